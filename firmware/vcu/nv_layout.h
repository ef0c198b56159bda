/* VCU firmware: what its 1 KB EEPROM holds (also read by the build tool firmware/tools/cycle_pack).
 */
#ifndef FW_NV_LAYOUT_H
#define FW_NV_LAYOUT_H

#include "common/link/msg_serial.h"

#define FW_NV_SETTINGS_ADDR 0u /* the settings image (common/hev/settings.h), 70 B */
/* the drive-cycle image (common/vehicle/cycle_image.h) in the rest: the protocol's cycle area */
#define FW_NV_CYCLE_ADDR 128u
#define FW_NV_CYCLE_BYTES MSG_CYCLE_AREA_BYTES
#define FW_NV_BYTES 1024u /* the ATmega328P's EEPROM */

#endif
