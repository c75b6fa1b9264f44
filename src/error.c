/* error.c: the one error path (error.h). */
#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>

#include "error.h"

/* GSL's default handler aborts the program on an error; the library reads GSL's status codes
 * instead. Switched off once, when a program linked with the library starts (before main). */
__attribute__((constructor)) static void gsl_errors_off(void) { gsl_set_error_handler_off(); }

static _Thread_local char message[2048];

int dg_error_set(int status, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(message, sizeof message, fmt, ap);
  va_end(ap);
  return status; /* a breakpoint here sees every failure */
}

const char *dg_error_message(void) { return message; }
