#!/usr/bin/env bash
# Angle of repose of the sand-pile test (Fig. 3 of Iikawa & Katsuragi 2024) against the pile
# protocol: disk radius, number of grains, pour height and material. Each row is one
# `granpen dem repose` run on a copy of cases/dem/repose_small.toml with the listed
# overrides; the table gives atan(H/R) (the paper's definition), the profile-fit angle, grains
# on the disk, steps and wall/CPU time.
#
#   bench/dem_repose_scan.sh                          # the default scan (see RUNS below)
#   RUNS="spherical:20:300:40 spherical:30:900:40" bench/dem_repose_scan.sh
# A run is material:disk_radius_mm:particles:pour_height_mm[:pour_radius_mm[:diameter_scale[:drop_mm[:seed]]]]
# (pour radius default R/2.2, diameter scale 1.5 as the test pile; drop_mm sets
# repose.drop_height, the raised column, and pour_height is then unused; "-" keeps a default). Outputs in $WORK (default
# /tmp/dem_repose_scan): one folder per run and table.md.
set -euo pipefail
PY=${PY:-/usr/bin/python3}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
GRANPEN=${GRANPEN:-$ROOT/build-dem/bin/granpen}
WORK=${WORK:-/tmp/dem_repose_scan}
NICE=${NICE:-5}
RUNS=${RUNS:-"spherical:20:300:40 spherical:20:300:16 spherical:30:900:20 angular:20:300:16"}
mkdir -p "$WORK"
echo "| material | R disk [mm] | poured | pour height [mm] or drop | pour radius [mm] | d scale | on disk | H [mm] | atan(H/R) [deg] | profile fit [deg] | steps | wall [s] | CPU [s] | load |" > "$WORK/table.md"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |" >> "$WORK/table.md"
for run in $RUNS; do
  IFS=: read -r mat rd n ph pr ds dh seed <<< "$run"
  [ "${pr:--}" = "-" ] && pr=$("$PY" -c "print(round($rd / 2.2, 2))")
  [ "${ds:--}" = "-" ] && ds=1.5
  tag="${mat}_R${rd}_n${n}_h${ph}_p${pr}_s${ds}${dh:+_drop$dh}${seed:+_seed$seed}"
  dir=$WORK/$tag
  mkdir -p "$dir"
  sed -e "s/^material = .*/material = \"$mat\"/" -e "s/^diameter_scale = .*/diameter_scale = $ds/" \
      -e "s/^disk_radius = .*/disk_radius = \"$rd mm\"/" -e "s/^pour_height = .*/pour_height = \"$ph mm\"/" \
      -e "s/^pour_radius = .*/pour_radius = \"$pr mm\"/" -e "s/^particles = .*/particles = $n/" \
      -e "s/^name = .*/name = \"$tag\"/" -e "/^drop_height = /d" "$ROOT/cases/dem/repose_small.toml" > "$dir/case.toml"
  [ -n "${seed:-}" ] && sed -i "s/^seed = .*/seed = $seed/" "$dir/case.toml"
  [ -n "${dh:-}" ] && sed -i "s/^\[repose\]$/[repose]\ndrop_height = \"$dh mm\"/" "$dir/case.toml"
  load=$(cut -d' ' -f1 /proc/loadavg)
  if /usr/bin/time -v -o "$dir/time.txt" nice -n "$NICE" "$GRANPEN" dem repose "$dir/case.toml" \
       --threads 1 --quiet -o "$dir" > "$dir/screen.txt" 2>&1; then
    "$PY" - "$dir/summary.json" "$dir/time.txt" "$mat" "$rd" "$n" "$([ -n "${dh:-}" ] && echo "drop $dh" || echo "$ph")" "$pr" "$ds" "$load" >> "$WORK/table.md" <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1])); t = open(sys.argv[2]).read()
cpu = sum(float(re.search(k + r": ([\d.]+)", t).group(1)) for k in (r"User time \(seconds\)", r"System time \(seconds\)"))
fit = s["angle_profile_fit_deg"]
print("| %s | %s | %s | %s | %s | %s | %d | %.2f | %.1f | %s | %d | %.1f | %.1f | %s |" % (
    sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6], sys.argv[7], sys.argv[8], s["on_disk"],
    1e3 * s["pile_height_m"], s["angle_of_repose_deg"], "-" if fit is None else "%.1f" % fit, s["steps"],
    s["wall_s"], cpu, sys.argv[9]))
PY
  else
    echo "| $mat | $rd | $n | $ph | $pr | $ds | FAILED: $(tail -1 "$dir/screen.txt") | | | | | | | $load |" >> "$WORK/table.md"
  fi
  tail -1 "$WORK/table.md"
done
cat "$WORK/table.md"
