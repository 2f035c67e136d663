#include "fact.h"

#include <ctype.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "anchor_derived.h"

static int fail(char *err, size_t errlen, const char *text, const char *at, const char *what)
{
    snprintf(err, errlen, "'%s' at character %d: %s", text, (int)(at - text) + 1, what);
    return -1;
}

static const char *skip_space(const char *p)
{
    while (isspace((unsigned char)*p))
        p++;
    return p;
}

static int is_symbol_char(int c) { return c && !isspace(c) && c != '(' && c != ')' && c != ';'; }

/* Copies one argument starting at *pp into out (canonical spacing); -1 when
 * it does not fit or its parentheses do not balance. */
static int read_arg(const char **pp, char *out, size_t n)
{
    const char *p = *pp;
    size_t len = 0;
    int depth = 0;
    bool space = false;
    do {
        if (isspace((unsigned char)*p)) {
            space = true;
            p++;
            continue;
        }
        if (*p == '\0')
            return -1;
        /* One space between tokens; none after '(' or before ')'. */
        if (space && len > 0 && out[len - 1] != '(' && *p != ')') {
            if (len + 1 >= n)
                return -1;
            out[len++] = ' ';
        }
        space = false;
        if (*p == '(') {
            depth++;
        } else if (*p == ')') {
            if (depth == 0)
                return -1;
            depth--;
        }
        if (len + 1 >= n)
            return -1;
        out[len++] = *p++;
        if (depth == 0 && out[0] != '(') {
            while (is_symbol_char((unsigned char)*p)) {
                if (len + 1 >= n)
                    return -1;
                out[len++] = *p++;
            }
        }
    } while (depth > 0);
    out[len] = '\0';
    *pp = p;
    return 0;
}

int cdsr_fact_split(const char *text, cdsr_fact_parts_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    const char *p = skip_space(text);
    if (*p != '(')
        return fail(err, errlen, text, p, "expected '('");
    p = skip_space(p + 1);
    size_t len = 0;
    while (is_symbol_char((unsigned char)*p)) {
        if (len + 1 >= sizeof out->functor)
            return fail(err, errlen, text, p, "functor too long");
        out->functor[len++] = *p++;
    }
    if (len == 0)
        return fail(err, errlen, text, p, "expected a functor");
    for (;;) {
        p = skip_space(p);
        if (*p == ')')
            break;
        if (*p == '\0')
            return fail(err, errlen, text, p, "expected ')'");
        if (out->nargs >= CDSR_FACT_MAX_ARGS)
            return fail(err, errlen, text, p, "more than CDSR_FACT_MAX_ARGS arguments");
        const char *start = p;
        if (read_arg(&p, out->args[out->nargs], sizeof out->args[0]) != 0)
            return fail(err, errlen, text, start, "argument too long or unbalanced");
        out->nargs++;
    }
    p = skip_space(p + 1);
    if (*p != '\0')
        return fail(err, errlen, text, p, "text after the fact's closing ')'");
    return 0;
}

int cdsr_fact_anchor(const char *expr, char *function, char *entity, size_t n)
{
    cdsr_fact_parts_t parts;
    char err[256];
    if (cdsr_fact_split(expr, &parts, err, sizeof err) != 0 || parts.nargs != 1 || parts.args[0][0] == '(')
        return -1;
    if (cdsr_anchor_derived_parse(parts.functor, NULL) < 0)
        return -1;
    if (strlen(parts.functor) >= n || strlen(parts.args[0]) >= n)
        return -1;
    strcpy(function, parts.functor);
    strcpy(entity, parts.args[0]);
    return 0;
}

bool cdsr_fact_name_char(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
}

bool cdsr_fact_functor_is(const char *text, const char *name)
{
    const char *p = text;
    while (*p == ' ' || *p == '(')
        p++;
    size_t n = strcspn(p, " ()\t");
    return n == strlen(name) && strncmp(p, name, n) == 0;
}

bool cdsr_fact_is_region(const char *text)
{
    return cdsr_fact_functor_is(text, "regionType") || cdsr_fact_functor_is(text, "boundarySegment");
}

int cdsr_fact_name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 63 || s[0] == '.' || s[0] == '-')
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!cdsr_fact_name_char(s[i]))
            return 0;
    return 1;
}
