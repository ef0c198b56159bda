/* Access to the panel's controls: loopback by default; elsewhere (or when asked) a token on every
 * control request. */
#ifndef PANEL_TOKEN_H
#define PANEL_TOKEN_H

#include <stdbool.h>
#include <stddef.h>

#define PANEL_TOKEN_MIN 16u /* characters of a token given on the command line */
#define PANEL_TOKEN_MAX 128u
#define PANEL_TOKEN_HEADER "X-Hevlab-Token" /* or Authorization: Bearer TOKEN */

typedef struct {
    bool required;
    char token[PANEL_TOKEN_MAX + 1];
} panel_token_t;

/* A fresh random token (32 hex digits from getrandom). 0, or -1 with err. */
int panel_token_generate(panel_token_t *t, char *err, size_t err_len);
/* A token given by the user: PANEL_TOKEN_MIN..MAX characters of [A-Za-z0-9._~-]. 0, or -1 with err.
 */
int panel_token_set(panel_token_t *t, const char *token, char *err, size_t err_len);

typedef enum {
    PANEL_TOKEN_OK = 0,
    PANEL_TOKEN_MISSING = -1, /* 401 */
    PANEL_TOKEN_WRONG = -2,   /* 403 */
} panel_token_result_t;

/* Checks a request's headers (either may be NULL). Compares in constant time. */
panel_token_result_t panel_token_check(const panel_token_t *t, const char *x_token,
                                       const char *authorization);

/* True if host (a numeric IPv4/IPv6 address) is a loopback address (127.0.0.0/8, ::1). */
bool panel_addr_is_loopback(const char *host);

#endif
