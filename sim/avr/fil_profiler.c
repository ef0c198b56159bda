/* Profiler of the FIL run (see fil_profiler.h): everything here is cycle-exact, so deterministic.
 */
#include "sim/avr/fil_profiler.h"

#include <stdlib.h>
#include <string.h>

#define RAM_END 0x8FFu
#define STACK_PAINT 0xA5u
#define PROFILE_ADDRS 32768u /* profile table: one entry per flash byte address (32 KB) */
#define PROF_WIN 20000u      /* instructions kept per step window (profile_min_cycles) */

int fil_profiler_init(fil_profiler_t *p, const fil_config_t *cfg, fil_summary_t *sum, char *err,
                      size_t err_len)
{
    memset(p, 0, sizeof *p);
    p->sum = sum;
    p->isr_vec[0] = p->isr_vec[1] = -1;
    p->isr_timing = cfg->isr_timing;
    if (cfg->steps_path && !(p->steps_out = fopen(cfg->steps_path, "w"))) {
        snprintf(err, (size_t)err_len, "%s: cannot write the step file", cfg->steps_path);
        return -1;
    }
    if (cfg->profile_path) {
        p->profile_path = cfg->profile_path;
        p->pc_hist = calloc(PROFILE_ADDRS, sizeof *p->pc_hist);
        if (cfg->profile_min_cycles >= 0) {
            p->prof_min_cycles = (uint32_t)cfg->profile_min_cycles;
            p->prof_win = calloc(PROF_WIN, sizeof *p->prof_win);
        }
        if (!p->pc_hist || (cfg->profile_min_cycles >= 0 && !p->prof_win)) {
            snprintf(err, (size_t)err_len, "out of memory (profile)");
            return -1;
        }
    }
    return 0;
}

static void paint_stack(fil_core_t *c, uint32_t from)
{
    for (uint32_t a = from; a < RAM_END - 8u; a++)
        c->avr->data[a] = STACK_PAINT;
}

static uint32_t stack_peak(const fil_core_t *c, uint32_t from)
{
    uint32_t a = from;
    while (a <= RAM_END && c->avr->data[a] == STACK_PAINT)
        a++;
    return RAM_END + 1u - a;
}

int fil_profiler_paint(fil_profiler_t *p, fil_core_t *vcu, fil_core_t *spd, const char *vcu_elf,
                       const char *spd_elf, char *err, size_t err_len)
{
    if (fil_elf_symbol(vcu_elf, "_end", &p->heap_start_vcu, NULL) != 0 ||
        fil_elf_symbol(spd_elf, "_end", &p->heap_start_spd, NULL) != 0) {
        snprintf(err, (size_t)err_len, "no _end symbol in the ELF files");
        return -1;
    }
    p->sum->vcu_static_ram = p->heap_start_vcu - 0x100u;
    p->sum->speed_static_ram = p->heap_start_spd - 0x100u;
    paint_stack(vcu, p->heap_start_vcu);
    paint_stack(spd, p->heap_start_spd);
    return 0;
}

/* Interrupts: vector entry = pc at a vector slot, exit = RETI (0x9518) executed (the firmware does
 * not nest interrupts). The VCU's inside its step window are not the step's cycles. */
void fil_profiler_before(fil_profiler_t *p, int core, const avr_t *avr, fil_insn_t *x)
{
    x->core = core;
    x->prof_pc = core == 0 && p->tp_high && avr->pc < PROFILE_ADDRS ? avr->pc : UINT32_MAX;
    if (p->isr_vec[core] < 0 && avr->pc > 0 && avr->pc < FIL_PROF_VECTORS * 4u &&
        (avr->pc & 3u) == 0) {
        p->isr_vec[core] = (int)(avr->pc / 4u);
        p->isr_t0[core] = avr->cycle;
    }
    x->in_isr = p->isr_vec[core] >= 0;
    x->reti = x->in_isr && avr->flash[avr->pc] == 0x18 && avr->flash[avr->pc + 1] == 0x95;
    x->c0 = avr->cycle;
}

void fil_profiler_after(fil_profiler_t *p, const avr_t *avr, const fil_insn_t *x)
{
    if (p->pc_hist && x->prof_pc != UINT32_MAX) { /* cycles spent at each flash address */
        uint32_t dc = (uint32_t)(avr->cycle - x->c0);
        if (!p->prof_win)
            p->pc_hist[x->prof_pc] += dc;
        else if (p->prof_win_n < PROF_WIN) {
            p->prof_win[p->prof_win_n][0] = x->prof_pc;
            p->prof_win[p->prof_win_n++][1] = dc;
        }
    }
    if (x->core == 0 && x->in_isr && p->tp_high)
        p->tp_isr_cycles += (uint32_t)(avr->cycle - x->c0);
    if (x->reti) {
        uint32_t dc = (uint32_t)(avr->cycle - p->isr_t0[x->core]);
        if (p->isr_timing && dc > p->isr_max[x->core][p->isr_vec[x->core]])
            p->isr_max[x->core][p->isr_vec[x->core]] = dc;
        p->isr_vec[x->core] = -1;
    }
}

void fil_profiler_vcu_reset(fil_profiler_t *p)
{
    p->isr_vec[0] = -1;
}

void fil_profiler_vcu_rise(fil_profiler_t *p, avr_cycle_count_t cycle)
{
    p->tp_high = true;
    p->tp_rise_vcu = cycle;
    p->tp_isr_cycles = 0;
}

void fil_profiler_vcu_fall(fil_profiler_t *p, avr_cycle_count_t cycle)
{
    p->tp_high = false;
    if (!p->tp_rise_vcu)
        return;
    p->pending_cycles = (uint32_t)(cycle - p->tp_rise_vcu); /* counted with its record */
    p->pending_isr_cycles =
        p->tp_isr_cycles < p->pending_cycles ? p->tp_isr_cycles : p->pending_cycles;
    if (p->prof_win) {
        bool keep = p->pending_cycles - p->pending_isr_cycles >= p->prof_min_cycles;
        for (uint32_t i = 0; keep && i < p->prof_win_n; i++)
            p->pc_hist[p->prof_win[i][0]] += p->prof_win[i][1];
        p->prof_steps += keep ? 1u : 0u;
        p->prof_win_n = 0;
    }
}

void fil_profiler_step(fil_profiler_t *p, bool count, uint32_t step, const vcu_outputs_t *out)
{
    fil_summary_t *s = p->sum;
    if (count && p->pending_cycles) {
        uint32_t isr = p->pending_isr_cycles;
        uint32_t cyc = p->pending_cycles - isr;
        if (isr > s->step_isr_cycles_max)
            s->step_isr_cycles_max = isr;
        if (p->pending_cycles > s->step_window_cycles_max)
            s->step_window_cycles_max = p->pending_cycles;
        s->steps++;
        if (p->steps_out) /* step, cycles, interrupt cycles, engine state, strategy phase */
            fprintf(p->steps_out, "%lu %lu %lu %u %u\n", (unsigned long)step, (unsigned long)cyc,
                    (unsigned long)isr, out->engine_state, out->strategy_phase);
        p->cyc_sum += cyc;
        if (cyc > s->step_cycles_max)
            s->step_cycles_max = cyc;
        if (s->step_cycles_min == 0 || cyc < s->step_cycles_min)
            s->step_cycles_min = cyc;
    }
    p->pending_cycles = 0;
}

void fil_profiler_speed_tp(fil_profiler_t *p, bool high, avr_cycle_count_t cycle)
{
    if (high)
        p->tp_rise_spd = cycle;
    else if (p->tp_rise_spd) {
        uint32_t c = (uint32_t)(cycle - p->tp_rise_spd);
        if (c > p->sum->speed_cycles_max)
            p->sum->speed_cycles_max = c;
    }
}

void fil_profiler_finish(fil_profiler_t *p, fil_core_t *vcu, fil_core_t *spd)
{
    fil_summary_t *s = p->sum;
    s->step_cycles_mean = s->steps ? p->cyc_sum / s->steps : 0.0;
    if (vcu->avr)
        s->vcu_stack_bytes = s->vcu_resets ? 0 : stack_peak(vcu, p->heap_start_vcu);
    if (spd->avr)
        s->speed_stack_bytes = stack_peak(spd, p->heap_start_spd);
    for (int core = 0; p->isr_timing && core < 2; core++)
        for (int v = 1; v < FIL_PROF_VECTORS; v++)
            if (p->isr_max[core][v])
                fprintf(
                    stderr,
                    "isr %s vector %d: worst %u cycles (entry to reti, incl. the 4-cycle jump)\n",
                    core ? "speed" : "vcu", v, p->isr_max[core][v]);
    if (p->pc_hist) {
        FILE *pf = fopen(p->profile_path, "w");
        if (pf && p->prof_win)
            fprintf(pf, "# steps of %u cycles or more: %u\n", p->prof_min_cycles, p->prof_steps);
        for (uint32_t i = 0; pf && i < PROFILE_ADDRS; i++)
            if (p->pc_hist[i])
                fprintf(pf, "%u %u\n", i, p->pc_hist[i]);
        if (pf)
            fclose(pf);
    }
    free(p->pc_hist);
    free(p->prof_win);
    p->pc_hist = NULL;
    p->prof_win = NULL;
    if (p->steps_out)
        fclose(p->steps_out);
    p->steps_out = NULL;
}
