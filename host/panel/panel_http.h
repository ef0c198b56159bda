/* The panel's HTTP server over libmicrohttpd: static page, SSE stream, bounded bodies, token check,
 * /api/ dispatch. */
#ifndef PANEL_HTTP_H
#define PANEL_HTTP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/panel/panel_sse.h"
#include "host/panel/panel_token.h"

#define PANEL_HTTP_BODY_MAX 4096u  /* larger request bodies: 413 */
#define PANEL_HTTP_CONNECTIONS 64u /* at once (one thread each) */
#define PANEL_HTTP_FILES_MAX 32u   /* files served from the page directory */
#define PANEL_HTTP_FILE_MAX (1u << 20)

/* One request as the application sees it (body complete, within the limit, token checked for
 * control requests). */
typedef struct {
    const char *method, *path; /* path without the query string */
    const char *body;
    size_t body_len;
} panel_request_t;

/* The application's answer: body is malloc'd (the server frees it) or NULL; fd >= 0 sends a
 * file instead (the server closes it); attachment names a download. */
typedef struct {
    int status;
    const char *content_type;
    char *body;
    size_t body_len;
    int fd;
    char attachment[64];
} panel_reply_t;

typedef void (*panel_api_fn)(void *ctx, const panel_request_t *req, panel_reply_t *out);

typedef struct {
    const char *host;           /* numeric address to bind */
    unsigned port;              /* 0 = any free port */
    const char *www;            /* the page's directory */
    panel_sse_t *hub;           /* GET /api/events */
    const panel_token_t *token; /* checked on POST requests when required */
    panel_api_fn api;           /* every other /api/ request */
    void *api_ctx;
} panel_http_config_t;

typedef struct panel_http panel_http_t;

/* Loads the page's files, binds and starts serving (threads of libmicrohttpd). NULL with err. */
panel_http_t *panel_http_start(const panel_http_config_t *cfg, char *err, size_t err_len);
/* The port actually bound. */
unsigned panel_http_port(const panel_http_t *h);
/* Bytes of the page's files (what a browser loads). */
size_t panel_http_page_bytes(const panel_http_t *h);
/* Ends the SSE streams (the hub must be closed first), stops serving and frees. */
void panel_http_stop(panel_http_t *h);

/* A JSON reply {"ok":false,"error":"..."} with this status (for the application's errors too). */
void panel_reply_error(panel_reply_t *out, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
