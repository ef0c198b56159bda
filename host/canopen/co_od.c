/* Object dictionary of a simulated CANopen node: typed entries, access, PDO mapping flags. */
#include "host/canopen/co_od.h"

#include <string.h>

#include "common/link/canopen.h"
#include "common/link/canopen_sdo.h"

unsigned co_type_size(co_type_t t)
{
    switch (t) {
    case CO_T_U8:
    case CO_T_I8:
        return 1;
    case CO_T_U16:
    case CO_T_I16:
        return 2;
    case CO_T_U32:
    case CO_T_I32:
        return 4;
    case CO_T_STRING:
        break;
    }
    return 0;
}

co_od_entry_t *co_od_find(const co_od_t *od, uint16_t index, uint8_t sub)
{
    for (size_t i = 0; i < od->count; i++)
        if (od->entry[i].index == index && od->entry[i].sub == sub)
            return &od->entry[i];
    return NULL;
}

bool co_od_has_index(const co_od_t *od, uint16_t index)
{
    for (size_t i = 0; i < od->count; i++)
        if (od->entry[i].index == index)
            return true;
    return false;
}

uint32_t co_od_get(const co_od_t *od, uint16_t index, uint8_t sub)
{
    const co_od_entry_t *e = co_od_find(od, index, sub);
    return e ? e->value : 0u;
}

void co_od_set(const co_od_t *od, uint16_t index, uint8_t sub, uint32_t value)
{
    co_od_entry_t *e = co_od_find(od, index, sub);
    if (e)
        e->value = value;
}

static uint32_t missing(const co_od_t *od, uint16_t index)
{
    return co_od_has_index(od, index) ? CANOPEN_SDO_ABORT_NO_SUB : CANOPEN_SDO_ABORT_NO_OBJECT;
}

uint32_t co_od_write(const co_od_t *od, uint16_t index, uint8_t sub, const uint8_t *data,
                     size_t len)
{
    co_od_entry_t *e = co_od_find(od, index, sub);
    if (!e)
        return missing(od, index);
    if (e->access == CO_RO || e->access == CO_CONST)
        return CANOPEN_SDO_ABORT_READ_ONLY;
    unsigned size = co_type_size(e->type);
    if (size == 0u) {
        if (len > CO_OD_STRING_MAX)
            return CANOPEN_SDO_ABORT_TYPE_TOO_HIGH;
        memcpy(e->str, data, len);
        e->str[len] = '\0';
        return 0;
    }
    if (len != size)
        return len > size ? CANOPEN_SDO_ABORT_TYPE_TOO_HIGH : CANOPEN_SDO_ABORT_TYPE_TOO_LOW;
    uint32_t v = 0;
    for (unsigned i = 0; i < size; i++)
        v |= (uint32_t)data[i] << (8u * i);
    if (od->on_write) {
        uint32_t abort_code = od->on_write(od->ctx, e, v);
        if (abort_code)
            return abort_code;
    }
    e->value = v;
    return 0;
}

uint32_t co_od_read(const co_od_t *od, uint16_t index, uint8_t sub, uint8_t *buf, size_t cap,
                    size_t *len)
{
    const co_od_entry_t *e = co_od_find(od, index, sub);
    if (!e)
        return missing(od, index);
    if (e->access == CO_WO)
        return CANOPEN_SDO_ABORT_WRITE_ONLY;
    unsigned size = co_type_size(e->type);
    if (size == 0u) {
        size_t n = strlen(e->str);
        if (n > cap)
            return CANOPEN_SDO_ABORT_OUT_OF_MEMORY;
        memcpy(buf, e->str, n);
        *len = n;
        return 0;
    }
    if (cap < size)
        return CANOPEN_SDO_ABORT_OUT_OF_MEMORY;
    for (unsigned i = 0; i < size; i++)
        buf[i] = (uint8_t)(e->value >> (8u * i));
    *len = size;
    return 0;
}
