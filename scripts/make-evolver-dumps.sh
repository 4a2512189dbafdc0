#!/bin/sh
# Regenerates the Surface Evolver dumps Plateau ships and tests against, and Evolver's own
# figures for each (total area and energy, body volumes, targets and pressures, printed by
# Evolver with 17 significant digits), by running Evolver itself:
#
#   data/evolver/cluster5.dmp     five bubbles of unequal volume (cluster5.fe, cluster5.cmd)
#   data/evolver/cubeframe.dmp    the film on a cube wire frame (cubeframe.fe, cubeframe.cmd)
#   tests/data/evolver/*.dmp      small dumps of Evolver's example datafiles and of Plateau's
#                                 test datafiles
#
# Each NAME.evolver.txt holds what Evolver printed (the lines after "# ..."). Usage, from the
# repository root:  scripts/make-evolver-dumps.sh [EVOLVER]   (default evolver-nox-d; Debian's
# evolver-nox 2.70 made the committed files; the examples come from evolver-doc).
set -eu
EVOLVER=${1:-evolver-nox-d}
EXAMPLES=/usr/share/doc/evolver/examples
ROOT=$(cd "$(dirname "$0")/.." && pwd)
VERSION=$("$EVOLVER" -x -f /dev/null </dev/null 2>&1 | sed -n 's/^Surface Evolver Version \(.*\)\.$/\1/p' | head -1)

# The lines appended to every command file: the dump and Evolver's figures.
report() {
  cat <<EOF
dump "$1"
printf "@@ total_area %.17g\n", total_area
printf "@@ total_energy %.17g\n", total_energy
printf "@@ scale %.17g\n", scale
printf "@@ counts %d %d %d %d\n", vertex_count, edge_count, facet_count, body_count
foreach body bb do printf "@@ body %d %.17g %.17g %.17g\n", bb.id, bb.volume, bb.target, bb.pressure
q
EOF
}

# run DIR NAME DATAFILE COMMANDFILE: runs Evolver in DIR, writes NAME.dmp and NAME.evolver.txt.
run() {
  dir=$1 name=$2 datafile=$3 cmd=$4
  tmp=$(mktemp -d)
  cp "$datafile" "$tmp/"
  cp "$cmd" "$tmp/$name.cmd"
  (cd "$tmp" && "$EVOLVER" -x -f "$name.cmd" "$(basename "$datafile")" </dev/null >log.txt 2>&1) || {
    tail -5 "$tmp/log.txt" >&2
    exit 2
  }
  cp "$tmp/$name.dmp" "$dir/$name.dmp"
  {
    echo "# Surface Evolver $VERSION"
    echo "# $(basename "$EVOLVER") -x -f $name.cmd $(basename "$datafile")"
    echo "# commands: $(grep -v '^dump\|^printf\|^foreach\|^q$\|^//' "$cmd" | sed ':a;N;$!ba;s/\n/; /g')"
    sed -n 's/^@@ //p' "$tmp/log.txt"
  } >"$dir/$name.evolver.txt"
  rm -rf "$tmp"
  echo "wrote $dir/$name.dmp, $name.evolver.txt"
}

# case DIR NAME DATAFILE "COMMANDS": a test dump made with the given commands.
case_() {
  dir=$1 name=$2 datafile=$3 commands=$4
  cmd=$(mktemp)
  { if [ -n "$commands" ]; then echo "$commands"; fi; report "$name.dmp"; } >"$cmd"
  run "$dir" "$name" "$datafile" "$cmd"
  rm -f "$cmd"
}

T=$ROOT/tests/data/evolver
case_ "$T" cube_r1 "$EXAMPLES/cube.fe" "g 5; r; g 5"
case_ "$T" cube_quadratic "$EXAMPLES/cube.fe" "g 5; r; quadratic; g 5"
case_ "$T" cat_open "$EXAMPLES/cat.fe" "zmax := 0.55; rmax := cosh(zmax); recalc; r; u; g 20; r; u; V; g 40"
case_ "$T" octa_frame "$EXAMPLES/octa.fe" "gogo"
case_ "$T" skew_box "$T/skew_box.fe" ""
case_ "$T" tetra_plus "$T/tetra_plus.fe" ""
case_ "$T" tetra_minus "$T/tetra_minus.fe" ""

# The presets: their command files are committed beside the datafiles.
D=$ROOT/data/evolver
run "$D" cluster5 "$D/cluster5.fe" "$D/cluster5.cmd"
run "$D" cubeframe "$D/cubeframe.fe" "$D/cubeframe.cmd"
