/* Text quoted in a one-line message or a comment line: control characters shown as '?'. */
#ifndef PRINTABLE_H
#define PRINTABLE_H

#include <stddef.h>

/* text with every control character (a line break, a tab, a CR, DEL) as '?', cut to len - 1
 * bytes, into out. Returns out. */
const char *printable_text(const char *text, char *out, size_t len);

#endif
