/* Intel HEX images (avr-objcopy -O ihex, optiboot's Makefile) read into a flash array, strictly. */
#ifndef UNO_BOOT_HEX_H
#define UNO_BOOT_HEX_H

#include <stddef.h>
#include <stdint.h>

/* What a read put where: the lowest and one past the highest byte address written. */
typedef struct {
    uint32_t lo, hi;
    uint32_t bytes; /* data bytes written (a byte written twice counts twice) */
} uno_hex_span_t;

/* Reads the Intel HEX file path into mem[0..mem_size): record types 00 (data), 01 (end of file),
 * 02/04 (extended segment / linear address) and 03/05 (start address: ignored, the AVR starts at
 * its reset vector). Every line is checked: the ':' mark, hex digits, the byte count against the
 * line's length, the checksum, the record type, data that fits inside mem, and the end-of-file
 * record (nothing but blank lines after it). Returns 0, or -1 with "PATH:LINE: what" in err
 * (mem is then partly written). */
int uno_hex_read(const char *path, uint8_t *mem, uint32_t mem_size, uno_hex_span_t *span, char *err,
                 size_t err_len);

#endif
