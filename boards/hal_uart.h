/* HAL seam: interrupt-driven serial port with receive and transmit ring buffers. */
#ifndef HAL_UART_H
#define HAL_UART_H

#include <stdbool.h>
#include <stdint.h>

void hal_uart_init(uint32_t baud);
/* Next received byte; false when the receive ring is empty. */
bool hal_uart_getc(uint8_t *byte);
/* Free space in the transmit ring. */
uint8_t hal_uart_tx_free(void);
/* Queues n bytes if they all fit (never blocks). Returns false (nothing queued) otherwise. */
bool hal_uart_write(const uint8_t *data, uint8_t n);
/* Bytes lost because the receive ring was full (wraps). */
uint16_t hal_uart_rx_overruns(void);

#endif
