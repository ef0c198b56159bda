/* A small strict JSON parser for the panel's commands: bounded (bytes, nodes, depth), one-line
 * errors. */
#ifndef PANEL_JSON_H
#define PANEL_JSON_H

#include <stdbool.h>
#include <stddef.h>

#define PANEL_JSON_MAX_BYTES 4096u /* larger documents are refused (the HTTP body limit too) */
#define PANEL_JSON_MAX_NODES 64u   /* values + object keys */
#define PANEL_JSON_MAX_DEPTH 8u    /* nested objects/arrays */
#define PANEL_JSON_MAX_STRING 128u /* decoded bytes of one string (keys included) */

typedef enum {
    PANEL_JSON_NULL = 0,
    PANEL_JSON_FALSE,
    PANEL_JSON_TRUE,
    PANEL_JSON_NUMBER,
    PANEL_JSON_STRING,
    PANEL_JSON_ARRAY,
    PANEL_JSON_OBJECT,
} panel_json_type_t;

/* One value. Children of an array or object follow it in the node array (pre-order); `next` is
 * the index of the following sibling (0 = none); an object's members are its children, each a
 * value carrying its key. */
typedef struct {
    panel_json_type_t type;
    char key[PANEL_JSON_MAX_STRING + 1]; /* member name when the parent is an object */
    char str[PANEL_JSON_MAX_STRING + 1]; /* string value, NUL-terminated (no NUL inside: refused) */
    double num;
    unsigned children; /* count of direct children */
    unsigned first;    /* index of the first child (0 = none) */
    unsigned next;     /* index of the next sibling (0 = none) */
} panel_json_node_t;

typedef struct {
    panel_json_node_t nodes[PANEL_JSON_MAX_NODES];
    unsigned count; /* nodes[0] is the root */
} panel_json_doc_t;

/* Parses exactly one JSON value (RFC 8259; UTF-8 checked; duplicate keys refused) from
 * text[0..len). 0, or -1 with "at byte N: problem" in err. */
int panel_json_parse(panel_json_doc_t *d, const char *text, size_t len, char *err, size_t err_len);

/* The member `key` of object node `obj`, or NULL. */
const panel_json_node_t *panel_json_member(const panel_json_doc_t *d, const panel_json_node_t *obj,
                                           const char *key);
/* The i-th child of an array or object, or NULL. */
const panel_json_node_t *panel_json_child(const panel_json_doc_t *d, const panel_json_node_t *n,
                                          unsigned i);
const char *panel_json_type_name(panel_json_type_t t);

#endif
