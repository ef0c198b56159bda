/* The panel's control commands: POST /api/command bodies (JSON) parsed into one typed command. */
#ifndef PANEL_COMMAND_H
#define PANEL_COMMAND_H

#include <stdbool.h>
#include <stddef.h>

#define PANEL_NAME_MAX 32 /* configuration, mode and cycle names */

typedef enum {
    PANEL_CMD_CONFIGURE = 1, /* change settings (idle only) */
    PANEL_CMD_START = 2,     /* optional settings, then start a run */
    PANEL_CMD_STOP = 3,      /* end the run (its log is kept) */
    PANEL_CMD_DIAL = 4,      /* driver mode: the dial (small car) or the pedal (bench) */
} panel_cmd_kind_t;

/* The run's settings as the page chooses them; which names are valid is the source's business
 * (GET /api/source lists them). */
typedef struct {
    char
        config[PANEL_NAME_MAX]; /* small car: electric|series|parallel|split; bench: a bench file */
    char mode[PANEL_NAME_MAX];  /* drive-cycle | driver */
    char cycle[PANEL_NAME_MAX]; /* a built-in cycle name */
    double soc_low_frac, soc_high_frac; /* small car: the SOC window (series thermostat) */
    double cs_soc_frac; /* small car: the charge-sustaining level (series-parallel) */
    bool braking_model; /* bench: the braking model (else the DM brakes alone) */
    double time_scale;  /* simulated seconds per wall second (simulations: 0.1 .. 100) */
} panel_settings_t;

/* Which settings a command carried (a configure or start changes only those). */
enum {
    PANEL_SET_CONFIG = 1u << 0,
    PANEL_SET_MODE = 1u << 1,
    PANEL_SET_CYCLE = 1u << 2,
    PANEL_SET_SOC_WINDOW = 1u << 3,
    PANEL_SET_CS = 1u << 4,
    PANEL_SET_BRAKING = 1u << 5,
    PANEL_SET_TIME_SCALE = 1u << 6,
};

typedef struct {
    panel_cmd_kind_t kind;
    unsigned set;       /* PANEL_SET_* present in the command */
    panel_settings_t s; /* the values of those */
    double dial;        /* PANEL_CMD_DIAL: -1 .. 1 (the source says which part it uses) */
} panel_command_t;

/* Parses one command:
 *   {"command":"configure", "config":"series", "mode":"drive-cycle"|"driver", "cycle":"udds",
 *    "soc_window":[0.4, 0.6], "cs_level":0.5, "braking_model":true, "time_scale":10}
 *   {"command":"start", ...the same optional settings}   {"command":"stop"}
 *   {"command":"dial", "value":0.5}
 * Unknown commands and members, wrong types and values out of range are refused. 0, or -1 with a
 * one-line message in err. */
int panel_command_parse(const char *body, size_t len, panel_command_t *out, char *err,
                        size_t err_len);

/* Applies the settings a command carried onto s. */
void panel_settings_apply(panel_settings_t *s, const panel_command_t *c);

#endif
