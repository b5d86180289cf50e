#!/usr/bin/env bash
# Side-by-side run of granpen's DEM engine and LIGGGHTS 3.8.0 on the shared benchmark case
# (../shared/bench/liggghts: 12 976 grains, Theta = 30 deg, R = 12 mm, 106 424 steps at FRAC=1),
# same contact model (hertz + tangential history + epsd3) and the same packing (out/layer.dump).
#
#   FRAC=0.1 bench/vs_liggghts.sh        # first 10 % of the stroke (throughput ratios)
#   FRAC=1   bench/vs_liggghts.sh        # full stroke (force-depth comparison; ~25 min)
#   SKIP_LIGGGHTS=1 ...                  # granpen only
# Needs: build-dem2/bin/granpen (or GRANPEN=path), `apt-get install -y liggghts` for the peer.
# Prints particle-steps/s of both engines and the ratios; outputs in $WORK (default /tmp/vs_liggghts).
set -euo pipefail
# a python3 with numpy (the pyenv python3 on PATH has none)
PY=${PY:-/usr/bin/python3}
# libgomp spins at barriers by default; on a shared, overloaded machine that stalls 2 threads
# (docs/performance.md). Passive waiting unless told otherwise.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
FRAC=${FRAC:-0.1}
GRANPEN=${GRANPEN:-$ROOT/build-dem2/bin/granpen}
WORK=${WORK:-/tmp/vs_liggghts}
SHARED=${SHARED:-$ROOT/../shared/bench/liggghts}
[ -d "$SHARED" ] || SHARED=/work/shared/bench/liggghts
mkdir -p "$WORK"
[ -d "$WORK/lig" ] || cp -r "$SHARED" "$WORK/lig"
chmod -R u+w "$WORK/lig"
CASE=$ROOT/cases/dem/liggghts_bench.toml
LAYER=$WORK/lig/out/layer.dump
# LIGGGHTS runs ceil(FRAC (gap + h) / (v dt)) steps; granpen stops at depth FRAC (gap + h) - gap
DEPTH=$("$PY" -c "import math; h=0.012/math.tan(math.radians(30)); print('%.9f' % (${FRAC}*(0.0005+h)-0.0005))")
echo "FRAC=$FRAC: stop depth $DEPTH m"
note_load() { echo "== $(date '+%F %T') $1: loadavg $(cut -d' ' -f1-3 /proc/loadavg)"; ps -eo pcpu,comm --sort=-pcpu | sed -n 2,5p; }

run_granpen() {  # threads
  local t=$1
  note_load "granpen $t threads" | tee -a "$WORK/load.txt" >/dev/null
  /usr/bin/time -v -o "$WORK/granpen_t$t.time" "$GRANPEN" dem penetrate "$CASE" --layer "$LAYER" \
    --depth "$DEPTH" --threads "$t" --quiet -o "$WORK/granpen_t$t" > "$WORK/granpen_t$t.screen"
  "$PY" - "$WORK/granpen_t$t/summary.json" "$WORK/granpen_t$t.time" <<'PY'
import json, sys, re
s = json.load(open(sys.argv[1]))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1))
print("granpen  %d thread(s): %8d steps, loop %7.1f s, %.2e particle-steps/s, peak RSS %d MB, state %.0f B/particle"
      % (s["threads"], s["steps_this_run"], s["loop_s"], s["particle_steps_per_s"], rss // 1024,
         s["memory_bytes_per_particle"]))
open(sys.argv[1] + ".rate", "w").write("%g\n" % s["particle_steps_per_s"])
PY
}

run_liggghts() {  # ranks
  local np=$1
  # the shared folder ships layer.dump but not the LIGGGHTS restart: rebuild it once
  # (pack + relax, ~3 min on 2 idle cores, but the pack alone took > 22 min at load 8-9 on
  # the shared machine; bit-identical to the shared layer.dump). $WORK/lig/out/layer.restart
  # is kept, so later runs of this script skip it.
  if [ ! -f "$WORK/lig/out/layer.restart" ]; then
    (cd "$WORK/lig" && ./run.sh stl pack relax > out/rebuild.screen 2>&1)
  fi
  note_load "liggghts $np ranks" | tee -a "$WORK/load.txt" >/dev/null
  local zs
  zs=$(cd "$WORK/lig" && "$PY" analyze.py layer out/layer.dump 2>/dev/null | tail -1)
  if [ "$np" = 1 ]; then
    (cd "$WORK/lig" && liggghts -in in.cone.liggghts -var zsurf "$zs" -var tag np1 -var frac "$FRAC" \
       -log out/log.cone_np1 > out/cone_np1.screen 2>&1)
  else
    (cd "$WORK/lig" && mpirun --allow-run-as-root --oversubscribe -np "$np" liggghts -in in.cone.liggghts \
       -var zsurf "$zs" -var tag np$np -var frac "$FRAC" -log out/log.cone_np$np > out/cone_np$np.screen 2>&1)
  fi
  "$PY" - "$WORK/lig/out/log.cone_np$np" "$np" <<'PY'
import re, sys
txt = open(sys.argv[1]).read()
m = re.findall(r"Loop time of ([\d.e+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", txt)[-1]
t, steps, atoms = float(m[0]), int(m[2]), int(m[3])
rate = steps * atoms / t
print("LIGGGHTS %s rank(s):  %8d steps, loop %7.1f s, %.2e particle-steps/s" % (sys.argv[2], steps, t, rate))
open(sys.argv[1] + ".rate", "w").write("%g\n" % rate)
PY
}

for t in 1 2; do
  [ -n "${SKIP_LIGGGHTS:-}" ] || run_liggghts $t
  run_granpen $t
done
if [ -z "${SKIP_LIGGGHTS:-}" ]; then
  for t in 1 2; do
    "$PY" -c "g=float(open('$WORK/granpen_t$t/summary.json.rate').read()); l=float(open('$WORK/lig/out/log.cone_np$t.rate').read()); print('ratio granpen/LIGGGHTS, %d thread(s) vs %d rank(s): %.1fx' % ($t, $t, g/l))"
  done
fi
