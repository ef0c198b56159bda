/* Sweep files (INI): the command, its base file, the cycles, fixed settings and the parameters to
 * vary. */
#ifndef SWEEP_FILE_H
#define SWEEP_FILE_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define SWEEP_MAX_PARAMS 32 /* [fixed] + [vary] entries */
#define SWEEP_MAX_LIST 64   /* values of one list */
#define SWEEP_MAX_CYCLES 32
#define SWEEP_MAX_RANGE 1000000 /* values of one range */
#define SWEEP_MAX_SAMPLES 10000000
#define SWEEP_MAX_CASES 100000000
#define SWEEP_NAME_MAX 64  /* "section.key" or an option name, with the NUL */
#define SWEEP_VALUE_MAX 64 /* one value as text, with the NUL */

typedef enum { SWEEP_CMD_ROAD, SWEEP_CMD_BENCH, SWEEP_CMD_HEV } sweep_command_t;
typedef enum { SWEEP_GRID, SWEEP_ZIP } sweep_combine_t;
typedef enum {
    SWEEP_LIST,   /* list V1 V2 ...: the values as written (numbers canonicalised, %.10g) */
    SWEEP_RANGE,  /* range LO HI step S: LO + i S for i = 0 .. floor((HI - LO) / S) */
    SWEEP_RANDOM, /* random LO HI: uniform in [LO, HI), one draw per sample (seeded) */
    SWEEP_LHS,    /* lhs LO HI: Latin hypercube over [LO, HI): one sample per stratum */
} sweep_kind_t;

typedef struct {
    char name[SWEEP_NAME_MAX]; /* "brake.regen_limit_nm" (a key of the base file) or an option */
    bool option;               /* no dot: a setting of the command (sweep_options) */
    bool fixed;                /* from [fixed]: one value in every case */
    int line;                  /* in the sweep file */
    sweep_kind_t kind;
    size_t count;                    /* values of a list or range (1 for a [fixed] entry) */
    char (*values)[SWEEP_VALUE_MAX]; /* list values (malloc'd) */
    double lo, hi, step;             /* range, random, lhs */
} sweep_param_t;

typedef struct {
    char path[PATH_MAX];
    sweep_command_t command;
    char base[512]; /* the base file as written: vehicle/bench file or car file */
    char cycles[SWEEP_MAX_CYCLES][128];
    size_t cycle_count;
    sweep_combine_t combine;
    long samples; /* rows of the random/lhs design; 0 = not given */
    uint32_t seed;
    bool keep_traces;                      /* bench/hev cases keep trace.csv (default: removed) */
    sweep_param_t param[SWEEP_MAX_PARAMS]; /* [fixed] and [vary] entries in file order */
    size_t fixed_count, count;
} sweep_file_t;

/* Reads and checks a sweep file (not the base file: sweep_validate does that). 0, or -1 with
 * one line "FILE:LINE: problem" in err. sweep_file_free() releases what it allocated, also after
 * a failure. */
int sweep_file_load(const char *path, sweep_file_t *sf, char *err, size_t err_len);
void sweep_file_free(sweep_file_t *sf);

/* Value i (0 .. count-1) of a list or range parameter as canonical text. */
void sweep_param_value(const sweep_param_t *p, size_t i, char *out, size_t len);
/* Canonical text of a number: %.10g, "-0" as "0". */
void sweep_number_text(double x, char *out, size_t len);

/* "road", "bench sim", "hev sim". */
const char *sweep_command_name(sweep_command_t c);

#endif
