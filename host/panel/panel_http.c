/* HTTP server over libmicrohttpd 0.9.7x (thread per connection): routes /, /api/events, /api/ to
 * the application. */
#include "host/panel/panel_http.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct {
    char name[64];
    const char *type;
    char *data;
    size_t len;
} page_file_t;

struct panel_http {
    panel_http_config_t cfg;
    struct MHD_Daemon *d;
    page_file_t files[PANEL_HTTP_FILES_MAX];
    unsigned nfiles;
    unsigned port;
};

/* Per request: the body collected so far. */
typedef struct {
    char body[PANEL_HTTP_BODY_MAX + 1];
    size_t len;
    bool too_large;
} request_ctx_t;

/* Per SSE connection. */
typedef struct {
    panel_sse_t *hub;
    panel_sse_cursor_t cur;
    char pending[PANEL_SSE_EVENT_MAX];
    size_t len, off;
} sse_conn_t;

static const struct {
    const char *ext, *type;
} mime[] = {
    {".html", "text/html; charset=utf-8"},
    {".js", "text/javascript; charset=utf-8"},
    {".css", "text/css; charset=utf-8"},
    {".png", "image/png"},
    {".svg", "image/svg+xml"},
    {".txt", "text/plain; charset=utf-8"},
    {".ico", "image/x-icon"},
};

static const char *type_of(const char *name)
{
    const char *dot = strrchr(name, '.');
    for (size_t i = 0; dot && i < sizeof mime / sizeof mime[0]; i++)
        if (!strcmp(dot, mime[i].ext))
            return mime[i].type;
    return NULL;
}

static int load_file(page_file_t *f, const char *dir, const char *name, char *err, size_t err_len)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *in = fopen(path, "rb");
    struct stat st;
    if (!in || fstat(fileno(in), &st) || st.st_size > (off_t)PANEL_HTTP_FILE_MAX) {
        snprintf(err, err_len, "%s: cannot read%s", path, in ? " (or larger than 1 MiB)" : "");
        if (in)
            fclose(in);
        return -1;
    }
    f->len = (size_t)st.st_size;
    f->data = malloc(f->len ? f->len : 1);
    bool ok = f->data && fread(f->data, 1, f->len, in) == f->len;
    fclose(in);
    if (!ok)
        return snprintf(err, err_len, "%s: read failed", path), -1;
    snprintf(f->name, sizeof f->name, "%s", name);
    f->type = type_of(name);
    return 0;
}

/* Every regular file of the page directory with a known type, read once at start. */
static int load_page(panel_http_t *h, char *err, size_t err_len)
{
    DIR *d = opendir(h->cfg.www);
    if (!d)
        return snprintf(err, err_len, "%s: cannot open the page directory: %s", h->cfg.www,
                        strerror(errno)),
               -1;
    int rc = 0;
    for (struct dirent *e; rc == 0 && (e = readdir(d));) {
        if (e->d_name[0] == '.' || !type_of(e->d_name) ||
            strlen(e->d_name) >= sizeof h->files[0].name)
            continue;
        if (h->nfiles == PANEL_HTTP_FILES_MAX) {
            rc =
                (snprintf(err, err_len, "%s: more than %u files", h->cfg.www, PANEL_HTTP_FILES_MAX),
                 -1);
            break;
        }
        rc = load_file(&h->files[h->nfiles], h->cfg.www, e->d_name, err, err_len);
        if (rc == 0)
            h->nfiles++;
    }
    closedir(d);
    return rc;
}

void panel_reply_error(panel_reply_t *out, int status, const char *fmt, ...)
{
    char msg[400], *body = NULL;
    size_t len = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    out->status = status;
    out->content_type = "application/json";
    FILE *f = open_memstream(&body, &len);
    if (f) {
        fputs("{\"ok\":false,\"error\":\"", f);
        for (const char *p = msg; *p; p++)
            if (*p == '"' || *p == '\\')
                fprintf(f, "\\%c", *p);
            else if ((unsigned char)*p < 0x20)
                fputc(' ', f);
            else
                fputc(*p, f);
        fputs("\"}\n", f);
        fclose(f);
    }
    free(out->body);
    out->body = body;
    out->body_len = body ? len : 0;
}

static enum MHD_Result send_reply(struct MHD_Connection *c, panel_reply_t *r)
{
    struct MHD_Response *resp;
    if (r->fd >= 0) {
        struct stat st;
        if (fstat(r->fd, &st)) {
            close(r->fd);
            r->fd = -1;
            panel_reply_error(r, 500, "cannot read the file");
            return send_reply(c, r);
        }
        resp = MHD_create_response_from_fd((size_t)st.st_size, r->fd);
    } else {
        resp = MHD_create_response_from_buffer(r->body_len, r->body ? r->body : (char *)"",
                                               r->body ? MHD_RESPMEM_MUST_FREE
                                                       : MHD_RESPMEM_PERSISTENT);
    }
    if (!resp) {
        if (r->fd < 0)
            free(r->body);
        return MHD_NO;
    }
    if (r->content_type)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, r->content_type);
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff");
    if (r->attachment[0]) {
        char disp[128];
        snprintf(disp, sizeof disp, "attachment; filename=\"%s\"", r->attachment);
        MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_DISPOSITION, disp);
    }
    enum MHD_Result ok = MHD_queue_response(c, (unsigned)r->status, resp);
    MHD_destroy_response(resp);
    return ok;
}

static ssize_t sse_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    (void)pos;
    sse_conn_t *s = cls;
    if (s->off == s->len) {
        long n =
            panel_sse_next(s->hub, &s->cur, s->pending, sizeof s->pending, PANEL_SSE_KEEPALIVE_MS);
        if (n < 0)
            return MHD_CONTENT_READER_END_OF_STREAM;
        if (n == 0) {
            static const char keepalive[] = ": keepalive\n\n";
            memcpy(s->pending, keepalive, sizeof keepalive - 1);
            n = (long)(sizeof keepalive - 1);
        }
        s->len = (size_t)n;
        s->off = 0;
    }
    size_t k = s->len - s->off < max ? s->len - s->off : max;
    memcpy(buf, s->pending + s->off, k);
    s->off += k;
    return (ssize_t)k;
}

static void sse_free(void *cls)
{
    sse_conn_t *s = cls;
    panel_sse_detach(s->hub);
    free(s);
}

static enum MHD_Result serve_events(panel_http_t *h, struct MHD_Connection *c)
{
    sse_conn_t *s = calloc(1, sizeof *s);
    if (!s)
        return MHD_NO;
    s->hub = h->cfg.hub;
    panel_sse_attach(s->hub, &s->cur);
    static const char hello[] = "retry: 1000\n\n"; /* the browser reconnects after a second */
    memcpy(s->pending, hello, sizeof hello - 1);
    s->len = sizeof hello - 1;
    struct MHD_Response *resp =
        MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 4096, sse_read, s, sse_free);
    if (!resp) {
        sse_free(s);
        return MHD_NO;
    }
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, "text/event-stream");
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    enum MHD_Result ok = MHD_queue_response(c, MHD_HTTP_OK, resp);
    MHD_destroy_response(resp);
    return ok;
}

static void serve_file(panel_http_t *h, const char *path, panel_reply_t *r)
{
    const char *name = !strcmp(path, "/") ? "index.html" : path + 1;
    for (unsigned i = 0; i < h->nfiles; i++)
        if (!strcmp(h->files[i].name, name)) {
            r->status = 200;
            r->content_type = h->files[i].type;
            r->body = malloc(h->files[i].len ? h->files[i].len : 1);
            if (!r->body)
                return panel_reply_error(r, 500, "out of memory");
            memcpy(r->body, h->files[i].data, h->files[i].len);
            r->body_len = h->files[i].len;
            return;
        }
    panel_reply_error(r, 404, "no such page: %.100s", path);
}

static bool is_json(const char *type)
{
    if (!type)
        return false;
    size_t n = strlen("application/json");
    return !strncasecmp(type, "application/json", n) &&
           (type[n] == '\0' || type[n] == ';' || type[n] == ' ');
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c, const char *url,
                                  const char *method, const char *version, const char *upload,
                                  size_t *upload_size, void **req_cls)
{
    (void)version;
    panel_http_t *h = cls;
    request_ctx_t *rq = *req_cls;
    if (!rq) { /* first call: the headers only */
        rq = calloc(1, sizeof *rq);
        if (!rq)
            return MHD_NO;
        *req_cls = rq;
        const char *cl =
            MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
        if (cl && strtoull(cl, NULL, 10) > PANEL_HTTP_BODY_MAX)
            rq->too_large = true;
        return MHD_YES;
    }
    if (*upload_size) { /* a piece of the body */
        if (rq->len + *upload_size > PANEL_HTTP_BODY_MAX)
            rq->too_large = true;
        else
            memcpy(rq->body + rq->len, upload, *upload_size), rq->len += *upload_size;
        *upload_size = 0;
        return MHD_YES;
    }
    rq->body[rq->len] = '\0';
    panel_reply_t r = {.fd = -1};
    bool api = !strncmp(url, "/api/", 5);
    bool post = !strcmp(method, MHD_HTTP_METHOD_POST);
    if (!strcmp(url, "/api/events") && !strcmp(method, MHD_HTTP_METHOD_GET))
        return serve_events(h, c);
    if (rq->too_large) {
        panel_reply_error(&r, 413, "request body larger than %u bytes", PANEL_HTTP_BODY_MAX);
    } else if (!api) {
        if (strcmp(method, MHD_HTTP_METHOD_GET) && strcmp(method, MHD_HTTP_METHOD_HEAD))
            panel_reply_error(&r, 405, "%s is not allowed on the page", method);
        else
            serve_file(h, url, &r);
    } else if (post && !is_json(MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                                            MHD_HTTP_HEADER_CONTENT_TYPE))) {
        panel_reply_error(&r, 415, "control requests are JSON: Content-Type: application/json");
    } else {
        panel_token_result_t tr = PANEL_TOKEN_OK;
        if (post)
            tr = panel_token_check(
                h->cfg.token, MHD_lookup_connection_value(c, MHD_HEADER_KIND, PANEL_TOKEN_HEADER),
                MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_AUTHORIZATION));
        if (tr == PANEL_TOKEN_MISSING)
            panel_reply_error(
                &r, 401,
                "this panel needs a token on control requests (header " PANEL_TOKEN_HEADER ")");
        else if (tr == PANEL_TOKEN_WRONG)
            panel_reply_error(&r, 403, "wrong token");
        else {
            panel_request_t req = {
                .method = method, .path = url, .body = rq->body, .body_len = rq->len};
            h->cfg.api(h->cfg.api_ctx, &req, &r);
        }
    }
    return send_reply(c, &r);
}

static void on_done(void *cls, struct MHD_Connection *c, void **req_cls,
                    enum MHD_RequestTerminationCode t)
{
    (void)cls, (void)c, (void)t;
    free(*req_cls);
    *req_cls = NULL;
}

panel_http_t *panel_http_start(const panel_http_config_t *cfg, char *err, size_t err_len)
{
    panel_http_t *h = calloc(1, sizeof *h);
    if (!h)
        return snprintf(err, err_len, "out of memory"), NULL;
    h->cfg = *cfg;
    if (load_page(h, err, err_len)) {
        panel_http_stop(h);
        return NULL;
    }
    struct sockaddr_storage ss;
    memset(&ss, 0, sizeof ss);
    unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_THREAD_PER_CONNECTION;
    struct sockaddr_in *a4 = (struct sockaddr_in *)&ss;
    struct sockaddr_in6 *a6 = (struct sockaddr_in6 *)&ss;
    if (inet_pton(AF_INET, cfg->host, &a4->sin_addr) == 1) {
        a4->sin_family = AF_INET;
        a4->sin_port = htons((uint16_t)cfg->port);
    } else if (inet_pton(AF_INET6, cfg->host, &a6->sin6_addr) == 1) {
        a6->sin6_family = AF_INET6;
        a6->sin6_port = htons((uint16_t)cfg->port);
        flags |= MHD_USE_IPv6;
    } else {
        snprintf(err, err_len, "--listen: '%s' is not a numeric IPv4 or IPv6 address", cfg->host);
        panel_http_stop(h);
        return NULL;
    }
    h->d =
        MHD_start_daemon(flags, (uint16_t)cfg->port, NULL, NULL, on_request, h,
                         MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&ss, MHD_OPTION_CONNECTION_LIMIT,
                         (unsigned)PANEL_HTTP_CONNECTIONS, MHD_OPTION_CONNECTION_TIMEOUT, 60u,
                         MHD_OPTION_NOTIFY_COMPLETED, on_done, NULL, MHD_OPTION_END);
    if (!h->d) {
        snprintf(err, err_len, "cannot listen on %s:%u (address in use, or not this machine's?)",
                 cfg->host, cfg->port);
        panel_http_stop(h);
        return NULL;
    }
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(h->d, MHD_DAEMON_INFO_BIND_PORT);
    h->port = info ? info->port : cfg->port;
    return h;
}

unsigned panel_http_port(const panel_http_t *h)
{
    return h->port;
}

size_t panel_http_page_bytes(const panel_http_t *h)
{
    size_t n = 0;
    for (unsigned i = 0; i < h->nfiles; i++)
        n += h->files[i].len;
    return n;
}

void panel_http_stop(panel_http_t *h)
{
    if (!h)
        return;
    if (h->d)
        MHD_stop_daemon(h->d);
    for (unsigned i = 0; i < h->nfiles; i++)
        free(h->files[i].data);
    free(h);
}
