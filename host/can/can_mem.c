/* In-process CAN bus: named buses of nodes, a bounded queue and an eventfd per node, send order
 * kept. */
#include "host/can/can_mem.h"

#include <errno.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "host/can/can_backend.h"

#define MEM_NAME_MAX 64

typedef struct mem_bus mem_bus_t;

typedef struct mem_node {
    mem_bus_t *bus;
    can_bus_t *owner;
    struct mem_node *next;
    can_frame_t *queue; /* ring of cap frames */
    size_t cap, head, count;
} mem_node_t;

struct mem_bus {
    char name[MEM_NAME_MAX];
    mem_node_t *nodes;
    struct mem_bus *next;
};

/* The process's buses; the one lock guards every bus and node queue (sends are short copies). */
static pthread_mutex_t mem_lock = PTHREAD_MUTEX_INITIALIZER;
static mem_bus_t *mem_buses;

static void signal_fd(int fd)
{
    uint64_t one = 1;
    ssize_t n = write(fd, &one, sizeof one);
    (void)n; /* only fails when the counter would overflow: it is already readable */
}

static void drain_fd(int fd)
{
    uint64_t v;
    ssize_t n = read(fd, &v, sizeof v);
    (void)n; /* EAGAIN: already drained */
}

static int mem_send(can_bus_t *b, const can_frame_t *f)
{
    mem_node_t *self = b->impl;
    pthread_mutex_lock(&mem_lock);
    for (mem_node_t *n = self->bus->nodes; n; n = n->next) {
        if (n == self && !b->opt.receive_own)
            continue;
        if (n->count == n->cap) {
            n->owner->stats.drops++;
            continue;
        }
        n->queue[(n->head + n->count) % n->cap] = *f;
        if (n->count++ == 0)
            signal_fd(n->owner->fd);
    }
    pthread_mutex_unlock(&mem_lock);
    return CAN_BUS_OK;
}

static int mem_recv(can_bus_t *b, can_frame_t *f)
{
    mem_node_t *self = b->impl;
    int rc = CAN_BUS_AGAIN;
    pthread_mutex_lock(&mem_lock);
    if (self->count) {
        *f = self->queue[self->head];
        self->head = (self->head + 1) % self->cap;
        if (--self->count == 0)
            drain_fd(b->fd);
        rc = CAN_BUS_OK;
    }
    pthread_mutex_unlock(&mem_lock);
    return rc;
}

static void mem_close(can_bus_t *b)
{
    mem_node_t *self = b->impl;
    pthread_mutex_lock(&mem_lock);
    mem_bus_t *bus = self->bus;
    for (mem_node_t **p = &bus->nodes; *p; p = &(*p)->next)
        if (*p == self) {
            *p = self->next;
            break;
        }
    if (!bus->nodes)
        for (mem_bus_t **p = &mem_buses; *p; p = &(*p)->next)
            if (*p == bus) {
                *p = bus->next;
                free(bus);
                break;
            }
    pthread_mutex_unlock(&mem_lock);
    free(self->queue);
    free(self);
    close(b->fd);
    b->fd = -1;
}

static const can_backend_ops_t mem_ops = {mem_send, mem_recv, mem_close};

int can_mem_open_bus(can_bus_t *b, const char *name, char *err, size_t errlen)
{
    size_t len = strlen(name);
    if (len == 0 || len >= MEM_NAME_MAX) {
        snprintf(err, errlen, "mem:%.40s: a bus name has 1..%d characters", name, MEM_NAME_MAX - 1);
        return CAN_BUS_INVALID;
    }
    for (size_t i = 0; i < len; i++)
        if ((unsigned char)name[i] <= ' ' || name[i] == 0x7F) {
            snprintf(err, errlen,
                     "mem:%.40s: character %zu of the bus name is a space or control "
                     "character",
                     name, i + 1);
            return CAN_BUS_INVALID;
        }
    mem_node_t *n = calloc(1, sizeof *n);
    can_frame_t *q = calloc(b->opt.mem_queue_frames, sizeof *q);
    int fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (!n || !q || fd < 0) {
        int e = errno;
        free(n);
        free(q);
        if (fd >= 0)
            close(fd);
        snprintf(err, errlen, "mem:%s: cannot make a node: %s", name, strerror(e));
        return CAN_BUS_NO_MEMORY;
    }
    n->queue = q;
    n->cap = b->opt.mem_queue_frames;
    n->owner = b;
    pthread_mutex_lock(&mem_lock);
    mem_bus_t *bus = mem_buses;
    while (bus && strcmp(bus->name, name))
        bus = bus->next;
    if (!bus) {
        bus = calloc(1, sizeof *bus);
        if (!bus) {
            pthread_mutex_unlock(&mem_lock);
            free(n);
            free(q);
            close(fd);
            snprintf(err, errlen, "mem:%s: out of memory", name);
            return CAN_BUS_NO_MEMORY;
        }
        memcpy(bus->name, name, len + 1);
        bus->next = mem_buses;
        mem_buses = bus;
    }
    /* Append: delivery order over the nodes is the order they joined. */
    mem_node_t **tail = &bus->nodes;
    while (*tail)
        tail = &(*tail)->next;
    *tail = n;
    n->bus = bus;
    pthread_mutex_unlock(&mem_lock);
    b->impl = n;
    b->fd = fd;
    b->ops = &mem_ops;
    snprintf(b->uri, sizeof b->uri, "mem:%s", name);
    snprintf(b->channel, sizeof b->channel, "%s", name);
    return CAN_BUS_OK;
}

int can_mem_open(can_bus_t **out, const char *name, const can_bus_options_t *opt, char *err,
                 size_t errlen)
{
    return can_bus_open_kind(out, "mem:", name, opt, err, errlen);
}

size_t can_mem_pending(const can_bus_t *b)
{
    if (b->ops != &mem_ops)
        return 0;
    const mem_node_t *self = b->impl;
    pthread_mutex_lock(&mem_lock);
    size_t n = self->count;
    pthread_mutex_unlock(&mem_lock);
    return n;
}
