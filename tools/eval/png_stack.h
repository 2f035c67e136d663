/* Stacks two PNG files vertically into a third (the two panels of a
 * figure), with a grey rule between them. OpenCV behind a C interface
 * (png_stack.cpp); nothing is allocated for the caller. */
#ifndef CDSR_EVAL_PNG_STACK_H
#define CDSR_EVAL_PNG_STACK_H

#ifdef __cplusplus
extern "C" {
#endif

/* 0, or -1 when an input cannot be read or the output written. */
int cdsr_eval_png_stack(const char *top, const char *bottom, const char *out);

#ifdef __cplusplus
}
#endif

#endif
