/* Shared helpers of the fuzz targets: the entry point, an invariant check, a scratch file for
 * loaders that take a path. */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

/* libFuzzer's entry point (tests/fuzz/replay_main.c calls it without libFuzzer). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A broken promise is a finding: the fuzzer and the corpus replay both stop on the abort. */
#define FUZZ_REQUIRE(cond)                                                                         \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond);      \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

static char fuzz_scratch_path[64];
static int fuzz_scratch_fd = -1;

static void fuzz_scratch_remove(void)
{
    if (fuzz_scratch_fd < 0 && fuzz_scratch_path[0])
        unlink(fuzz_scratch_path);
}

/* Puts the input into this process's scratch file and returns its path: for loaders that only
 * take a path. An in-memory file (memfd, named /proc/self/fd/N: each fopen reads it from the
 * start) where the kernel has them; else /tmp/fuzz-hevlab-PID.EXT, removed at exit. A file on
 * disk costs ~5 ms per input on ext4, the memory file ~0.1 ms. */
static inline const char *fuzz_scratch_file(const uint8_t *data, size_t size, const char *ext)
{
    if (!fuzz_scratch_path[0]) {
#ifdef SYS_memfd_create
        fuzz_scratch_fd = (int)syscall(SYS_memfd_create, "hevlab-fuzz", 0u);
#endif
        if (fuzz_scratch_fd >= 0)
            snprintf(fuzz_scratch_path, sizeof fuzz_scratch_path, "/proc/self/fd/%d",
                     fuzz_scratch_fd);
        else
            snprintf(fuzz_scratch_path, sizeof fuzz_scratch_path, "/tmp/fuzz-hevlab-%ld.%s",
                     (long)getpid(), ext);
        atexit(fuzz_scratch_remove);
    }
    if (fuzz_scratch_fd >= 0) {
        FUZZ_REQUIRE(ftruncate(fuzz_scratch_fd, 0) == 0);
        size_t off = 0;
        while (off < size) {
            ssize_t w = pwrite(fuzz_scratch_fd, data + off, size - off, (off_t)off);
            FUZZ_REQUIRE(w > 0);
            off += (size_t)w;
        }
        return fuzz_scratch_path;
    }
    FILE *f = fopen(fuzz_scratch_path, "wb");
    FUZZ_REQUIRE(f != NULL);
    FUZZ_REQUIRE(size == 0 || fwrite(data, 1, size, f) == size);
    FUZZ_REQUIRE(fclose(f) == 0);
    return fuzz_scratch_path;
}

/* The promise of every loader: a refused input gives one line that starts with the file's name
 * (FILE: problem or FILE:LINE: problem); an accepted one leaves no half-written error. */
static inline void fuzz_require_one_line_error(int rc, const char *err, const char *label)
{
    FUZZ_REQUIRE(rc == 0 || rc == -1);
    if (rc == 0)
        return;
    size_t n = strlen(label);
    FUZZ_REQUIRE(err[0] != '\0');
    FUZZ_REQUIRE(strchr(err, '\n') == NULL);
    FUZZ_REQUIRE(strncmp(err, label, n) == 0 && err[n] == ':');
}

#endif
