/* SSE hub: formatted events in a ring under one mutex; readers wait on a condition variable. */
#include "host/panel/panel_sse.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int panel_sse_init(panel_sse_t *h)
{
    memset(h, 0, sizeof *h);
    h->next_seq = 1;
    pthread_condattr_t a;
    if (pthread_condattr_init(&a) || pthread_condattr_setclock(&a, CLOCK_MONOTONIC))
        return -1;
    int rc = pthread_mutex_init(&h->mu, NULL) || pthread_cond_init(&h->cv, &a);
    pthread_condattr_destroy(&a);
    return rc ? -1 : 0;
}

void panel_sse_free(panel_sse_t *h)
{
    pthread_cond_destroy(&h->cv);
    pthread_mutex_destroy(&h->mu);
}

int panel_sse_publish(panel_sse_t *h, const char *event, const char *json)
{
    pthread_mutex_lock(&h->mu);
    uint64_t seq = h->next_seq;
    char *slot = h->slots[seq & (PANEL_SSE_SLOTS - 1u)];
    int n = snprintf(slot, PANEL_SSE_EVENT_MAX, "event: %s\nid: %llu\ndata: %s\n\n", event,
                     (unsigned long long)seq, json);
    if (n < 0 || (size_t)n >= PANEL_SSE_EVENT_MAX) {
        slot[0] = '\0';
        pthread_mutex_unlock(&h->mu);
        return -1;
    }
    h->lens[seq & (PANEL_SSE_SLOTS - 1u)] = (size_t)n;
    if (!strcmp(event, "state")) {
        memcpy(h->state, slot, (size_t)n + 1);
        h->state_len = (size_t)n;
    }
    h->next_seq++;
    h->published++;
    pthread_cond_broadcast(&h->cv);
    pthread_mutex_unlock(&h->mu);
    return 0;
}

void panel_sse_close(panel_sse_t *h)
{
    pthread_mutex_lock(&h->mu);
    h->closing = true;
    pthread_cond_broadcast(&h->cv);
    pthread_mutex_unlock(&h->mu);
}

void panel_sse_attach(panel_sse_t *h, panel_sse_cursor_t *c)
{
    pthread_mutex_lock(&h->mu);
    c->seq = h->next_seq;
    c->got_state = false;
    h->readers++;
    pthread_mutex_unlock(&h->mu);
}

void panel_sse_detach(panel_sse_t *h)
{
    pthread_mutex_lock(&h->mu);
    h->readers--;
    pthread_mutex_unlock(&h->mu);
}

long panel_sse_next(panel_sse_t *h, panel_sse_cursor_t *c, char *out, size_t cap, int timeout_ms)
{
    struct timespec until;
    clock_gettime(CLOCK_MONOTONIC, &until);
    until.tv_sec += timeout_ms / 1000;
    until.tv_nsec += (long)(timeout_ms % 1000) * 1000000L;
    if (until.tv_nsec >= 1000000000L)
        until.tv_sec++, until.tv_nsec -= 1000000000L;
    long n = 0;
    pthread_mutex_lock(&h->mu);
    for (;;) {
        if (h->closing) {
            n = -1;
            break;
        }
        if (!c->got_state && h->state_len) {
            c->got_state = true;
            memcpy(out, h->state, h->state_len < cap ? h->state_len : cap);
            n = (long)(h->state_len < cap ? h->state_len : cap);
            break;
        }
        if (h->next_seq - c->seq >
            PANEL_SSE_SLOTS - 1u) { /* fell behind: skip to the oldest kept */
            h->skipped += h->next_seq - c->seq - (PANEL_SSE_SLOTS - 1u);
            c->seq = h->next_seq - (PANEL_SSE_SLOTS - 1u);
        }
        if (c->seq < h->next_seq) {
            size_t i = c->seq & (PANEL_SSE_SLOTS - 1u);
            size_t k = h->lens[i] < cap ? h->lens[i] : cap;
            memcpy(out, h->slots[i], k);
            n = (long)k;
            c->seq++;
            break;
        }
        if (pthread_cond_timedwait(&h->cv, &h->mu, &until) == ETIMEDOUT)
            break;
    }
    pthread_mutex_unlock(&h->mu);
    return n;
}
