/* The VCU image in simavr for the boards tests (vcu_sim.h). */
#include "tests/boards/vcu_sim.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "avr_uart.h"
#include "sim_elf.h"

#include "common/link/frame.h"

typedef struct {
    void (*on_out)(void *param, uint8_t byte);
    void *param;
} vcu_sim_out_t;

static void quiet(avr_t *avr, const int level, const char *fmt, va_list ap)
{
    (void)avr, (void)level, (void)fmt, (void)ap;
}

static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr, (void)how_long;
}

static void uart_out(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    const vcu_sim_out_t *o = param;
    o->on_out(o->param, (uint8_t)value);
}

avr_t *vcu_sim_load(const char *who, const char *elf, avr_irq_t **rx,
                    void (*on_out)(void *param, uint8_t byte), void *param)
{
    static vcu_sim_out_t out; /* one image a program */
    avr_global_logger_set(quiet);
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(elf, &fw) != 0) {
        fprintf(stderr, "%s: cannot read %s\n", who, elf);
        return NULL;
    }
    avr_t *avr = avr_make_mcu_by_name("atmega328p");
    if (!avr) {
        fprintf(stderr, "%s: simavr has no atmega328p\n", who);
        return NULL;
    }
    avr_init(avr);
    avr->frequency = VCU_SIM_F_HZ;
    avr->vcc = avr->avcc = avr->aref = 5000;
    avr_load_firmware(avr, &fw);
    avr->sleep = no_sleep;
    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    *rx = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_t *tx = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
    if (!*rx || !tx) {
        fprintf(stderr, "%s: no UART IRQ\n", who);
        return NULL;
    }
    out.on_out = on_out;
    out.param = param;
    avr_irq_register_notify(tx, uart_out, &out);
    return avr;
}

#define VCU_SIM_RAM_END 0x8FFu /* ATmega328P: 2 KB from 0x100 */
#define VCU_SIM_PAINT 0xA5u

void vcu_sim_paint_stack(avr_t *avr, uint16_t from)
{
    for (uint16_t a = from; a < VCU_SIM_RAM_END - 8u; a++) /* not the reset's first frame */
        avr->data[a] = VCU_SIM_PAINT;
}

uint16_t vcu_sim_stack_peak(const avr_t *avr, uint16_t from)
{
    uint16_t a = from;
    while (a <= VCU_SIM_RAM_END && avr->data[a] == VCU_SIM_PAINT)
        a++;
    return (uint16_t)(VCU_SIM_RAM_END + 1u - a);
}

void vcu_sim_send(avr_irq_t *rx, uint8_t id, uint8_t seq, const uint8_t *payload, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, seq, payload, len);
    for (size_t i = 0; i < n; i++)
        avr_raise_irq(rx, buf[i]);
}
