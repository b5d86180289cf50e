#!/usr/bin/env bash
# Scale benchmark of the DEM engine: loose random layers of 1e4, 1e5, 1e6 grains (bench/dem_scale_bench.cpp),
# 300 steps each, 1 and 2 threads, each size in its own process so that its peak RSS is its own.
#   bench/dem_scale.sh                     # uses build-dem2/bin/bench_dem_scale (or BENCH=path)
#   SIZES="10000 100000" THREADS=1 bench/dem_scale.sh
# Prints N, threads, ns per particle-step, particle-steps/s, state and peak RSS per particle, load.
set -euo pipefail
# libgomp spins at barriers by default; on a shared, overloaded machine that stalls 2 threads
# (docs/performance.md). Passive waiting unless told otherwise.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BENCH=${BENCH:-$ROOT/build-dem2/bin/bench_dem_scale}
SIZES=${SIZES:-10000 100000 1000000}
THREADS=${THREADS:-1 2}
WORK=${WORK:-/tmp/dem_scale}
mkdir -p "$WORK"
printf "%9s %3s %10s %12s %9s %10s %6s %s\n" N thr ns/pst pst/s state_B RSS_B/part pairs loadavg
for n in $SIZES; do
  for t in $THREADS; do
    out=$WORK/n${n}_t${t}
    /usr/bin/time -v -o "$out.time" "$BENCH" --benchmark_filter="BM_DemScale/$n/$t/" \
      --benchmark_format=json > "$out.json"
    python3 - "$out.json" "$out.time" "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, re, sys
b = json.load(open(sys.argv[1]))["benchmarks"][0]
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1)) * 1024
n = b["particles"]
t = int(b["name"].split("/")[2])
print("%9d %3d %10.1f %12.3g %9.0f %10.0f %6.2f %s" % (n, t, b["ns_per_particle_step"], b["particle_steps_per_s"],
      b["state_B_per_particle"], rss / n, b["pairs_per_particle"], sys.argv[3]))
PY
  done
done
