#!/bin/sh
# cli_layers.sh: no include circle among the modules of src/ (docs/disk.md, "Source layout").
# A module is a .c file with its .h (a private header NAME_priv.h belongs to module NAME);
# module A depends on B when A.c or A.h includes B.h. No module may depend on itself through
# the others, and si, the bottom of the SI layer (the SI physics below the sticking rule, the
# disk scenes and the estimator), includes only constants.h and the core modules that
# dustgas.h gathers (scene, mixture, restitution, ...).
top=$(cd "$(dirname "$0")/.." && pwd)
cycle=$(awk '
FNR == 1 { m = FILENAME; sub(/.*\//, "", m); sub(/\.[ch]$/, "", m); sub(/_priv$/, "", m); node[m] = 1 }
/^[ \t]*#[ \t]*include[ \t]*"/ {
  h = $0; sub(/^[^"]*"/, "", h); sub(/".*/, "", h); sub(/\.h$/, "", h); sub(/_priv$/, "", h)
  if (h != m) r[m, h] = e[m, h] = 1
}
END {
  for (k in node) for (a in node) if (r[a, k]) for (b in node) if (r[k, b]) r[a, b] = 1
  for (a in node) if (r[a, a]) {
    bad = bad " " a
    for (b in node) if (e[a, b] && r[b, a]) edges = edges " " a "->" b
  }
  if (bad != "") print "modules on a circle:" bad "; the includes that close it:" edges
}' "$top"/src/*.c "$top"/src/*.h)
# the headers si may include: its own, constants.h, and the core modules under dustgas.h
core=$(sed -n 's/^#include "\(.*\)"$/\1/p' "$top/src/dustgas.h" | sed 's/^/-e /' | tr '\n' ' ')
# shellcheck disable=SC2086
below=$(grep -h '^[ 	]*#[ 	]*include[ 	]*"' "$top/src/si.c" "$top/src/si.h" 2>/dev/null |
        sed 's/^[^"]*"//; s/".*//' | grep -v -x -e si.h -e dustgas.h -e constants.h $core | tr '\n' ' ')
if [ ! -f "$top/src/si.h" ]; then echo "FAIL modules without include circles: no src/si.h"
elif [ -n "$cycle" ]; then echo "FAIL modules without include circles: $cycle"
elif [ -n "$below" ]; then echo "FAIL modules without include circles: si includes $below"
else echo "PASS modules without include circles: every module of src/, si on constants.h and the core modules only"; fi
