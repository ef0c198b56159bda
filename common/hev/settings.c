/* VCU settings: ranges, defaults, EEPROM image encode/decode with version, length and CRC-16. */
#include "common/hev/settings.h"

#include "common/base/crc.h"
#include "common/base/rom.h"
#include "common/link/msg_wire.h"

/* in the AVR's flash (96 B of RAM otherwise): read through range_get() */
static const settings_range_t ranges[SETTINGS_COUNT] ROM_CONST = {
    [SET_CONFIG] = {0, 3, 1},
    [SET_MODE] = {0, 2, 0},
    [SET_SOC_LOW_PERMILLE] = {50, 950, 400},
    [SET_SOC_HIGH_PERMILLE] = {100, 1000, 600},
    [SET_TELEM_PERIOD_MS] = {0, 30000, 100},
    [SET_DEADMAN_MS] = {100, 30000, 2000},
    [SET_CYCLE_ID] = {0, 0, 0},
    [SET_MOTOR_EPR] = {1, 48, 4},
    [SET_ENGINE_EPR] = {1, 48, 2},
    [SET_GEN_EPR] = {1, 48, 2},
    [SET_SPEED_KP_X1000] = {0, 30000, 300},
    [SET_SPEED_KI_X1000] = {0, 30000, 300},
    [SET_CS_SOC_PERMILLE] = {50, 950, 500},
    [SET_BASE_SPEED_RPM] = {1, 18000, 5000}, /* > 0, as vcu_validate() */
    [SET_IO_DEADMAN_MS] = {20, 10000, 200},
    [SET_SOC_INIT_PERMILLE] = {-1, 1000, 600},
};

/* the image's first four bytes (magic, version, value bytes) as one little-endian u32 */
#define SETTINGS_HEADER_U32                                                                        \
    ((uint32_t)SETTINGS_MAGIC0 | (uint32_t)SETTINGS_MAGIC1 << 8 |                                  \
     (uint32_t)SETTINGS_VERSION << 16 | (uint32_t)(uint8_t)(4u * SETTINGS_COUNT) << 24)

static int32_t range_min(uint8_t id)
{
    return rom_read_i16(&ranges[id].min);
}

static int32_t range_max(uint8_t id)
{
    return rom_read_i16(&ranges[id].max);
}

bool settings_range(uint8_t id, settings_range_t *r)
{
    if (id >= SETTINGS_COUNT)
        return false;
    if (r) {
        r->min = rom_read_i16(&ranges[id].min);
        r->max = rom_read_i16(&ranges[id].max);
        r->def = rom_read_i16(&ranges[id].def);
    }
    return true;
}

void settings_defaults(settings_t *s)
{
    /* NOLINTNEXTLINE(bugprone-too-small-loop-variable): 16 ids, an 8-bit AVR counter */
    for (uint8_t i = 0; i < SETTINGS_COUNT; i++)
        s->value[i] = rom_read_i16(&ranges[i].def);
}

core_err_t settings_set(settings_t *s, uint8_t id, int32_t value)
{
    if (id >= SETTINGS_COUNT)
        return CORE_ERR_RANGE;
    if (value < range_min(id) || value > range_max(id))
        return CORE_ERR_PARAM;
    s->value[id] = value;
    return CORE_OK;
}

core_err_t settings_validate(const settings_t *s)
{
    /* NOLINTNEXTLINE(bugprone-too-small-loop-variable): 16 ids, an 8-bit AVR counter */
    for (uint8_t i = 0; i < SETTINGS_COUNT; i++)
        if (s->value[i] < range_min(i) || s->value[i] > range_max(i))
            return CORE_ERR_PARAM;
    if (s->value[SET_SOC_LOW_PERMILLE] >= s->value[SET_SOC_HIGH_PERMILLE])
        return CORE_ERR_PARAM;
    if ((uint16_t)s->value[SET_TELEM_PERIOD_MS] % 10u != 0) /* 0..30,000 by its range above */
        return CORE_ERR_PARAM;
    return CORE_OK;
}

size_t settings_encode(const settings_t *s, uint8_t *out, size_t out_size)
{
    if (!s || !out || out_size < SETTINGS_IMAGE_BYTES)
        return 0;
    out[0] = SETTINGS_MAGIC0;
    out[1] = SETTINGS_MAGIC1;
    out[2] = SETTINGS_VERSION;
    out[3] = (uint8_t)(4u * SETTINGS_COUNT);
    /* NOLINTNEXTLINE(bugprone-too-small-loop-variable): 16 ids, an 8-bit AVR counter */
    for (uint8_t i = 0; i < SETTINGS_COUNT; i++)
        wire_put_i32(out + 4 + 4 * i, s->value[i]);
    uint16_t crc = crc16(out, SETTINGS_IMAGE_BYTES - 2u);
    wire_put_u16(out + SETTINGS_IMAGE_BYTES - 2u, crc);
    return SETTINGS_IMAGE_BYTES;
}

core_err_t settings_decode(settings_t *s, const uint8_t *in, size_t len)
{
    /* decoded in place; on any error the defaults overwrite what was decoded */
    core_err_t err = CORE_ERR_EMPTY;
    if (in && len >= SETTINGS_IMAGE_BYTES) {
        err = CORE_ERR_PARAM;
        if (wire_get_u32(in) == SETTINGS_HEADER_U32 && /* the four header bytes at once */
            crc16(in, SETTINGS_IMAGE_BYTES - 2u) == wire_get_u16(in + SETTINGS_IMAGE_BYTES - 2u)) {
            /* NOLINTNEXTLINE(bugprone-too-small-loop-variable): 16 ids, an 8-bit AVR counter */
            for (uint8_t i = 0; i < SETTINGS_COUNT; i++)
                s->value[i] = wire_get_i32(in + 4 + 4 * i);
            err = settings_validate(s) == CORE_OK ? CORE_OK : CORE_ERR_RANGE;
        }
    }
    if (err != CORE_OK)
        settings_defaults(s);
    return err;
}
