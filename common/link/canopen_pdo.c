/* CANopen PDO mapping (CiA 301 7.4.8): mapping entries, and packing mapped values into a PDO. */
#include "common/link/canopen_pdo.h"

uint32_t canopen_pdo_entry_pack(const canopen_pdo_entry_t *e)
{
    return ((uint32_t)e->index << 16) | ((uint32_t)e->sub << 8) | e->bits;
}

int canopen_pdo_entry_unpack(uint32_t raw, canopen_pdo_entry_t *e)
{
    e->index = (uint16_t)(raw >> 16);
    e->sub = (uint8_t)((raw >> 8) & 0xFFu);
    e->bits = (uint8_t)(raw & 0xFFu);
    if (e->index == 0u || (e->bits != 8u && e->bits != 16u && e->bits != 32u))
        return CANOPEN_ERR_VALUE;
    return CANOPEN_OK;
}

int canopen_pdo_map_bytes(const canopen_pdo_map_t *map)
{
    if (map->count > CANOPEN_PDO_ENTRIES_MAX)
        return CANOPEN_ERR_VALUE;
    unsigned bits = 0;
    for (unsigned i = 0; i < map->count; i++) {
        unsigned b = map->entry[i].bits;
        if (b != 8u && b != 16u && b != 32u)
            return CANOPEN_ERR_VALUE;
        bits += b;
    }
    if (bits > 64u)
        return CANOPEN_ERR_VALUE;
    return (int)(bits / 8u);
}

int canopen_pdo_pack(const canopen_pdo_map_t *map, const uint32_t *values, canopen_msg_t *m)
{
    int n = canopen_pdo_map_bytes(map);
    if (n < 0)
        return n;
    unsigned off = 0;
    for (unsigned i = 0; i < map->count; i++) {
        uint32_t v = values[i];
        for (unsigned b = 0; b < map->entry[i].bits / 8u; b++) {
            m->data[off++] = (uint8_t)(v & 0xFFu);
            v >>= 8;
        }
    }
    for (unsigned i = off; i < 8u; i++)
        m->data[i] = 0;
    m->dlc = (uint8_t)n;
    return CANOPEN_OK;
}

int canopen_pdo_unpack(const canopen_pdo_map_t *map, const canopen_msg_t *m, uint32_t *values)
{
    int n = canopen_pdo_map_bytes(map);
    if (n < 0)
        return n;
    if (m->dlc < (unsigned)n || m->dlc > 8u)
        return CANOPEN_ERR_LENGTH;
    unsigned off = 0;
    for (unsigned i = 0; i < map->count; i++) {
        uint32_t v = 0;
        unsigned bytes = map->entry[i].bits / 8u;
        for (unsigned b = 0; b < bytes; b++)
            v |= (uint32_t)m->data[off + b] << (8u * b);
        off += bytes;
        values[i] = v;
    }
    return CANOPEN_OK;
}
