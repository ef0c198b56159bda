/* Uno USART0: interrupt-driven RX/TX with ring buffers (RX 32 B, TX 64 B). */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_uart.h"

#define RX_SIZE 32u /* powers of two */
#define TX_SIZE 64u /* holds a telemetry frame (53 B) and an ACK (9 B): 63 usable */

static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail;
static volatile uint8_t tx_buf[TX_SIZE];
static volatile uint8_t tx_head, tx_tail;
static volatile uint16_t rx_overruns;

void hal_uart_init(uint32_t baud)
{
    uint16_t ubrr = (uint16_t)((BOARD_F_CPU_HZ / 8u + baud / 2u) / baud - 1u);
    UBRR0 = ubrr;
    UCSR0A = (1 << U2X0);
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00); /* 8N1 */
    UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
}

/* RX complete: one byte into the ring. Measured worst case in simavr (entry to reti): 75 cycles. */
ISR(USART_RX_vect)
{
    uint8_t status = UCSR0A;
    uint8_t b = UDR0;
    uint8_t next = (uint8_t)((rx_head + 1u) & (RX_SIZE - 1u));
    if (next == rx_tail || (status & ((1 << DOR0) | (1 << FE0)))) {
        rx_overruns++;
        if (next == rx_tail)
            return;
    }
    rx_buf[rx_head] = b;
    rx_head = next;
}

/* Data register empty: next byte from the ring, or stop the interrupt. Measured worst case in
 * simavr: 60 cycles. */
ISR(USART_UDRE_vect)
{
    if (tx_head == tx_tail) {
        UCSR0B &= (uint8_t) ~(1 << UDRIE0);
        return;
    }
    UDR0 = tx_buf[tx_tail];
    tx_tail = (uint8_t)((tx_tail + 1u) & (TX_SIZE - 1u));
}

bool hal_uart_getc(uint8_t *byte)
{
    if (rx_head == rx_tail)
        return false;
    *byte = rx_buf[rx_tail];
    rx_tail = (uint8_t)((rx_tail + 1u) & (RX_SIZE - 1u));
    return true;
}

uint8_t hal_uart_tx_free(void)
{
    return (uint8_t)((tx_tail - tx_head - 1u) & (TX_SIZE - 1u));
}

bool hal_uart_write(const uint8_t *data, uint8_t n)
{
    if (n > hal_uart_tx_free())
        return false;
    for (uint8_t i = 0; i < n; i++) {
        tx_buf[tx_head] = data[i];
        tx_head = (uint8_t)((tx_head + 1u) & (TX_SIZE - 1u));
    }
    UCSR0B |= (1 << UDRIE0);
    return true;
}

uint16_t hal_uart_rx_overruns(void)
{
    return rx_overruns;
}
