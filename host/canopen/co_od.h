/* Object dictionary of a simulated CANopen node: typed entries, access, PDO mapping flags. */
#ifndef CO_OD_H
#define CO_OD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* CiA 301 data types used here (the EDS DataType numbers). */
typedef enum {
    CO_T_U8 = 0x0005,
    CO_T_U16 = 0x0006,
    CO_T_U32 = 0x0007,
    CO_T_I8 = 0x0002,
    CO_T_I16 = 0x0003,
    CO_T_I32 = 0x0004,
    CO_T_STRING = 0x0009, /* VISIBLE_STRING, up to CO_OD_STRING_MAX bytes */
} co_type_t;

typedef enum { CO_RO = 0, CO_RW = 1, CO_WO = 2, CO_CONST = 3 } co_access_t;

#define CO_OD_STRING_MAX 32u

typedef struct {
    uint16_t index;
    uint8_t sub;
    co_type_t type;
    co_access_t access;
    bool mappable;
    const char *name; /* the EDS ParameterName */
    uint32_t value;   /* numbers: the raw little-endian value (sign in the type) */
    char str[CO_OD_STRING_MAX + 1];
} co_od_entry_t;

/* A node's dictionary: its own copy of the entries (no shared mutable state). on_write may
 * refuse a value with an SDO abort code (0 = accept); it runs after the type checks. */
typedef struct {
    co_od_entry_t *entry;
    size_t count;
    uint32_t (*on_write)(void *ctx, co_od_entry_t *e, uint32_t value);
    void *ctx;
} co_od_t;

/* Size in bytes of a numeric type (1, 2, 4); 0 for a string. */
unsigned co_type_size(co_type_t t);

co_od_entry_t *co_od_find(const co_od_t *od, uint16_t index, uint8_t sub);
/* True if some sub-index of index exists (abort 0x06090011 vs 0x06020000). */
bool co_od_has_index(const co_od_t *od, uint16_t index);

/* Value of a numeric entry (0 if missing); set from the application (no access check). */
uint32_t co_od_get(const co_od_t *od, uint16_t index, uint8_t sub);
void co_od_set(const co_od_t *od, uint16_t index, uint8_t sub, uint32_t value);

/* An SDO write of len bytes: 0 or the abort code (type length, read-only, application). */
uint32_t co_od_write(const co_od_t *od, uint16_t index, uint8_t sub, const uint8_t *data,
                     size_t len);
/* An SDO read into buf (cap >= CO_OD_STRING_MAX): 0 and *len, or the abort code. */
uint32_t co_od_read(const co_od_t *od, uint16_t index, uint8_t sub, uint8_t *buf, size_t cap,
                    size_t *len);

#endif
