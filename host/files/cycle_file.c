/* Drive-cycle file loader: CSV with named columns or EPA two-column text; strict validation. */
#include "host/files/cycle_file.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/base/units.h"
#include "host/util/decimal.h"
#include "host/util/input_file.h"

const char *const cycle_builtin_names[] = {"udds", "hwfet", "us06",   "sc03", "nycc",
                                           "la92", "ftp75", "wltc3b", "nedc", NULL};

typedef enum { UNIT_MPS, UNIT_MPH, UNIT_KMH } speed_unit_t;

typedef struct {
    const char *label;
    char *err;
    size_t err_len;
    unsigned line;
    double t_prev_s, v_prev_mps; /* the previous sample as written (the stored one is a float) */
} parse_ctx_t;

#define CYCLE_MAX_FIELDS 16
/* Beyond these the float samples lose their meaning (a 1e39 s time is inf as a float, float time
 * steps at 1e6 s are 0.06 s) and a run would never end: refused with the line named. */
#define CYCLE_MAX_ABS_TIME_S 1e6
#define CYCLE_MAX_SPEED_MPS 200.0

static int fail(parse_ctx_t *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(parse_ctx_t *p, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (p->line)
        snprintf(p->err, p->err_len, "%s:%u: %s", p->label, p->line, msg);
    else
        snprintf(p->err, p->err_len, "%s: %s", p->label, msg);
    return -1;
}

static bool file_exists(const char *path)
{
    return access(path, R_OK) == 0;
}

const char *hevlab_data_dir(void)
{
    static char dir[PATH_MAX];
    const char *env = getenv("HEVLAB_DATA");
    if (env && *env)
        return env;
    if (dir[0])
        return dir;
    /* Look upwards from the executable (build/host/hevlab -> ./data), then the working dir. */
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        for (int up = 0; up < 5; up++) {
            char *slash = strrchr(exe, '/');
            if (!slash)
                break;
            *slash = '\0';
            char probe[PATH_MAX + 32];
            snprintf(probe, sizeof probe, "%s/data/cycles/udds.csv", exe);
            if (file_exists(probe) && strlen(exe) + 6 < sizeof dir) {
                snprintf(dir, sizeof dir, "%.*s/data", (int)(sizeof dir - 6), exe);
                return dir;
            }
        }
    }
    if (file_exists("/usr/share/hevlab/cycles/udds.csv"))
        snprintf(dir, sizeof dir, "/usr/share/hevlab");
    else
        snprintf(dir, sizeof dir, "data");
    return dir;
}

/* Splits a line into fields on commas (if any) or whitespace; strips quotes and blanks. */
static int split_fields(char *line, char **fields, int max_fields)
{
    bool commas = strchr(line, ',') != NULL;
    int n = 0;
    char *s = line;
    while (*s && n < max_fields) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s)
            break;
        char *start = s;
        if (commas) {
            bool quoted = false;
            while (*s && (quoted || *s != ',')) {
                if (*s == '"')
                    quoted = !quoted;
                s++;
            }
        } else {
            while (*s && *s != ' ' && *s != '\t')
                s++;
        }
        char *end = s;
        if (*s)
            *s++ = '\0';
        while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
            *--end = '\0';
        if (*start == '"' && end > start + 1 && end[-1] == '"') {
            start++;
            end[-1] = '\0';
        }
        fields[n++] = start;
    }
    return n;
}

static bool parse_number(const char *s, double *out)
{
    double v;
    const char *end = decimal_parse(s, &v);
    if (!end) { /* inf and nan get their own message ("not finite"); hexadecimal is refused */
        char *e;
        errno = 0;
        v = strtod(s, &e);
        if (e == s || errno == ERANGE || isfinite(v))
            return false;
        end = e;
    }
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return false;
    *out = v;
    return true;
}

static bool is_data_line(char *copy)
{
    char *fields[CYCLE_MAX_FIELDS];
    int n = split_fields(copy, fields, CYCLE_MAX_FIELDS);
    double v;
    return n >= 1 && parse_number(fields[0], &v);
}

static void lower(char *s)
{
    for (; *s; s++)
        *s = (char)tolower((unsigned char)*s);
}

typedef struct {
    int time_col;
    int speed_col;
    speed_unit_t unit;
    bool have_header;
} layout_t;

/* Reads the header lines (all lines before the first numeric one). */
static int parse_header(parse_ctx_t *p, char *header, layout_t *lay)
{
    char *fields[CYCLE_MAX_FIELDS];
    lower(header);
    int n = split_fields(header, fields, CYCLE_MAX_FIELDS);
    lay->time_col = -1;
    lay->speed_col = -1;
    for (int i = 0; i < n; i++) {
        const char *f = fields[i];
        if (lay->time_col < 0 && (!strncmp(f, "time", 4) || strstr(f, "test time")))
            lay->time_col = i;
        else if (lay->speed_col < 0 &&
                 (strstr(f, "speed") || strstr(f, "mph") || strstr(f, "km/h"))) {
            lay->speed_col = i;
            if (strstr(f, "mph"))
                lay->unit = UNIT_MPH;
            else if (strstr(f, "kmh") || strstr(f, "km/h") || strstr(f, "kph"))
                lay->unit = UNIT_KMH;
            else if (strstr(f, "mps") || strstr(f, "m/s"))
                lay->unit = UNIT_MPS;
            else
                return fail(
                    p,
                    "speed column '%s' does not name its unit (speed_mps, speed_mph or speed_kmh)",
                    f);
        }
    }
    if (lay->time_col < 0)
        return fail(p, "missing column time_s in the header");
    /* The time column must be in seconds: time_ms or time_min read as seconds would be a cycle
     * 1000 times too long or 60 times too short, with no error. */
    const char *tc = fields[lay->time_col];
    if (strcmp(tc, "time") && strcmp(tc, "time_s") && strcmp(tc, "time (s)") &&
        strcmp(tc, "time [s]") && !strstr(tc, "sec"))
        return fail(p, "time column '%s' does not say seconds (time_s)", tc);
    if (lay->speed_col < 0)
        return fail(p, "missing column speed_mps, speed_mph or speed_kmh in the header");
    lay->have_header = true;
    return 0;
}

static int push_sample(parse_ctx_t *p, cycle_data_t *out, uint32_t *cap, double t, double v)
{
    if (out->count == *cap) {
        uint32_t ncap = *cap ? *cap * 2 : 2048;
        float *nt = realloc(out->time_s, ncap * sizeof(float));
        if (!nt)
            return fail(p, "out of memory");
        out->time_s = nt;
        float *nv = realloc(out->speed_mps, ncap * sizeof(float));
        if (!nv)
            return fail(p, "out of memory");
        out->speed_mps = nv;
        *cap = ncap;
    }
    out->time_s[out->count] = (float)t;
    out->speed_mps[out->count] = (float)v;
    out->count++;
    return 0;
}

static int parse_data_line(parse_ctx_t *p, char *line, const layout_t *lay, cycle_data_t *out,
                           uint32_t *cap)
{
    char *fields[CYCLE_MAX_FIELDS];
    int n = split_fields(line, fields, CYCLE_MAX_FIELDS);
    int need = (lay->time_col > lay->speed_col ? lay->time_col : lay->speed_col) + 1;
    if (n < need)
        return fail(p, "missing column: %d field(s), expected at least %d", n, need);
    double t, v;
    if (!parse_number(fields[lay->time_col], &t))
        return fail(p, "time '%s' is not a number", fields[lay->time_col]);
    if (!parse_number(fields[lay->speed_col], &v))
        return fail(p, "speed '%s' is not a number", fields[lay->speed_col]);
    if (!isfinite(t))
        return fail(p, "time is not finite (%s)", fields[lay->time_col]);
    if (!isfinite(v))
        return fail(p, "speed is not finite (%s)", fields[lay->speed_col]);
    if (v < 0.0)
        return fail(p, "negative speed %s", fields[lay->speed_col]);
    if (fabs(t) > CYCLE_MAX_ABS_TIME_S)
        return fail(p, "time %s s is beyond the %g s limit", fields[lay->time_col],
                    CYCLE_MAX_ABS_TIME_S);
    if (lay->unit == UNIT_MPH)
        v *= (double)UNITS_MPS_PER_MPH;
    else if (lay->unit == UNIT_KMH)
        v /= 3.6;
    if (v > CYCLE_MAX_SPEED_MPS)
        return fail(p, "speed %s is beyond the %g m/s limit", fields[lay->speed_col],
                    CYCLE_MAX_SPEED_MPS);
    if (out->count == 0 && t != 0.0)
        /* drive_cycle reads times from the first sample: t = 100 s would silently become 0 */
        return fail(p,
                    "the first sample is at t = %s s: a cycle starts at t = 0 s (shift its times)",
                    fields[lay->time_col]);
    if (out->count > 0) {
        /* compared as written, then as the float samples the cycle keeps */
        double t_prev = p->t_prev_s;
        double v_prev = p->v_prev_mps;
        if (t == t_prev)
            return fail(p, "duplicate time %g s", t);
        if (t < t_prev)
            return fail(p, "time goes backwards (%.9g s after %.9g s)", t, t_prev);
        if ((float)t <= out->time_s[out->count - 1])
            return fail(p,
                        "time %.9g s is too close to the previous %.9g s: as float samples they "
                        "are the same instant",
                        t, t_prev);
        double a = (v - v_prev) / (t - t_prev);
        if (fabs(a) > (double)CYCLE_FILE_MAX_ACCEL_MPS2)
            return fail(p,
                        fabs(a) < 1e6
                            ? "acceleration %.2f m/s^2 beyond the %g m/s^2 limit (from t = %g s)"
                            : "acceleration %.3g m/s^2 beyond the %g m/s^2 limit (from t = %g s)",
                        a, (double)CYCLE_FILE_MAX_ACCEL_MPS2, t_prev);
    }
    p->t_prev_s = t;
    p->v_prev_mps = v;
    return push_sample(p, out, cap, t, v);
}

int cycle_parse(const char *label, const char *text, size_t len, cycle_data_t *out, char *err,
                size_t err_len)
{
    parse_ctx_t p = {.label = label, .err = err, .err_len = err_len};
    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", label);
    if (len > CYCLE_FILE_MAX_BYTES)
        return fail(&p, "file of %zu bytes is over the %u-byte limit", len, CYCLE_FILE_MAX_BYTES);
    layout_t lay = {0};
    char header[CYCLE_FILE_MAX_LINE * 3 + 4] = "";
    uint32_t cap = 0;
    size_t pos = 0;
    if (len >= 3 && !memcmp(text, "\xef\xbb\xbf", 3))
        pos = 3; /* a UTF-8 byte-order mark (spreadsheet exports) is not part of the header */
    bool any_line = false;
    while (pos < len) {
        p.line++;
        size_t end = pos;
        while (end < len && text[end] != '\n')
            end++;
        size_t n = end - pos;
        if (n > 0 && text[pos + n - 1] == '\r')
            n--;
        if (n > CYCLE_FILE_MAX_LINE) {
            cycle_free(out);
            return fail(&p, "line longer than %d characters", CYCLE_FILE_MAX_LINE);
        }
        char line[CYCLE_FILE_MAX_LINE + 1];
        memcpy(line, text + pos, n);
        line[n] = '\0';
        pos = end + 1;
        if (memchr(line, '\0', n)) {
            cycle_free(out);
            return fail(&p, "binary data (NUL byte) in the file");
        }
        char *s = line;
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s || *s == '#')
            continue;
        any_line = true;
        char probe[CYCLE_FILE_MAX_LINE + 1];
        strcpy(probe, s);
        if (!lay.have_header) {
            if (!is_data_line(probe)) {
                if (strlen(header) + strlen(s) + 2 < sizeof header && p.line <= 3) {
                    /* Header lines accumulate: EPA files have a title line, then the names. */
                    strcpy(header, s);
                    continue;
                }
                cycle_free(out);
                return fail(&p, "unexpected text before the data: '%.60s'", s);
            }
            if (!header[0]) {
                cycle_free(out);
                return fail(&p, "no header line naming the columns (e.g. time_s,speed_mps)");
            }
            unsigned data_line = p.line;
            p.line--;
            if (parse_header(&p, header, &lay) != 0) {
                cycle_free(out);
                return -1;
            }
            p.line = data_line;
        }
        if (parse_data_line(&p, s, &lay, out, &cap) != 0) {
            cycle_free(out);
            return -1;
        }
    }
    p.line = 0;
    if (!any_line) {
        cycle_free(out);
        return fail(&p, "empty file");
    }
    if (out->count == 0) {
        cycle_free(out);
        return fail(&p, "no data lines after the header");
    }
    if (out->count < 2) {
        cycle_free(out);
        return fail(&p, "fewer than 2 samples");
    }
    if (drive_cycle_init_array(&out->cycle, out->time_s, out->speed_mps, out->count, 1.0f) !=
        CORE_OK) {
        cycle_free(out);
        return fail(&p, "times are not strictly increasing");
    }
    return 0;
}

static bool is_builtin(const char *name)
{
    for (const char *const *b = cycle_builtin_names; *b; b++)
        if (!strcmp(*b, name))
            return true;
    return false;
}

int cycle_load(const char *name_or_path, cycle_data_t *out, char *err, size_t err_len)
{
    char path[PATH_MAX];
    memset(out, 0, sizeof *out);
    if (is_builtin(name_or_path))
        snprintf(path, sizeof path, "%s/cycles/%s.csv", hevlab_data_dir(), name_or_path);
    else
        snprintf(path, sizeof path, "%s", name_or_path);
    char why[128];
    FILE *f = input_file_open(path, why, sizeof why);
    if (!f) {
        if (!strchr(name_or_path, '/') && !strchr(name_or_path, '.'))
            snprintf(err, err_len,
                     "%s: unknown cycle (built-in: udds hwfet us06 sc03 nycc la92 "
                     "ftp75 wltc3b nedc) and no such file",
                     name_or_path);
        else
            snprintf(err, err_len, "%s: cannot open: %s", path, why);
        return -1;
    }
    /* As much as the file holds (one byte more shows a file that grew past the limit), not
     * the limit for every file */
    struct stat st;
    size_t want = CYCLE_FILE_MAX_BYTES + 1u;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && (uintmax_t)st.st_size < want)
        want = (size_t)st.st_size + 1u;
    char *buf = malloc(want);
    if (!buf) {
        fclose(f);
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    size_t len = fread(buf, 1, want, f);
    int read_errno = ferror(f) ? (errno ? errno : EIO) : 0;
    fclose(f);
    if (read_errno) {
        free(buf);
        snprintf(err, err_len, "%s: cannot read: %s", path, strerror(read_errno));
        return -1;
    }
    if (len == want && want <= CYCLE_FILE_MAX_BYTES) {
        free(buf);
        snprintf(err, err_len, "%s: the file grew while it was read", path);
        return -1;
    }
    if (len > CYCLE_FILE_MAX_BYTES) {
        free(buf);
        snprintf(err, err_len, "%s: file is over the %u-byte limit", path, CYCLE_FILE_MAX_BYTES);
        return -1;
    }
    int rc = cycle_parse(path, buf, len, out, err, err_len);
    free(buf);
    if (rc == 0) {
        const char *base = strrchr(name_or_path, '/');
        base = base ? base + 1 : name_or_path;
        snprintf(out->name, sizeof out->name, "%.*s", (int)strcspn(base, "."), base);
        snprintf(out->path, sizeof out->path, "%.*s", (int)sizeof out->path - 1, path);
    }
    return rc;
}

void cycle_free(cycle_data_t *c)
{
    free(c->time_s);
    free(c->speed_mps);
    c->time_s = NULL;
    c->speed_mps = NULL;
    c->count = 0;
}
