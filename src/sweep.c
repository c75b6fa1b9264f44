/* sweep.c: manifests (parse, validate, expand into an immutable job table) and collection
 * of the per-point outputs into one table (sweep.h). */
#include "sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine.h"

/* ---- small helpers ---------------------------------------------------------------------- */
static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = 0;
  return s;
}

static int parse_double(const char *t, double *v) {
  char why[8];
  return dg_number_parse(t, v, why, sizeof why) == 0;
}

static unsigned long long fnv(unsigned long long h, const char *s) {
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ULL;
  return (h ^ 0xff) * 1099511628211ULL; /* separator, so "ab"+"c" != "a"+"bc" */
}
#define FNV0 14695981039346656037ULL

static char *xstrdup(const char *s) {
  char *d = malloc(strlen(s) + 1);
  if (d) strcpy(d, s);
  return d;
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Append a value; the array doubles when full (its size is the power of two >= n). */
static int push_value(struct dg_sweep_key *k, const char *v) {
  if (!(k->n & (k->n - 1))) { /* n = 0, 1, 2, 4, ...: full at a power of two */
    char **nv = realloc(k->value, (size_t)(k->n ? 2 * k->n : 1) * sizeof *nv);
    if (!nv) return -1;
    k->value = nv;
  }
  if (!(k->value[k->n] = xstrdup(v))) return -1;
  k->n++;
  return 0;
}

/* Parse one manifest value: a list or a single value into k->value[], a range as its ends and
 * count (expand_range). On error, write the reason to why. */
static int parse_values(struct dg_sweep_key *k, char *text, char *why, size_t nwhy) {
  text = trim(text);
  if (!*text) return snprintf(why, nwhy, "empty value"), -1;
  size_t len = strlen(text);
  if (text[0] == '"') { /* "a, b:c": one value, taken literally */
    if (len < 3 || text[len - 1] != '"')
      return snprintf(why, nwhy, "unterminated or empty quoted value"), -1;
    text[len - 1] = 0;
    if (push_value(k, text + 1)) return snprintf(why, nwhy, "out of memory"), -1;
  } else if (strchr(text, ',')) {
    /* strtok_r skips empty fields, so count commas first to catch "1,,2" and "1," */
    int commas = 0;
    for (char *p = text; *p; p++) commas += *p == ',';
    char *save = NULL;
    for (char *p = text;; p = NULL) {
      char *tok = strtok_r(p, ",", &save);
      if (!tok) break;
      tok = trim(tok);
      if (!*tok) return snprintf(why, nwhy, "empty element in the list"), -1;
      if (strchr(tok, ':')) return snprintf(why, nwhy, "a list element cannot be a range"), -1;
      if (push_value(k, tok)) return snprintf(why, nwhy, "out of memory"), -1;
    }
    if (commas + 1 != k->n) return snprintf(why, nwhy, "empty element in the list"), -1;
  } else if (strchr(text, ':')) {
    /* FROM:TO:COUNT or FROM..TO:COUNT: the separator comes before the last ':', and the TO
     * part holds no other separator */
    char *colon = strrchr(text, ':'), *dots = strstr(text, "..");
    int logr = dots != NULL;
    char *sep = logr ? dots : strchr(text, ':');
    char *bs = sep + (logr ? 2 : 1);
    if (sep >= colon || memchr(bs, ':', (size_t)(colon - bs)) || strstr(bs, ".."))
      return snprintf(why, nwhy, "'%s' is not a range FROM:TO:COUNT or FROM..TO:COUNT", text),
             -1;
    char *orig = xstrdup(text);
    if (!orig) return snprintf(why, nwhy, "out of memory"), -1;
    *sep = 0, *colon = 0;
    char *a = text, *b = bs, *c = colon + 1;
    double lo, hi, cnt;
    int e = 0;
    if (!parse_double(a, &lo) || !parse_double(b, &hi) || !parse_double(c, &cnt))
      e = snprintf(why, nwhy, "'%s' is not a range FROM:TO:COUNT or FROM..TO:COUNT with "
                   "decimal numbers", orig);
    else if (cnt != floor(cnt) || cnt < 0)
      e = snprintf(why, nwhy, "range count '%s' is not a whole number of points", trim(c));
    else if (cnt > DG_SWEEP_POINTS_MAX)
      e = snprintf(why, nwhy, "range count %s is more than %ld points (the limit of a "
                   "manifest)", trim(c), DG_SWEEP_POINTS_MAX);
    else if (cnt == 0) e = snprintf(why, nwhy, "range '%s' has zero points", orig);
    else if (logr && (lo <= 0 || hi <= 0))
      e = snprintf(why, nwhy, "logarithmic range '%s' needs positive ends", orig);
    else if (cnt == 1 && lo != hi)
      e = snprintf(why, nwhy, "range '%s' of one point needs FROM = TO", orig);
    free(orig);
    if (e) return -1;
    /* expanded by expand_range once the manifest's point count is known */
    k->n = (int)cnt, k->lo = lo, k->hi = hi, k->range = logr ? 2 : 1;
  } else if (push_value(k, text)) {
    return snprintf(why, nwhy, "out of memory"), -1;
  }
  return k->n == 0 ? snprintf(why, nwhy, "no values"), -1 : 0;
}

/* The values of a range, written with %.12g (its ends exactly as parsed). */
static int expand_range(struct dg_sweep_key *k) {
  long cnt = k->n;
  if (!(k->value = calloc((size_t)cnt, sizeof *k->value))) return -1;
  double lo = k->lo, hi = k->hi;
  for (long i = 0; i < cnt; i++) {
    double t = cnt > 1 ? (double)i / (double)(cnt - 1) : 0, v;
    if (i == 0) v = lo;
    else if (i == cnt - 1) v = hi;
    else v = k->range == 2 ? exp(log(lo) + (log(hi) - log(lo)) * t) : lo + (hi - lo) * t;
    char buf[64];
    snprintf(buf, sizeof buf, "%.12g", v);
    if (!(k->value[i] = xstrdup(buf))) return -1;
  }
  return 0;
}

/* ---- values twice ----------------------------------------------------------------------- */
/* A value compared as what it means: numbers by value (100 = 1e2 = 100.0), numbers before
 * words, words by spelling. */
struct value_of { const char *text; double v; int number; };

static int cmp_value(const struct value_of *a, const struct value_of *b) {
  if (a->number && b->number) return (a->v > b->v) - (a->v < b->v);
  if (a->number != b->number) return b->number - a->number;
  return strcmp(a->text, b->text);
}

/* qsort of the value indices of one key, or of the tuples of the zipped keys */
static _Thread_local struct { const struct dg_manifest *m; struct value_of **val; } order;

static int cmp_index(const void *pa, const void *pb) {
  long a = *(const long *)pa, b = *(const long *)pb;
  for (int i = 0; i < order.m->nkeys; i++) {
    if (!order.val[i]) continue; /* not a key being compared */
    int c = cmp_value(&order.val[i][a], &order.val[i][b]);
    if (c) return c;
  }
  return (a > b) - (a < b); /* equal values: in manifest order, so the second is named */
}

/* Two values of a key that mean the same (or, for the zipped keys, two tuples that do) would
 * be two runs of one point: refused, naming the key's line (the zip line for tuples), found
 * by sorting (n log n). */
static int check_twice(const struct dg_manifest *m) {
  int st = DG_OK;
  struct value_of **val = calloc((size_t)m->nkeys, sizeof *val);
  long *idx = NULL;
  if (!val) return dg_error_set(DG_EFAIL, "out of memory");
  char why[8];
  /* every product key alone (ix = its index), then the zipped keys together (ix = nkeys) */
  for (int ix = 0; ix < m->nkeys + 1 && !st; ix++) {
    int group = ix == m->nkeys;
    if (group ? m->zip_leader < 0 : m->keys[ix].zip || m->keys[ix].n < 2) continue;
    long n = m->keys[group ? m->zip_leader : ix].n;
    for (int i = 0; i < m->nkeys && !st; i++) {
      free(val[i]), val[i] = NULL;
      if (group ? !m->keys[i].zip : i != ix) continue;
      if (!(val[i] = malloc((size_t)n * sizeof **val))) { st = DG_EFAIL; break; }
      for (long j = 0; j < n; j++) {
        val[i][j].text = m->keys[i].value[j];
        val[i][j].number = dg_number_parse(val[i][j].text, &val[i][j].v, why, sizeof why) == 0;
      }
    }
    free(idx);
    if (st || !(idx = malloc((size_t)n * sizeof *idx))) {
      st = dg_error_set(DG_EFAIL, "out of memory");
      break;
    }
    for (long j = 0; j < n; j++) idx[j] = j;
    order.m = m, order.val = val;
    qsort(idx, (size_t)n, sizeof *idx, cmp_index);
    for (long j = 1; j < n && !st; j++) {
      long a = idx[j - 1], b = idx[j];
      int same = 1;
      for (int i = 0; i < m->nkeys && same; i++)
        if (val[i]) same = !cmp_value(&val[i][a], &val[i][b]);
      if (!same) continue;
      const struct dg_sweep_key *k = &m->keys[group ? m->zip_leader : ix];
      if (group)
        st = dg_error_set(DG_EINPUT, "%s:%d: sweep.zip: values %ld and %ld of the zipped keys "
                          "are the same point (%s = %.100s, ...)", m->path, m->zip_line, a + 1,
                          b + 1, k->key, k->value[a]);
      else if (strcmp(k->value[a], k->value[b]))
        st = dg_error_set(DG_EINPUT, "%s:%d: %s: value '%.100s' appears twice (as '%.100s')",
                          m->path, k->line, k->key, k->value[a], k->value[b]);
      else
        st = dg_error_set(DG_EINPUT, "%s:%d: %s: value '%.200s' appears twice", m->path,
                          k->line, k->key, k->value[a]);
    }
  }
  for (int i = 0; i < m->nkeys; i++) free(val[i]);
  free(val);
  free(idx);
  return st;
}

/* ---- loading ---------------------------------------------------------------------------- */
void dg_manifest_free(struct dg_manifest *m) {
  for (int i = 0; i < m->nkeys; i++) {
    for (int j = 0; m->keys[i].value && j < m->keys[i].n; j++) free(m->keys[i].value[j]);
    free(m->keys[i].value);
  }
  free(m->keys);
  m->keys = NULL;
  m->nkeys = 0;
}

struct loader {
  struct dg_manifest *m;
  int seen[4], sweep_line;
  char *zip; /* the value of [sweep] zip (resolved once every key is read), line seen[3] */
};

static int sweep_key(struct loader *l, const char *name, char *value, int line) {
  struct dg_manifest *m = l->m;
  int *seen = l->seen;
  value = trim(value);
  static const char *const names[] = {"engine", "batch", "row", "zip", NULL};
  int i;
  for (i = 0; names[i] && strcmp(names[i], name); i++) {}
  if (!names[i])
    return dg_error_set(DG_EINPUT, "%s:%d: sweep.%s: unknown key (known: engine, batch, "
                        "row, zip)", m->path, line, name);
  if (seen[i])
    return dg_error_set(DG_EINPUT, "%s:%d: sweep.%s: given twice (first at line %d)", m->path,
                        line, name, seen[i]);
  seen[i] = line;
  if (i == 0) {
    if (!dg_engine_find(value))
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.engine: '%s' is not one of: %s", m->path,
                          line, value, dg_engine_names(" "));
    snprintf(m->engine, sizeof m->engine, "%s", value);
  } else if (i == 1) {
    double v;
    if (!parse_double(value, &v) || v != floor(v) || v < 1 || v > 1e6)
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.batch: '%s' is not a whole number >= 1",
                          m->path, line, value);
    m->batch = (int)v;
  } else if (i == 2) {
    if (strcmp(value, "none") && strcmp(value, "first") && strcmp(value, "last") &&
        strcmp(value, "all"))
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.row: '%s' is not one of: none first last "
                          "all", m->path, line, value);
    snprintf(m->row, sizeof m->row, "%s", value);
    m->row_line = line;
  } else if (!(l->zip = xstrdup(value))) {
    return dg_error_set(DG_EFAIL, "out of memory");
  }
  return DG_OK;
}

/* [sweep] zip = a.b, c.d, ...: two or more keys of the manifest, each once, with the same
 * number of values; they vary together. */
static int resolve_zip(struct dg_manifest *m, char *text, int line) {
  int nz = 0, n = 0, first = -1, commas = 0;
  for (char *p = text; *p; p++) commas += *p == ',';
  m->zip_line = line;
  char *save = NULL;
  for (char *tok = strtok_r(text, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    tok = trim(tok);
    int i;
    for (i = 0; i < m->nkeys && strcmp(m->keys[i].key, tok); i++) {}
    if (i == m->nkeys)
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.zip: '%s' is not a key of this manifest",
                          m->path, line, tok);
    if (m->keys[i].zip)
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.zip: %s named twice", m->path, line, tok);
    if (nz && m->keys[i].n != n)
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.zip: %s has %d values, %s has %d: keys "
                          "that vary together need the same number", m->path, line, tok,
                          m->keys[i].n, m->keys[first].key, n);
    if (!nz++) n = m->keys[i].n, first = i;
    m->keys[i].zip = 1;
  }
  if (nz < 2 || commas + 1 != nz)
    return dg_error_set(DG_EINPUT, "%s:%d: sweep.zip: name two or more keys, separated by "
                        "commas%s", m->path, line, nz >= 2 ? " (an empty element)" : "");
  for (m->zip_leader = 0; !m->keys[m->zip_leader].zip; m->zip_leader++) {}
  return DG_OK;
}

/* Is key i a factor of the product: not a zipped key behind the first of them? */
static int product_key(const struct dg_manifest *m, int i) {
  return !m->keys[i].zip || i == m->zip_leader;
}

static int on_line(void *user, const char *section, char *name, char *value, int line) {
  struct loader *l = user;
  struct dg_manifest *m = l->m;
  if (!strcmp(section, "sweep")) {
    if (!l->sweep_line) l->sweep_line = line;
    if (!name) return DG_OK;
    return sweep_key(l, name, value, line);
  }
  if (!name) return DG_OK;
  char key[DG_SWEEP_KEY_MAX];
  if (snprintf(key, sizeof key, "%s.%s", section, name) >= (int)sizeof key)
    return dg_error_set(DG_EINPUT, "%s:%d: %s.%s: name too long", m->path, line, section, name);
  for (int i = 0; i < m->nkeys; i++)
    if (!strcmp(m->keys[i].key, key))
      return dg_error_set(DG_EINPUT, "%s:%d: %s: given twice (first at line %d)", m->path, line,
                          key, m->keys[i].line);
  if (m->nkeys >= DG_SWEEP_KEYS_MAX)
    return dg_error_set(DG_EINPUT, "%s:%d: %s: more than %d keys", m->path, line, key,
                        DG_SWEEP_KEYS_MAX);
  struct dg_sweep_key *nk = realloc(m->keys, (size_t)(m->nkeys + 1) * sizeof *nk);
  if (!nk) return dg_error_set(DG_EFAIL, "out of memory");
  m->keys = nk;
  struct dg_sweep_key *k = &m->keys[m->nkeys++];
  memset(k, 0, sizeof *k);
  snprintf(k->key, sizeof k->key, "%s", key);
  k->line = line;
  char why[512];
  if (parse_values(k, value, why, sizeof why))
    return dg_error_set(DG_EINPUT, "%s:%d: %s: %s", m->path, line, key, why);
  return DG_OK;
}

int dg_manifest_load(struct dg_manifest *m, const char *path) {
  memset(m, 0, sizeof *m);
  m->batch = 64;
  m->zip_leader = -1;
  strcpy(m->row, "none");
  if (strlen(path) >= sizeof m->path)
    return dg_error_set(DG_EINPUT, "%.64s...: manifest path too long", path);
  strcpy(m->path, path);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  if (strlen(base) >= sizeof m->name)
    return dg_error_set(DG_EINPUT, "%s: manifest file name too long", path);
  memcpy(m->name, base, strlen(base) + 1);
  char *dot = strrchr(m->name, '.');
  if (dot && !strcmp(dot, ".ini")) *dot = 0;
  for (char *p = m->name; *p; p++)
    if ((!isalnum((unsigned char)*p) && *p != '-' && *p != '_' && *p != '.') ||
        m->name[0] == '.')
      return dg_error_set(DG_EINPUT, "%s: the manifest name '%s' may hold only letters, "
                          "digits, '-', '_' and '.' (not first)", path, m->name);

  struct loader l = {.m = m};
  int st = dg_ini_parse(path, "manifest", on_line, &l);
  if (!st && !m->engine[0])
    st = dg_error_set(DG_EINPUT, "%s:%d: sweep.engine: required key missing (one of: %s)",
                      path, l.sweep_line ? l.sweep_line : 1, dg_engine_names(" "));
  if (!st && m->nkeys == 0)
    st = dg_error_set(DG_EINPUT, "%s: no scene keys: nothing to sweep", path);
  if (!st && l.zip) st = resolve_zip(m, l.zip, l.seen[3]);
  free(l.zip);
  if (st) {
    dg_manifest_free(m);
    return st;
  }
  m->npoints = 1;
  for (int i = 0; i < m->nkeys; i++) {
    if (!product_key(m, i)) continue;
    if (m->npoints > DG_SWEEP_POINTS_MAX / m->keys[i].n) {
      st = dg_error_set(DG_EINPUT, "%s:%d: %s: %ld values make more than %ld points in all "
                        "(the limit)", path, m->keys[i].line, m->keys[i].key,
                        (long)m->keys[i].n, DG_SWEEP_POINTS_MAX);
      dg_manifest_free(m);
      return st;
    }
    m->npoints *= m->keys[i].n;
  }
  /* the counts are within the limit: now the ranges are expanded */
  for (int i = 0; i < m->nkeys && !st; i++)
    if (m->keys[i].range && expand_range(&m->keys[i])) st = dg_error_set(DG_EFAIL, "out of memory");
  if (!st) st = check_twice(m);
  if (st) {
    dg_manifest_free(m);
    return st;
  }
  unsigned long long h = fnv(FNV0, m->engine);
  char b[32];
  snprintf(b, sizeof b, "%d", m->batch);
  h = fnv(h, b);
  h = fnv(h, m->row);
  if (m->zip_leader >= 0) { /* only then: the hashes of manifests without zip stay */
    h = fnv(h, "zip");
    for (int i = 0; i < m->nkeys; i++)
      if (m->keys[i].zip) h = fnv(h, m->keys[i].key);
  }
  for (int i = 0; i < m->nkeys; i++) {
    h = fnv(h, m->keys[i].key);
    for (int j = 0; j < m->keys[i].n; j++) h = fnv(h, m->keys[i].value[j]);
  }
  m->hash = h;
  return DG_OK;
}

/* ---- points ----------------------------------------------------------------------------- */
void dg_manifest_choice(const struct dg_manifest *m, long index, int *choice) {
  for (int i = m->nkeys - 1; i >= 0; i--) {
    if (!product_key(m, i)) continue;
    choice[i] = (int)(index % m->keys[i].n);
    index /= m->keys[i].n;
  }
  for (int i = 0; i < m->nkeys; i++)
    if (!product_key(m, i)) choice[i] = choice[m->zip_leader];
}

void dg_manifest_run_id(const struct dg_manifest *m, long index, char id[17]) {
  int *choice = malloc((size_t)m->nkeys * sizeof *choice);
  char **kv = malloc((size_t)m->nkeys * sizeof *kv);
  unsigned long long h = fnv(FNV0, m->engine);
  if (!choice || !kv) { free(choice); free(kv); snprintf(id, 17, "%016llx", 0ULL); return; }
  dg_manifest_choice(m, index, choice);
  for (int i = 0; i < m->nkeys; i++) {
    const char *v = m->keys[i].value[choice[i]];
    kv[i] = malloc(strlen(m->keys[i].key) + strlen(v) + 2);
    if (kv[i]) sprintf(kv[i], "%s=%s", m->keys[i].key, v);
    else kv[i] = xstrdup("");
  }
  qsort(kv, (size_t)m->nkeys, sizeof *kv, cmp_str);
  for (int i = 0; i < m->nkeys; i++) {
    h = fnv(h, kv[i] ? kv[i] : "");
    free(kv[i]);
  }
  free(kv);
  free(choice);
  snprintf(id, 17, "%016llx", h);
}

int dg_sweep_engine_require(const char *engine, const struct dg_scene *s) {
  const struct dg_engine *e = dg_engine_find(engine);
  return e ? e->require(s) : dg_error_set(DG_EINPUT, "unknown engine '%s'", engine);
}

/* A scene error names the key it is about (dg_scene_failed_key); say where that key is in
 * the manifest, or the manifest only when the key is not in it. */
static int blame(const struct dg_manifest *m, const char *what) {
  const char *reason, *key = dg_scene_failed_key(&reason);
  char copy[2048];
  if (!key) {
    snprintf(copy, sizeof copy, "%s", dg_error_message());
    return dg_error_set(DG_EINPUT, "%s: %s%s", m->path, copy, what);
  }
  snprintf(copy, sizeof copy, "%s", reason);
  for (int i = 0; i < m->nkeys; i++)
    if (!strcmp(m->keys[i].key, key))
      return dg_error_set(DG_EINPUT, "%s:%d: %s: %s%s", m->path, m->keys[i].line, key, copy,
                          what);
  return dg_error_set(DG_EINPUT, "%s: %s: %s%s", m->path, key, copy, what);
}

/* "key=value" of key i at value j, into buf (DG_SWEEP_KEY_MAX + 1100 bytes) */
#define OVERRIDE_MAX (DG_SWEEP_KEY_MAX + 1100)
static void override(char *buf, const struct dg_manifest *m, int i, int j) {
  snprintf(buf, OVERRIDE_MAX, "%s=%s", m->keys[i].key, m->keys[i].value[j]);
}

int dg_manifest_validate(const struct dg_manifest *m) {
  struct dg_scene *s = malloc(sizeof *s);
  char **ov = calloc((size_t)m->nkeys, sizeof *ov);
  int *choice = malloc((size_t)m->nkeys * sizeof *choice);
  int *swept = malloc((size_t)m->nkeys * sizeof *swept), nsw = 0;
  int st = DG_OK;
  if (!s || !ov || !choice || !swept) { st = dg_error_set(DG_EFAIL, "out of memory"); goto done; }
  for (int i = 0; i < m->nkeys; i++) {
    if (!(ov[i] = malloc(OVERRIDE_MAX))) { st = dg_error_set(DG_EFAIL, "out of memory"); goto done; }
    if (m->keys[i].n > 1) swept[nsw++] = i;
  }
  if (!strcmp(m->row, "all") && !dg_engine_find(m->engine)->row_all) {
    st = dg_error_set(DG_EINPUT, "%s:%d: sweep.row: all: the %s engine's table has columns "
                      "named as its scalars, which one collected table cannot hold both of "
                      "(row = none, first or last can)", m->path, m->row_line, m->engine);
    goto done;
  }
  /* the base scene, every key at its first value, parsed once; then each value of each key
   * with the others at their first value, so that an error in a single value names the line
   * it is on */
  for (int i = 0; i < m->nkeys; i++) override(ov[i], m, i, 0);
  if (dg_scene_load(s, "/dev/null", m->nkeys, ov)) st = blame(m, "");
  for (int a = 0; a < nsw && !st; a++) {
    int i = swept[a];
    for (int j = 1; j <= m->keys[i].n && !st; j++) { /* j = n: back to the first value */
      override(ov[0], m, i, j % m->keys[i].n);
      if (dg_scene_vary(s, 1, ov)) st = blame(m, "");
    }
  }
  /* then every point: rules that involve several keys, and the keys the engine needs */
  for (long p = 0; p < m->npoints && !st; p++) {
    dg_manifest_choice(m, p, choice);
    for (int a = 0; a < nsw; a++) override(ov[a], m, swept[a], choice[swept[a]]);
    char what[64];
    snprintf(what, sizeof what, " (at point %ld)", p);
    if (dg_scene_vary(s, nsw, ov)) st = blame(m, what);
    else if (dg_sweep_engine_require(m->engine, s)) st = blame(m, " (engine needs it)");
  }
done:
  if (ov)
    for (int i = 0; i < m->nkeys; i++) free(ov[i]);
  free(ov);
  free(choice);
  free(swept);
  free(s);
  return st;
}

/* ---- expansion -------------------------------------------------------------------------- */
static int mkdir_p(const char *dir) {
  char tmp[DG_PATH_MAX + 64];
  if (strlen(dir) >= sizeof tmp) return errno = ENAMETOOLONG, -1;
  memcpy(tmp, dir, strlen(dir) + 1);
  for (char *p = tmp + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      if (mkdir(tmp, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(tmp, 0777) && errno != EEXIST ? -1 : 0;
}

/* The manifest hash recorded in an existing jobs.tsv, or "" */
static void jobs_hash(const char *path, char hash[17]) {
  hash[0] = 0;
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[512];
  while (fgets(line, sizeof line, f) && line[0] == '#')
    if (sscanf(line, "# manifest_hash = %16s", hash) == 1) break;
  fclose(f);
}

/* A scene resolves mixture.list relative to the scene file; base.ini lives in the work
 * folder, so a relative list path of the manifest is made absolute from the manifest's
 * folder. (The run id keeps the value as written.) */
static const char *resolved(const struct dg_manifest *m, const char *key, const char *v,
                            char *buf, size_t n) {
  if (strcmp(key, "mixture.list") || v[0] == '/' || !v[0]) return v;
  char mdir[DG_PATH_MAX];
  snprintf(mdir, sizeof mdir, "%s", m->path);
  char *slash = strrchr(mdir, '/');
  if (slash) *slash = 0;
  else strcpy(mdir, ".");
  char *abs = realpath(mdir, NULL);
  if (!abs) return v;
  snprintf(buf, n, "%s/%s", abs, v);
  free(abs);
  return buf;
}

int dg_sweep_expand(const struct dg_manifest *m, const char *dir) {
  char rbuf[2 * DG_PATH_MAX];
  char path[DG_PATH_MAX + 64], hash[17], have[17];
  snprintf(hash, sizeof hash, "%016llx", m->hash);
  snprintf(path, sizeof path, "%s/points", dir);
  if (mkdir_p(path))
    return dg_error_set(DG_EFAIL, "%s: cannot create: %s", path, strerror(errno));

  struct dg_atomic a;
  snprintf(path, sizeof path, "%s/base.ini", dir);
  if (dg_atomic_open(&a, path)) return DG_EFAIL;
  fprintf(a.f, "; written by dustgas sweep from %s: the keys with one value\n", m->path);
  const char *last = "";
  size_t lastlen = 0;
  for (int i = 0; i < m->nkeys; i++) {
    if (m->keys[i].n != 1) continue;
    const char *k = m->keys[i].key, *d = strchr(k, '.');
    if (strlen(last) == 0 || lastlen != (size_t)(d - k) || strncmp(last, k, lastlen)) {
      fprintf(a.f, "[%.*s]\n", (int)(d - k), k);
      last = k;
      lastlen = (size_t)(d - k);
    }
    fprintf(a.f, "%s = %s\n", d + 1, resolved(m, k, m->keys[i].value[0], rbuf, sizeof rbuf));
  }
  if (dg_atomic_commit(&a)) return DG_EFAIL;

  snprintf(path, sizeof path, "%s/jobs.tsv", dir);
  jobs_hash(path, have);
  if (!strcmp(have, hash)) return DG_OK; /* the job table is immutable */
  if (have[0])
    fprintf(stderr, "dustgas sweep: %s changed: new job table %s (finished points with the "
            "same run id are kept)\n", m->path, path);
  if (dg_atomic_open(&a, path)) return DG_EFAIL;
  FILE *f = a.f;
  long nbatch = (m->npoints + m->batch - 1) / m->batch;
  dg_tsv_scalar_str(f, "program", "dustgas");
  dg_tsv_scalar_str(f, "version", dg_version);
  dg_tsv_scalar_str(f, "manifest", m->path);
  dg_tsv_scalar_str(f, "manifest_hash", hash);
  dg_tsv_scalar_str(f, "name", m->name);
  dg_tsv_scalar_str(f, "engine", m->engine);
  dg_tsv_scalar_str(f, "row", m->row);
  fprintf(f, "# points = %ld\n# batches = %ld\n# batch_size = %d\n", m->npoints, nbatch,
          m->batch);
  fprintf(f, "run_id\tindex\tbatch");
  for (int i = 0; i < m->nkeys; i++)
    if (m->keys[i].n > 1) fprintf(f, "\t%s", m->keys[i].key);
  fprintf(f, "\n");
  int *choice = malloc((size_t)m->nkeys * sizeof *choice);
  char (*ids)[17] = malloc((size_t)m->npoints * sizeof *ids);
  if (!choice || !ids) {
    free(choice), free(ids);
    dg_atomic_abort(&a);
    return dg_error_set(DG_EFAIL, "out of memory");
  }
  for (long p = 0; p < m->npoints; p++) {
    dg_manifest_choice(m, p, choice);
    dg_manifest_run_id(m, p, ids[p]);
    fprintf(f, "%s\t%ld\t%ld", ids[p], p, p / m->batch);
    for (int i = 0; i < m->nkeys; i++)
      if (m->keys[i].n > 1)
        fprintf(f, "\t%s", resolved(m, m->keys[i].key, m->keys[i].value[choice[i]], rbuf, sizeof rbuf));
    fprintf(f, "\n");
  }
  free(choice);
  /* distinct points have distinct ids unless the 64-bit hash collides: check */
  qsort(ids, (size_t)m->npoints, sizeof *ids, (int (*)(const void *, const void *))strcmp);
  for (long p = 1; p < m->npoints; p++)
    if (!strcmp(ids[p], ids[p - 1])) {
      dg_error_set(DG_EFAIL, "%s: two points share run id %s", m->path, ids[p]);
      free(ids);
      dg_atomic_abort(&a);
      return DG_EFAIL;
    }
  free(ids);
  return dg_atomic_commit(&a) ? DG_EFAIL : DG_OK;
}

/* ---- the job table read back ------------------------------------------------------------ */
void dg_jobs_free(struct dg_jobs *j) {
  for (int a = 0; a < j->naxis; a++) free(j->axis[a]);
  free(j->axis);
  if (j->values)
    for (long i = 0; i < j->n * j->naxis; i++) free(j->values[i]);
  free(j->values);
  free(j->run_id);
  free(j->batch);
  memset(j, 0, sizeof *j);
}

int dg_jobs_read(struct dg_jobs *j, const char *dir) {
  memset(j, 0, sizeof *j);
  char path[DG_PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/jobs.tsv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return dg_error_set(DG_EINPUT, "%s: cannot open: %s (run 'dustgas sweep expand' "
                              "first)", path, strerror(errno));
  static char line[1 << 16];
  long n = -1, cap = 0, row = 0;
  int header = 0, st = DG_OK, lineno = 0;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    line[strcspn(line, "\n")] = 0;
    if (line[0] == '#') {
      sscanf(line, "# points = %ld", &n);
      sscanf(line, "# batches = %d", &j->nbatch);
      sscanf(line, "# name = %127s", j->name);
      sscanf(line, "# engine = %15s", j->engine);
      sscanf(line, "# row = %7s", j->row);
      sscanf(line, "# manifest_hash = %16s", j->hash);
      continue;
    }
    char *save = NULL, *tok;
    if (!header) {
      header = 1;
      int c = 0;
      for (tok = strtok_r(line, "\t", &save); tok; tok = strtok_r(NULL, "\t", &save), c++) {
        if (c < 3) continue;
        char **na = realloc(j->axis, (size_t)(j->naxis + 1) * sizeof *na);
        if (!na) { st = DG_EFAIL; break; }
        j->axis = na;
        j->axis[j->naxis++] = xstrdup(tok);
      }
      if (n < 0) { st = dg_error_set(DG_EFAIL, "%s: no '# points' line", path); break; }
      cap = n;
      j->run_id = malloc((size_t)(cap ? cap : 1) * sizeof *j->run_id);
      j->batch = malloc((size_t)(cap ? cap : 1) * sizeof *j->batch);
      j->values = calloc((size_t)(cap * j->naxis + 1), sizeof *j->values);
      if (!j->run_id || !j->batch || !j->values) { st = dg_error_set(DG_EFAIL, "out of memory"); break; }
      continue;
    }
    if (row >= cap) { st = dg_error_set(DG_EFAIL, "%s:%d: more rows than points", path, lineno); break; }
    int c = 0;
    for (tok = strtok_r(line, "\t", &save); tok; tok = strtok_r(NULL, "\t", &save), c++) {
      if (c == 0) snprintf(j->run_id[row], 17, "%s", tok);
      else if (c == 2) j->batch[row] = atoi(tok);
      else if (c >= 3 && c - 3 < j->naxis) j->values[row * j->naxis + c - 3] = xstrdup(tok);
    }
    if (c != 3 + j->naxis) { st = dg_error_set(DG_EFAIL, "%s:%d: %d columns, expected %d", path, lineno, c, 3 + j->naxis); break; }
    row++;
  }
  fclose(f);
  if (!st && row != n) st = dg_error_set(DG_EFAIL, "%s: %ld rows, expected %ld (truncated job table)", path, row, n);
  j->n = row;
  if (st) dg_jobs_free(j);
  return st;
}

void dg_sweep_point_path(char *buf, size_t n, const char *dir, const char *run_id) {
  snprintf(buf, n, "%s/points/%s.tsv", dir, run_id);
}

int dg_sweep_point_done(const char *path, const char *run_id) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char want[64], tail[64];
  int n = snprintf(want, sizeof want, "# point_done = %s\n", run_id);
  int ok = 0;
  if (fseek(f, -n, SEEK_END) == 0 && fread(tail, 1, (size_t)n, f) == (size_t)n)
    ok = !memcmp(tail, want, (size_t)n);
  fclose(f);
  return ok;
}

/* ---- running a point -------------------------------------------------------------------- */
int dg_sweep_run_point(const struct dg_engine *e, const char *dir, const struct dg_jobs *j,
                       long p) {
  char base[DG_PATH_MAX + 16], final[DG_PATH_MAX + 64];
  snprintf(base, sizeof base, "%s/base.ini", dir);
  dg_sweep_point_path(final, sizeof final, dir, j->run_id[p]);
  char **ov = calloc((size_t)j->naxis + 1, sizeof *ov);
  struct dg_scene *s = malloc(sizeof *s);
  int st = !ov || !s ? dg_error_set(DG_EFAIL, "out of memory") : DG_OK;
  for (int a = 0; !st && a < j->naxis; a++) {
    const char *v = j->values[p * j->naxis + a];
    if (!(ov[a] = malloc(strlen(j->axis[a]) + strlen(v) + 2)))
      st = dg_error_set(DG_EFAIL, "out of memory");
    else sprintf(ov[a], "%s=%s", j->axis[a], v);
  }
  if (st) goto done;
  /* the engine's status and message go into the point file, which is complete or absent */
  struct dg_record rec;
  dg_record_init(&rec, e->name, s);
  int rc = dg_scene_load(s, base, j->naxis, ov);
  if (!rc) rc = e->require(s);
  if (!rc) rc = e->run(s, &rec);
  char msg[512];
  snprintf(msg, sizeof msg, "%s", rc ? dg_error_message() : rec.note);
  /* temporary name and rename, without the fsync of dg_atomic_commit: a point file lost in
   * a crash lacks its trailer and is run again, and thousands of fsyncs would triple the
   * time of a sweep of quick points */
  char tmp[DG_PATH_MAX + 96];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", final, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) st = dg_error_set(DG_EFAIL, "%s: cannot write: %s", tmp, strerror(errno));
  else {
    /* an I/O error shows at the close; an incomplete record fails the point */
    if (rec.nscalar && dg_record_write(f, &rec) && !rc)
      rc = DG_EFAIL, snprintf(msg, sizeof msg, "%s", dg_error_message());
    if (msg[0]) fprintf(f, "# point_message = %s\n", msg);
    fprintf(f, "# point_status = %d\n# point_done = %s\n", rc, j->run_id[p]);
    if (ferror(f) | fclose(f)) st = dg_error_set(DG_EFAIL, "%s: write failed", tmp);
    if (!st && rename(tmp, final)) st = dg_error_set(DG_EFAIL, "%s: %s", final, strerror(errno));
    if (st) remove(tmp);
  }
  dg_record_free(&rec);
  if (msg[0]) fprintf(stderr, "dustgas %s: %s\n", e->name, msg);
done:
  if (ov)
    for (int a = 0; a < j->naxis; a++) free(ov[a]);
  free(ov);
  free(s);
  return st;
}

/* ---- collection ------------------------------------------------------------------------- */
struct point_scalars {
  int n;
  char **name, **value;
  int status;
  /* row = all: the table, split into fields: col[0..ncol), cell[r * ncol + c] for nrow rows,
   * pointing into the copies text[0..nrow] (header first) */
  int ncol;
  long nrow;
  char **col, **cell, **text;
};

static void ps_free(struct point_scalars *p) {
  for (int i = 0; i < p->n; i++) free(p->name[i]), free(p->value[i]);
  free(p->name), free(p->value);
  if (p->text)
    for (long r = 0; r <= p->nrow; r++) free(p->text[r]);
  free(p->text), free(p->col), free(p->cell);
  memset(p, 0, sizeof *p);
}

/* Split s in place at tabs into at most max fields; the number of fields. */
static int split_tabs(char *s, char **field, int max) {
  int n = 0;
  for (char *t = s;; t++) {
    if (n < max) field[n] = t;
    n++;
    if (!(t = strchr(t, '\t'))) break;
    *t = 0;
  }
  return n;
}

/* row = all: copy the header and rows of a point's table into p, split into fields. */
static int ps_add_table(struct point_scalars *p, const struct dg_record_text *t) {
  int nf = 1;
  for (const char *c = t->header; *c; c++) nf += *c == '\t';
  p->text = calloc((size_t)t->nrow + 1, sizeof *p->text);
  p->col = malloc((size_t)nf * sizeof *p->col);
  p->cell = malloc((size_t)(t->nrow * nf + 1) * sizeof *p->cell);
  if (!p->text || !p->col || !p->cell) return -1;
  p->ncol = nf;
  for (long r = 0; r <= t->nrow; r++) {
    if (!(p->text[r] = xstrdup(r ? t->row[r - 1] : t->header))) return -1;
    p->nrow = r; /* ps_free frees text[0..nrow] */
    if (split_tabs(p->text[r], r ? p->cell + (r - 1) * nf : p->col, nf) != nf) return -1;
  }
  return 0;
}

static int ps_add(struct point_scalars *p, const char *name, const char *value) {
  char **nn = realloc(p->name, (size_t)(p->n + 1) * sizeof *nn);
  if (nn) p->name = nn;
  char **nv = realloc(p->value, (size_t)(p->n + 1) * sizeof *nv);
  if (nv) p->value = nv;
  if (!nn || !nv) return -1;
  p->name[p->n] = xstrdup(name);
  p->value[p->n] = xstrdup(value);
  p->n++;
  return 0;
}

/* The columns of one table row as scalars "<prefix><column>". */
static void ps_add_row(struct point_scalars *p, const char *prefix, const char *header,
                       const char *row) {
  char *h0 = xstrdup(header), *r0 = xstrdup(row), *hs = NULL, *rs = NULL;
  char *h = h0 ? strtok_r(h0, "\t", &hs) : NULL, *v = r0 ? strtok_r(r0, "\t", &rs) : NULL;
  for (; h && v; h = strtok_r(NULL, "\t", &hs), v = strtok_r(NULL, "\t", &rs)) {
    char name[256];
    snprintf(name, sizeof name, "%s%s", prefix, h);
    if (ps_add(p, name, v)) break;
  }
  free(h0), free(r0);
}

/* A point file: the engine's record (dg_record_write), then the trailer of
 * dg_sweep_run_point. Its scalars and, with row = first or last, that row of the record's
 * table as first_<col> / last_<col>; the status from the trailer. -1 if it cannot be read. */
static int ps_read(struct point_scalars *p, const char *path, const char *row) {
  memset(p, 0, sizeof *p);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char **line = NULL, *buf = NULL;
  size_t cap = 0;
  long n = 0, ncap = 0;
  ssize_t len;
  int st = 0;
  while ((len = getline(&buf, &cap, f)) >= 0) {
    if (len && buf[len - 1] == '\n') buf[len - 1] = 0;
    if (n == ncap) {
      ncap = ncap ? 2 * ncap : 256;
      char **nl = realloc(line, (size_t)ncap * sizeof *nl);
      if (!nl) { st = -1; break; }
      line = nl;
    }
    if (!(line[n++] = xstrdup(buf))) { st = -1; break; }
  }
  free(buf);
  fclose(f);
  /* the trailer: [point_message,] point_status, point_done */
  long end = n;
  if (!st && end > 0) end--; /* point_done, checked by dg_sweep_point_done */
  if (!st && end > 0 && sscanf(line[end - 1], "# point_status = %d", &p->status) == 1) end--;
  else st = -1;
  if (!st && end > 0 && !strncmp(line[end - 1], "# point_message = ", 18)) end--;
  struct dg_record_text t;
  if (!st && dg_record_parse(line, end, &t) == DG_OK) {
    for (int i = 0; i < t.nscalar && !st; i++) st = ps_add(p, t.name[i], t.value[i]);
    if (!st && t.first && !strcmp(row, "first")) ps_add_row(p, "first_", t.header, t.first);
    if (!st && t.last && !strcmp(row, "last")) ps_add_row(p, "last_", t.header, t.last);
    if (!st && t.header && !strcmp(row, "all")) st = ps_add_table(p, &t);
    dg_record_text_free(&t);
  } else {
    st = -1;
  }
  for (long i = 0; i < n; i++) free(line[i]);
  free(line);
  if (st) ps_free(p);
  return st;
}

/* A column of text values: numbers (nan and inf allowed) become doubles. */
static int all_numeric(long n, char *const *v, double *out) {
  for (long i = 0; i < n; i++) {
    char *end;
    out[i] = strtod(v[i], &end);
    if (end == v[i] || *end) return 0;
  }
  return 1;
}

/* HDF5 table: /columns/<name> one dataset per column (double where every value is a number,
 * else fixed-length text), attributes program, version, name, engine, manifest_hash. Written
 * to path.tmp.PID and renamed. */
static int write_h5(const char *path, const struct dg_jobs *j, long nrow, int ncol,
                    char **names, char **cells /* [r * ncol + c] */) {
  struct dg_h5 *h;
  int st = dg_h5_open_bare(&h, path);
  if (st) return st;
  if (!st) st = dg_h5_attr_string(h, "name", j->name);
  if (!st) st = dg_h5_attr_string(h, "engine", j->engine);
  if (!st) st = dg_h5_attr_string(h, "manifest_hash", j->hash);
  double *d = malloc((size_t)(nrow ? nrow : 1) * sizeof *d);
  char **col = malloc((size_t)(nrow ? nrow : 1) * sizeof *col);
  if (!st && (!d || !col)) st = dg_error_set(DG_EFAIL, "out of memory");
  for (int c = 0; c < ncol && !st; c++) {
    char name[512];
    snprintf(name, sizeof name, "columns/%s", names[c]);
    for (long r = 0; r < nrow; r++) col[r] = cells[r * ncol + c];
    st = all_numeric(nrow, col, d) ? dg_h5_column_double(h, name, nrow, d)
                                   : dg_h5_column_string(h, name, nrow, col);
  }
  free(d);
  free(col);
  int st2 = dg_h5_close(h, st == DG_OK);
  return st ? st : st2;
}

int dg_sweep_collect(const char *dir, const char *tsv, const char *h5) {
  struct dg_jobs j;
  int st = dg_jobs_read(&j, dir);
  if (st) return st;
  struct point_scalars *ps = calloc((size_t)(j.n ? j.n : 1), sizeof *ps);
  if (!ps) { dg_jobs_free(&j); return dg_error_set(DG_EFAIL, "out of memory"); }
  long missing = 0, failed = 0, ref = -1;
  char path[DG_PATH_MAX + 64], first_missing[17] = "";
  for (long p = 0; p < j.n; p++) {
    dg_sweep_point_path(path, sizeof path, dir, j.run_id[p]);
    if (!dg_sweep_point_done(path, j.run_id[p]) || ps_read(&ps[p], path, j.row[0] ? j.row : "none")) {
      if (!missing++) snprintf(first_missing, sizeof first_missing, "%s", j.run_id[p]);
      continue;
    }
    if (ps[p].status) failed++;
    else if (ref < 0) ref = p;
  }
  if (missing) {
    st = dg_error_set(DG_EFAIL, "%s: %ld of %ld points not finished (first: %s); run the sweep "
                      "again", dir, missing, j.n, first_missing);
    goto done;
  }
  if (ref < 0) ref = 0;
  /* columns: run_id, the swept keys, the engine's scalars (from a point that succeeded),
   * with row = all the columns of its table, point_status */
  int all = !strcmp(j.row, "all");
  int nsc = j.n ? ps[ref].n : 0, ntc = all && j.n ? ps[ref].ncol : 0;
  int nfix = 1 + j.naxis + nsc, ncol = nfix + ntc + 1;
  long nrow = 0; /* rows of the collected table: a point's rows (row = all), or one */
  for (long p = 0; p < j.n; p++) nrow += ntc && !ps[p].status && ps[p].nrow ? ps[p].nrow : 1;
  char **names = malloc((size_t)ncol * sizeof *names);
  char **cells = malloc((size_t)(ncol * nrow + 1) * sizeof *cells);
  char (*status)[12] = malloc((size_t)(j.n + 1) * sizeof *status);
  int *map = malloc((size_t)(ntc + 1) * sizeof *map);
  if (!names || !cells || !status || !map) {
    free(names), free(cells), free(status), free(map);
    st = dg_error_set(DG_EFAIL, "out of memory");
    goto done;
  }
  int c = 0;
  names[c++] = "run_id";
  for (int a = 0; a < j.naxis; a++) names[c++] = j.axis[a];
  for (int s = 0; s < nsc; s++) names[c++] = ps[ref].name[s];
  for (int t = 0; t < ntc; t++) {
    for (int s = 0; s < nsc; s++)
      if (!strcmp(ps[ref].col[t], ps[ref].name[s])) {
        st = dg_error_set(DG_EFAIL, "%s: '%s' is both a scalar and a column of the table: "
                          "row = all cannot put both in one table", dir, ps[ref].name[s]);
        free(names), free(cells), free(status), free(map);
        goto done;
      }
    names[c++] = ps[ref].col[t];
  }
  names[c++] = "point_status";
  static char nan_text[] = "nan";
  char **row = cells;
  for (long p = 0; p < j.n; p++, row += ncol) {
    c = 0;
    row[c++] = j.run_id[p];
    for (int a = 0; a < j.naxis; a++) row[c++] = j.values[p * j.naxis + a];
    for (int s = 0; s < nsc; s++) {
      /* the same engine writes the same names in the same order: try that place first */
      const char *name = ps[ref].name[s];
      char *v = nan_text;
      if (s < ps[p].n && !strcmp(ps[p].name[s], name)) v = ps[p].value[s];
      else
        for (int q = 0; q < ps[p].n; q++)
          if (!strcmp(ps[p].name[q], name)) { v = ps[p].value[q]; break; }
      row[c++] = ps[p].status ? nan_text : v;
    }
    snprintf(status[p], sizeof status[p], "%d", ps[p].status);
    row[ncol - 1] = status[p];
    if (!ntc) continue;
    /* the table's columns by name (the same order but for another engine version) */
    for (int t = 0; t < ntc; t++) {
      map[t] = -1;
      for (int q = 0; q < ps[p].ncol && map[t] < 0; q++)
        if (!strcmp(ps[p].col[(t + q) % ps[p].ncol], ps[ref].col[t])) map[t] = (t + q) % ps[p].ncol;
    }
    long nr = !ps[p].status && ps[p].nrow ? ps[p].nrow : 1;
    for (long r = 0; r < nr; r++) {
      if (r) memcpy(row + ncol, row, (size_t)ncol * sizeof *row), row += ncol;
      for (int t = 0; t < ntc; t++)
        row[nfix + t] = ps[p].status || !ps[p].nrow || map[t] < 0
                            ? nan_text : ps[p].cell[r * ps[p].ncol + map[t]];
    }
  }

  struct dg_atomic a;
  if ((st = dg_atomic_open(&a, tsv))) goto free_table;
  dg_tsv_scalar_str(a.f, "program", "dustgas");
  dg_tsv_scalar_str(a.f, "version", dg_version);
  dg_tsv_scalar_str(a.f, "command", "sweep collect");
  dg_tsv_scalar_str(a.f, "name", j.name);
  dg_tsv_scalar_str(a.f, "engine", j.engine);
  dg_tsv_scalar_str(a.f, "manifest_hash", j.hash);
  fprintf(a.f, "# points = %ld\n# failed_points = %ld\n", j.n, failed);
  if (all) fprintf(a.f, "# rows = %ld\n", nrow);
  for (c = 0; c < ncol; c++) fprintf(a.f, "%s%s", c ? "\t" : "", names[c]);
  fputc('\n', a.f);
  for (long r = 0; r < nrow; r++)
    for (c = 0; c < ncol; c++)
      fprintf(a.f, "%s%s", cells[r * ncol + c], c == ncol - 1 ? "\n" : "\t");
  if ((st = dg_atomic_commit(&a))) goto free_table;
  if (h5) st = write_h5(h5, &j, nrow, ncol, names, cells);
free_table:
  free(names), free(cells), free(status), free(map);
done:
  for (long p = 0; p < j.n; p++) ps_free(&ps[p]);
  free(ps);
  dg_jobs_free(&j);
  return st;
}
