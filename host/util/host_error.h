/* The host layer's error convention: exit statuses of the hevlab command, return codes of calls. */
#ifndef HOST_ERROR_H
#define HOST_ERROR_H

/* Process exit statuses (documented in docs/cli.md). Commands and sessions return these. */
#define EXIT_OK 0
#define EXIT_FAILURE_RUN 1 /* a run failed (solver failure, I/O error, hardware fault) */
#define EXIT_BAD_INPUT 2   /* bad command line, file or parameter: one line on stderr says what */

/* Calls of the host layer (loaders, plants, sinks, links) return int: 0 = OK, -1 = failed, with a
 * one-line message naming what and where in the caller's buffer, passed as (char *err, size_t
 * err_len) — always size_t. Layers with their own vocabulary keep one enum each, 0 = OK, negative
 * = a specific error: sup_status_t (which drive and which step), drive_err_t (the drive seam),
 * core_err_t (common/). */

#endif
