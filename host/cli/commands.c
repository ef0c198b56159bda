/* The subcommand table of `hevlab`: one line per subcommand (each lives in cmd_<name>.c). */
#include "host/cli/cli.h"

int cmd_cycle(int argc, char **argv);
int cmd_road(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_ocv_fit(int argc, char **argv);
int cmd_hev(int argc, char **argv);
int cmd_sweep(int argc, char **argv); /* host/cli/cmd_sweep.c [sweep] */
int cmd_panel(int argc, char **argv);
int cmd_can(int argc, char **argv);
int cmd_drives(int argc, char **argv);
int cmd_vehicle(int argc, char **argv);
int cmd_uno(int argc, char **argv);

const cli_command_t cli_commands[] = {
    {"cycle", "drive cycles: statistics of a built-in cycle or a file", cmd_cycle},
    {"road", "backward (quasi-static) calculation of a vehicle over a cycle", cmd_road},
    {"bench", "simulated full-scale bench: hevlab bench sim (supervisor + CVODE plant)", cmd_bench},
    {"compare", "compare one signal of two traces: (B - A) = m A + c, RMS, max", cmd_compare},
    {"hev", "small-scale hybrid vehicle: closed-loop simulation (hev sim)", cmd_hev},
    {"panel", "the front panel: a web page for both benches (live plots, run control, logs)",
     cmd_panel},
    {"vehicle", "vehicle files: import a FASTSim database row (vehicle import fastsim)",
     cmd_vehicle},
    {"can", "CAN bus: dump, send, stats on socketcan:, udp: (python-can) or mem: buses; bus budget",
     cmd_can},
    {"drives", "simulated CiA 402 drives and DC source on a CAN bus (drives sim); their EDS files",
     cmd_drives},
    {"ocv-fit", "fit an OCV-vs-SOC polynomial to battery measurements (CSV)", cmd_ocv_fit},
    {"sweep", "parameter studies over road, bench sim or hev sim, local or on Slurm", cmd_sweep},
    {"uno", "a simulated Uno behind its bootloader on a pty (uno sim): make flash, hev monitor",
     cmd_uno},
    {0, 0, 0},
};
