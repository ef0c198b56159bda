/* The CANopen sections of a bench file ([canopen], [canopen.dm], [canopen.dyno],
 * [canopen.source]): node ids, the master's heartbeat id, PDO maps, the drives' scaling, and a
 * node's EDS or DCF (CiA 306), read for its dictionary. Keys: docs/hil.md "Nodes, PDOs, scaling".
 */
#ifndef CANOPEN_FILE_H
#define CANOPEN_FILE_H

#include <stddef.h>

#include "host/canopen/co_net.h"

/* Project defaults (co_net_defaults), then the file's keys; each eds/dcf named is read (a path
 * relative to the bench file's folder, else a file of data/eds/) and applied: a DCF's NodeID
 * when the file gives no node_id, rated torque 0x6076 / velocity unit 0x2101 / increments
 * 0x2102 from ParameterValue or DefaultValue when the file does not set them, its device type
 * 0x1000 for the master to check. Every PDO map is checked against the node's dictionary (its
 * EDS/DCF, else hevlab's simulated node's). A bare name such as "bench_a" is
 * data/vehicles/NAME.ini. 0, or -1 with "FILE:LINE: problem" in err. */
int canopen_file_load(const char *path_or_name, co_net_t *out, char *err, size_t err_len);

/* The sections this loader reads (NULL-terminated). */
extern const char *const canopen_file_sections[];

/* Parses one map value: objects separated by blanks or commas, each INDEX (0x6041), INDEX:SUB
 * (0x1018:2) or the raw mapping value of 0x1600/0x1A00 (0x60410010: index, sub, bits); an empty
 * value or "off" is an empty map. Entries without bits get 0 (the dictionary gives them). 0, or
 * -1 with why. */
int canopen_file_parse_map(const char *value, canopen_pdo_map_t *map, char *why, size_t why_len);

#endif
