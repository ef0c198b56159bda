/* SDO abort codes (CiA 301 table 22) in words, for messages and logs. */
#ifndef CO_SDO_ABORT_H
#define CO_SDO_ABORT_H

#include <stdint.h>

/* "object does not exist in the object dictionary"; "unknown abort code" for others. */
const char *co_sdo_abort_text(uint32_t code);

#endif
