/* Case layout of a sweep (mixed-radix axes, the last fastest), sampled values and canonical ids. */
#include "host/sweep/sweep_cases.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/sweep/sweep_sample.h"
#include "host/util/ini_file.h"

static bool sampled(const sweep_param_t *p)
{
    return p->kind == SWEEP_RANDOM || p->kind == SWEEP_LHS;
}

static void add_param(sweep_axis_t *a, int i)
{
    a->param[a->nparams++] = i;
}

static int fail(char *err, size_t err_len, const sweep_file_t *sf, int line, const char *msg)
{
    if (line > 0)
        snprintf(err, err_len, "%s:%d: %s", sf->path, line, msg);
    else
        snprintf(err, err_len, "%s: %s", sf->path, msg);
    return -1;
}

int sweep_plan_make(sweep_plan_t *pl, const sweep_file_t *sf, char *err, size_t err_len)
{
    memset(pl, 0, sizeof *pl);
    pl->sf = sf;
    char msg[300];
    int first_sampled = -1;
    for (size_t i = 0; i < sf->count; i++)
        if (sampled(&sf->param[i]) && first_sampled < 0)
            first_sampled = (int)i;
    if (sf->samples > 0 && first_sampled < 0)
        return fail(err, err_len, sf, 0,
                    "[sweep] samples is given but no parameter is random or lhs");

    if (sf->combine == SWEEP_ZIP) {
        sweep_axis_t *a = &pl->axis[pl->axis_count++];
        int first = -1;
        for (size_t i = 0; i < sf->count; i++) {
            const sweep_param_t *p = &sf->param[i];
            if (p->fixed)
                continue;
            add_param(a, (int)i);
            if (sampled(p))
                continue;
            if (first < 0) {
                first = (int)i;
                a->size = p->count;
            } else if (p->count != a->size) {
                snprintf(msg, sizeof msg, "combine = zip: %s has %zu values, %s (line %d) has %zu",
                         p->name, p->count, sf->param[first].name, sf->param[first].line, a->size);
                return fail(err, err_len, sf, p->line, msg);
            }
        }
        if (first_sampled >= 0) {
            if (first < 0 && sf->samples <= 0)
                return fail(err, err_len, sf, sf->param[first_sampled].line,
                            "random and lhs need [sweep] samples = N");
            if (first >= 0 && sf->samples > 0 && (size_t)sf->samples != a->size) {
                snprintf(msg, sizeof msg,
                         "combine = zip: samples = %ld but the lists have %zu values", sf->samples,
                         a->size);
                return fail(err, err_len, sf, 0, msg);
            }
            if (first < 0)
                a->size = (size_t)sf->samples;
            pl->rows = a->size;
        }
        if (a->nparams == 0)
            pl->axis_count = 0;
    } else {
        if (first_sampled >= 0 && sf->samples <= 0)
            return fail(err, err_len, sf, sf->param[first_sampled].line,
                        "random and lhs need [sweep] samples = N");
        pl->rows = first_sampled >= 0 ? (size_t)sf->samples : 0;
        for (int pass = 0; pass < 3; pass++) { /* base-file lists, sample rows, option lists */
            if (pass == 1 && pl->rows) {
                sweep_axis_t *a = &pl->axis[pl->axis_count++];
                a->size = pl->rows;
                for (size_t i = 0; i < sf->count; i++)
                    if (sampled(&sf->param[i]))
                        add_param(a, (int)i);
            }
            for (size_t i = 0; pass != 1 && i < sf->count; i++) {
                const sweep_param_t *p = &sf->param[i];
                if (p->fixed || sampled(p) || p->option != (pass == 2))
                    continue;
                sweep_axis_t *a = &pl->axis[pl->axis_count++];
                a->size = p->count;
                add_param(a, (int)i);
            }
        }
    }
    sweep_axis_t *c = &pl->axis[pl->axis_count++];
    c->size = sf->cycle_count;
    c->cycle = true;

    double total = 1.0;
    for (size_t k = 0; k < pl->axis_count; k++)
        total *= (double)pl->axis[k].size;
    if (total > SWEEP_MAX_CASES) {
        snprintf(msg, sizeof msg, "%.0f cases: more than %d", total, SWEEP_MAX_CASES);
        return fail(err, err_len, sf, 0, msg);
    }
    pl->count = (size_t)total;
    for (size_t i = 0; i < sf->count; i++) {
        if (sf->param[i].kind != SWEEP_LHS)
            continue;
        pl->perm[i] = sweep_sample_lhs_perm(sf->seed, sf->param[i].name, pl->rows);
        if (!pl->perm[i])
            return fail(err, err_len, sf, 0, "out of memory");
    }
    return 0;
}

void sweep_plan_free(sweep_plan_t *pl)
{
    for (size_t i = 0; i < SWEEP_MAX_PARAMS; i++) {
        free(pl->perm[i]);
        pl->perm[i] = NULL;
    }
}

static void param_text(const sweep_plan_t *pl, int i, size_t pos, char *out, size_t len)
{
    const sweep_file_t *sf = pl->sf;
    const sweep_param_t *p = &sf->param[i];
    double x;
    switch (p->kind) {
    case SWEEP_RANDOM:
        x = sweep_sample_random(sf->seed, p->name, pos, p->lo, p->hi);
        sweep_number_text(x, out, len);
        break;
    case SWEEP_LHS:
        x = sweep_sample_lhs(sf->seed, p->name, pl->perm[i], pl->rows, pos, p->lo, p->hi);
        sweep_number_text(x, out, len);
        break;
    default:
        sweep_param_value(p, pos, out, len);
        break;
    }
}

static uint64_t fnv1a64(const char *s, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 0x100000001b3ull;
    return h;
}

void sweep_case_get(const sweep_plan_t *pl, size_t index, sweep_case_t *c)
{
    const sweep_file_t *sf = pl->sf;
    c->index = index;
    c->count = sf->count;
    c->cycle = sf->cycles[0];
    for (size_t i = 0; i < sf->count; i++) {
        c->param[i] = &sf->param[i];
        if (sf->param[i].fixed)
            snprintf(c->value[i], SWEEP_VALUE_MAX, "%s", sf->param[i].values[0]);
    }
    size_t rest = index;
    for (size_t k = pl->axis_count; k-- > 0;) {
        const sweep_axis_t *a = &pl->axis[k];
        size_t pos = rest % a->size;
        rest /= a->size;
        if (a->cycle)
            c->cycle = sf->cycles[pos];
        for (size_t j = 0; j < a->nparams; j++)
            param_text(pl, a->param[j], pos, c->value[a->param[j]], SWEEP_VALUE_MAX);
    }
    char text[SWEEP_MAX_PARAMS * (SWEEP_NAME_MAX + SWEEP_VALUE_MAX) + 1024];
    size_t n = sweep_case_canonical(pl, c, text, sizeof text);
    if (n >= sizeof text)
        n = sizeof text - 1;
    snprintf(c->id, sizeof c->id, "%016llx", (unsigned long long)fnv1a64(text, n));
}

size_t sweep_case_canonical(const sweep_plan_t *pl, const sweep_case_t *c, char *out, size_t len)
{
    size_t order[SWEEP_MAX_PARAMS];
    size_t count = c->count < SWEEP_MAX_PARAMS ? c->count : SWEEP_MAX_PARAMS;
    for (size_t i = 0; i < count; i++)
        order[i] = i;
    for (size_t i = 1; i < count; i++) /* insertion sort by name */
        for (size_t j = i;
             j > 0 && strcmp(c->param[order[j - 1]]->name, c->param[order[j]]->name) > 0; j--) {
            size_t t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    size_t used = 0;
    int w = snprintf(out, len, "command=%s\nbase=%s\ncycle=%s\n",
                     sweep_command_name(pl->sf->command), pl->sf->base, c->cycle);
    used = w > 0 ? (size_t)w : 0;
    for (size_t i = 0; i < count; i++) {
        w = snprintf(out + (used < len ? used : len), used < len ? len - used : 0, "%s=%s\n",
                     c->param[order[i]]->name, c->value[order[i]]);
        used += w > 0 ? (size_t)w : 0;
    }
    return used;
}

const char *sweep_case_value(const sweep_case_t *c, const char *name)
{
    for (size_t i = 0; i < c->count; i++)
        if (!strcmp(c->param[i]->name, name))
            return c->value[i];
    return NULL;
}

bool sweep_case_number(const sweep_case_t *c, const char *name, double *out)
{
    const char *v = sweep_case_value(c, name);
    return v && ini_parse_number(v, out);
}
