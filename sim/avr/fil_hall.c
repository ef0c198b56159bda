/* Hall signal source (see fil_hall.h): a phase accumulator per channel whose cycle timer lands on
 * each edge. */
#include "sim/avr/fil_hall.h"

#include <math.h>

#include <avr_ioport.h>
#include <sim_cycle_timers.h>

#include "boards/uno/pins.h"

#define HALL_RECHECK_CYCLES                                                                        \
    16000u /* 1 ms: how often a channel with no edge due looks at its frequency */

/* The pin's external level (the port's declared external bits) and its IRQ at h->level. */
static void hall_drive(fil_hall_ch_t *h)
{
    avr_ioport_external_t x;
    x.name = (unsigned)h->port & 0x7Fu;
    x.mask = h->ext_mask;
    x.value = *h->ext;
    avr_ioctl(h->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(h->port), &x);
    avr_raise_irq(h->pin, h->level ? 1 : 0);
}

/* Cycles until the next edge (at most 1 ms, at least 1). */
static avr_cycle_count_t hall_wait(const fil_hall_ch_t *h)
{
    double wait_s = h->hz > 1e-6 ? (1.0 - h->phase) / (2.0 * h->hz) : 1.0;
    if (wait_s > 1e-3)
        wait_s = 1e-3;
    avr_cycle_count_t w = (avr_cycle_count_t)llround(wait_s * FIL_F_CPU_HZ);
    return w > 0 ? w : 1;
}

/* The phase advances with the plant's pulse frequency; the timer lands exactly on each edge when
 * the edge is within 1 ms, else it re-checks at 1 ms (so a speed change is followed within 1 ms,
 * and a start from rest is not missed). */
static avr_cycle_count_t hall_toggle(avr_t *avr, avr_cycle_count_t when, void *param)
{
    fil_hall_ch_t *h = param;
    (void)avr;
    h->phase += 2.0 * h->hz * (double)(when - h->last) / FIL_F_CPU_HZ;
    h->last = when;
    if (h->phase < 1.0 - 1e-9)
        return when + hall_wait(h);
    h->phase -= 1.0;
    if (h->phase > 1.0)
        h->phase = 0.0; /* more than one edge per update cannot happen below 8 kHz */
    h->level = !h->level;
    /* simavr 1.6 drives an input pin to its PORT bit (the pull-up) on every PORT write unless an
     * external level is declared: the speed board's test-point writes to PORTB made false Hall
     * edges at every tick. So the Hall level is declared external, then raised. */
    if (h->level)
        *h->ext |= (uint8_t)(1u << h->bit);
    else
        *h->ext &= (uint8_t) ~(1u << h->bit);
    hall_drive(h);
    return when + hall_wait(h);
}

/* Drives the pin at its level (through the opposite one: simavr filters an unchanged IRQ value)
 * and starts the edge timer (at set-up and after a reset of the speed core, which cancels it). */
static void hall_arm(fil_hall_ch_t *h)
{
    avr_raise_irq(h->pin, !h->level);
    hall_drive(h);
    h->last = h->avr->cycle;
    avr_cycle_timer_register(h->avr, HALL_RECHECK_CYCLES, hall_toggle, h);
}

int fil_hall_init(fil_hall_t *h, fil_core_t *spd, char *err, size_t err_len)
{
    static const char ports[FIL_HALL_CHANNELS] = {
        BOARD_PIN_HALL_MOTOR_PORT, BOARD_PIN_HALL_ENGINE_PORT, BOARD_PIN_HALL_GEN_PORT};
    static const uint8_t bits[FIL_HALL_CHANNELS] = {
        BOARD_PIN_HALL_MOTOR_BIT, BOARD_PIN_HALL_ENGINE_BIT, BOARD_PIN_HALL_GEN_BIT};
    h->ext_b = h->ext_d = 0;
    for (int i = 0; i < FIL_HALL_CHANNELS; i++) {
        h->ch[i].pin = fil_core_irq(spd, AVR_IOCTL_IOPORT_GETIRQ(ports[i]),
                                    IOPORT_IRQ_PIN0 + bits[i], err, err_len);
        if (!h->ch[i].pin)
            return -1;
    }
    uint8_t mask_b = 0, mask_d = 0;
    for (int i = 0; i < FIL_HALL_CHANNELS; i++)
        *(ports[i] == 'B' ? &mask_b : &mask_d) |= (uint8_t)(1u << bits[i]);
    for (int i = 0; i < FIL_HALL_CHANNELS; i++) {
        fil_hall_ch_t *c = &h->ch[i];
        c->avr = spd->avr;
        c->port = ports[i];
        c->bit = bits[i];
        c->ext = ports[i] == 'B' ? &h->ext_b : &h->ext_d;
        c->ext_mask = ports[i] == 'B' ? mask_b : mask_d;
        c->hz = c->phase = 0.0;
        c->level = false; /* low, its external bit clear */
        hall_arm(c);
    }
    return 0;
}

void fil_hall_set_hz(fil_hall_t *h, const double hz[FIL_HALL_CHANNELS])
{
    for (int i = 0; i < FIL_HALL_CHANNELS; i++)
        h->ch[i].hz = hz[i];
}

void fil_hall_after_reset(fil_hall_t *h)
{
    for (int i = 0; i < FIL_HALL_CHANNELS; i++)
        hall_arm(&h->ch[i]);
}
