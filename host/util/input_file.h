/* Opening an input file: never blocks on a FIFO or a device, refuses anything but a regular file.
 */
#ifndef INPUT_FILE_H
#define INPUT_FILE_H

#include <stddef.h>
#include <stdio.h>

/* Opens path for reading ("r"). A FIFO, device or socket is refused at once (fopen would wait
 * for a writer forever); a directory opens, and its first read fails with EISDIR as before.
 * Returns the stream, or NULL with why = strerror(errno) or "not a regular file (a FIFO,
 * device or socket)", for the loader's own "PATH: cannot open: WHY". */
FILE *input_file_open(const char *path, char *why, size_t why_len);

#endif
