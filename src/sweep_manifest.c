/* sweep_manifest.c: manifests: parse, check every value and every point, the points and
 * their run ids (sweep.h). */
#include "sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine.h"
#include "sweep_priv.h"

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
  int seen[5], sweep_line;
  char *zip; /* the value of [sweep] zip (resolved once every key is read), line seen[3] */
};

/* [sweep] table = NAME[, NAME...]: names without blanks, each once, at most
 * DG_SWEEP_TABLES; kept space-separated in m->table. */
static int table_list(struct dg_manifest *m, char *value, int line) {
  m->table_line = line;
  char *save = NULL, *tok, name[DG_SWEEP_TABLES][DG_SWEEP_TABLE_NAME];
  int commas = 0;
  for (char *p = value; *p; p++) commas += *p == ',';
  for (tok = strtok_r(value, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    tok = trim(tok);
    if (!tok[0] || strlen(tok) >= DG_SWEEP_TABLE_NAME || strpbrk(tok, " \t"))
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.table: '%s' is not a table name", m->path,
                          line, tok);
    for (int t = 0; t < m->ntable; t++)
      if (!strcmp(name[t], tok))
        return dg_error_set(DG_EINPUT, "%s:%d: sweep.table: %s named twice", m->path, line, tok);
    if (m->ntable == DG_SWEEP_TABLES)
      return dg_error_set(DG_EINPUT, "%s:%d: sweep.table: more than %d tables", m->path, line,
                          DG_SWEEP_TABLES);
    snprintf(name[m->ntable], sizeof name[0], "%s", tok);
    size_t len = strlen(m->table);
    snprintf(m->table + len, sizeof m->table - len, "%s%s", m->ntable++ ? " " : "", tok);
  }
  if (!m->ntable || commas + 1 != m->ntable)
    return dg_error_set(DG_EINPUT, "%s:%d: sweep.table: an empty element", m->path, line);
  return DG_OK;
}

static int sweep_key(struct loader *l, const char *name, char *value, int line) {
  struct dg_manifest *m = l->m;
  int *seen = l->seen;
  value = trim(value);
  static const char *const names[] = {"engine", "batch", "row", "zip", "table", NULL};
  int i;
  for (i = 0; names[i] && strcmp(names[i], name); i++) {}
  if (!names[i])
    return dg_error_set(DG_EINPUT, "%s:%d: sweep.%s: unknown key (known: engine, batch, "
                        "row, zip, table)", m->path, line, name);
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
  } else if (i == 4) {
    return table_list(m, value, line);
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
  if (m->table[0]) h = fnv(fnv(h, "table"), m->table); /* only then: other hashes stay */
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

int dg_manifest_run_id(const struct dg_manifest *m, long index, char id[17]) {
  int *choice = malloc((size_t)m->nkeys * sizeof *choice);
  char **kv = calloc((size_t)m->nkeys, sizeof *kv);
  int st = !choice || !kv ? DG_EFAIL : DG_OK;
  if (!st) dg_manifest_choice(m, index, choice);
  for (int i = 0; i < m->nkeys && !st; i++) {
    const char *v = m->keys[i].value[choice[i]];
    if (!(kv[i] = malloc(strlen(m->keys[i].key) + strlen(v) + 2))) st = DG_EFAIL;
    else sprintf(kv[i], "%s=%s", m->keys[i].key, v);
  }
  unsigned long long h = fnv(FNV0, m->engine);
  if (!st) {
    qsort(kv, (size_t)m->nkeys, sizeof *kv, cmp_str);
    for (int i = 0; i < m->nkeys; i++) h = fnv(h, kv[i]);
    snprintf(id, 17, "%016llx", h);
  }
  for (int i = 0; kv && i < m->nkeys; i++) free(kv[i]);
  free(kv);
  free(choice);
  return st ? dg_error_set(DG_EFAIL, "out of memory for the run id of point %ld", index) : DG_OK;
}

static int engine_require(const char *engine, const struct dg_scene *s) {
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
  const struct dg_engine *e = dg_engine_find(m->engine);
  char name[DG_SWEEP_TABLES][DG_SWEEP_TABLE_NAME];
  int nt = table_names(m->table, name);
  for (int t = 0; t < nt && !st; t++)
    /* a single name: a table beyond the first; in a list also the first (first in it) */
    if (!dg_engine_table(e, name[t]) && !(nt > 1 && !t && dg_word_in(e->first, name[t])))
      st = dg_error_set(DG_EINPUT, "%s:%d: sweep.table: the %s engine has no table '%s' a "
                        "sweep can collect (%s%s%s%s)", m->path, m->table_line, m->engine,
                        name[t], e->tables[0] ? "its tables beyond the first: " : "only its first",
                        e->tables, nt > 1 && !t ? "; first in a list also its first: " : "",
                        nt > 1 && !t ? e->first : "");
  if (st) goto done;
  if (!strcmp(m->row, "all") && !e->row_all) {
    st = dg_error_set(DG_EINPUT, "%s:%d: sweep.row: all: the %s engine's table has columns "
                      "named as its scalars, which one collected table cannot hold both of "
                      "(row = none, first or last can)", m->path, m->row_line, m->engine);
    goto done;
  }
  /* the base scene, every key at its first value, parsed once; then each value of each key
   * with the others at their first value, so that an error in a single value names the line
   * it is on */
  for (int i = 0; i < m->nkeys; i++) override(ov[i], m, i, 0);
  if (dg_scene_defaults(s, m->path) || dg_scene_vary(s, m->nkeys, ov)) st = blame(m, "");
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
    else if (engine_require(m->engine, s)) st = blame(m, " (engine needs it)");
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

