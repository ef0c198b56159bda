/* A classic CAN frame as hevlab carries it, and its candump/cansend text form (123#DEADBEEF). */
#ifndef CAN_FRAME_H
#define CAN_FRAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define CAN_FRAME_DLC_MAX 8u
#define CAN_FRAME_STD_ID_MAX 0x7FFu      /* 11-bit identifier */
#define CAN_FRAME_EXT_ID_MAX 0x1FFFFFFFu /* 29-bit identifier */
/* candump's error-frame marker in the text form (linux/can.h CAN_ERR_FLAG): 20000040#... */
#define CAN_FRAME_TEXT_ERR_FLAG 0x20000000u
/* Longest text form: 8 id digits, '#', 16 data digits, NUL. */
#define CAN_FRAME_TEXT_MAX 32u

/* One classic CAN 2.0 frame (no CAN FD).
 * id: the identifier (0..0x7FF standard, 0..0x1FFFFFFF extended). For an error frame: the error
 *     classes (linux/can/error.h CAN_ERR_*: bus-off 0x40, controller 0x04, ...), see can_error.h.
 * rtr: remote request; dlc is the requested length and data is unused.
 * timestamp_ns: receive time, CLOCK_REALTIME nanoseconds since the epoch (kernel SO_TIMESTAMPNS on
 *     socketcan and udp; what the sender put on mem:); 0 = unknown. Ignored on send. */
typedef struct {
    uint32_t id;
    bool extended;
    bool rtr;
    bool error;
    uint8_t dlc;
    uint8_t data[CAN_FRAME_DLC_MAX];
    int64_t timestamp_ns;
} can_frame_t;

/* 0 when the frame can be sent: dlc <= 8, id in range for its format, not RTR and error at once.
 * Otherwise -1 and, when err is given, why ("standard id 0x800 is above 0x7FF"). */
int can_frame_check(const can_frame_t *f, char *err, size_t errlen);

/* Parses cansend's syntax into *f (timestamp 0):
 *   123#DEADBEEF   standard id: exactly 3 hex digits; data: 0..8 bytes as hex pairs, '.' between
 *                  bytes allowed (5AA#11.22.33)
 *   1F334455#      extended id: exactly 8 hex digits (at most 1FFFFFFF); no data
 *   123#R  123#R5  remote request, optional DLC digit 0..8
 *   20000040#...   8 digits with the 0x20000000 bit: an error frame, id = the error classes
 * Returns 0, or -1 with a message naming the character position ("column 4: 'G' is not a hex
 * digit") in err. Never reads past the terminating NUL. */
int can_frame_parse(const char *text, can_frame_t *f, char *err, size_t errlen);

/* Formats *f as candump -L prints it (uppercase hex, %03X or %08X id, R[dlc], error frames with
 * the 0x20000000 marker); buf needs CAN_FRAME_TEXT_MAX bytes. Returns the length written (0 if
 * buf is too small). */
size_t can_frame_format(const can_frame_t *f, char *buf, size_t n);

/* True when both frames carry the same id, format, flags, dlc and data (timestamps ignored). */
bool can_frame_equal(const can_frame_t *a, const can_frame_t *b);

#endif
