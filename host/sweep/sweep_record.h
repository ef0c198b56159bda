/* Case records of a sweep's outputs: DIR/parts/WRITER.tsv, one whole line per case, and reading
 * them back. */
#ifndef SWEEP_RECORD_H
#define SWEEP_RECORD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/sweep/sweep_result.h"

/* Opens (creates, appends to) DIR/parts/NAME.tsv; a file descriptor, or -1 with err. Every
 * writer (a local worker, a Slurm task's worker) has a file of its own. */
int sweep_record_open(const char *dir, const char *name, char *err, size_t err_len);

/* "R\tID\tok|failed\tSECONDS\tERROR\tNAME=VALUE\t...\n" in one write(): a killed writer leaves
 * whole lines (and at worst one unterminated tail, which readers ignore). 0 or -1. */
int sweep_record_put(int fd, const char *id, const sweep_result_t *r);
/* "S\tID\n": the case has started (long cases: status shows them running). 0 or -1. */
int sweep_record_start(int fd, const char *id);

typedef enum { SWEEP_REC_STARTED, SWEEP_REC_FAILED, SWEEP_REC_OK } sweep_rec_state_t;

typedef struct {
    uint64_t key;            /* the id's 64 bits; 0 = empty slot */
    sweep_rec_state_t state; /* the best record of the id: ok > failed > started */
    char *rest;              /* "SECONDS\tERROR\tNAME=VALUE..." of that record (malloc'd) */
} sweep_rec_t;

typedef struct {
    sweep_rec_t *slot; /* open addressing on key */
    size_t cap, count;
} sweep_records_t;

/* Reads every DIR/parts/WRITER.tsv (none yet: an empty set). 0, or -1 with err. */
int sweep_records_read(sweep_records_t *rs, const char *dir, char *err, size_t err_len);
void sweep_records_free(sweep_records_t *rs);
/* The record of a case id (16 hex digits), or NULL. */
const sweep_rec_t *sweep_records_find(const sweep_records_t *rs, const char *id);
/* The record's error and figures back into a result (seconds too). */
void sweep_record_result(const sweep_rec_t *rec, sweep_result_t *r);

#endif
