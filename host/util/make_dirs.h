/* Creating an output directory with its parents (mkdir -p), for --out and the panel's logs. */
#ifndef MAKE_DIRS_H
#define MAKE_DIRS_H

#include <stddef.h>

/* Creates dir and every missing parent (mode 0777 before the umask); existing ones are fine.
 * 0, or -1 with errno and the path that could not be made in failed (if not NULL): the first
 * parent that failed, or dir itself (ENAMETOOLONG for a path of PATH_MAX or more). Whether dir
 * is a directory is the caller's check. */
int make_dirs(const char *dir, char *failed, size_t failed_len);

#endif
