/* error.h: the status codes and the one error path (error.c). Part of the library whose
 * umbrella is dustgas.h. */
#ifndef DG_ERROR_H
#define DG_ERROR_H

enum { DG_OK = 0, DG_EFAIL = 1, DG_EINPUT = 2 };

/* Record a printf-style message for the current failure and return `status`, so that a
 * caller writes `return dg_error_set(DG_EINPUT, "%s:%d: %s: %s", ...)`. The message is kept in
 * a thread-local buffer until the next call. */
int dg_error_set(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
const char *dg_error_message(void);
#endif
