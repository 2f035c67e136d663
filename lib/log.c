#include "log.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static char log_name[64] = "cdsr";
static cdsr_log_level_t log_level = CDSR_LOG_INFO;
static const char *const level_names[] = {"debug", "info", "warn", "error"};

void cdsr_log_init(const char *name, cdsr_log_level_t level)
{
    snprintf(log_name, sizeof log_name, "%s", name);
    log_level = level;
}

void cdsr_log_set_level(cdsr_log_level_t level) { log_level = level; }

int cdsr_log_level_parse(const char *s)
{
    for (int i = 0; i < 4; i++)
        if (strcmp(s, level_names[i]) == 0)
            return i;
    return -1;
}

void cdsr_log(cdsr_log_level_t level, const char *fmt, ...)
{
    if (level < log_level)
        return;
    /* One fprintf per line so that lines of several processes sharing a
     * terminal do not interleave mid-line. */
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(stderr, "%s: %s: %s\n", log_name, level_names[level], line);
}
