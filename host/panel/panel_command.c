/* Command parsing for POST /api/command: one table of commands, one of setting members. */
#include "host/panel/panel_command.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "host/panel/panel_json.h"
#include "host/util/printable.h"

typedef enum { ARG_NAME, ARG_WINDOW, ARG_FRAC, ARG_BOOL, ARG_SCALE, ARG_DIAL } arg_kind_t;

typedef struct {
    const char *key;
    arg_kind_t kind;
    unsigned flag; /* PANEL_SET_*, 0 for the dial value */
    size_t offset; /* into panel_settings_t (names, numbers, bool) */
} member_t;

#define S_OFF(f) offsetof(panel_settings_t, f)
static const member_t settings_members[] = {
    {"config", ARG_NAME, PANEL_SET_CONFIG, S_OFF(config)},
    {"mode", ARG_NAME, PANEL_SET_MODE, S_OFF(mode)},
    {"cycle", ARG_NAME, PANEL_SET_CYCLE, S_OFF(cycle)},
    {"soc_window", ARG_WINDOW, PANEL_SET_SOC_WINDOW, S_OFF(soc_low_frac)},
    {"cs_level", ARG_FRAC, PANEL_SET_CS, S_OFF(cs_soc_frac)},
    {"braking_model", ARG_BOOL, PANEL_SET_BRAKING, S_OFF(braking_model)},
    {"time_scale", ARG_SCALE, PANEL_SET_TIME_SCALE, S_OFF(time_scale)},
    {NULL, ARG_NAME, 0, 0},
};
static const member_t dial_members[] = {{"value", ARG_DIAL, 0, 0}, {NULL, ARG_NAME, 0, 0}};
static const member_t no_members[] = {{NULL, ARG_NAME, 0, 0}};

static const struct {
    const char *name;
    panel_cmd_kind_t kind;
    const member_t *members;
} commands[] = {
    {"configure", PANEL_CMD_CONFIGURE, settings_members},
    {"start", PANEL_CMD_START, settings_members},
    {"stop", PANEL_CMD_STOP, no_members},
    {"dial", PANEL_CMD_DIAL, dial_members},
};

static bool name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= PANEL_NAME_MAX)
        return false;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '-' || *s == '_'))
            return false;
    return true;
}

static int number_in(const panel_json_node_t *v, double lo, double hi, double *out)
{
    if (v->type != PANEL_JSON_NUMBER || !(v->num >= lo && v->num <= hi))
        return -1;
    *out = v->num;
    return 0;
}

static int take_member(const panel_json_doc_t *d, const member_t *m, const panel_json_node_t *v,
                       panel_command_t *out, char *err, size_t err_len)
{
    char *base = (char *)&out->s + m->offset;
    switch (m->kind) {
    case ARG_NAME:
        if (v->type != PANEL_JSON_STRING || !name_ok(v->str)) {
            snprintf(err, err_len, "'%s' must be a name of 1 to %d characters a-z 0-9 - _", m->key,
                     PANEL_NAME_MAX - 1);
            return -1;
        }
        snprintf(base, PANEL_NAME_MAX, "%s", v->str);
        break;
    case ARG_WINDOW: {
        const panel_json_node_t *lo = panel_json_child(d, v, 0), *hi = panel_json_child(d, v, 1);
        double *w = (double *)(void *)base;
        if (v->type != PANEL_JSON_ARRAY || v->children != 2 || number_in(lo, 0.0, 1.0, &w[0]) ||
            number_in(hi, 0.0, 1.0, &w[1]) || !(w[0] < w[1])) {
            snprintf(err, err_len, "'soc_window' must be [low, high] with 0 <= low < high <= 1");
            return -1;
        }
        break;
    }
    case ARG_FRAC:
        if (number_in(v, 0.0, 1.0, (double *)(void *)base)) {
            snprintf(err, err_len, "'%s' must be a number from 0 to 1", m->key);
            return -1;
        }
        break;
    case ARG_BOOL:
        if (v->type != PANEL_JSON_TRUE && v->type != PANEL_JSON_FALSE) {
            snprintf(err, err_len, "'%s' must be true or false", m->key);
            return -1;
        }
        *(bool *)(void *)base = v->type == PANEL_JSON_TRUE;
        break;
    case ARG_SCALE:
        if (number_in(v, 0.1, 100.0, (double *)(void *)base)) {
            snprintf(err, err_len, "'%s' must be a number from 0.1 to 100", m->key);
            return -1;
        }
        break;
    case ARG_DIAL:
        if (number_in(v, -1.0, 1.0, &out->dial)) {
            snprintf(err, err_len, "'value' must be a number from -1 to 1");
            return -1;
        }
        break;
    }
    out->set |= m->flag;
    return 0;
}

int panel_command_parse(const char *body, size_t len, panel_command_t *out, char *err,
                        size_t err_len)
{
    panel_json_doc_t local; /* about 19 KB: on the HTTP thread's stack */
    panel_json_doc_t *d = &local;
    char jerr[160];
    memset(out, 0, sizeof *out);
    if (panel_json_parse(d, body, len, jerr, sizeof jerr)) {
        snprintf(err, err_len, "malformed JSON: %s", jerr);
        return -1;
    }
    const panel_json_node_t *root = &d->nodes[0];
    if (root->type != PANEL_JSON_OBJECT) {
        snprintf(err, err_len, "a command is a JSON object, not %s",
                 panel_json_type_name(root->type));
        return -1;
    }
    const panel_json_node_t *cmd = panel_json_member(d, root, "command");
    if (!cmd || cmd->type != PANEL_JSON_STRING) {
        snprintf(err, err_len, "missing \"command\" (a string: configure, start, stop, dial)");
        return -1;
    }
    const member_t *members = NULL;
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(cmd->str, commands[i].name)) {
            out->kind = commands[i].kind;
            members = commands[i].members;
        }
    if (!members) {
        char name[41];
        snprintf(err, err_len, "unknown command '%s' (configure, start, stop, dial)",
                 printable_text(cmd->str, name, sizeof name));
        return -1;
    }
    for (unsigned c = root->first; c; c = d->nodes[c].next) {
        const panel_json_node_t *v = &d->nodes[c];
        if (!strcmp(v->key, "command"))
            continue;
        const member_t *m = members;
        while (m->key && strcmp(m->key, v->key))
            m++;
        if (!m->key) {
            char name[41];
            snprintf(err, err_len, "unknown member '%s' for command '%s'",
                     printable_text(v->key, name, sizeof name), cmd->str);
            return -1;
        }
        if (take_member(d, m, v, out, err, err_len))
            return -1;
    }
    if (out->kind == PANEL_CMD_DIAL && !panel_json_member(d, root, "value")) {
        snprintf(err, err_len, "command 'dial' needs 'value' (-1 to 1)");
        return -1;
    }
    return 0;
}

void panel_settings_apply(panel_settings_t *s, const panel_command_t *c)
{
    const panel_settings_t *n = &c->s;
    if (c->set & PANEL_SET_CONFIG)
        memcpy(s->config, n->config, sizeof s->config);
    if (c->set & PANEL_SET_MODE)
        memcpy(s->mode, n->mode, sizeof s->mode);
    if (c->set & PANEL_SET_CYCLE)
        memcpy(s->cycle, n->cycle, sizeof s->cycle);
    if (c->set & PANEL_SET_SOC_WINDOW) {
        s->soc_low_frac = n->soc_low_frac;
        s->soc_high_frac = n->soc_high_frac;
    }
    if (c->set & PANEL_SET_CS)
        s->cs_soc_frac = n->cs_soc_frac;
    if (c->set & PANEL_SET_BRAKING)
        s->braking_model = n->braking_model;
    if (c->set & PANEL_SET_TIME_SCALE)
        s->time_scale = n->time_scale;
}
