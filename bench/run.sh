#!/usr/bin/env bash
# Plateau's whole-command benchmark: start-up of the core commands, a batch of 10^6 film
# evaluations, the two preset renders at 1920x1080, and the peer comparison with POV-Ray 3.7 on
# a comparable seven-bubble room (bench/bubbles_room.pov) at 640x360 and 1920x1080. Every time
# is hyperfine's mean ± σ over RUNS runs after WARMUP warm-up runs (whole processes, as a user
# waits for them), with the mean CPU time (user + system, every thread) beside it: on a shared
# machine the wall time grows with the load, the CPU time much less. Max RSS is GNU time's.
# Prints Markdown tables (quoted in the README).
#
#   bench/run.sh [PLATEAU]        PLATEAU: the program (default: build/bin/plateau)
#   RUNS=10 WARMUP=2              hyperfine settings (defaults)
#   BASELINE=/path/to/plateau     also time another build of plateau (a "before" column)
#   PEER_RUNS=10                  runs of the peer comparison (POV-Ray at 1080p takes seconds)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
plateau=$(realpath "${1:-$here/../build/bin/plateau}")
runs=${RUNS:-10}
warmup=${WARMUP:-2}
peer_runs=${PEER_RUNS:-$runs}
baseline=${BASELINE:-}
[ -n "$baseline" ] && baseline=$(realpath "$baseline")
for tool in hyperfine povray python3 /usr/bin/time; do
  command -v "$tool" >/dev/null || { echo "bench/run.sh: '$tool' is needed (scripts/setup.sh installs it)" >&2; exit 1; }
done
[ -x "$plateau" ] || { echo "bench/run.sh: no program at $plateau (build it first)" >&2; exit 1; }

work=$(mktemp -d /tmp/plateau-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"

# "MEAN SD CPU" (s) of one command, through hyperfine's JSON export; "n/a" when it fails.
measure() {  # measure RUNS WARMUP COMMAND
  local n=$1 w=$2 cmd=$3 json="$work/h.json"
  if ! hyperfine -N --style none --warmup "$w" --runs "$n" --export-json "$json" "$cmd" >/dev/null 2>&1; then
    echo "n/a"; return
  fi
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"][0]; print("%.4f %.4f %.4f" % (r["mean"], r["stddev"] or 0, r["user"] + r["system"]))' "$json"
}
fmt() {  # fmt "MEAN SD CPU" -> "12.3 ± 0.4 ms" / "1.234 ± 0.012 s"
  [ "$1" = "n/a" ] && { echo "n/a"; return; }
  python3 -c 'import sys
m,s=map(float,sys.argv[1].split()[:2])
print("%.1f ± %.1f ms" % (m*1e3, s*1e3) if m < 1 else "%.3f ± %.3f s" % (m, s))' "$1"
}
cpu() {  # cpu "MEAN SD CPU" -> "12.3 ms" / "1.234 s"
  [ "$1" = "n/a" ] && { echo "n/a"; return; }
  python3 -c 'import sys
c=float(sys.argv[1].split()[2])
print("%.1f ms" % (c*1e3) if c < 1 else "%.3f s" % c)' "$1"
}
rss() {  # max RSS in MB of one run
  # shellcheck disable=SC2086  # the command is a word list on purpose
  /usr/bin/time -o "$work/rss" -f "%M" $1 >/dev/null 2>&1 || { echo "n/a"; return; }
  python3 -c 'import sys; print("%.1f MB" % (int(open(sys.argv[1]).read().split()[-1]) / 1024))' "$work/rss"
}
ratio() {  # ratio A B [FIELD]: A / B of the means (FIELD 0) or of the CPU times (FIELD 2)
  { [ "$1" = "n/a" ] || [ "$2" = "n/a" ]; } && { echo "n/a"; return; }
  python3 -c 'import sys; k=int(sys.argv[3]); a=float(sys.argv[1].split()[k]); b=float(sys.argv[2].split()[k]); print("%.1f×" % (a/b))' "$1" "$2" "${3:-0}"
}

echo "## Plateau whole-command benchmark ($(date -u +%Y-%m-%d))"
echo
echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) CPUs," \
     "$(awk '/MemTotal/ {printf "%.0f GB", $2/1048576}' /proc/meminfo); load average before: $(cut -d' ' -f1-3 /proc/loadavg)."
echo "hyperfine --warmup $warmup --runs $runs (peer comparison: --runs $peer_runs); program: $plateau"
echo

declare -a names cmds
add() { names+=("$1"); cmds+=("$2"); }
add '`plateau --version`' "PLATEAU --version"
add '`plateau film` (one point)' "PLATEAU film --thickness 250 --angle 30 --wavelength 550 --ior 1.33"
add '`plateau color delta-e`' "PLATEAU color delta-e --lab1 50,2.6772,-79.7751 --lab2 50,0,-82.7485"
add '`plateau film` 10⁶ points → CSV' "PLATEAU film --thickness 0:1246:1 --angle 0,45 --wavelength 380:780:1 --csv $work/film.csv"
add '`plateau render --preset hypercube` 1920×1080' "PLATEAU render --preset hypercube --size 1920x1080 --quiet --out $work/r"
add '`plateau render --preset 120cell` 1920×1080' "PLATEAU render --preset 120cell --size 1920x1080 --quiet --out $work/r"
add '`plateau render --preset hypercube` 1920×1080, pixel centres (`render.adaptive_spp=0`)' "PLATEAU render --preset hypercube --size 1920x1080 --quiet --out $work/r --set render.adaptive_spp=0"
add '`plateau render --preset 120cell` 1920×1080, pixel centres (`render.adaptive_spp=0`)' "PLATEAU render --preset 120cell --size 1920x1080 --quiet --out $work/r --set render.adaptive_spp=0"
mkdir -p "$work/r"

if [ -n "$baseline" ]; then
  echo "| command | before (mean ± σ) | after (mean ± σ) | CPU before | CPU after | max RSS before | max RSS after |"
  echo "|---|---:|---:|---:|---:|---:|---:|"
else
  echo "| command | mean ± σ | CPU (user + sys) | max RSS |"
  echo "|---|---:|---:|---:|"
fi
for i in "${!names[@]}"; do
  cmd=${cmds[$i]//PLATEAU/$plateau}
  after=$(measure "$runs" "$warmup" "$cmd")
  if [ -n "$baseline" ]; then
    bcmd=${cmds[$i]//PLATEAU/$baseline}
    before=$(measure "$runs" "$warmup" "$bcmd")
    echo "| ${names[$i]} | $(fmt "$before") | $(fmt "$after") | $(cpu "$before") | $(cpu "$after") | $(rss "$bcmd") | $(rss "$cmd") |"
  else
    echo "| ${names[$i]} | $(fmt "$after") | $(cpu "$after") | $(rss "$cmd") |"
  fi
done
echo

echo "### Peer comparison: POV-Ray 3.7 on a comparable seven-bubble room"
echo
echo "POV-Ray: bench/bubbles_room.pov (one ray per pixel, every film reflects and transmits, $(nproc) threads)."
echo "Plateau: \`render --preset hypercube\` (EXR + PNG, as by default)."
echo
echo "| size | POV-Ray | Plateau | POV-Ray / Plateau | CPU: POV-Ray | CPU: Plateau | CPU ratio |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for size in 640x360 1920x1080; do
  w=${size%x*} h=${size#*x}
  pov=$(measure "$peer_runs" 1 "povray +I$here/bubbles_room.pov +O$work/pov.png +W$w +H$h -A +FN -D -V +WT$(nproc)")
  plt=$(measure "$peer_runs" 1 "$plateau render --preset hypercube --size $size --quiet --out $work/r")
  echo "| $w×$h | $(fmt "$pov") | $(fmt "$plt") | $(ratio "$pov" "$plt") | $(cpu "$pov") | $(cpu "$plt") | $(ratio "$pov" "$plt" 2) |"
done
echo
echo "Load average after: $(cut -d' ' -f1-3 /proc/loadavg)."
