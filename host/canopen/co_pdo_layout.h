/* hevlab's PDO layout of the bench's CANopen nodes: which objects travel in which PDO. The
 * master configures these maps by SDO at start-up; the simulated nodes start with them. */
#ifndef CO_PDO_LAYOUT_H
#define CO_PDO_LAYOUT_H

#include <stdint.h>

#include "common/link/canopen_pdo.h"

/* Drives (CiA 402):
 *   RPDO1 controlword 0x6040, target torque 0x6071, target velocity 0x60FF   (8 bytes, every
 *         tick, sent last: it commits the tick's command)
 *   RPDO2 torque offset 0x60B2, reference rate 0x2100, modes of operation 0x6060 (7 bytes,
 *         every tick)
 *   RPDO3 positive/negative torque limits 0x60E0/0x60E1 (4 bytes, on change and every 10th tick)
 *   TPDO1 statusword 0x6041, torque actual 0x6077, velocity actual 0x606C (8 bytes, every SYNC)
 *   TPDO2 position actual 0x6064, error code 0x603F, modes display 0x6061 (7 bytes, every SYNC)
 *   TPDO3 statusword 0x6041 (2 bytes, event-driven: on a statusword change)
 * DC source: TPDO1 voltage 0x2000 (u16 10 mV), current 0x2001 (i16 10 mA), power 0x2004 (i32 W);
 *            TPDO2 energy consumed 0x2002 (u32 0.1 J), recovered 0x2003 (i32 0.1 J, <= 0). */
#define CO_PDO_DRIVE_RPDOS 3u
#define CO_PDO_DRIVE_TPDOS 3u
#define CO_PDO_COMMIT_RPDO 1u
#define CO_PDO_EVENT_TPDO 3u
#define CO_PDO_SOURCE_TPDOS 2u

const canopen_pdo_map_t *co_pdo_drive_rpdo(uint8_t n);  /* n = 1..3 */
const canopen_pdo_map_t *co_pdo_drive_tpdo(uint8_t n);  /* n = 1..3 */
const canopen_pdo_map_t *co_pdo_source_tpdo(uint8_t n); /* n = 1..2 */

#endif
