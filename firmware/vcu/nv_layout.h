/* VCU firmware: what its 1 KB EEPROM holds (also read by the build tool firmware/tools/cycle_pack).
 */
#ifndef FW_NV_LAYOUT_H
#define FW_NV_LAYOUT_H

#define FW_NV_SETTINGS_ADDR 0u /* the settings image (common/hev/settings.h), 70 B */
/* the drive-cycle image (common/vehicle/cycle_image.h) in the rest */
#define FW_NV_CYCLE_ADDR 128u
#define FW_NV_CYCLE_BYTES (1024u - FW_NV_CYCLE_ADDR)

#endif
