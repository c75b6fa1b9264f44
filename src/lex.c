/* lex.c: the one lexer of dustgas's text inputs (docs/input.md): lines of any length without
 * control bytes, the INI layout of scenes and sweep manifests, and the number grammar. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "lex.h"

int dg_text_line(FILE *f, const char *path, int lineno, char **buf, size_t *cap, int *eof) {
  *eof = 0;
  ssize_t n = getline(buf, cap, f);
  if (n < 0) {
    if (ferror(f)) return dg_error_set(DG_EINPUT, "%s:%d: read error: %s", path, lineno,
                                       strerror(errno));
    *eof = 1;
    return DG_OK;
  }
  if (n > DG_LINE_MAX)
    return dg_error_set(DG_EINPUT, "%s:%d: line longer than %d characters", path, lineno,
                        DG_LINE_MAX);
  if (n && (*buf)[n - 1] == '\n') (*buf)[--n] = 0;
  if (n && (*buf)[n - 1] == '\r') (*buf)[--n] = 0;
  for (ssize_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)(*buf)[i];
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return dg_error_set(DG_EINPUT, "%s:%d: column %zd: control byte 0x%02x (%s)", path,
                          lineno, i + 1, c, c ? "not text" : "NUL");
  }
  return DG_OK;
}

static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = 0;
  return s;
}

FILE *dg_text_open(const char *path, const char *what) {
  FILE *f = fopen(path, "r");
  if (!f) {
    dg_error_set(DG_EINPUT, "%s: cannot open %s: %s", path, what, strerror(errno));
    return NULL;
  }
  struct stat sb;
  if (fstat(fileno(f), &sb) || S_ISDIR(sb.st_mode)) {
    fclose(f);
    dg_error_set(DG_EINPUT, "%s: is a directory, not a %s", path, what);
    return NULL;
  }
  return f;
}

int dg_ini_parse(const char *path, const char *what, dg_ini_handler fn, void *user) {
  FILE *f = dg_text_open(path, what);
  if (!f) return DG_EINPUT;
  char *buf = NULL, section[64] = "";
  size_t cap = 0;
  int st = DG_OK, eof = 0;
  for (int line = 1; !st; line++) {
    if ((st = dg_text_line(f, path, line, &buf, &cap, &eof)) || eof) break;
    char *t = buf;
    if (line == 1 && !strncmp(t, "\xef\xbb\xbf", 3)) t += 3; /* a UTF-8 byte-order mark */
    /* comments: from a ';' or '#' at the start of the line or after a blank */
    for (char *p = t; *p; p++)
      if ((*p == ';' || *p == '#') && (p == t || isspace((unsigned char)p[-1]))) {
        *p = 0;
        break;
      }
    t = trim(t);
    if (!*t) continue;
    if (*t == '[') {
      char *close = strchr(t, ']');
      if (!close || close[1] || close == t + 1 || close - t - 1 >= (long)sizeof section) {
        st = dg_error_set(DG_EINPUT, "%s:%d: malformed section header", path, line);
        break;
      }
      *close = 0;
      snprintf(section, sizeof section, "%s", trim(t + 1));
      st = fn(user, section, NULL, NULL, line);
      continue;
    }
    char *eq = strchr(t, '=');
    if (!eq || eq == t) {
      st = dg_error_set(DG_EINPUT, "%s:%d: malformed line (expected [section] or key = value)",
                        path, line);
      break;
    }
    *eq = 0;
    char *name = trim(t), *value = trim(eq + 1);
    if (!*section) {
      st = dg_error_set(DG_EINPUT, "%s:%d: %s: key outside any section", path, line, name);
      break;
    }
    st = fn(user, section, name, value, line);
  }
  free(buf);
  fclose(f);
  return st;
}

int dg_number_parse(const char *text, double *v, char *why, size_t nwhy) {
  const char *p = text;
  while (*p == ' ' || *p == '\t') p++;
  const char *start = p;
  if (*p == '+' || *p == '-') p++;
  int digits = 0, nonzero = 0;
  for (; isdigit((unsigned char)*p); p++) digits++, nonzero |= *p != '0';
  if (*p == '.')
    for (p++; isdigit((unsigned char)*p); p++) digits++, nonzero |= *p != '0';
  if (digits && (*p == 'e' || *p == 'E')) {
    const char *q = p + 1;
    if (*q == '+' || *q == '-') q++;
    if (isdigit((unsigned char)*q)) {
      while (isdigit((unsigned char)*q)) q++;
      p = q;
    }
  }
  const char *end = p;
  while (*p == ' ' || *p == '\t') p++;
  if (!digits || *p) {
    snprintf(why, nwhy, "'%s' is not a decimal number (digits, '.', exponent e)", text);
    return -1;
  }
  errno = 0;
  char *e;
  *v = strtod(start, &e);
  if (e != end) { /* cannot happen for the grammar above; refuse rather than guess */
    snprintf(why, nwhy, "'%s' is not a decimal number", text);
    return -1;
  }
  if (isinf(*v)) {
    snprintf(why, nwhy, "'%s' overflows a double (|x| > %.3g)", text, DBL_MAX);
    return -1;
  }
  if (*v == 0 && nonzero) {
    snprintf(why, nwhy, "'%s' underflows to zero (|x| < %.3g)", text, DBL_TRUE_MIN);
    return -1;
  }
  return 0;
}
