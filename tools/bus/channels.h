/* The channels of the pipeline and the type each carries (README's table),
 * so that tools can decode any message they meet on the bus or in a log. */
#ifndef CDSR_CHANNELS_H
#define CDSR_CHANNELS_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    const char *channel;
    const char *type;
    /* 0 when the bytes are a whole message of the type (lib/wire.h), else -1. */
    int (*decode_check)(const void *data, int size);
    /* Its sim or wall time, or -1 when it does not decode. */
    int64_t (*utime)(const void *data, int size);
} cdsr_channel_t;

extern const cdsr_channel_t cdsr_channels[];
extern const size_t cdsr_nchannels;

/* The entry for a channel name, or NULL. */
const cdsr_channel_t *cdsr_channel_find(const char *channel);

#endif
