/* trace.csv of a simulated-bench run: header with units in the names, '#' comment first. */
#include "host/bench/trace_write.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#define J_PER_WH 3600.0

int trace_write_csv(const char *path, const char *title, const sim_row_t *rows, size_t n,
                    char *err, size_t err_len)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, err_len, "%s: cannot write (%s)", path, strerror(errno));
        return -1;
    }
    fprintf(f, "# hevlab bench sim trace: %s. Dyno torques: positive = resisting the DM. "
               "Friction torques at the wheels. Energies since the start.\n",
            title);
    fputs("time_s,speed_ref_mps,speed_mps,vehicle_speed_mps,omega_ref_radps,omega_dm_radps,"
          "omega_dyno_radps,dm_torque_ref_nm,dm_torque_nm,dyno_torque_ref_nm,dyno_torque_nm,"
          "regen_torque_nm,friction_front_wheel_nm,friction_rear_wheel_nm,friction_motor_nm,"
          "shaft_torque_nm,iq_a,ia_a,dc_voltage_v,dc_current_a,dc_power_w,consumed_wh,"
          "recovered_wh,net_wh,friction_wh,dc_power_mean_w\n",
          f);
    for (size_t i = 0; i < n; i++) {
        const supervisor_sample_t *s = &rows[i].sup;
        const bench_plant_outputs_t *p = &rows[i].plant;
        /* dc_power_w is the meter's value at the row's instant (just after a new command);
         * dc_power_mean_w the mean since the previous row from the integrated DC energy, so the
         * trace integrates to the ledger's net energy */
        double mean_w = p->dc_power_w;
        if (i > 0) {
            const bench_plant_outputs_t *q = &rows[i - 1].plant;
            double dt_s = (double)s->t_s - (double)rows[i - 1].sup.t_s;
            if (dt_s > 0.0)
                mean_w = ((p->dc_positive_j + p->dc_negative_j) - (q->dc_positive_j + q->dc_negative_j)) / dt_s;
        }
        fprintf(f,
                "%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                "%.4f,%.3f,%.3f,%.2f,%.4f,%.2f,%.5f,%.5f,%.5f,%.5f,%.3f\n",
                (double)s->t_s, (double)s->speed_ref_mps, rows[i].speed_mps,
                (double)s->vehicle_speed_mps, (double)s->omega_ref_radps,
                (double)s->omega_dm_radps, (double)s->omega_dyno_radps,
                (double)s->dm_torque_ref_nm, (double)s->dm_torque_nm,
                (double)s->dyno_torque_ref_nm, (double)s->dyno_torque_nm,
                (double)s->regen_torque_nm, (double)s->friction_front_wheel_nm,
                (double)s->friction_rear_wheel_nm, (double)s->friction_motor_nm,
                p->shaft_torque_nm, p->iq_a, p->ia_a, p->dc_voltage_v, p->dc_current_a,
                p->dc_power_w, p->dc_positive_j / J_PER_WH, p->dc_negative_j / J_PER_WH,
                (p->dc_positive_j + p->dc_negative_j) / J_PER_WH,
                -rows[i].friction_j / J_PER_WH, mean_w);
    }
    if (fclose(f)) {
        snprintf(err, err_len, "%s: write failed (%s)", path, strerror(errno));
        return -1;
    }
    return 0;
}
