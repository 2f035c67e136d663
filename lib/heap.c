/* Heap retention for the matching processes (heap.h says why). */
#include "heap.h"

#include <stdlib.h> /* defines __GLIBC__ under glibc */
#ifdef __GLIBC__
#include <malloc.h>
#endif

int cdsr_heap_keep(size_t bytes)
{
#ifdef __GLIBC__
    const size_t mmap_max = (size_t)32 << 20; /* glibc's DEFAULT_MMAP_THRESHOLD_MAX on 64-bit */
    if (bytes > (size_t)0x7fffffff)
        bytes = 0x7fffffff;
    int ok = mallopt(M_TRIM_THRESHOLD, (int)bytes);
    ok &= mallopt(M_MMAP_THRESHOLD, (int)(bytes < mmap_max ? bytes : mmap_max));
    /* One arena: a worker thread's own arena gives its top back only on a
     * free past M_TRIM_THRESHOLD, just raised, and malloc_trim trims only
     * the main arena's top, so the matches' scratch stayed resident there
     * (heap.h). */
    ok &= mallopt(M_ARENA_MAX, 1);
    return ok ? 0 : -1;
#else
    (void)bytes;
    return -1;
#endif
}

int cdsr_heap_release(void)
{
#ifdef __GLIBC__
    return malloc_trim(0);
#else
    return -1;
#endif
}
