/* How a process that runs SME keeps its freed memory.
 *
 * glibc gives the top of the heap back to the system as soon as 128 KB of
 * it is free, and maps every block over its (growing) mmap threshold anew.
 * A match allocates megabytes of scratch and frees it at its end, so the
 * next match faulted every page in again: on the rows16 room pair that was
 * 4 to 5 ms of a 12 ms match, on this machine, and 1,571 brk calls in one
 * cdsr-bench-sme run. A process that matches again and again keeps up to
 * `bytes` free instead; what it keeps is bounded by its own peak.
 *
 * cdsr-sme calls it once its library is loaded (called first, the
 * loading of 1,000 rooms left 130 MB more resident: its growing arrays
 * came from the heap instead of their own mappings), and gives what it
 * keeps back after a second without requests (cdsr_heap_release: the
 * 1,000-room library's 88 MB peak, 59 MB when idle), and the programs
 * that time or evaluate the libraries in one process (cdsr-bench-sme,
 * cdsr-eval, ...) call it first thing, so that they match as the
 * service does. */
#ifndef CDSR_HEAP_H
#define CDSR_HEAP_H

#include <stddef.h>

/* What the SME processes keep: above the largest match's scratch measured
 * (the 100-desk grid: a 22 MB peak, the whole process). */
#define CDSR_HEAP_KEEP_SME ((size_t)32 << 20)

/* Keeps up to bytes of freed heap mapped, and serves blocks up to bytes
 * (at most glibc's 32 MB bound) from the heap rather than fresh mappings,
 * all threads from one arena, so that cdsr_heap_release reaches what the
 * worker threads freed: with an arena each, cdsr-sme with the 1,000-room
 * library held 65.6 MB a second after 119 queries, 46.2 MB with one
 * (cdsr-bench-first, every dataset room asked; its first answers and
 * cdsr-bench-transfer's CPU time alike, 2026-12-25).
 * Returns 0, or -1 when the C library has no such setting (not glibc) or
 * refused it; the process then runs as before. */
int cdsr_heap_keep(size_t bytes);

/* Gives the freed heap kept back to the system (every arena's free pages),
 * for a process that has gone quiet: the next match faults its scratch in
 * again. Returns 1 when memory was released, 0 when none was, -1 when the
 * C library cannot (not glibc). */
int cdsr_heap_release(void);

#endif
