/* Intel HEX images read strictly into a flash array (see uno_boot_hex.h). */
#include "sim/avr/uno_boot_hex.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

/* The record's bytes from the hex digits after ':'. Returns how many, or -1 (bad digit at *bad). */
static int record_bytes(const char *s, size_t n, uint8_t *out, size_t out_max, size_t *bad)
{
    if (n % 2 != 0 || n / 2 > out_max) {
        *bad = n;
        return -1;
    }
    for (size_t i = 0; i < n; i += 2) {
        int h = hex_digit(s[i]), l = hex_digit(s[i + 1]);
        if (h < 0 || l < 0) {
            *bad = h < 0 ? i : i + 1;
            return -1;
        }
        out[i / 2] = (uint8_t)(h * 16 + l);
    }
    return (int)(n / 2);
}

int uno_hex_read(const char *path, uint8_t *mem, uint32_t mem_size, uno_hex_span_t *span, char *err,
                 size_t err_len)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return snprintf(err, err_len, "%s: %s", path, strerror(errno)), -1;
    span->lo = UINT32_MAX;
    span->hi = 0;
    span->bytes = 0;
    char line[600];
    uint32_t base = 0;
    int lineno = 0, eof = 0, rc = 0;
    while (rc == 0 && fgets(line, sizeof line, f)) {
        lineno++;
        size_t n = strlen(line);
        if (n == sizeof line - 1 && line[n - 1] != '\n') {
            rc = snprintf(err, err_len, "%s:%d: line longer than %zu characters", path, lineno,
                          sizeof line - 2);
            break;
        }
        while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            line[--n] = '\0';
        if (n == 0)
            continue;
        if (eof) {
            rc = snprintf(err, err_len, "%s:%d: a record after the end-of-file record", path,
                          lineno);
            break;
        }
        if (line[0] != ':') {
            rc = snprintf(err, err_len, "%s:%d: a record starts with ':' (got '%c')", path, lineno,
                          line[0]);
            break;
        }
        uint8_t b[262] = {0}; /* record_bytes() fills nb of them */
        size_t bad = 0;
        int nb = record_bytes(line + 1, n - 1, b, sizeof b, &bad);
        if (nb < 0) {
            if (bad < n - 1)
                rc = snprintf(err, err_len, "%s:%d: column %zu: '%c' is not a hex digit", path,
                              lineno, bad + 2, line[bad + 1]);
            else
                rc = snprintf(err, err_len,
                              "%s:%d: %zu hex digits after ':' (an even number, at "
                              "most %zu)",
                              path, lineno, n - 1, 2 * sizeof b);
            break;
        }
        if (nb < 5 || nb != 5 + b[0]) {
            rc = snprintf(err, err_len,
                          "%s:%d: the record holds %d bytes, its byte count says %d (+ 5)", path,
                          lineno, nb, nb > 0 ? b[0] : 0);
            break;
        }
        uint8_t sum = 0;
        for (int i = 0; i < nb; i++)
            sum = (uint8_t)(sum + b[i]);
        if (sum != 0) {
            rc = snprintf(err, err_len, "%s:%d: checksum 0x%02x, the record's bytes need 0x%02x",
                          path, lineno, b[nb - 1], (uint8_t)(b[nb - 1] - sum));
            break;
        }
        uint8_t count = b[0], type = b[3];
        uint32_t addr = (uint32_t)b[1] << 8 | b[2];
        const uint8_t *data = b + 4;
        switch (type) {
        case 0x00: {
            uint32_t at = base + addr;
            if (at > mem_size || count > mem_size - at) { /* base + addr + count may wrap */
                rc = snprintf(err, err_len,
                              "%s:%d: %u bytes at 0x%05lx do not fit the %lu-byte flash", path,
                              lineno, count, (unsigned long)at, (unsigned long)mem_size);
                break;
            }
            memcpy(mem + at, data, count);
            if (count > 0) {
                span->lo = at < span->lo ? at : span->lo;
                span->hi = at + count > span->hi ? at + count : span->hi;
            }
            span->bytes += count;
            break;
        }
        case 0x01:
            if (count != 0)
                rc = snprintf(err, err_len, "%s:%d: an end-of-file record carries no data", path,
                              lineno);
            eof = 1;
            break;
        case 0x02:
        case 0x04:
            if (count != 2) {
                rc = snprintf(err, err_len, "%s:%d: an extended address record has 2 data bytes",
                              path, lineno);
                break;
            }
            base = ((uint32_t)data[0] << 8 | data[1]) << (type == 0x02 ? 4 : 16);
            break;
        case 0x03:
        case 0x05:
            if (count != 4)
                rc = snprintf(err, err_len, "%s:%d: a start address record has 4 data bytes", path,
                              lineno);
            break;
        default:
            rc = snprintf(err, err_len, "%s:%d: record type 0x%02x is not Intel HEX (00-05)", path,
                          lineno, type);
        }
    }
    if (rc == 0 && ferror(f))
        rc = snprintf(err, err_len, "%s: read error", path);
    fclose(f);
    if (rc != 0)
        return -1;
    if (!eof)
        return snprintf(err, err_len, "%s:%d: no end-of-file record (a cut file?)", path, lineno),
               -1;
    if (span->bytes == 0)
        return snprintf(err, err_len, "%s: no data records", path), -1;
    return 0;
}
