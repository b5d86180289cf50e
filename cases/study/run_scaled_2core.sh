#!/bin/sh
# Runs the scaled_2core study (README.md) as two processes, one per material, into one output
# folder, then the joint report of both (which reuses all 40 runs):
#   cases/study/run_scaled_2core.sh [OUT]        (default OUT = out/scaled_2core)
# Needs a built granpen (GRANPEN=path, default build-cmp/bin/granpen). Logs: OUT/log_<material>.txt,
# OUT/time_<material>.txt (/usr/bin/time -v); the wall time of the whole run in OUT/wall_s.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
granpen=${GRANPEN:-$root/build-cmp/bin/granpen}
out=${1:-$root/out/scaled_2core}
case "$out" in /*) ;; *) out=$(pwd)/$out ;; esac
mkdir -p "$out"
cd "$here"
t0=$(date +%s)
for m in spherical angular; do
  /usr/bin/time -v nice -n 5 "$granpen" compare "scaled_2core_$m.toml" --out-dir "$out" \
    --threads 1 --no-plots > "$out/log_$m.txt" 2> "$out/time_$m.txt" &
done
wait
echo $(( $(date +%s) - t0 )) > "$out/wall_s"
"$granpen" compare scaled_2core.toml --out-dir "$out" --threads 1
echo "wall time of the DEM runs: $(cat "$out/wall_s") s; report: $out/report.html"
