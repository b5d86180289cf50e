#!/usr/bin/env bash
# Full-stroke force-depth comparison of granpen's DEM with the peer engines on the shared
# benchmark case (../shared/bench/liggghts: 12 976 grains from out/layer.dump, Theta = 30 deg,
# R = 12 mm, 50 mm/s, 106 424 steps): granpen runs `dem penetrate` from the SAME packing and
# the table compares its curve with the committed LIGGGHTS 2-rank (force_depth.csv), LIGGGHTS
# 1-rank (out/force_depth_np1.csv) and LAMMPS 2-rank (out/lammps_force_depth_np2.csv) curves.
#
#   bench/dem_peer_curves.sh                       # 1 thread, epsd3 case (~6-20 min, load-dependent)
#   THREADS="1 2" bench/dem_peer_curves.sh         # 1 and 2 threads, one after the other
#   CASE=cases/dem/liggghts_bench_jiang.toml TAG=jiang bench/dem_peer_curves.sh   # the paper's model
#   TABLE_ONLY=1 CURVES="a.csv b.csv" bench/dem_peer_curves.sh   # table of existing granpen curves
# Outputs in $WORK (default /tmp/dem_peer_curves): granpen_<TAG>_t<N>/ (force_depth.csv,
# summary.json), table.md. The numbers (same definitions as ../shared/bench/liggghts/analyze.py):
#   window   = rows with z_p >= 0.2 z_p,end (the last 80 % of the depth; paper section 3.1)
#   mean F   = mean F_z over the window
#   n        = slope of ln F_z vs ln z_p over the window (least squares, rows with F_z > 0)
#   F(h)     = mean F_z of the last 4 rows (full burial)
#   D_MALT   = mean over the window of F_z / (K_phi rho psi g V_p), V_p = pi/3 z_p^3 tan^2 Theta,
#              K_phi = 11.7, psi = 0.60 (the paper's SPHERICAL values, as the peer's analyze.py)
# Criteria of issue 4: mean F within 10 % and n within +-0.3 of LIGGGHTS.
set -euo pipefail
PY=${PY:-/usr/bin/python3}   # needs numpy (the pyenv python3 on PATH has none)
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
GRANPEN=${GRANPEN:-$ROOT/build-dem/bin/granpen}
WORK=${WORK:-/tmp/dem_peer_curves}
SHARED=${SHARED:-$ROOT/../shared/bench/liggghts}
[ -d "$SHARED" ] || SHARED=/work/shared/bench/liggghts
CASE=${CASE:-$ROOT/cases/dem/liggghts_bench.toml}
TAG=${TAG:-epsd3}
THREADS=${THREADS:-1}
NICE=${NICE:-5}
mkdir -p "$WORK"
curves=()
if [ -z "${TABLE_ONLY:-}" ]; then
  for t in $THREADS; do
    out=$WORK/granpen_${TAG}_t$t
    echo "== $(date -u '+%F %T') granpen $TAG, $t thread(s): loadavg $(cut -d' ' -f1-3 /proc/loadavg)" \
      | tee -a "$WORK/load.txt"
    resume=()
    [ -f "$out/checkpoint.bin" ] && [ -n "${RESUME:-}" ] && resume=(--resume "$out")
    /usr/bin/time -v -o "$out.time" nice -n "$NICE" "$GRANPEN" dem penetrate "$CASE" \
      --layer "$SHARED/out/layer.dump" --threads "$t" --quiet -o "$out" "${resume[@]}" > "$out.screen"
    echo "== $(date -u '+%F %T') done: loadavg $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$WORK/load.txt"
    cat "$out.screen"
    # throughput per wall second (summary.json) and per CPU second (user + sys of /usr/bin/time:
    # robust to the other jobs on a shared machine)
    "$PY" - "$out/summary.json" "$out.time" <<'PY2'
import json, re, sys
s = json.load(open(sys.argv[1])); t = open(sys.argv[2]).read()
cpu = sum(float(re.search(p + r": ([\d.]+)", t).group(1)) for p in ("User time \\(seconds\\)", "System time \\(seconds\\)"))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
ps = s["steps_this_run"] * s["particles"]
print("granpen %d thread(s): %d steps x %d particles, wall %.0f s (loop %.0f s) = %.2e particle-steps/s; "
      "CPU %.0f s = %.2e particle-steps per CPU s; peak RSS %d MB" % (s["threads"], s["steps_this_run"], s["particles"],
      s["wall_s"], s["loop_s"], s["particle_steps_per_s"], cpu, ps / cpu, rss // 1024))
PY2
    curves+=("$out/force_depth.csv")
  done
else
  read -r -a curves <<< "${CURVES:?TABLE_ONLY needs CURVES}"
fi

"$PY" - "$SHARED" "${curves[@]}" > "$WORK/table.md" <<'PY'
import csv, json, math, os, sys
import numpy as np

K_PHI, RHO, PSI, G, THETA = 11.7, 2500.0, 0.60, 9.81, math.radians(30.0)

def load(path):
    with open(path) as f:
        r = list(csv.DictReader(f))
    if "z_p_mm" in r[0]:   # peer CSV: depth in mm
        z = np.array([float(x["z_p_mm"]) for x in r]) * 1e-3
    else:                  # granpen: depth_m
        z = np.array([float(x["depth_m"]) for x in r])
    return z, np.array([float(x["F_z_N"]) for x in r])

def stats(z, f):
    zend = float(z.max())
    sel = (z >= 0.2 * zend) & (f > 0)
    n, _ = np.polyfit(np.log(z[sel]), np.log(f[sel]), 1)
    sel50 = (z >= 0.5 * zend) & (f > 0)
    n50 = np.polyfit(np.log(z[sel50]), np.log(f[sel50]), 1)[0]
    vp = math.pi / 3 * z[sel] ** 3 * math.tan(THETA) ** 2
    return {"zend": zend, "mean": float(np.mean(f[(z >= 0.2 * zend)])), "n": float(n), "n50": float(n50),
            "fend": float(np.mean(f[-4:])), "dmalt": float(np.mean(f[sel] / (K_PHI * RHO * PSI * G * vp))),
            "first": float(z[np.argmax(f > 0)]), "rows": len(z)}

shared = sys.argv[1]
peers = [("LIGGGHTS 2 ranks", os.path.join(shared, "force_depth.csv")),
         ("LIGGGHTS 1 rank", os.path.join(shared, "out/force_depth_np1.csv")),
         ("LAMMPS 2 ranks", os.path.join(shared, "out/lammps_force_depth_np2.csv"))]
ours = []
for p in sys.argv[2:]:
    label = "granpen " + os.path.basename(os.path.dirname(os.path.abspath(p)))
    s = os.path.join(os.path.dirname(p), "summary.json")
    if os.path.exists(s):
        j = json.load(open(s))
        label += " (%d thr, %.2e p-steps/s)" % (j["threads"], j["particle_steps_per_s"])
    ours.append((label, p))
rows = [(lab, stats(*load(p))) for lab, p in peers + ours]
ref = rows[0][1]
print("| run | rows | z_p,end [mm] | first F>0 at z_p [mm] | mean F last 80 % [N] | ratio to LIGGGHTS 2r | n last 80 % | n - n_LIG2 | n last 50 % | F(h) [N] | D_MALT |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for lab, s in rows:
    print("| %s | %d | %.2f | %.2f | %.4f | %.3f | %.2f | %+.2f | %.2f | %.3f | %.2f |"
          % (lab, s["rows"], 1e3 * s["zend"], 1e3 * s["first"], s["mean"], s["mean"] / ref["mean"], s["n"],
             s["n"] - ref["n"], s["n50"], s["fend"], s["dmalt"]))
print()
lig1 = rows[1][1]
print("Run-to-run scatter of the peer itself (LIGGGHTS 1 vs 2 ranks, same model and packing): "
      "mean F ratio %.3f, n difference %+.2f." % (lig1["mean"] / ref["mean"], lig1["n"] - ref["n"]))
for lab, s in rows[3:]:
    ok_f = abs(s["mean"] / ref["mean"] - 1) <= 0.10
    ok_n = abs(s["n"] - ref["n"]) <= 0.3
    print("%s: mean F within 10 %%: %s; n within +-0.3: %s." % (lab, "yes" if ok_f else "NO", "yes" if ok_n else "NO"))
PY
cat "$WORK/table.md"
