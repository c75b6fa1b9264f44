/* lex.h: text inputs: files, lines, the INI layout and the number grammar (lex.c;
 * docs/input.md). Part of the library whose umbrella is dustgas.h. */
#ifndef DG_LEX_H
#define DG_LEX_H
#include <stddef.h>
#include <stdio.h>
#include "error.h"

#define DG_LINE_MAX 1048576  /* characters in a line of a scene, manifest or list file */
/* Open a file for reading (a directory is refused); NULL with the
 * message "path: ..." set. `what` names the file's role in messages ("scene"). */
FILE *dg_text_open(const char *path, const char *what);
/* Read line `lineno` of any length up to DG_LINE_MAX into *buf (malloc'd, grown as needed,
 * free it after), without its newline or a CR before it. *eof = 1 at the end of the file.
 * DG_EINPUT "path:line: ..." for an over-long line or a control byte (NUL included). */
int dg_text_line(FILE *f, const char *path, int lineno, char **buf, size_t *cap, int *eof);
/* The INI layout shared by scenes and manifests: [section] headers, key = value lines,
 * comments from ';' or '#' at the start of a line or after a blank, a UTF-8 BOM allowed.
 * Calls fn for each section header (name and value NULL) and each key (name and value
 * trimmed); stops at fn's first nonzero status, which
 * it returns. Layout errors are DG_EINPUT "path:line: reason". */
typedef int (*dg_ini_handler)(void *user, const char *section, char *name, char *value,
                              int line);
int dg_ini_parse(const char *path, const char *what, dg_ini_handler fn, void *user);
/* The number grammar: optional sign, decimal digits with an optional fraction and exponent,
 * blanks around; no hex, inf or nan. A value beyond a double's range or one that underflows to
 * zero is refused (subnormals are kept). 0, or -1 with the reason in why. */
int dg_number_parse(const char *text, double *v, char *why, size_t nwhy);
#endif
