/* CAN captures: candump -L .log text and .pcap (LINKTYPE_CAN_SOCKETCAN), flushed frame by frame. */
#ifndef CAN_CAPTURE_H
#define CAN_CAPTURE_H

#include <stddef.h>

#include "host/can/can_frame.h"

typedef enum {
    CAN_CAPTURE_LOG = 0, /* candump -L: "(1700000000.123456) can0 123#DEADBEEF" per line */
    CAN_CAPTURE_PCAP,    /* pcap, microsecond timestamps, link type 227 (LINKTYPE_CAN_SOCKETCAN) */
} can_capture_format_t;

#define CAN_PCAP_LINKTYPE_CAN_SOCKETCAN 227u

typedef struct can_capture can_capture_t;

/* The format a file name asks for: .pcap -> CAN_CAPTURE_PCAP, .log -> CAN_CAPTURE_LOG, else -1. */
int can_capture_format_for(const char *path);

/* Creates (truncates) path for a capture in the format its extension names (.log or .pcap).
 * channel is the interface name written on each .log line (can_bus_channel()). Returns NULL with
 * "PATH: cannot write: <reason>" or "PATH: a capture file ends in .log or .pcap" in err.
 * Files are written with one write(2) per frame (a pcap record or a log line), never buffered in
 * the process: a run that is killed leaves a readable capture up to its last frame. That is file
 * I/O: call it from the slow side of a program, never from a real-time tick (hand frames over
 * through a queue). */
can_capture_t *can_capture_open(const char *path, const char *channel, char *err, size_t errlen);

/* Appends one frame; its timestamp_ns (0: the current CLOCK_REALTIME) dates it. Returns 0 or -1
 * (errno set: disk full, ...). */
int can_capture_write(can_capture_t *c, const can_frame_t *f);

/* Frames written so far. */
unsigned long can_capture_count(const can_capture_t *c);

/* Closes the file; returns 0, or -1 when the close failed (NULL is fine and returns 0). */
int can_capture_close(can_capture_t *c);

/* Formats one candump -L line without its newline: "(1700000000.123456) can0 123#DEADBEEF".
 * buf needs 64 + strlen(channel) bytes; returns the length. */
size_t can_capture_log_line(const can_frame_t *f, const char *channel, char *buf, size_t n);

/* Parses one candump -L line back into *f (timestamp_ns to the microsecond) and copies its
 * channel into channel[channel_n]. Returns 0, or -1 with "column N: ..." in err. */
int can_capture_parse_log_line(const char *line, can_frame_t *f, char *channel, size_t channel_n,
                               char *err, size_t errlen);

#endif
