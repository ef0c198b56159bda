/* Uno interrupt enable/disable (seam boards/hal_irq.h): avr-libc's sei/cli, one instruction each,
 * with a memory barrier. */
#ifndef BOARDS_UNO_HAL_IRQ_H
#define BOARDS_UNO_HAL_IRQ_H

#include <avr/interrupt.h>

static inline __attribute__((always_inline)) void hal_irq_enable(void)
{
    sei();
}

static inline __attribute__((always_inline)) void hal_irq_disable(void)
{
    cli();
}

#endif
