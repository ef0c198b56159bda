/* Sweep status from the outputs: records against the cases of DIR/sweep.ini, and the engines'
 * traces. */
#include "host/sweep/sweep_status.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/types.h>

#include "host/sweep/sweep_dir.h"
#include "host/sweep/sweep_slurm.h"
#include "host/sweep/sweep_table.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/util/decimal.h"

bool sweep_status_local_active(const char *dir)
{
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/local.pid", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return false;
    char line[32];
    unsigned long long pid = 0; /* the pid line sweep run wrote */
    const char *end = fgets(line, sizeof line, f) ? decimal_parse_whole(line, INT_MAX, &pid) : NULL;
    fclose(f);
    if (!end || (*end && *end != '\n'))
        return false;
    return pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM);
}

int sweep_status_run(const char *dir, bool json)
{
    char err[800];
    sweep_file_t *sf = malloc(sizeof *sf);
    sweep_plan_t pl;
    if (!sf || sweep_dir_open(dir, sf, &pl, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: sweep status: %s\n", sf ? err : "out of memory");
        free(sf);
        return EXIT_BAD_INPUT;
    }
    sweep_records_t rs;
    sweep_counts_t n;
    int rc = EXIT_OK;
    if (sweep_records_read(&rs, dir, err, sizeof err) != 0 ||
        sweep_table_write(&pl, &rs, dir, &n, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: sweep status: %s\n", err);
        rc = EXIT_FAILURE_RUN;
    } else {
        bool local = sweep_status_local_active(dir), slurm = sweep_slurm_active(dir);
        size_t running = local || slurm ? n.started : 0;
        if (json) {
            json_out_t j;
            json_begin(&j, stdout);
            json_str(&j, "dir", dir);
            json_str(&j, "command", sweep_command_name(sf->command));
            json_int(&j, "cases", (long long)n.cases);
            json_int(&j, "done", (long long)n.ok + (long long)n.failed);
            json_int(&j, "ok", (long long)n.ok);
            json_int(&j, "failed", (long long)n.failed);
            json_int(&j, "running", (long long)running);
            json_int(&j, "missing", (long long)(n.missing - running));
            json_str(&j, "active", local ? "local" : slurm ? "slurm" : "none");
            json_end(&j);
        } else {
            printf("%s: %s sweep of %zu cases (base %s)\n", dir, sweep_command_name(sf->command),
                   n.cases, sf->base);
            printf("  done %zu (ok %zu, failed %zu), running %zu, missing %zu; %s\n",
                   n.ok + n.failed, n.ok, n.failed, running, n.missing - running,
                   local   ? "a local run is active"
                   : slurm ? "a Slurm job is active"
                           : "no run is active");
            sweep_case_t c;
            sweep_result_t *res = malloc(sizeof *res);
            size_t shown = 0;
            for (size_t i = 0; res && i < pl.count && shown < 5; i++) {
                sweep_case_get(&pl, i, &c);
                const sweep_rec_t *r = sweep_records_find(&rs, c.id);
                if (!r || r->state != SWEEP_REC_FAILED)
                    continue;
                sweep_record_result(r, res);
                printf("  failed: case %zu (%s): %s\n", i, c.id, res->error);
                shown++;
            }
            free(res);
            printf("  table: %s/results.csv\n", dir);
        }
        rc = n.ok == n.cases ? EXIT_OK : EXIT_FAILURE_RUN;
    }
    sweep_records_free(&rs);
    sweep_dir_close(sf, &pl);
    free(sf);
    return rc;
}
