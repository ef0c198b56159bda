/* The cases of a sweep: grid or zip of lists, ranges and sampled rows, times the cycles; stable
 * ids. */
#ifndef SWEEP_CASES_H
#define SWEEP_CASES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/sweep/sweep_file.h"

typedef struct {
    size_t size; /* values along this axis */
    size_t nparams;
    int param[SWEEP_MAX_PARAMS]; /* indices into sf->param that move with this axis */
    bool cycle;                  /* the cycles axis (always the last, fastest) */
} sweep_axis_t;

typedef struct {
    const sweep_file_t *sf;
    size_t count; /* cases */
    size_t rows;  /* rows of the random/lhs design (0: none) */
    size_t axis_count;
    sweep_axis_t axis[SWEEP_MAX_PARAMS + 2];
    uint32_t *perm[SWEEP_MAX_PARAMS]; /* the lhs permutation of each lhs parameter */
} sweep_plan_t;

typedef struct {
    size_t index; /* 0 .. count-1 in plan order */
    size_t count; /* assignments: every [fixed] and [vary] entry, in file order */
    const sweep_param_t *param[SWEEP_MAX_PARAMS];
    char value[SWEEP_MAX_PARAMS][SWEEP_VALUE_MAX];
    const char *cycle;
    char id[17]; /* 16 hex digits: FNV-1a 64 of the canonical text */
} sweep_case_t;

/* Lays out the cases. Grid: one axis per list/range parameter of the base file (file order),
 * then the sample rows, then the option lists/ranges, then the cycles (the last axis moves
 * fastest, so that consecutive cases share a base-file variant). Zip: every list/range and the
 * sample rows move together (equal lengths), times the cycles. 0, or -1 with "FILE:LINE:
 * problem" in err. */
int sweep_plan_make(sweep_plan_t *pl, const sweep_file_t *sf, char *err, size_t err_len);
void sweep_plan_free(sweep_plan_t *pl);

/* Case index (< pl->count): its assignments, cycle and id. */
void sweep_case_get(const sweep_plan_t *pl, size_t index, sweep_case_t *c);

/* The canonical text the id is the hash of: "command=..\nbase=..\ncycle=..\n" then every
 * assignment "name=value\n" sorted by name. Returns its length (as snprintf). */
size_t sweep_case_canonical(const sweep_plan_t *pl, const sweep_case_t *c, char *out, size_t len);

/* The value a case gives to name, or NULL. */
const char *sweep_case_value(const sweep_case_t *c, const char *name);
/* The case's value of name as a number (the run options are checked as numbers in their
 * ranges when the sweep file loads, host/sweep/sweep_options): false when it has none. */
bool sweep_case_number(const sweep_case_t *c, const char *name, double *out);

#endif
