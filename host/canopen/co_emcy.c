/* EMCY error codes (CiA 301 table 21, CiA 402 annex) in words, for the master's trip log. */
#include "host/canopen/co_emcy.h"

#include <stdio.h>
#include <string.h>

static const struct {
    uint16_t code, mask;
    const char *text;
} emcy_texts[] = {
    {0x0000, 0xFFFF, "error reset or no error"},
    {0x2310, 0xFFFF, "continuous over-current"},
    {0x3210, 0xFFFF, "DC link over-voltage"},
    {0x3220, 0xFFFF, "DC link under-voltage"},
    {0x8110, 0xFFFF, "CAN overrun (objects lost)"},
    {0x8120, 0xFFFF, "CAN in error passive mode"},
    {0x8130, 0xFFFF, "life guard or heartbeat error"},
    {0x8140, 0xFFFF, "recovered from bus off"},
    {0x8150, 0xFFFF, "CAN-ID collision"},
    {0x8210, 0xFFFF, "PDO not processed due to length error"},
    {0x8220, 0xFFFF, "PDO length exceeded"},
    {0x8240, 0xFFFF, "unexpected SYNC data length"},
    {0x8250, 0xFFFF, "RPDO timeout"},
    {0x8400, 0xFF00, "velocity speed controller (overspeed)"},
    {0x1000, 0xFF00, "generic error"},
    {0x2000, 0xF000, "current"},
    {0x3000, 0xF000, "voltage"},
    {0x4000, 0xF000, "temperature"},
    {0x5000, 0xF000, "device hardware"},
    {0x6000, 0xF000, "device software"},
    {0x7000, 0xF000, "additional modules"},
    {0x8100, 0xFF00, "communication"},
    {0x8200, 0xFF00, "protocol error"},
    {0x8000, 0xF000, "monitoring"},
    {0x9000, 0xFF00, "external error"},
    {0xF000, 0xFF00, "additional functions"},
    {0xFF00, 0xFF00, "device specific"},
};

const char *co_emcy_text(uint16_t code, char *buf, size_t n)
{
    for (size_t i = 0; i < sizeof emcy_texts / sizeof emcy_texts[0]; i++)
        if ((code & emcy_texts[i].mask) == emcy_texts[i].code) {
            snprintf(buf, n, "%s", emcy_texts[i].text);
            return buf;
        }
    snprintf(buf, n, "unknown error code");
    return buf;
}

const char *co_error_register_text(uint8_t reg, char *buf, size_t n)
{
    static const char *const bits[8] = {"generic",     "current",       "voltage",
                                        "temperature", "communication", "device profile",
                                        "reserved",    "manufacturer"};
    buf[0] = '\0';
    for (unsigned b = 0; b < 8; b++)
        if (reg & (1u << b)) {
            size_t l = strlen(buf);
            snprintf(buf + l, n - l, "%s%s", l ? ", " : "", bits[b]);
        }
    if (!buf[0])
        snprintf(buf, n, "none");
    return buf;
}
