/* Logging to stderr, one line a message, "cdsr-slam: warn: ...". A process
 * has one log: cdsr_log_init() names it once at start. */
#ifndef CDSR_LOG_H
#define CDSR_LOG_H

typedef enum { CDSR_LOG_DEBUG = 0, CDSR_LOG_INFO, CDSR_LOG_WARN, CDSR_LOG_ERROR } cdsr_log_level_t;

void cdsr_log_init(const char *name, cdsr_log_level_t level);
void cdsr_log_set_level(cdsr_log_level_t level);
/* "debug", "info", "warn", "error" -> level; -1 when unknown. */
int cdsr_log_level_parse(const char *s);
void cdsr_log(cdsr_log_level_t level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#define CDSR_DEBUG(...) cdsr_log(CDSR_LOG_DEBUG, __VA_ARGS__)
#define CDSR_INFO(...) cdsr_log(CDSR_LOG_INFO, __VA_ARGS__)
#define CDSR_WARN(...) cdsr_log(CDSR_LOG_WARN, __VA_ARGS__)
#define CDSR_ERROR(...) cdsr_log(CDSR_LOG_ERROR, __VA_ARGS__)

#endif
