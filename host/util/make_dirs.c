/* mkdir -p: each parent of the path in turn, then the path itself. */
#include "host/util/make_dirs.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static int failed_at(const char *path, char *failed, size_t failed_len)
{
    int e = errno;
    if (failed && failed_len)
        snprintf(failed, failed_len, "%s", path);
    errno = e;
    return -1;
}

int make_dirs(const char *dir, char *failed, size_t failed_len)
{
    char buf[PATH_MAX];
    if (strlen(dir) >= sizeof buf) {
        errno = ENAMETOOLONG;
        return failed_at(dir, failed, failed_len);
    }
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return failed_at(buf, failed, failed_len);
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return failed_at(buf, failed, failed_len);
    return 0;
}
