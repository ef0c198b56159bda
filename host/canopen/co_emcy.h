/* EMCY error codes (CiA 301 table 21, CiA 402 annex) in words, for the master's trip log. */
#ifndef CO_EMCY_H
#define CO_EMCY_H

#include <stddef.h>
#include <stdint.h>

/* Writes "heartbeat or life guard error" (the exact code when known, else its class: "current,
 * device output side") into buf. Returns buf. */
const char *co_emcy_text(uint16_t code, char *buf, size_t n);
/* The set bits of an error register 0x1001 in words ("generic, communication"). */
const char *co_error_register_text(uint8_t reg, char *buf, size_t n);

#endif
