/* Case records: whole lines appended with one write() each; read back into a hash on the case id.
 */
#include "host/sweep/sweep_record.h"
#include "host/util/ini_file.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sweep_record_open(const char *dir, const char *name, char *err, size_t err_len)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/parts", dir);
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    snprintf(path, sizeof path, "%s/parts/%s.tsv", dir, name);
    int fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    if (fd < 0)
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
    return fd;
}

static int write_all(int fd, const char *s, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

int sweep_record_put(int fd, const char *id, const sweep_result_t *r)
{
    char line[SWEEP_MAX_FIGURES * (SWEEP_FIGURE_NAME + SWEEP_FIGURE_VALUE + 2) + 600];
    int n = snprintf(line, sizeof line, "R\t%s\t%s\t%.6f\t%s", id, r->ok ? "ok" : "failed",
                     r->seconds, r->error);
    for (size_t i = 0; i < r->count && n > 0 && (size_t)n < sizeof line; i++)
        n += snprintf(line + n, sizeof line - (size_t)n, "\t%s=%s", r->name[i], r->value[i]);
    if (n < 0 || (size_t)n + 2 > sizeof line)
        return -1;
    line[n++] = '\n';
    return write_all(fd, line, (size_t)n);
}

int sweep_record_start(int fd, const char *id)
{
    char line[40];
    int n = snprintf(line, sizeof line, "S\t%s\n", id);
    return write_all(fd, line, (size_t)n);
}

static uint64_t key_of(const char *id, size_t len)
{
    if (len != 16)
        return 0;
    uint64_t k = 0;
    for (size_t i = 0; i < 16; i++) {
        char c = id[i];
        int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0)
            return 0;
        k = k << 4 | (uint64_t)d;
    }
    return k ? k : 1; /* 0 marks an empty slot */
}

static sweep_rec_t *slot_of(const sweep_records_t *rs, uint64_t key)
{
    size_t i = (size_t)(key * 0x9E3779B97F4A7C15ull) & (rs->cap - 1);
    while (rs->slot[i].key && rs->slot[i].key != key)
        i = (i + 1) & (rs->cap - 1);
    return &rs->slot[i];
}

static int grow(sweep_records_t *rs)
{
    size_t cap = rs->cap ? rs->cap * 2 : 1024;
    sweep_rec_t *old = rs->slot;
    size_t old_cap = rs->cap;
    rs->slot = calloc(cap, sizeof *rs->slot);
    if (!rs->slot) {
        rs->slot = old;
        return -1;
    }
    rs->cap = cap;
    for (size_t i = 0; i < old_cap; i++)
        if (old[i].key)
            *slot_of(rs, old[i].key) = old[i];
    free(old);
    return 0;
}

/* One whole line (without its newline). Unknown or damaged lines are skipped. */
static int add_line(sweep_records_t *rs, char *line)
{
    sweep_rec_state_t st;
    char *id = line + 2, *rest = NULL;
    if (line[0] == 'S' && line[1] == '\t') {
        st = SWEEP_REC_STARTED;
    } else if (line[0] == 'R' && line[1] == '\t') {
        char *t1 = strchr(id, '\t');
        if (!t1)
            return 0;
        *t1 = '\0';
        char *state = t1 + 1, *t2 = strchr(state, '\t');
        if (!t2)
            return 0;
        *t2 = '\0';
        st = !strcmp(state, "ok") ? SWEEP_REC_OK : SWEEP_REC_FAILED;
        rest = t2 + 1;
    } else {
        return 0;
    }
    uint64_t key = key_of(id, strlen(id));
    if (!key)
        return 0;
    if ((rs->count + 1) * 2 > rs->cap && grow(rs) != 0)
        return -1;
    sweep_rec_t *s = slot_of(rs, key);
    if (s->key && s->state >= st)
        return 0;
    char *copy = rest ? strdup(rest) : NULL;
    if (rest && !copy)
        return -1;
    if (!s->key)
        rs->count++;
    free(s->rest);
    *s = (sweep_rec_t){key, st, copy};
    return 0;
}

static int read_file(sweep_records_t *rs, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    int rc = 0;
    while (rc == 0 && (n = getline(&line, &cap, f)) > 0) {
        if (line[n - 1] != '\n')
            break; /* the unfinished tail of a killed writer */
        line[n - 1] = '\0';
        rc = add_line(rs, line);
    }
    free(line);
    fclose(f);
    return rc;
}

int sweep_records_read(sweep_records_t *rs, const char *dir, char *err, size_t err_len)
{
    memset(rs, 0, sizeof *rs);
    if (grow(rs) != 0) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/parts", dir);
    DIR *d = opendir(path);
    if (!d)
        return errno == ENOENT
                   ? 0
                   : (snprintf(err, err_len, "%s: cannot read: %s", path, strerror(errno)), -1);
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d))) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".tsv"))
            continue;
        snprintf(path, sizeof path, "%s/parts/%s", dir, e->d_name);
        if (read_file(rs, path) != 0) {
            snprintf(err, err_len, "%s: cannot read (or out of memory)", path);
            rc = -1;
        }
    }
    closedir(d);
    return rc;
}

void sweep_records_free(sweep_records_t *rs)
{
    for (size_t i = 0; i < rs->cap; i++)
        free(rs->slot[i].rest);
    free(rs->slot);
    memset(rs, 0, sizeof *rs);
}

const sweep_rec_t *sweep_records_find(const sweep_records_t *rs, const char *id)
{
    uint64_t key = key_of(id, strlen(id));
    if (!key || !rs->cap)
        return NULL;
    const sweep_rec_t *s = slot_of(rs, key);
    return s->key ? s : NULL;
}

void sweep_record_result(const sweep_rec_t *rec, sweep_result_t *r)
{
    sweep_result_clear(r);
    r->ok = rec->state == SWEEP_REC_OK;
    if (!rec->rest)
        return;
    char buf[SWEEP_MAX_FIGURES * (SWEEP_FIGURE_NAME + SWEEP_FIGURE_VALUE + 2) + 600];
    snprintf(buf, sizeof buf, "%s", rec->rest);
    char *save = NULL;
    char *f = buf, *tab = strchr(f, '\t');
    if (tab)
        *tab = '\0';
    if (!ini_parse_number(f, &r->seconds)) /* a record cut or edited by hand: no time */
        r->seconds = 0.0;
    if (!tab)
        return;
    f = tab + 1;
    tab = strchr(f, '\t');
    if (tab)
        *tab = '\0';
    snprintf(r->error, sizeof r->error, "%s", f);
    if (!tab)
        return;
    for (char *t = strtok_r(tab + 1, "\t", &save); t; t = strtok_r(NULL, "\t", &save)) {
        char *eq = strchr(t, '=');
        if (!eq)
            continue;
        *eq = '\0';
        sweep_result_text(r, t, eq + 1);
    }
}
