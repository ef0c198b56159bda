/* Server-Sent Events hub: one publisher, many readers, a bounded backlog; slow readers skip ahead.
 */
#ifndef PANEL_SSE_H
#define PANEL_SSE_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define PANEL_SSE_SLOTS 64u         /* events kept for readers (a power of two) */
#define PANEL_SSE_EVENT_MAX 2048u   /* bytes of one formatted event */
#define PANEL_SSE_KEEPALIVE_MS 1000 /* a comment line when nothing happened for this long */

/* Wire format of one event (text/event-stream):
 *   event: NAME\n id: SEQ\n data: JSON\n \n
 * The latest "state" event is also kept apart: every new reader gets it first. */
typedef struct {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    char slots[PANEL_SSE_SLOTS][PANEL_SSE_EVENT_MAX];
    size_t lens[PANEL_SSE_SLOTS];
    uint64_t next_seq;               /* sequence number of the next event (the first is 1) */
    char state[PANEL_SSE_EVENT_MAX]; /* the latest state event */
    size_t state_len;
    bool closing;
    unsigned readers;
    uint64_t published, skipped; /* events published; events readers missed by falling behind */
} panel_sse_t;

/* A reader's position (one per connection). */
typedef struct {
    uint64_t seq; /* next event it wants */
    bool got_state;
} panel_sse_cursor_t;

int panel_sse_init(panel_sse_t *h);
void panel_sse_free(panel_sse_t *h);
/* Publishes one event (json: one line, no newline). Events larger than PANEL_SSE_EVENT_MAX are
 * refused (-1). "state" events are kept for new readers. */
int panel_sse_publish(panel_sse_t *h, const char *event, const char *json);
/* Wakes every reader and makes them end their streams. */
void panel_sse_close(panel_sse_t *h);

void panel_sse_attach(panel_sse_t *h, panel_sse_cursor_t *c);
void panel_sse_detach(panel_sse_t *h);
/* Copies the reader's next event into out (cap >= PANEL_SSE_EVENT_MAX), waiting up to
 * timeout_ms: its length; 0 on timeout; -1 when the hub is closing. */
long panel_sse_next(panel_sse_t *h, panel_sse_cursor_t *c, char *out, size_t cap, int timeout_ms);

#endif
