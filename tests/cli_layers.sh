#!/bin/sh
# cli_layers.sh: the SI layer has no include circle (docs/disk.md, "Source layout"). A module
# is a .c file with its .h; module A depends on B when A.c or A.h includes B.h. Among the SI
# modules (si, sticking, disk, astro: the SI physics, the sticking rule, the disk scenes, the
# estimator) no module may depend on itself through the others, and si, the bottom layer,
# includes only dustgas.h and constants.h.
top=$(cd "$(dirname "$0")/.." && pwd)
mods="si sticking disk astro"
files=""
for m in $mods; do for f in "$top/src/$m.c" "$top/src/$m.h"; do [ -f "$f" ] && files="$files $f"; done; done
# shellcheck disable=SC2086
cycle=$(awk -v mods="$mods" '
BEGIN { n = split(mods, l, " "); for (i = 1; i <= n; i++) node[l[i]] = 1 }
FNR == 1 { m = FILENAME; sub(/.*\//, "", m); sub(/\.[ch]$/, "", m) }
/^[ \t]*#[ \t]*include[ \t]*"/ {
  h = $0; sub(/^[^"]*"/, "", h); sub(/".*/, "", h); sub(/\.h$/, "", h)
  if (h != m && (h in node)) { r[m, h] = 1; edges = edges " " m "->" h }
}
END {
  for (k in node) for (a in node) if (r[a, k]) for (b in node) if (r[k, b]) r[a, b] = 1
  for (a in node) if (r[a, a]) bad = bad " " a
  if (bad != "") print "modules on a circle:" bad "; includes:" edges
}' $files)
below=$(grep -h '^[ 	]*#[ 	]*include[ 	]*"' "$top/src/si.c" "$top/src/si.h" 2>/dev/null |
        sed 's/^[^"]*"//; s/".*//' | grep -v -x -e si.h -e dustgas.h -e constants.h | tr '\n' ' ')
if [ ! -f "$top/src/si.h" ]; then echo "FAIL SI layer without include circles: no src/si.h"
elif [ -n "$cycle" ]; then echo "FAIL SI layer without include circles: $cycle"
elif [ -n "$below" ]; then echo "FAIL SI layer without include circles: si includes $below"
else echo "PASS SI layer without include circles: $mods, si on dustgas.h and constants.h only"; fi
