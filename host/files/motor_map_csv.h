/* Reader of motor efficiency maps (CSV grid over speed and torque) into common/vehicle/motor_map.
 */
#ifndef MOTOR_MAP_CSV_H
#define MOTOR_MAP_CSV_H

#include <stddef.h>

#include "common/vehicle/motor_map.h"

/* Grid file: the header row is "speed_rpm/torque_nm" then the torque axis (N m, increasing; all
 * >= 0 for a one-quadrant map looked up with |T|); every further row is a speed (rpm, increasing,
 * >= 0) then the efficiencies (0, 1] at each torque. Rows whose first field starts with '#' are
 * comments. 2..24 speeds and torques. -1 with "PATH:LINE:COLUMN: problem" in err. */
int motor_map_csv_load(const char *path, motor_map_t *out, char *err, size_t err_len);

#endif
