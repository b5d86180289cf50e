#!/bin/sh
# Regenerates the numbers of docs/validation/fields/README.md: packs the scaled ANGULAR layer,
# pushes the Theta = 30 deg and 60 deg cones into it with snapshots, runs `granpen fields` on
# the final snapshots (w = 1 d, and 0.5 d / 2 d for the width study) and copies the small
# outputs here. Usage: sh docs/validation/fields/run.sh [path/to/granpen] (from the repo root).
set -eu
G=${1:-build/bin/granpen}
D=$(cd "$(dirname "$0")" && pwd)
W=${WORK:-/tmp/granpen_fields_validation}
mkdir -p "$W"
t0=$(date +%s)
[ -f "$W/layer/layer.dump" ] || "$G" dem pack "$D/angular_t30.toml" -o "$W/layer" --quiet
[ -f "$W/t30/snapshot_13.850mm.bin" ] || "$G" dem penetrate "$D/angular_t30.toml" --layer "$W/layer/layer.dump" --snapshot-depths 7mm,13.85mm -o "$W/t30" --quiet
[ -f "$W/t60/snapshot_5.770mm.bin" ] || "$G" dem penetrate "$D/angular_t60.toml" --layer "$W/layer/layer.dump" --snapshot-depths 3mm,5.77mm -o "$W/t60" --quiet
t1=$(date +%s)
for c in t30:13.850 t60:5.770; do
  name=${c%%:*}; depth=${c#*:}
  for w in 1.2mm 2.4mm 4.8mm; do
    "$G" fields "$W/$name/snapshot_${depth}mm.bin" --width $w -o "$W/fields_${name}_w$w" > "$W/fields_${name}_w$w.log"
  done
  mkdir -p "$D/$name"
  cp "$W/fields_${name}_w2.4mm/fields.json" "$W/fields_${name}_w2.4mm/cone_face.csv" "$D/$name/"
  for w in 1.2mm 4.8mm; do cp "$W/fields_${name}_w$w/fields.json" "$D/$name/fields_w$w.json"; done
  # a VTU small enough to commit: the n = 36 net
  "$G" fields "$W/$name/snapshot_${depth}mm.bin" --n 36 -o "$W/fields_${name}_n36" > /dev/null
  cp "$W/fields_${name}_n36/fields.vtu" "$D/$name/fields_n36.vtu"
  cp "$W/$name/summary.json" "$D/$name/dem_summary.json"
done
t2=$(date +%s)
echo "DEM $((t1 - t0)) s, fields $((t2 - t1)) s; load average $(cut -d' ' -f1-3 /proc/loadavg)"
