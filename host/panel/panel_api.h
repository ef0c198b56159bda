/* The panel's /api/ endpoints: one route table over run control, the source's choices and the logs.
 */
#ifndef PANEL_API_H
#define PANEL_API_H

#include "host/panel/panel_http.h"
#include "host/panel/panel_run.h"

typedef struct {
    panel_run_t *run;
    panel_source_t *src;
    bool token_required; /* told to the page (GET /api/source) */
} panel_api_t;

/* The panel_api_fn of the HTTP server (ctx = panel_api_t *). */
void panel_api_handle(void *ctx, const panel_request_t *req, panel_reply_t *out);

#endif
