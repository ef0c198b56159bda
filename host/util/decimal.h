/* Strict decimal numbers: the one number syntax of hevlab's input files and command-line options.
 */
#ifndef DECIMAL_H
#define DECIMAL_H

/* Parses the decimal number at s ([+-]digits[.digits][e[+-]digits], leading blanks skipped)
 * into *out and returns the first character after it; NULL when s does not start with one:
 * no hexadecimal (0x10, 0x1p3: strtod takes them), no inf or nan, nothing beyond the range of
 * a double (ERANGE, also underflow). What follows the number is the caller's to check. */
const char *decimal_parse(const char *s, double *out);

/* Parses the whole number at s (digits only: no blanks, sign or exponent) of at most max into
 * *out and returns the first character after it; NULL when s does not start with a digit or the
 * number is beyond max. For the counts and ids of hevlab's own files (run logs, sweep tasks). */
const char *decimal_parse_whole(const char *s, unsigned long long max, unsigned long long *out);

#endif
