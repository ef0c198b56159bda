/* VCU board front end (see fil_front_end.h): the scaling of boards/uno/pins.h between plant
 * quantities and pins. */
#include "sim/avr/fil_front_end.h"

#include <math.h>
#include <string.h>

#include <avr_adc.h>
#include <avr_ioport.h>

#include "boards/uno/pins.h"

/* ATmega328P data-space addresses of the registers the plant reads (datasheet register summary) */
#define REG_PORTB 0x25u  /* PORTC, PORTD follow 3 apart */
#define REG_OCR1AL 0x88u /* OCR1B follows 2 apart */
#define REG_OCR2A 0xB3u
#define REG_PORT(letter) (REG_PORTB + 3u * (unsigned)((letter) - 'B'))
#define REG_SERVO(channel) (REG_OCR1AL + 2u * (unsigned)(channel))

int fil_front_end_init(fil_front_end_t *fe, fil_core_t *vcu, char *err, size_t err_len)
{
    static const int adc[3] = {BOARD_ADC_PACK_VOLTAGE, BOARD_ADC_PACK_CURRENT, BOARD_ADC_DIAL};
    static const int jumper[3] = {BOARD_PIN_JUMPER_RING_COUPLED_BIT,
                                  BOARD_PIN_JUMPER_RING_LOCKED_BIT,
                                  BOARD_PIN_JUMPER_SUN_LOCKED_BIT};
    fe->avr = vcu->avr;
    for (int i = 0; i < 3; i++)
        if (!(fe->adc[i] =
                  fil_core_irq(vcu, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + adc[i], err, err_len)))
            return -1;
    for (int i = 0; i < 3; i++)
        if (!(fe->jumper[i] = fil_core_irq(vcu, AVR_IOCTL_IOPORT_GETIRQ(BOARD_PIN_JUMPER_PORT),
                                           IOPORT_IRQ_PIN0 + jumper[i], err, err_len)))
            return -1;
    return 0;
}

static double servo_us(const uint8_t *d, int channel)
{
    uint16_t counts = (uint16_t)(d[REG_SERVO(channel)] | d[REG_SERVO(channel) + 1] << 8);
    return counts / (BOARD_TIMER1_HZ / 1e6);
}

static unsigned pin(const uint8_t *d, char port, int bit)
{
    return (d[REG_PORT(port)] >> bit) & 1u;
}

void fil_front_end_actuators(const fil_front_end_t *fe, hev_car_inputs_t *u)
{
    const uint8_t *d = fe->avr->data;
    double motor_us = servo_us(d, BOARD_SERVO_MOTOR),
           throttle_us = servo_us(d, BOARD_SERVO_THROTTLE);
    u->motor_speed_cmd_rpm =
        fmax(0.0, (motor_us - BOARD_MOTOR_CMD_ZERO_US) * BOARD_MOTOR_CMD_RPM_PER_US);
    u->throttle_frac = fmin(1.0, fmax(0.0, (throttle_us - BOARD_THROTTLE_IDLE_US) /
                                               (1000.0 * BOARD_THROTTLE_US_PER_PERMILLE)));
    u->generator_duty =
        d[REG_OCR2A] / (double)BOARD_GEN_PWM_TOP; /* phase-correct: duty = OCR/TOP */
    u->starter = pin(d, BOARD_PIN_STARTER_PORT, BOARD_PIN_STARTER_BIT);
    u->ignition = pin(d, BOARD_PIN_IGNITION_PORT, BOARD_PIN_IGNITION_BIT);
    u->drive_enable = pin(d, BOARD_PIN_DRIVE_ENABLE_PORT, BOARD_PIN_DRIVE_ENABLE_BIT);
}

static uint32_t pack_pin_mv(const hev_car_outputs_t *o)
{
    return (uint32_t)lround(fmax(0.0, o->pack_voltage_sensor_mv * (double)BOARD_PACK_DIVIDER_DEN /
                                          BOARD_PACK_DIVIDER_NUM));
}

void fil_front_end_sensors(const fil_front_end_t *fe, const hev_car_outputs_t *o)
{
    avr_raise_irq(fe->adc[0], pack_pin_mv(o));
    double cur_mv =
        BOARD_CURRENT_ZERO_MV + o->current_sensor_ma * (BOARD_CURRENT_UV_PER_MA / 1000.0);
    avr_raise_irq(fe->adc[1], (uint32_t)lround(fmin((double)BOARD_ADC_VREF_MV, fmax(0.0, cur_mv))));
}

void fil_front_end_rest(const fil_front_end_t *fe, const hev_car_outputs_t *o)
{
    avr_raise_irq(fe->adc[2], 0);
    avr_raise_irq(fe->adc[0], pack_pin_mv(o));
    avr_raise_irq(fe->adc[1], (uint32_t)BOARD_CURRENT_ZERO_MV);
}

void fil_front_end_dial(const fil_front_end_t *fe, double frac)
{
    avr_raise_irq(fe->adc[2], (uint32_t)lround(fmin(1.0, fmax(0.0, frac)) * BOARD_ADC_VREF_MV));
}

void fil_front_end_jumpers(const fil_front_end_t *fe, const hev_car_locks_t *locks)
{
    /* a fitted jumper pulls its pin to ground. simavr 1.6 copies PORT (the pull-up) into PIN on
     * every PORT write, so a raised IRQ level does not last; the external pin state
     * (SET_EXTERNAL) is what its pull-up logic honours. */
    static const int bits[3] = {BOARD_PIN_JUMPER_RING_COUPLED_BIT, BOARD_PIN_JUMPER_RING_LOCKED_BIT,
                                BOARD_PIN_JUMPER_SUN_LOCKED_BIT};
    const bool fitted[3] = {locks->ring_coupled, locks->ring_locked, locks->sun_locked};
    avr_ioport_external_t ext;
    memset(&ext, 0, sizeof ext);
    ext.name = BOARD_PIN_JUMPER_PORT;
    ext.mask = 0;
    ext.value = 0;
    for (int i = 0; i < 3; i++) {
        ext.mask |= 1u << bits[i];
        ext.value |= (fitted[i] ? 0u : 1u) << bits[i];
    }
    avr_ioctl(fe->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(BOARD_PIN_JUMPER_PORT), &ext);
    for (int i = 0; i < 3;
         i++) { /* through the opposite level: an unchanged IRQ value is filtered */
        uint32_t v = (ext.value >> bits[i]) & 1u;
        avr_raise_irq(fe->jumper[i], !v);
        avr_raise_irq(fe->jumper[i], v);
    }
}
