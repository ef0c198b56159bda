/* Exit statuses of the hevlab command and error codes of the host layer. */
#ifndef HOST_ERROR_H
#define HOST_ERROR_H

/* Process exit statuses (documented in docs/cli.md). */
#define EXIT_OK 0
#define EXIT_FAILURE_RUN 1 /* a run failed (solver failure, I/O error, hardware fault) */
#define EXIT_BAD_INPUT 2   /* bad command line, file or parameter: one line on stderr says what */

#endif
