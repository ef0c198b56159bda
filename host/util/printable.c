/* Text quoted in a one-line message or a comment line: control characters shown as '?'. */
#include "host/util/printable.h"

const char *printable_text(const char *text, char *out, size_t len)
{
    size_t n = 0;
    for (; len > 0 && text[n] && n < len - 1; n++) {
        unsigned char ch = (unsigned char)text[n];
        out[n] = ch < 0x20u || ch == 0x7Fu ? '?' : (char)ch;
    }
    if (len > 0)
        out[n] = '\0';
    return out;
}
