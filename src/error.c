/* error.c: the one error path (see dustgas.h). */
#include <stdarg.h>
#include <stdio.h>

#include "dustgas.h"

static _Thread_local char message[2048];

int dg_error_set(int status, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(message, sizeof message, fmt, ap);
  va_end(ap);
  return status; /* a breakpoint here sees every failure */
}

const char *dg_error_message(void) { return message; }
