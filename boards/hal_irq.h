/* HAL seam: global interrupt enable/disable around data shared with interrupt handlers (inline per
 * board). */
#ifndef HAL_IRQ_H
#define HAL_IRQ_H

/* They are single instructions on the AVR and sit in timed code, so each board implements them as
 * static inline functions in its header boards/<board>/hal_irq.h:
 *   void hal_irq_enable(void);   interrupts on (after start-up, and to end a critical section)
 *   void hal_irq_disable(void);  interrupts off (a critical section: keep it a few instructions)
 * Both are compiler barriers: memory accesses are not moved across them. */
#include "boards/uno/hal_irq.h"

#endif
