/* Token generation and constant-time check; which listen addresses count as loopback. */
#include "host/panel/panel_token.h"

#include <arpa/inet.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/random.h>

int panel_token_generate(panel_token_t *t, char *err, size_t err_len)
{
    uint8_t raw[16];
    size_t got = 0;
    while (got < sizeof raw) {
        ssize_t n = getrandom(raw + got, sizeof raw - got, 0);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return snprintf(err, err_len, "cannot make a token: getrandom: %s", strerror(errno)),
                   -1;
        got += (size_t)n;
    }
    for (size_t i = 0; i < sizeof raw; i++)
        snprintf(t->token + 2 * i, 3, "%02x", raw[i]);
    t->required = true;
    return 0;
}

int panel_token_set(panel_token_t *t, const char *token, char *err, size_t err_len)
{
    size_t n = strlen(token);
    bool ok = n >= PANEL_TOKEN_MIN && n <= PANEL_TOKEN_MAX;
    for (const char *p = token; ok && *p; p++)
        ok = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
             strchr("._~-", *p) != NULL;
    if (!ok)
        return snprintf(err, err_len, "--token needs %u to %u characters of A-Z a-z 0-9 . _ ~ -",
                        PANEL_TOKEN_MIN, PANEL_TOKEN_MAX),
               -1;
    memcpy(t->token, token, n + 1);
    t->required = true;
    return 0;
}

/* Equal strings, in time that depends on the lengths only. */
static bool same(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    unsigned diff = na != nb;
    for (size_t i = 0; i < na; i++)
        diff |= (unsigned)(unsigned char)a[i] ^ (unsigned)(unsigned char)b[i % (nb ? nb : 1)];
    return diff == 0 && nb > 0;
}

panel_token_result_t panel_token_check(const panel_token_t *t, const char *x_token,
                                       const char *authorization)
{
    if (!t->required)
        return PANEL_TOKEN_OK;
    const char *given = x_token;
    if (!given && authorization && !strncmp(authorization, "Bearer ", 7))
        given = authorization + 7;
    if (!given || !*given)
        return PANEL_TOKEN_MISSING;
    return same(given, t->token) ? PANEL_TOKEN_OK : PANEL_TOKEN_WRONG;
}

bool panel_addr_is_loopback(const char *host)
{
    struct in_addr a4;
    struct in6_addr a6;
    if (inet_pton(AF_INET, host, &a4) == 1)
        return (ntohl(a4.s_addr) >> 24) == 127;
    if (inet_pton(AF_INET6, host, &a6) == 1)
        return IN6_IS_ADDR_LOOPBACK(&a6);
    return false;
}
