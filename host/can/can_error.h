/* CAN error frames decoded (linux/can/error.h): bus-off, error passive, lost arbitration, ... */
#ifndef CAN_ERROR_H
#define CAN_ERROR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/can/can_frame.h"

/* What one error frame says. The class flags come from the frame's id (CAN_ERR_* of
 * linux/can/error.h), the details from its data bytes as the kernel fills them. */
typedef struct {
    bool tx_timeout;       /* CAN_ERR_TX_TIMEOUT */
    bool lost_arbitration; /* CAN_ERR_LOSTARB; lost_arbitration_bit: data[0], 0 = unspecified */
    uint8_t lost_arbitration_bit;
    bool controller; /* CAN_ERR_CRTL: the controller flags below (data[1]) */
    bool rx_overflow, tx_overflow, rx_warning, tx_warning, rx_passive, tx_passive, back_to_active;
    bool protocol; /* CAN_ERR_PROT: protocol_type (data[2]), protocol_location (data[3]) */
    uint8_t protocol_type, protocol_location;
    bool transceiver; /* CAN_ERR_TRX: transceiver_status (data[4]) */
    uint8_t transceiver_status;
    bool no_ack;         /* CAN_ERR_ACK */
    bool bus_off;        /* CAN_ERR_BUSOFF */
    bool bus_error;      /* CAN_ERR_BUSERROR */
    bool restarted;      /* CAN_ERR_RESTARTED */
    bool counters_valid; /* CAN_ERR_CNT: tx_errors (data[6]) and rx_errors (data[7]) are set */
    uint8_t tx_errors, rx_errors;
    bool error_passive; /* rx_passive or tx_passive: the node is error passive */
} can_error_info_t;

/* Decodes an error frame. Returns 0, or -1 when f is not an error frame (info zeroed). */
int can_error_decode(const can_frame_t *f, can_error_info_t *info);

/* One line for a person: "bus-off; controller: tx-error-passive; tx errors 128, rx errors 0".
 * A frame that is not an error frame gives "not an error frame". Returns the length (truncated
 * to n - 1 like snprintf). */
size_t can_error_text(const can_frame_t *f, char *buf, size_t n);

#endif
