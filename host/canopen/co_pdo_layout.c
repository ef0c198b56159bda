/* hevlab's PDO layout of the bench's CANopen nodes (docs/hil.md). */
#include "host/canopen/co_pdo_layout.h"

static const canopen_pdo_map_t drive_rpdo[3] = {
    {3, {{0x6040, 0, 16}, {0x6071, 0, 16}, {0x60FF, 0, 32}}},
    {3, {{0x60B2, 0, 16}, {0x2100, 0, 32}, {0x6060, 0, 8}}},
    {2, {{0x60E0, 0, 16}, {0x60E1, 0, 16}}},
};
static const canopen_pdo_map_t drive_tpdo[3] = {
    {3, {{0x6041, 0, 16}, {0x6077, 0, 16}, {0x606C, 0, 32}}},
    {3, {{0x6064, 0, 32}, {0x603F, 0, 16}, {0x6061, 0, 8}}},
    {1, {{0x6041, 0, 16}}},
};
static const canopen_pdo_map_t source_tpdo[2] = {
    {3, {{0x2000, 0, 16}, {0x2001, 0, 16}, {0x2004, 0, 32}}},
    {2, {{0x2002, 0, 32}, {0x2003, 0, 32}}},
};

const canopen_pdo_map_t *co_pdo_drive_rpdo(uint8_t n)
{
    return &drive_rpdo[n - 1u];
}

const canopen_pdo_map_t *co_pdo_drive_tpdo(uint8_t n)
{
    return &drive_tpdo[n - 1u];
}

const canopen_pdo_map_t *co_pdo_source_tpdo(uint8_t n)
{
    return &source_tpdo[n - 1u];
}
