#!/usr/bin/env bash
# The shared benchmark case with the paper's own contact model (issue 4): Hertz + tangential
# history + Jiang rolling and twisting (Eq. 5), dry (cases/dem/liggghts_bench_jiang.toml) and
# wet (cases/dem/liggghts_bench_jiang_wet.toml, Eq. 6 bond, C = 480 Pa), from the peer's packing
# (../shared/bench/liggghts/out/layer.dump), 1 thread each, one after the other.
#
#   bench/dem_paper_model.sh                 # full strokes (~2 x 6-8 min CPU)
#   LIMIT=1200 bench/dem_paper_model.sh      # stop each run after 1200 s wall (SIGINT: checkpoint,
#                                            # force_depth.csv so far; RESUME=1 continues them)
#   TABLE_ONLY=1 bench/dem_paper_model.sh    # the table of the runs in $WORK
# Prints per run: steps done, particle-steps per wall and per CPU second, load average; then
# F_z at z_p = 1, 2, 3, ... mm (mean over +-0.25 mm) for granpen epsd3 (EPSD3_CSV, default the
# committed docs/validation/dem_liggghts curve), Jiang C = 0, Jiang C = 480 Pa, LIGGGHTS 2 ranks,
# and F_C = F_wet - F_dry.
set -euo pipefail
PY=${PY:-/usr/bin/python3}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
GRANPEN=${GRANPEN:-$ROOT/build-dem/bin/granpen}
WORK=${WORK:-/tmp/dem_paper_model}
SHARED=${SHARED:-$ROOT/../shared/bench/liggghts}
[ -d "$SHARED" ] || SHARED=/work/shared/bench/liggghts
EPSD3_CSV=${EPSD3_CSV:-$ROOT/docs/validation/dem_liggghts/granpen_epsd3_t1_force_depth.csv}
NICE=${NICE:-5}
mkdir -p "$WORK"
if [ -z "${TABLE_ONLY:-}" ]; then
  for tag in jiang_c0 jiang_c480; do
    case $tag in
      jiang_c0) case_file=$ROOT/cases/dem/liggghts_bench_jiang.toml ;;
      *) case_file=$ROOT/cases/dem/liggghts_bench_jiang_wet.toml ;;
    esac
    out=$WORK/${tag}_t1
    resume=()
    [ -n "${RESUME:-}" ] && [ -f "$out/checkpoint.bin" ] && resume=(--resume "$out")
    echo "$(date -u +%T) start $tag: load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$WORK/load.txt"
    limit=()
    [ -n "${LIMIT:-}" ] && limit=(timeout -s INT "$LIMIT")
    set +e
    "${limit[@]}" /usr/bin/time -v -o "$out.time" nice -n "$NICE" "$GRANPEN" dem penetrate "$case_file" \
      --layer "$SHARED/out/layer.dump" --threads 1 --quiet -o "$out" "${resume[@]}" > "$out.screen" 2>&1
    echo "$(date -u +%T) end $tag (exit $?): load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$WORK/load.txt"
    set -e
  done
fi
"$PY" - "$WORK" "$EPSD3_CSV" "$SHARED/force_depth.csv" <<'PY'
import csv, json, os, re, sys
import numpy as np
work, epsd3, lig = sys.argv[1:4]
def load(p):
    r = list(csv.DictReader(open(p)))
    z = np.array([float(x["depth_m"]) * 1e3 if "depth_m" in x else float(x["z_p_mm"]) for x in r])
    return z, np.array([float(x["F_z_N"]) for x in r])
runs = {}
for tag in ("jiang_c0", "jiang_c480"):
    out = os.path.join(work, tag + "_t1")
    if not os.path.exists(os.path.join(out, "force_depth.csv")):
        continue
    runs[tag] = load(os.path.join(out, "force_depth.csv"))
    if not os.path.exists(os.path.join(out, "summary.json")):
        print("%s: running (no summary yet), z_p reached %.2f mm" % (tag, runs[tag][0].max()))
        continue
    s = json.load(open(os.path.join(out, "summary.json")))
    cpu = float("nan")
    if os.path.exists(out + ".time"):
        t = open(out + ".time").read()
        cpu = sum(float(re.search(k + r": ([\d.]+)", t).group(1)) for k in (r"User time \(seconds\)", r"System time \(seconds\)"))
    ps = s["steps_this_run"] * s["particles"]
    print("%s: %d of %d steps (%s), z_p reached %.2f mm, %.2e particle-steps/s wall, %.2e per CPU s (CPU %.0f s), %.0f B/particle"
          % (tag, s["steps_done"], s["steps_total"], "interrupted" if s["interrupted"] else "complete",
             s["final_depth_m"] * 1e3, s["particle_steps_per_s"], ps / cpu, cpu, s["memory_bytes_per_particle"]))
curves = [("granpen epsd3", load(epsd3)), ("LIGGGHTS 2r", load(lig))] + [(k, v) for k, v in runs.items()]
zmax = min(v[0].max() for k, v in curves) if runs else 20.0
print()
print("| z_p [mm] | " + " | ".join(k + " [N]" for k, _ in curves) + (" | F_C = wet - dry [N] |" if len(runs) == 2 else " |"))
print("| --- " * (len(curves) + 1 + (len(runs) == 2)) + "|")
for z in np.arange(1.0, zmax - 0.2, 1.0):
    vals = [float(np.mean(f[abs(zz - z) <= 0.25])) for _, (zz, f) in curves]
    row = "| %.0f | " % z + " | ".join("%.4f" % v for v in vals)
    if len(runs) == 2:
        row += " | %.4f" % (vals[-1] - vals[-2])
    print(row + " |")
PY
