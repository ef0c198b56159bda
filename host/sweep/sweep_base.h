/* The base file of a sweep: read once, a case's keys applied, checked by the command's own loader.
 */
#ifndef SWEEP_BASE_H
#define SWEEP_BASE_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>

#include "common/vehicle/vehicle.h"
#include "host/sweep/sweep_cases.h"

typedef struct {
    const sweep_file_t *sf;
    char path[PATH_MAX];    /* the base file, resolved (a bare name: data/vehicles or data/hev) */
    char *text;             /* its contents */
    char scratch[PATH_MAX]; /* a private file the loaders read merged texts from */
    int fd;                 /* the scratch file's, when it is in memory (memfd); else -1 */
} sweep_base_t;

/* Reads the base file. 0, or -1 with "FILE: problem" in err. */
int sweep_base_open(sweep_base_t *b, const sweep_file_t *sf, char *err, size_t err_len);
void sweep_base_close(sweep_base_t *b);

/* The base text with the case's base-file keys (section.key = value); malloc'd, NULL if out of
 * memory. Options (names without a dot) are not base-file keys and are left out. */
char *sweep_base_apply(const sweep_base_t *b, const sweep_case_t *c);

/* Loads a merged text through the command's loaders (vehicle_file; bench sim also plant_file;
 * hev sim hev_car_file). 0, or -1 with the loader's message (its file and line dropped) in msg
 * and *of_a_line (may be NULL) telling whether the loader named a line (a key or value it
 * refuses) rather than the whole set (keys that do not fit together). v receives the vehicle
 * for road and bench sim (may be NULL). */
int sweep_base_load(sweep_base_t *b, const char *text, vehicle_params_t *v, char *msg, size_t len,
                    bool *of_a_line);

/* Every [fixed] value and every value of every [vary] parameter (a range's ends beyond 100
 * values, a sample's LO and HI) over the base file, one at a time, through the loaders; and the
 * cycles through the cycle loader. What the loader refuses on a line (a key it does not know,
 * a value out of its range or not a number) is refused by name; a set that does not fit
 * together (the loader names no line) is left to the cases, which then fail with it. 0, or -1
 * with "SWEEP:LINE: NAME = VALUE: the loader's message" in err. */
int sweep_base_validate(sweep_base_t *b, const sweep_plan_t *pl, char *err, size_t err_len);

#endif
