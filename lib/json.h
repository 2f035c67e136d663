/* JSON text that more than one program writes: one string escaper, so
 * cdsr-match, cdsr-query and cdsr-eval write the same text the same way.
 * No allocation. */
#ifndef CDSR_JSON_H
#define CDSR_JSON_H

#include <stdio.h>

/* s as a JSON string literal: quotes around it; '"' and '\' escaped with a
 * backslash, newline as \n, tab as \t, every other byte below 0x20 as
 * \u00XX; other bytes as they are (UTF-8 passes through). NULL is "".
 * Returns 0, or -1 when writing failed. */
int cdsr_json_string(FILE *f, const char *s);

#endif
