/* The four figures of a small-scale HEV run (source): speed, component speeds, currents, SOC. */
#ifndef HEV_PLOTS_H
#define HEV_PLOTS_H

#include <stddef.h>

/* Reads DIR/trace.csv, writes DIR/plot_a_speed.png, plot_b_component_speeds.png,
 * plot_c_currents.png, plot_d_soc.png; title names the configuration. 0 or -1 with err. */
int hev_plots_write(const char *dir, const char *title, char *err, size_t err_len);

#endif
