/* gnuplot scripts of the four small-scale HEV figures, reading the run's trace.csv by column name.
 */
#include "host/hev/hev_plots.h"

#include <stdio.h>

#include "host/sink/plot.h"

typedef struct {
    const char *file;
    const char *ylabel;
    const char *series; /* gnuplot plot clause using columns of trace.csv */
} hev_plot_def_t;

static const hev_plot_def_t hev_plot_defs[] = {
    {"plot_a_speed.png", "vehicle speed (m/s)",
     "f using 't_s':'ref_speed_mps' with lines lw 2 title 'commanded', "
     "f using 't_s':'speed_mps' with lines title 'actual'"},
    {"plot_b_component_speeds.png", "speed (rpm)",
     "f using 't_s':'motor_rpm' with lines title 'motor', f using 't_s':'engine_rpm' with lines "
     "title "
     "'engine', f using 't_s':'generator_rpm' with lines title 'generator'"},
    {"plot_c_currents.png", "current (A): + consuming, - generating; battery + charging",
     "f using 't_s':'motor_current_a' with lines title 'motor', f using "
     "'t_s':'generator_current_a' with "
     "lines title 'generator', f using 't_s':'battery_current_a' with lines title 'battery'"},
    {"plot_d_soc.png", "state of charge",
     "f using 't_s':'soc' with lines lw 2 title 'SOC (VCU coulomb counter)', f using "
     "'t_s':'soc_true' with "
     "lines dt 2 title 'SOC (plant)'"},
};

int hev_plots_write(const char *dir, const char *title, char *err, size_t err_len)
{
    for (size_t i = 0; i < sizeof hev_plot_defs / sizeof hev_plot_defs[0]; i++) {
        const hev_plot_def_t *d = &hev_plot_defs[i];
        char script[2048];
        snprintf(
            script, sizeof script,
            "%sset output '%s/%s'\nset datafile separator ','\nset key autotitle columnhead\n"
            "set title '%s'\nset xlabel 'time (s)'\nset ylabel '%s'\nset grid\nf = '%s/trace.csv'\n"
            "plot %s\n",
            plot_png_terminal(), dir, d->file, title, d->ylabel, dir, d->series);
        if (plot_run(script, err, err_len) != 0)
            return -1;
    }
    return 0;
}
