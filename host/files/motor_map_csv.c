/* Motor efficiency map files: a CSV grid (docs/parameters.md, [motor] efficiency_map). */
#include "host/files/motor_map_csv.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/base/units.h"
#include "host/files/csv_reader.h"
#include "host/util/printable.h"
#include "host/util/ini_file.h"

#define MAP_HEADER "speed_rpm/torque_nm"

static int field_fail(const char *path, const csv_field_t *f, char *err, size_t len,
                      const char *what)
{
    snprintf(err, len, "%s:%d:%d: %s", path, f->line, f->column, what);
    return -1;
}

static int number(const char *path, const csv_field_t *f, double lo, double hi, double *out,
                  char *err, size_t len, const char *what)
{
    char msg[160];
    if (!ini_parse_number(f->text, out)) {
        char shown[48];
        snprintf(msg, sizeof msg, "%s '%s' is not a number", what,
                 printable_text(f->text, shown, sizeof shown));
        return field_fail(path, f, err, len, msg);
    }
    if (*out < lo || *out > hi) {
        char shown[48];
        snprintf(msg, sizeof msg, "%s %s is outside %g .. %g", what,
                 printable_text(f->text, shown, sizeof shown), lo, hi);
        return field_fail(path, f, err, len, msg);
    }
    return 0;
}

int motor_map_csv_load(const char *path, motor_map_t *out, char *err, size_t err_len)
{
    *out = (motor_map_t){0};
    csv_table_t t;
    if (csv_read(path, &t, err, err_len) != 0)
        return -1;
    int rc = -1;
    size_t r = 0;
    while (r < t.count && t.records[r].fields[0].text[0] == '#')
        r++;
    if (r == t.count) {
        snprintf(err, err_len, "%s: no header row '" MAP_HEADER ",T1,T2,...'", path);
        goto done;
    }
    const csv_record_t *h = &t.records[r++];
    if (strcmp(h->fields[0].text, MAP_HEADER) != 0) {
        field_fail(path, &h->fields[0], err, err_len,
                   "the header row starts with '" MAP_HEADER "' (then the torques in N m)");
        goto done;
    }
    if (h->count - 1 < 2 || h->count - 1 > MOTOR_MAP_MAX_TORQUES) {
        field_fail(path, &h->fields[0], err, err_len, "the map needs 2 to 24 torques");
        goto done;
    }
    out->torque_count = (unsigned char)(h->count - 1);
    for (size_t j = 1; j < h->count; j++) {
        double x;
        if (number(path, &h->fields[j], -1e5, 1e5, &x, err, err_len, "torque") != 0)
            goto done;
        out->torque_nm[j - 1] = (float)x;
        if (j > 1 && !(out->torque_nm[j - 1] > out->torque_nm[j - 2])) {
            field_fail(path, &h->fields[j], err, err_len, "torques must increase");
            goto done;
        }
    }
    for (; r < t.count; r++) {
        const csv_record_t *row = &t.records[r];
        if (row->fields[0].text[0] == '#')
            continue;
        if (row->count != h->count) {
            char msg[120];
            snprintf(msg, sizeof msg, "row has %zu fields, the header %zu", row->count, h->count);
            field_fail(path, &row->fields[0], err, err_len, msg);
            goto done;
        }
        if (out->speed_count == MOTOR_MAP_MAX_SPEEDS) {
            field_fail(path, &row->fields[0], err, err_len, "more than 24 speeds");
            goto done;
        }
        unsigned i = out->speed_count;
        double rpm;
        if (number(path, &row->fields[0], 0.0, 1e6, &rpm, err, err_len, "speed") != 0)
            goto done;
        out->speed_radps[i] = radps_from_rpm((float)rpm);
        if (i > 0 && !(out->speed_radps[i] > out->speed_radps[i - 1])) {
            field_fail(path, &row->fields[0], err, err_len, "speeds must increase");
            goto done;
        }
        for (size_t j = 1; j < row->count; j++) {
            double e;
            if (number(path, &row->fields[j], 1e-6, 1.0, &e, err, err_len, "efficiency") != 0)
                goto done;
            out->eff[i][j - 1] = (float)e;
        }
        out->speed_count++;
    }
    if (out->speed_count < 2) {
        snprintf(err, err_len, "%s: the map needs 2 to 24 speed rows", path);
        goto done;
    }
    rc = motor_map_validate(out) == CORE_OK ? 0 : -1;
    if (rc != 0)
        snprintf(err, err_len, "%s: the map is inconsistent", path);
done:
    csv_free(&t);
    if (rc != 0)
        *out = (motor_map_t){0};
    return rc;
}
