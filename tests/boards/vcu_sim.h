/* The VCU image alone in simavr, as the boards tests run it (tests/boards/cmd_acks.c and
 * wdt_behind_bootloader.c): an ATmega328P at 16 MHz, 5 V, simavr's logs and sleeping off, the
 * UART's output bytes to a callback and frames to its input. */
#ifndef TESTS_BOARDS_VCU_SIM_H
#define TESTS_BOARDS_VCU_SIM_H

#include <stdint.h>

#include "sim_avr.h"

#define VCU_SIM_F_HZ 16000000UL

/* The image ELF loaded and reset; every byte the VCU sends goes to on_out(param, byte); *rx is the
 * UART input for vcu_sim_send(). NULL with a message on stderr (naming who and the file). */
avr_t *vcu_sim_load(const char *who, const char *elf, avr_irq_t **rx,
                    void (*on_out)(void *param, uint8_t byte), void *param);
/* The stack painted from from (the ELF's _end) to the top of SRAM, as the FIL harness paints it
 * (sim/avr/fil_profiler.c), before the image runs; then the peak: the bytes from the top down to
 * the lowest one written. */
void vcu_sim_paint_stack(avr_t *avr, uint16_t from);
uint16_t vcu_sim_stack_peak(const avr_t *avr, uint16_t from);
/* One frame (frame_encode(), sequence seq) into the VCU's UART. */
void vcu_sim_send(avr_irq_t *rx, uint8_t id, uint8_t seq, const uint8_t *payload, uint8_t len);

#endif
