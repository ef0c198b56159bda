/* Profiler of the FIL run: control-step cycle counts (test points, interrupts excluded), interrupt
 * times, flash-address profile, painted-stack peaks. */
#ifndef FIL_PROFILER_H
#define FIL_PROFILER_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include <sim_avr.h>

#include "sim/avr/fil_config.h"
#include "sim/avr/fil_core.h"
#include "common/hev/vcu.h"

#define FIL_PROF_VECTORS 26 /* ATmega328P interrupt vectors (reset included) */

typedef struct {
    fil_summary_t
        *sum; /* steps, step_cycles_*, step_isr/window, speed_cycles_max, stack and static RAM */
    /* the VCU's control step: test point high around vcu_step() */
    bool tp_high;
    avr_cycle_count_t tp_rise_vcu, tp_rise_spd;
    uint32_t tp_isr_cycles;  /* interrupt cycles inside the current window */
    uint32_t pending_cycles; /* the last window, counted with its step record at the next rise */
    uint32_t pending_isr_cycles;
    double cyc_sum;
    /* interrupts, both cores: the vector being serviced (-1 = none), from entry to RETI */
    int isr_vec[2];
    avr_cycle_count_t isr_t0[2];
    bool isr_timing; /* cfg->isr_timing: keep each vector's worst case */
    uint32_t isr_max[2][FIL_PROF_VECTORS];
    /* cfg->profile_path: cycles per flash address inside the window */
    const char *profile_path;
    uint32_t *pc_hist;
    uint32_t prof_min_cycles;
    uint32_t (*prof_win)[2]; /* with profile_min_cycles >= 0: the window's (address, cycles) */
    uint32_t prof_win_n, prof_steps;
    FILE *steps_out; /* cfg->steps_path */
    /* stack painting: SRAM above _end */
    uint32_t heap_start_vcu, heap_start_spd;
} fil_profiler_t;

/* One instruction as the profiler saw it before it ran. */
typedef struct {
    int core;         /* 0 VCU, 1 speed board */
    uint32_t prof_pc; /* VCU flash address inside the window, UINT32_MAX otherwise */
    bool in_isr, reti;
    avr_cycle_count_t c0;
} fil_insn_t;

/* Opens the outputs of cfg (steps file, profile tables). Returns 0, or -1 with a reason in err. */
int fil_profiler_init(fil_profiler_t *p, const fil_config_t *cfg, fil_summary_t *sum, char *err,
                      size_t err_len);
/* Static RAM from the ELFs' _end, and SRAM above it painted (before the cores run). Returns 0 or
 * -1. */
int fil_profiler_paint(fil_profiler_t *p, fil_core_t *vcu, fil_core_t *spd, const char *vcu_elf,
                       const char *spd_elf, char *err, size_t err_len);
/* Around every instruction of either core (avr is the core about to run / that ran). */
void fil_profiler_before(fil_profiler_t *p, int core, const avr_t *avr, fil_insn_t *x);
void fil_profiler_after(fil_profiler_t *p, const avr_t *avr, const fil_insn_t *x);
/* A reset of the VCU core ends any interrupt it was in. */
void fil_profiler_vcu_reset(fil_profiler_t *p);
/* The VCU's test point: rise (start of a step) and fall (end of the step's window), at cycle. */
void fil_profiler_vcu_rise(fil_profiler_t *p, avr_cycle_count_t cycle);
void fil_profiler_vcu_fall(fil_profiler_t *p, avr_cycle_count_t cycle);
/* At a rise: the record of the previous step arrived; count its window if count (a new running
 * step). */
void fil_profiler_step(fil_profiler_t *p, bool count, uint32_t step, const vcu_outputs_t *out);
/* The speed board's test point (its 10 ms update). */
void fil_profiler_speed_tp(fil_profiler_t *p, bool high, avr_cycle_count_t cycle);
/* Means, stack peaks (the VCU's only without a reset: .noinit and the boot move the stack), the
 * interrupt table (stderr) and the profile file; frees. */
void fil_profiler_finish(fil_profiler_t *p, fil_core_t *vcu, fil_core_t *spd);

#endif
