/* Loader of the CANopen sections of a bench file: a typed key table (host/util/ini_file), then
 * the nodes' EDS/DCF files (host/canopen/co_eds_read) and the PDO map checks (co_net). */
#include "host/files/canopen_file.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/files/cycle_file.h"
#include "host/util/ini_file.h"

#define CF_TWO_PI 6.283185307179586

/* A value of the file with the line it was on (0 = not given). */
typedef struct {
    canopen_pdo_map_t map;
    int line;
} cf_map_t;

typedef struct {
    int node_id;
    int id_line;
    cf_map_t rpdo[CO_NET_PDOS], tpdo[CO_NET_PDOS];
    uint16_t rpdo_cob[CO_NET_PDOS], tpdo_cob[CO_NET_PDOS]; /* 0: predefined */
    int cob_line;                                          /* the last COB-id the file gave */
    double rated_torque_nm, velocity_unit_rpm;
    uint32_t increments_per_rev;
    char eds[CO_NET_PATH_MAX], dcf[CO_NET_PATH_MAX];
    int eds_line;
} cf_node_t;

typedef struct {
    int master_id;
    int master_line;
    cf_node_t node[CO_NET_NODES];
} cf_ctx_t;

const char *const canopen_file_sections[] = {"canopen", "canopen.dm", "canopen.dyno",
                                             "canopen.source", NULL};

int canopen_file_parse_map(const char *value, canopen_pdo_map_t *map, char *why, size_t why_len)
{
    memset(map, 0, sizeof *map);
    const char *p = value;
    while (*p == ' ' || *p == '\t')
        p++;
    if (!strcmp(p, "off") || !*p)
        return 0;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p)
            break;
        char tok[32];
        size_t n = 0;
        while (p[n] && p[n] != ' ' && p[n] != '\t' && p[n] != ',')
            n++;
        if (n >= sizeof tok) {
            snprintf(why, why_len, "'%.*s...' is not an object", 12, p);
            return -1;
        }
        memcpy(tok, p, n);
        tok[n] = '\0';
        p += n;
        if (map->count == CANOPEN_PDO_ENTRIES_MAX) {
            snprintf(why, why_len, "more than %u objects in one PDO", CANOPEN_PDO_ENTRIES_MAX);
            return -1;
        }
        char *colon = strchr(tok, ':');
        if (colon)
            *colon = '\0';
        char *end;
        errno = 0;
        unsigned long x = strtoul(tok, &end, 0);
        unsigned long sub = 0;
        bool ok = isdigit((unsigned char)tok[0]) && !errno && *end == '\0' && x > 0;
        if (ok && colon) {
            sub = strtoul(colon + 1, &end, 0);
            ok = isdigit((unsigned char)colon[1]) && *end == '\0' && sub <= 255 && x <= 0xFFFF;
        }
        if (colon)
            *colon = ':';
        if (!ok || x > 0xFFFFFFFFul) {
            snprintf(why, why_len,
                     "'%s' is not an object (0x6041, 0x1018:2 or a mapping value 0x60410010)", tok);
            return -1;
        }
        canopen_pdo_entry_t *e = &map->entry[map->count++];
        if (x > 0xFFFFul) { /* the raw mapping value: index << 16 | sub << 8 | bits */
            e->index = (uint16_t)(x >> 16);
            e->sub = (uint8_t)(x >> 8);
            e->bits = (uint8_t)x;
            if (e->bits == 0) {
                snprintf(why, why_len, "'%s': a mapping value of 0 bits", tok);
                return -1;
            }
        } else {
            e->index = (uint16_t)x;
            e->sub = (uint8_t)sub;
            e->bits = 0;
        }
    }
    return 0;
}

static int parse_map(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    cf_map_t *m = (cf_map_t *)((char *)base + k->offset);
    char why[160];
    if (canopen_file_parse_map(value, &m->map, why, sizeof why))
        return ini_file_fail(f, "[%s] %s: %s", k->section, k->key, why);
    m->line = f->line;
    return 1;
}

/* The node a row of [canopen.ROLE] writes into (its offset says which). */
static cf_node_t *row_node(cf_ctx_t *c, const ini_key_t *k)
{
    return &c->node[(k->offset - offsetof(cf_ctx_t, node)) / sizeof(cf_node_t)];
}

static int parse_id(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    cf_ctx_t *c = base;
    char *end;
    errno = 0;
    long x = strtol(value, &end, 0); /* decimal or 0x hex */
    while (*end == ' ' || *end == '\t')
        end++;
    if (errno || end == value || *end || x < 1 || x > 127)
        return ini_file_fail(f, "[%s] %s must be a node id 1 to 127, not '%s'", k->section, k->key,
                             value);
    if (k->offset == offsetof(cf_ctx_t, master_id)) {
        c->master_id = (int)x;
        c->master_line = f->line;
    } else {
        row_node(c, k)->node_id = (int)x;
        row_node(c, k)->id_line = f->line;
    }
    return 1;
}

/* A PDO's COB-id: 0x hex (as CANopen writes them) or decimal, in the range CiA 301 leaves to
 * PDOs. */
static int parse_cob(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    bool hex = value[0] == '0' && (value[1] == 'x' || value[1] == 'X');
    const char *digits = hex ? value + 2 : value;
    char *end;
    errno = 0;
    unsigned long x = strtoul(digits, &end, hex ? 16 : 10);
    while (*end == ' ' || *end == '\t')
        end++;
    if (!isxdigit((unsigned char)digits[0]) || errno || *end || !co_net_cob_allowed(x))
        return ini_file_fail(f,
                             "[%s] %s must be a PDO COB-id 0x181 to 0x57F or 0x680 to 0x6DF, "
                             "not '%s'",
                             k->section, k->key, value);
    *(uint16_t *)((char *)base + k->offset) = (uint16_t)x;
    row_node(base, k)->cob_line = f->line;
    return 1;
}

static int parse_path(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    char *dst = (char *)base + k->offset;
    if (!*value || strlen(value) >= CO_NET_PATH_MAX)
        return ini_file_fail(f, "[%s] %s must name a file (1 to %u characters)", k->section, k->key,
                             CO_NET_PATH_MAX - 1u);
    memcpy(dst, value, strlen(value) + 1);
    row_node(base, k)->eds_line = f->line; /* eds or dcf, whichever the file gives */
    return 1;
}

#define NO(r, field)                                                                               \
    (offsetof(cf_ctx_t, node) + (r) * sizeof(cf_node_t) + offsetof(cf_node_t, field))
#define CUSTOM(sec, k, off, fn)                                                                    \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_CUSTOM, .offset = (off), .parse = (fn)           \
    }
#define MAPS(sec, r)                                                                               \
    CUSTOM(sec, "rpdo1", NO(r, rpdo[0]), parse_map),                                               \
        CUSTOM(sec, "rpdo2", NO(r, rpdo[1]), parse_map),                                           \
        CUSTOM(sec, "rpdo3", NO(r, rpdo[2]), parse_map),                                           \
        CUSTOM(sec, "tpdo1", NO(r, tpdo[0]), parse_map),                                           \
        CUSTOM(sec, "tpdo2", NO(r, tpdo[1]), parse_map),                                           \
        CUSTOM(sec, "tpdo3", NO(r, tpdo[2]), parse_map),                                           \
        CUSTOM(sec, "rpdo1_cob", NO(r, rpdo_cob[0]), parse_cob),                                   \
        CUSTOM(sec, "rpdo2_cob", NO(r, rpdo_cob[1]), parse_cob),                                   \
        CUSTOM(sec, "rpdo3_cob", NO(r, rpdo_cob[2]), parse_cob),                                   \
        CUSTOM(sec, "tpdo1_cob", NO(r, tpdo_cob[0]), parse_cob),                                   \
        CUSTOM(sec, "tpdo2_cob", NO(r, tpdo_cob[1]), parse_cob),                                   \
        CUSTOM(sec, "tpdo3_cob", NO(r, tpdo_cob[2]), parse_cob)
#define NODE(sec, r)                                                                               \
    CUSTOM(sec, "node_id", NO(r, node_id), parse_id), CUSTOM(sec, "eds", NO(r, eds), parse_path),  \
        CUSTOM(sec, "dcf", NO(r, dcf), parse_path)
#define SCALE(sec, r)                                                                              \
    {.section = (sec),                                                                             \
     .key = "rated_torque_nm",                                                                     \
     .type = INI_DOUBLE,                                                                           \
     .offset = NO(r, rated_torque_nm),                                                             \
     .min = 0.001,                                                                                 \
     .max = 1e6},                                                                                  \
        {.section = (sec),                                                                         \
         .key = "velocity_unit_rpm",                                                               \
         .type = INI_DOUBLE,                                                                       \
         .offset = NO(r, velocity_unit_rpm),                                                       \
         .min = 1e-6,                                                                              \
         .max = 1e3},                                                                              \
    {                                                                                              \
        .section = (sec), .key = "increments_per_rev", .type = INI_U32,                            \
        .offset = NO(r, increments_per_rev), .min = 1, .max = 2147483647.0                         \
    }

static const ini_key_t canopen_keys[] = {
    CUSTOM("canopen", "master_id", offsetof(cf_ctx_t, master_id), parse_id),
    NODE("canopen.dm", 0),
    MAPS("canopen.dm", 0),
    SCALE("canopen.dm", 0),
    NODE("canopen.dyno", 1),
    MAPS("canopen.dyno", 1),
    SCALE("canopen.dyno", 1),
    NODE("canopen.source", 2),
    CUSTOM("canopen.source", "tpdo1", NO(2, tpdo[0]), parse_map),
    CUSTOM("canopen.source", "tpdo2", NO(2, tpdo[1]), parse_map),
    CUSTOM("canopen.source", "tpdo1_cob", NO(2, tpdo_cob[0]), parse_cob),
    CUSTOM("canopen.source", "tpdo2_cob", NO(2, tpdo_cob[1]), parse_cob),
};

/* Sections that are not CANopen's belong to the vehicle and plant loaders. */
static const ini_table_t canopen_table = {
    .keys = canopen_keys,
    .count = sizeof canopen_keys / sizeof canopen_keys[0],
    .nocase = true,
    .skip_unknown_sections = true,
};

/* An EDS/DCF named in the bench file: absolute, beside the bench file, or in data/eds/. */
static void resolve_eds(const char *bench, const char *name, char *out, size_t len)
{
    if (name[0] == '/') {
        snprintf(out, len, "%s", name);
        return;
    }
    const char *slash = strrchr(bench, '/');
    if (slash)
        snprintf(out, len, "%.*s/%s", (int)(slash - bench), bench, name);
    else
        snprintf(out, len, "%s", name);
    if (access(out, F_OK) != 0 && !strchr(name, '/'))
        snprintf(out, len, "%s/eds/%s", hevlab_data_dir(), name);
}

static int fail(char *err, size_t err_len, const char *path, int line, const char *section,
                const char *what)
{
    if (line > 0)
        snprintf(err, err_len, "%s:%d: [%s] %s", path, line, section, what);
    else
        snprintf(err, err_len, "%s: [%s] %s", path, section, what);
    return -1;
}

/* The node's EDS/DCF: read, applied to n (node id, scaling, device type). */
static int apply_eds(const char *path, cf_node_t *c, co_net_node_t *n, co_net_role_t role,
                     co_eds_t *e, bool *have, char *err, size_t err_len)
{
    char section[32];
    snprintf(section, sizeof section, "canopen.%s", co_net_role_name(role));
    *have = false;
    if (!c->eds[0] && !c->dcf[0])
        return 0;
    if (c->eds[0] && c->dcf[0])
        return fail(err, err_len, path, c->eds_line, section, "give eds or dcf, not both");
    n->dcf = c->dcf[0] != '\0';
    resolve_eds(path, n->dcf ? c->dcf : c->eds, n->eds, sizeof n->eds);
    char why[1024];
    if (co_eds_read(n->eds, e, why, sizeof why)) {
        snprintf(err, err_len, "%s: [%s] %s", path, section, why);
        return -1;
    }
    *have = true;
    if (n->dcf && !e->dcf) {
        snprintf(why, sizeof why, "%.400s has no [DeviceComissioning]: an EDS, not a DCF (eds =)",
                 n->eds);
        return fail(err, err_len, path, c->eds_line, section, why);
    }
    if (n->dcf && e->node_id && !c->id_line)
        n->id = e->node_id;
    int64_t v;
    const co_eds_obj_t *o = co_eds_find(e, 0x1000, 0);
    if (o && co_eds_value(o, n->id, &v)) {
        n->has_device_type = true;
        n->device_type = (uint32_t)v;
        if (role != CO_NET_SOURCE && (n->device_type & 0xFFFFu) != 402u) {
            snprintf(why, sizeof why,
                     "%.400s: device type 0x1000 = 0x%08X is not a CiA 402 drive (profile 402)",
                     n->eds, n->device_type);
            return fail(err, err_len, path, c->eds_line, section, why);
        }
    }
    if (role == CO_NET_SOURCE)
        return 0;
    /* the scaling the bench file does not set: the file's ParameterValue / DefaultValue */
    o = co_eds_find(e, 0x6076, 0);
    if (!(n->rated_torque_nm > 0) && o && co_eds_value(o, n->id, &v) && v > 0)
        n->rated_torque_nm = (double)v / 1000.0;
    o = co_eds_find(e, 0x2101, 0);
    if (!(n->velocity_unit_radps > 0) && o && co_eds_value(o, n->id, &v) && v > 0)
        n->velocity_unit_radps = (double)v / 1e6;
    o = co_eds_find(e, 0x2102, 0);
    if (!(n->increments_per_rev > 0) && o && co_eds_value(o, n->id, &v) && v > 0)
        n->increments_per_rev = (double)v;
    return 0;
}

/* The maps: sizes from the dictionary, then the checks. */
static int check_maps(const char *path, cf_node_t *c, co_net_node_t *n, co_net_role_t role,
                      const co_eds_t *e, char *err, size_t err_len)
{
    char section[32], why[300], msg[1024];
    snprintf(section, sizeof section, "canopen.%s", co_net_role_name(role));
    const char *dict = e ? n->eds : "hevlab's simulated node";
    for (int t = 0; t < 2; t++)
        for (unsigned p = 0; p < CO_NET_PDOS; p++) {
            canopen_pdo_map_t *m = t ? &n->tpdo[p] : &n->rpdo[p];
            int line = t ? c->tpdo[p].line : c->rpdo[p].line;
            for (unsigned k = 0; k < m->count; k++)
                if (m->entry[k].bits == 0) {
                    co_net_obj_t o = co_net_lookup(e, role, m->entry[k].index, m->entry[k].sub);
                    m->entry[k].bits = (uint8_t)(o.found && o.bits <= 32u ? o.bits : 0u);
                    if (!o.found) {
                        snprintf(msg, sizeof msg,
                                 "%spdo%u: %.400s: object 0x%04X is not in the "
                                 "dictionary",
                                 t ? "t" : "r", p + 1u, dict, m->entry[k].index);
                        return fail(err, err_len, path, line, section, msg);
                    }
                }
            if (co_net_check_map(e, role, t == 1, m, why, sizeof why)) {
                snprintf(msg, sizeof msg, "%spdo%u: %.400s: %s", t ? "t" : "r", p + 1u, dict, why);
                return fail(err, err_len, path, line, section, msg);
            }
        }
    if (co_net_check_roles(n, role, why, sizeof why))
        return fail(err, err_len, path, 0, section, why);
    return 0;
}

int canopen_file_load(const char *path_or_name, co_net_t *out, char *err, size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "vehicles", path, sizeof path);
    co_net_t net;
    co_net_defaults(&net);
    cf_ctx_t *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    c->master_id = net.master_id;
    for (int r = 0; r < CO_NET_NODES; r++) {
        c->node[r].node_id = net.node[r].id;
        for (unsigned p = 0; p < CO_NET_PDOS; p++) {
            c->node[r].rpdo[p].map = net.node[r].rpdo[p];
            c->node[r].tpdo[p].map = net.node[r].tpdo[p];
        }
    }
    int rc = ini_table_read(path, &canopen_table, c, NULL, err, err_len);
    net.master_id = (uint8_t)c->master_id;
    for (int r = 0; rc == 0 && r < CO_NET_NODES; r++) {
        cf_node_t *cn = &c->node[r];
        co_net_node_t *n = &net.node[r];
        n->id = (uint8_t)cn->node_id;
        for (unsigned p = 0; p < CO_NET_PDOS; p++) {
            n->rpdo[p] = cn->rpdo[p].map;
            n->tpdo[p] = cn->tpdo[p].map;
            n->rpdo_cob[p] = cn->rpdo_cob[p];
            n->tpdo_cob[p] = cn->tpdo_cob[p];
        }
        n->rated_torque_nm = cn->rated_torque_nm;
        n->velocity_unit_radps = cn->velocity_unit_rpm * CF_TWO_PI / 60.0;
        n->increments_per_rev = (double)cn->increments_per_rev;
        co_eds_t e;
        bool have = false;
        rc = apply_eds(path, cn, n, (co_net_role_t)r, &e, &have, err, err_len);
        if (rc == 0)
            rc = check_maps(path, cn, n, (co_net_role_t)r, have ? &e : NULL, err, err_len);
        if (have)
            co_eds_free(&e);
    }
    for (int r = 0; rc == 0 && r < CO_NET_NODES; r++) {
        char section[32], msg[120];
        snprintf(section, sizeof section, "canopen.%s", co_net_role_name((co_net_role_t)r));
        int line = c->node[r].id_line;
        if (net.node[r].id == net.master_id) {
            snprintf(msg, sizeof msg,
                     "node id %u is the master's heartbeat id ([canopen] "
                     "master_id)",
                     net.node[r].id);
            rc = fail(err, err_len, path, line, section, msg);
        }
        for (int q = 0; rc == 0 && q < r; q++)
            if (net.node[q].id == net.node[r].id) {
                /* named where the file set it (the other one may be a default) */
                int a = c->node[q].id_line > line ? q : r, b = a == q ? r : q;
                snprintf(section, sizeof section, "canopen.%s", co_net_role_name((co_net_role_t)a));
                snprintf(msg, sizeof msg, "node_id %u is also [canopen.%s]'s", net.node[r].id,
                         co_net_role_name((co_net_role_t)b));
                rc = fail(err, err_len, path, c->node[a].id_line, section, msg);
            }
    }
    char why[160];
    if (rc == 0 && co_net_check_cobs(&net, why, sizeof why)) {
        int line = 0; /* the line of the last COB-id given, if any: where a user looks */
        for (int r = 0; r < CO_NET_NODES; r++)
            line = c->node[r].cob_line > line ? c->node[r].cob_line : line;
        if (line > 0)
            snprintf(err, err_len, "%s:%d: PDO COB-ids: %s", path, line, why);
        else
            snprintf(err, err_len, "%s: PDO COB-ids: %s", path, why);
        rc = -1;
    }
    free(c);
    if (rc == 0)
        *out = net;
    return rc ? -1 : 0;
}
