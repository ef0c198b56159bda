/* `hevlab hev fil`: both unmodified AVR images in simavr with the simulated car; same trace/summary
 * as `hev sim`. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim/avr/fil_harness.h"
#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/hev/hev_cycle_load.h"
#include "host/hev/hev_plots.h"
#include "host/util/host_error.h"
#include "host/hev/hev_session.h"
#include "host/hev/hev_trace.h"
#include "host/util/json_out.h"

int cmd_hev_fil(int argc, char **argv);

static const char fil_help[] =
    "usage: hevlab hev fil --config electric|series|parallel|split --cycle NAME --out DIR\n"
    "                      [--seconds N] [--mode drive-cycle|driver|io] [--pty] [--soc0 F]\n"
    "                      [--soc-window LO,HI] [--cs-level F] [--build DIR] [--trace-hz F]\n"
    "                      [--no-conformance] [--no-plots] [--json] [--param ID=VALUE]...\n"
    "                      [--deadman-at S] [--io-stop-at S] [--hang-at S] [--restart-at S]\n"
    "                      [--speed-reset-at S [--speed-off S]]\n"
    "                      [--garbage-at S] [--garbage-bytes N]\n"
    "                      [--steps FILE] [--isr-timing] [--profile FILE [--profile-min N]]\n\n"
    "Firmware in the loop: runs build/avr/vcu.elf and build/avr/speed.elf unmodified in simavr\n"
    "(two ATmega328P cores, their I2C link bridged), with the simulated small-scale HEV "
    "(sim/hev/hev_car)\n"
    "attached as parts: Hall pulses into the speed board, pack voltage/current and dial on the "
    "VCU's\n"
    "ADC, servo pulses, converter PWM, starter/ignition/drive-enable pins out. Writes "
    "DIR/trace.csv\n"
    "and DIR/summary.json like `hevlab hev sim` (summary adds a \"fil\" object: link, timing, "
    "memory,\n"
    "conformance) and the four plots.\n"
    "  --config C         powertrain (the gear-lock jumpers are set to match)\n"
    "  --cycle NAME|FILE  the drive cycle, scaled to the car's 10 mph: udds is the one in "
    "vcu.elf's\n"
    "                     EEPROM image; another built-in (hwfet us06 sc03 nycc la92 ftp75 wltc3b\n"
    "                     nedc) or a 1 Hz CSV file is written into the EEPROM before the run, as\n"
    "                     hev monitor --load-cycle writes it (it must fit the VCU's 896 B)\n"
    "  --seconds N        simulated seconds after START (default: the whole cycle, 1369 s UDDS)\n"
    "  --mode M           drive-cycle (default), driver (dial on ADC2 turned along the cycle) or "
    "io\n"
    "                     (the host runs the strategy on telemetry; the board reads and applies)\n"
    "  --pty              expose the VCU serial port as a pseudo-terminal (name printed), run at "
    "real\n"
    "                     time; the program on it (hevlab hev monitor --port ...) is the PC (the\n"
    "                     replay assumes this run's settings and cycle: one changed over the pty,\n"
    "                     --set or --load-cycle, shows as mismatches: --no-conformance then)\n"
    "  --soc0 F           initial SOC of the pack and of the VCU (default 0.6)\n"
    "  --vcu-soc0-ocv     the VCU finds SOC_0 from the rested pack voltage instead (setting -1)\n"
    "  --soc-window LO,HI SOC window (thermostat, follower) (default 0.40,0.60)\n"
    "  --cs-level F       series-parallel charge-sustaining level (default 0.50)\n"
    "  --build DIR        where avr/vcu.elf and avr/speed.elf are (default $HEVLAB_BUILD or "
    "build)\n"
    "  --no-conformance   skip the host replay of every AVR control step\n"
    "  --param ID=VALUE   any VCU setting (docs/protocol-serial.md, parameter table)\n"
    "  scenarios (seconds after START): --deadman-at (PC stops talking), --io-stop-at (set-points\n"
    "  stop), --hang-at (firmware hang: watchdog), --restart-at (STOP+START), --garbage-at "
    "(hostile\n"
    "  serial input, --garbage-bytes N, default 2000), --speed-reset-at (the speed board resets;\n"
    "  with --speed-off S it is first without power for S seconds)\n"
    "  timing (cycle-exact; the control step's window is the test point D12 around vcu_step()):\n"
    "  --steps FILE       one line per control step: step, AVR cycles (interrupts excluded), "
    "interrupt\n"
    "                     cycles inside the window, engine state, strategy phase\n"
    "  --isr-timing       print the worst-case cycles of every interrupt vector of both cores "
    "(stderr)\n"
    "  --profile FILE     AVR cycles spent at each flash address inside the step window: \"ADDR "
    "CYCLES\"\n"
    "  --profile-min N    with --profile: only the steps of N cycles or more (the costly ones)\n"
    "The VCU settings are pre-programmed in its EEPROM image (as a configured board would be).\n"
    "Bad input: one line on stderr naming what and where, exit status 2 (--param takes whole\n"
    "decimal numbers: an id 0..255 and a value in the setting's range). A run failure: exit 1.\n"
    "Ctrl-C or SIGTERM ends the run (after the current AVR instruction): trace, summary.json\n"
    "(\"interrupted\": true) and plots are kept up to there, exit status 1. The trace is written\n"
    "in whole rows at least once a second, so even a killed run (kill -9) leaves whole rows.\n";

typedef struct {
    const char *config, *cycle, *out, *build;
    const char *cycle_name; /* the cycle as summary.json and the plots name it */
    double trace_hz;
    int no_plots, json;
} fil_opts_t;

static int num(const char *name, const char *v, double lo, double hi, double *out)
{
    double d;
    if (!v || !cli_parse_double(v, &d) || d < lo || d > hi)
        return cli_usage_error("hev fil: %s needs a number in [%g, %g] (got '%s')", name, lo, hi,
                               v ? v : "nothing");
    *out = d;
    return 0;
}

static const char *const config_names[VCU_CONFIG_COUNT] = {"electric", "series", "parallel",
                                                           "split"};

static int parse(int argc, char **argv, fil_opts_t *o, fil_config_t *c)
{
    memset(o, 0, sizeof *o);
    o->trace_hz = 10.0;
    const char *env = getenv("HEVLAB_BUILD");
    o->build = env && *env ? env : "build";
    for (int i = 1; i < argc; i++) {
        if (i + 1 < argc && !strcmp(argv[i], "--build"))
            o->build = argv[++i];
    }
    fil_defaults(c, o->build);
    c->seconds = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double d;
        int rc = 0, used = 1;
        if (!strcmp(a, "--pty"))
            c->pty = true, used = 0;
        else if (!strcmp(a, "--no-conformance"))
            c->conformance = false, used = 0;
        else if (!strcmp(a, "--vcu-soc0-ocv"))
            c->vcu_soc0_ocv = true, used = 0;
        else if (!strcmp(a, "--isr-timing"))
            c->isr_timing = true, used = 0;
        else if (!strcmp(a, "--no-plots"))
            o->no_plots = 1, used = 0;
        else if (!strcmp(a, "--json"))
            o->json = 1, used = 0;
        else if (!v)
            return cli_usage_error(
                "hev fil: %s needs a value (or is unknown: hevlab hev fil --help)", a);
        else if (!strcmp(a, "--config"))
            o->config = v;
        else if (!strcmp(a, "--cycle"))
            o->cycle = v;
        else if (!strcmp(a, "--out"))
            o->out = v;
        else if (!strcmp(a, "--build"))
            ;
        else if (!strcmp(a, "--seconds"))
            rc = num(a, v, 0.1, 100000, &c->seconds);
        else if (!strcmp(a, "--soc0"))
            rc = num(a, v, 0.05, 1.0, &c->soc0_frac);
        else if (!strcmp(a, "--trace-hz"))
            rc = num(a, v, 0.01, 100, &o->trace_hz);
        else if (!strcmp(a, "--cs-level")) {
            rc = num(a, v, 0.05, 0.95, &d);
            if (!rc && settings_set(&c->settings, SET_CS_SOC_PERMILLE, (int32_t)lround(d * 1000)) !=
                           CORE_OK)
                rc = cli_usage_error("hev fil: --cs-level out of range");
        } else if (!strcmp(a, "--soc-window")) {
            double lo, hi;
            if (!cli_parse_soc_window(v, &lo, &hi) ||
                settings_set(&c->settings, SET_SOC_LOW_PERMILLE, (int32_t)lround(lo * 1000)) !=
                    CORE_OK ||
                settings_set(&c->settings, SET_SOC_HIGH_PERMILLE, (int32_t)lround(hi * 1000)) !=
                    CORE_OK)
                rc = cli_usage_error(
                    "hev fil: --soc-window needs LO,HI with 0.05 <= LO < HI <= 1 (got '%s')", v);
        } else if (!strcmp(a, "--param")) {
            long id, val;
            settings_range_t r;
            rc = cli_parse_param("hev fil", a, v, &id, &val);
            if (!rc && !settings_range((uint8_t)id, &r))
                rc = cli_usage_error("hev fil: --param '%s': there is no setting %ld "
                                     "(docs/protocol-serial.md, parameter table)",
                                     v, id);
            else if (!rc && settings_set(&c->settings, (uint8_t)id, (int32_t)val) != CORE_OK)
                rc = cli_usage_error("hev fil: --param '%s': setting %ld takes %d..%d", v, id,
                                     r.min, r.max);
        } else if (!strcmp(a, "--mode")) {
            if (!strcmp(v, "drive-cycle"))
                c->mode = FIL_MODE_CYCLE;
            else if (!strcmp(v, "driver"))
                c->mode = FIL_MODE_DRIVER;
            else if (!strcmp(v, "io"))
                c->mode = FIL_MODE_IO;
            else
                rc = cli_usage_error("hev fil: --mode '%s' is not drive-cycle, driver or io", v);
        } else if (!strcmp(a, "--deadman-at"))
            rc = num(a, v, 0, 100000, &c->heartbeat_stop_s);
        else if (!strcmp(a, "--io-stop-at"))
            rc = num(a, v, 0, 100000, &c->io_stop_s);
        else if (!strcmp(a, "--hang-at"))
            rc = num(a, v, 0, 100000, &c->hang_at_s);
        else if (!strcmp(a, "--restart-at"))
            rc = num(a, v, 0, 100000, &c->restart_at_s);
        else if (!strcmp(a, "--speed-reset-at"))
            rc = num(a, v, 0, 100000, &c->speed_reset_at_s);
        else if (!strcmp(a, "--speed-off"))
            rc = num(a, v, 0, 60, &c->speed_off_s);
        else if (!strcmp(a, "--garbage-at"))
            rc = num(a, v, 0, 100000, &c->garbage_at_s);
        else if (!strcmp(a, "--garbage-bytes")) {
            if (!(rc = num(a, v, 1, 1000000, &d)))
                c->garbage_bytes = (uint32_t)d;
        } else if (!strcmp(a, "--steps"))
            c->steps_path = v;
        else if (!strcmp(a, "--profile"))
            c->profile_path = v;
        else if (!strcmp(a, "--profile-min")) {
            if (!(rc = num(a, v, 0, 1000000, &d)))
                c->profile_min_cycles = (int32_t)d;
        } else
            return cli_usage_error("hev fil: unknown argument '%s' (hevlab hev fil --help)", a);
        if (rc)
            return rc;
        i += used;
    }
    if (!o->config)
        return cli_usage_error("hev fil: --config electric|series|parallel|split is required");
    if (c->profile_min_cycles >= 0 && !c->profile_path)
        return cli_usage_error("hev fil: --profile-min needs --profile FILE");
    int k = 0;
    while (k < VCU_CONFIG_COUNT && strcmp(o->config, config_names[k]))
        k++;
    if (k == VCU_CONFIG_COUNT)
        return cli_usage_error("hev fil: --config '%s' is not electric, series, parallel or split",
                               o->config);
    c->config = (vcu_config_t)k;
    if (!o->cycle)
        return cli_usage_error("hev fil: --cycle NAME|FILE is required (udds: the one in vcu.elf)");
    if (strcmp(o->cycle, "udds")) { /* another one: into the EEPROM as --load-cycle writes it */
        static uint8_t img[HEV_CYCLE_IMAGE_MAX_BYTES];
        static char name[sizeof((cycle_data_t *)0)->name];
        cycle_data_t cd;
        char err[600];
        int bad = cycle_load(o->cycle, &cd, err, sizeof err) != 0;
        if (!bad) {
            double scale;
            bad = hev_cycle_image(&cd, img, sizeof img, &c->cycle_image_bytes, &scale, err,
                                  sizeof err);
            snprintf(name, sizeof name, "%s", cd.name);
            o->cycle_name = name;
            if (!bad && scale < 1.0)
                fprintf(stderr,
                        "hev fil: --cycle %s: %zu B image, speeds in 0.1 mph x %.3f (to fit the "
                        "code)\n",
                        o->cycle, c->cycle_image_bytes, scale);
            cycle_free(&cd);
        }
        if (bad)
            return cli_usage_error("hev fil: --cycle: %s", err);
        c->cycle_image = img;
    }
    if (!o->out)
        return cli_usage_error("hev fil: --out DIR is required");
    if (settings_validate(&c->settings) != CORE_OK)
        return cli_usage_error("hev fil: inconsistent settings (SOC window?)");
    return 0;
}

/* One FIL run as the session's runner: fil_run into the summary of the FIL, the car's part out. */
typedef struct {
    const fil_opts_t *o;
    const fil_config_t *c;
    fil_summary_t s;
} fil_runner_t;

static int run_fil(void *ctx, hev_run_sample_fn on_sample, void *sample_ctx, hev_run_summary_t *sum,
                   char *err, size_t err_len)
{
    fil_runner_t *r = ctx;
    int rc = fil_run(r->c, on_sample, sample_ctx, &r->s, err, err_len);
    *sum = r->s.run;
    return rc;
}

/* summary.json's "fil" object beside the keys common to both runs */
static void summary_fil(void *ctx, json_out_t *jp)
{
    const fil_runner_t *r = ctx;
    const fil_config_t *c = r->c;
    const fil_summary_t *x = &r->s;
    static const char *const modes[] = {"drive-cycle", "driver", "io"};
    json_out_t *j0 = jp;
    json_out_t j = *j0;
    json_key_object(&j, "fil");
    json_str(&j, "mode", modes[c->mode]);
    json_num(&j, "sim_s", x->sim_s);
    json_int(&j, "frames", x->frames);
    json_int(&j, "telemetry", x->telemetry);
    json_int(&j, "acks", x->acks);
    json_int(&j, "acks_error", x->acks_error);
    json_int(&j, "seq_gaps", x->seq_gaps);
    json_int(&j, "crc_errors", x->crc_errors);
    json_int(&j, "length_errors", x->length_errors);
    json_int(&j, "bytes_dropped", x->bytes_dropped);
    json_int(&j, "vcu_bad_frames", x->vcu_bad_frames);
    json_int(&j, "vcu_i2c_errors", x->vcu_i2c_errors);
    json_int(&j, "garbage_sent", x->garbage_sent);
    json_int(&j, "faults_seen", x->faults_seen);
    json_int(&j, "last_run_state", x->last_run_state);
    json_num(&j, "deadman_fault_s", x->deadman_fault_s);
    json_num(&j, "motor_zero_s", x->motor_zero_s);
    json_int(&j, "vcu_resets", x->vcu_resets);
    json_int(&j, "watchdog_resets", x->watchdog_resets);
    json_int(&j, "speed_resets", x->speed_resets);
    json_num(&j, "speed_link_fault_s", x->speed_link_fault_s);
    json_int(&j, "i2c_errors_at_restart", x->i2c_errors_at_restart);
    json_num(&j, "watchdog_info_s", x->watchdog_info_s);
    json_int(&j, "run_state_after_reset", x->run_state_after_reset);
    json_int(&j, "soc_before_reset_ppm", x->soc_before_reset_ppm);
    json_int(&j, "soc_after_reset_ppm", x->soc_after_reset_ppm);
    json_int(&j, "steps", x->steps);
    json_int(&j, "step_cycles_min", x->step_cycles_min);
    json_int(&j, "step_cycles_max", x->step_cycles_max);
    json_num(&j, "step_cycles_mean", x->step_cycles_mean);
    json_int(&j, "step_isr_cycles_max", x->step_isr_cycles_max);
    json_int(&j, "step_window_cycles_max", x->step_window_cycles_max);
    json_int(&j, "speed_update_cycles_max", x->speed_cycles_max);
    json_int(&j, "vcu_static_ram", x->vcu_static_ram);
    json_int(&j, "vcu_stack_bytes", x->vcu_stack_bytes);
    json_int(&j, "speed_static_ram", x->speed_static_ram);
    json_int(&j, "speed_stack_bytes", x->speed_stack_bytes);
    json_int(&j, "twi_transactions", x->twi_transactions);
    json_int(&j, "twi_stalls", x->twi_stalls);
    json_int(&j, "twi_timeouts", x->twi_timeouts);
    json_int(&j, "twi_nacks", x->twi_nacks);
    json_int(&j, "conf_steps", x->conf_steps);
    json_int(&j, "conf_bitexact", x->conf_bitexact);
    json_int(&j, "conf_discrete_mismatch", x->conf_discrete_mismatch);
    json_int(&j, "conf_gaps", x->conf_gaps);
    json_num(&j, "conf_max_motor_rpm", x->conf_max_motor_rpm);
    json_num(&j, "conf_max_throttle", x->conf_max_throttle);
    json_num(&j, "conf_max_duty", x->conf_max_duty);
    json_num(&j, "conf_max_ref_mps", x->conf_max_ref_mps);
    json_int(&j, "conf_max_soc_ppm", x->conf_max_soc_ppm);
    json_close(&j);
    *j0 = j;
}

static void print_fil(void *ctx, const hev_run_summary_t *run, const char *dir)
{
    const fil_runner_t *r = ctx;
    const fil_summary_t *s = &r->s;
    printf("hev fil %s: %.0f s simulated in %.1f s wall (%.1fx real time), SOC %.3f -> %.3f, speed "
           "error rms "
           "%.4f m/s, %u telemetry frames, %u CRC errors, %u sequence gaps, step %u-%u cycles, "
           "conformance "
           "%u/%u steps bit-exact\nwrote %s/trace.csv, %s/summary.json\n",
           r->o->config, s->sim_s, s->wall_s, s->realtime_ratio, run->soc_start, run->soc_end,
           run->speed_error_rms_mps, s->telemetry, s->crc_errors, s->seq_gaps, s->step_cycles_min,
           s->step_cycles_max, s->conf_bitexact, s->conf_steps, dir, dir);
}

static volatile sig_atomic_t fil_interrupted;

static void on_stop_signal(int sig)
{
    (void)sig;
    fil_interrupted = 1;
}

int cmd_hev_fil(int argc, char **argv)
{
    if (cli_wants_help(argc, argv))
        return fputs(fil_help, stdout), EXIT_OK;
    fil_opts_t o;
    fil_config_t c;
    int rc = parse(argc, argv, &o, &c);
    if (rc)
        return rc;
    if ((rc = hev_session_prepare_out("hev fil", o.out)))
        return rc;
    char title[200];
    const char *cycle_name = o.cycle_name ? o.cycle_name : "udds";
    snprintf(title, sizeof title, "%s, %s (firmware in the loop)", o.config, cycle_name);
    /* Ctrl-C or SIGTERM ends the run after the current step (or, before START, at once): the
     * trace, summary.json ("interrupted": true) and plots are kept up to there, exit status 1. */
    c.stop = &fil_interrupted;
    struct sigaction sa = {.sa_handler = on_stop_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    fil_runner_t runner = {.o = &o, .c = &c};
    hev_session_t session = {.tool = "hev fil",
                             .out = o.out,
                             .config_name = o.config,
                             .cycle_name = cycle_name,
                             .title = title,
                             .trace_hz = o.trace_hz,
                             .plots = !o.no_plots,
                             .json = o.json != 0,
                             .run = run_fil,
                             .run_ctx = &runner,
                             .summary_extra = summary_fil,
                             .print_text = print_fil,
                             .ctx = &runner,
                             .stop = &fil_interrupted};
    return hev_session_run(&session);
}
