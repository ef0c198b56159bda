/* Names of the drive seam's states, requests and errors, and the enable sequence. */
#include "host/bench/drive_if.h"

const char *drive_state_name(drive_state_t s)
{
    switch (s) {
    case DRIVE_STATE_NOT_READY:
        return "not ready to switch on";
    case DRIVE_STATE_SWITCH_ON_DISABLED:
        return "switch on disabled";
    case DRIVE_STATE_READY:
        return "ready to switch on";
    case DRIVE_STATE_SWITCHED_ON:
        return "switched on";
    case DRIVE_STATE_ENABLED:
        return "operation enabled";
    case DRIVE_STATE_QUICK_STOP:
        return "quick stop active";
    case DRIVE_STATE_FAULT_REACTION:
        return "fault reaction active";
    case DRIVE_STATE_FAULT:
        return "fault";
    }
    return "unknown state";
}

const char *drive_request_name(drive_request_t r)
{
    switch (r) {
    case DRIVE_REQ_DISABLE:
        return "disable voltage";
    case DRIVE_REQ_SHUTDOWN:
        return "shutdown";
    case DRIVE_REQ_SWITCH_ON:
        return "switch on";
    case DRIVE_REQ_ENABLE:
        return "enable operation";
    case DRIVE_REQ_QUICK_STOP:
        return "quick stop";
    case DRIVE_REQ_FAULT_RESET:
        return "fault reset";
    }
    return "unknown request";
}

const char *drive_err_name(drive_err_t e)
{
    switch (e) {
    case DRIVE_OK:
        return "ok";
    case DRIVE_ERR_INVALID:
        return "invalid command";
    case DRIVE_ERR_UNREACHABLE:
        return "unreachable";
    case DRIVE_ERR_STALE:
        return "no fresh sample";
    }
    return "unknown error";
}

drive_request_t drive_request_towards_enabled(drive_state_t state)
{
    switch (state) {
    case DRIVE_STATE_SWITCH_ON_DISABLED:
        return DRIVE_REQ_SHUTDOWN;
    case DRIVE_STATE_READY:
        return DRIVE_REQ_SWITCH_ON;
    case DRIVE_STATE_SWITCHED_ON:
    case DRIVE_STATE_ENABLED:
        return DRIVE_REQ_ENABLE;
    case DRIVE_STATE_FAULT:
        return DRIVE_REQ_FAULT_RESET;
    case DRIVE_STATE_QUICK_STOP:
        return DRIVE_REQ_DISABLE; /* leave quick stop through switch on disabled */
    case DRIVE_STATE_NOT_READY:
    case DRIVE_STATE_FAULT_REACTION:
        break;
    }
    return DRIVE_REQ_DISABLE; /* wait: nothing to ask until the drive is ready */
}

static drive_err_t idle_read(void *ctx, uint64_t now_us, drive_feedback_t *out)
{
    (void)ctx;
    (void)now_us;
    *out = (drive_feedback_t){.state = DRIVE_STATE_SWITCH_ON_DISABLED};
    return DRIVE_OK;
}

static drive_err_t idle_command(void *ctx, uint64_t now_us, const drive_command_t *c)
{
    (void)ctx;
    (void)now_us;
    (void)c;
    return DRIVE_OK;
}

drive_if_t drive_if_idle(const char *name)
{
    return (drive_if_t){.name = name, .read = idle_read, .command = idle_command};
}
