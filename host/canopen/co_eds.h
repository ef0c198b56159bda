/* EDS files (CiA 306) of the simulated nodes, written from their object dictionaries. */
#ifndef CO_EDS_H
#define CO_EDS_H

#include <stddef.h>
#include <stdio.h>

#include "host/canopen/co_slave.h"

/* Writes the EDS of a node's dictionary to f. 0, or -1 on a write error. */
int co_eds_write(FILE *f, const co_slave_t *node, const char *file_name, const char *description);

/* Writes DIR/hevlab_pmsm_drive.eds, hevlab_dyno_drive.eds, hevlab_dc_source.eds (the files
 * shipped in data/eds/). 0, or -1 with a message naming the file. */
int co_eds_write_bench(const char *dir, char *err, size_t err_len);

#endif
