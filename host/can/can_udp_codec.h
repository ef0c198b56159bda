/* python-can udp_multicast wire format: one msgpack map per datagram, encoded and strictly decoded.
 */
#ifndef CAN_UDP_CODEC_H
#define CAN_UDP_CODEC_H

#include <stddef.h>
#include <stdint.h>

#include "host/can/can_frame.h"

/* Largest datagram the encoder writes (a frame with 8 data bytes takes about 190 bytes). */
#define CAN_UDP_DATAGRAM_MAX 256u
/* Largest datagram the receiver reads whole; longer ones are malformed (python-can: 4096). */
#define CAN_UDP_RECV_MAX 4096u

/* Encodes f as python-can's pack_message does: a map of the 11 keys timestamp (float, seconds),
 * arbitration_id, is_extended_id, is_remote_frame, is_error_frame, channel (nil), dlc, data (bin),
 * is_fd, bitrate_switch, error_state_indicator (false). An error frame whose class bits exceed
 * 0x7FF is sent with is_extended_id true (python-can checks ids against the format). No
 * allocation. Returns the length, or 0 if cap is too small or f fails can_frame_check. */
size_t can_udp_encode(const can_frame_t *f, double timestamp_s, uint8_t *buf, size_t cap);

/* A decoder keeps its msgpack memory zone between datagrams (no allocation once warm). */
typedef struct can_udp_decoder can_udp_decoder_t;
can_udp_decoder_t *can_udp_decoder_new(void);
void can_udp_decoder_free(can_udp_decoder_t *d);

/* Decodes one datagram into *f (timestamp_ns 0: the receiver sets its own, as python-can does).
 * The datagram must be exactly one msgpack map with string keys out of the 11 above, each at most
 * once, of their types (booleans bool, channel nil or str, data bin, ids and dlc integers,
 * timestamp a number); arbitration_id, is_extended_id, dlc and data are required, the others
 * default to false. The frame must pass python-can's own checks (id below 2^11 or 2^29 for its
 * format, dlc 0..8, dlc equal to the data length except for remote frames, which carry no data,
 * not remote and error at once). Returns 0; CAN_BUS_UNSUPPORTED (can_bus.h) for a well-formed
 * CAN FD frame; CAN_BUS_INVALID with the reason in err ("key 'dlc': 9 is above 8") for anything
 * else. The datagram is checked to be one flat map of scalars before msgpack-c sees it (no
 * header can make the decoder reserve memory). *f is written only on success. */
int can_udp_decode(can_udp_decoder_t *d, const uint8_t *buf, size_t len, can_frame_t *f, char *err,
                   size_t errlen);

#endif
