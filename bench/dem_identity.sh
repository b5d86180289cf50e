#!/usr/bin/env bash
# Byte-identity of DEM results between two granpen builds (a refactor must not change a bit):
# packs one layer of cases/dem/small.toml with NEW, then penetrates it 3 mm with OLD and with NEW
# for the four contact models epsd3, cdt, Jiang and Jiang + the liquid bridge (C = 2.1 kPa), on
# THREADS threads (default 2), and compares force_depth.csv byte for byte.
#   bench/dem_identity.sh OLD/bin/granpen NEW/bin/granpen [WORKDIR]
# Exit 0 when all four are identical, 1 otherwise. A minute or two on 2 cores.
set -euo pipefail
old=$1 new=$2
work=${3:-$(mktemp -d /tmp/granpen-identity.XXXXXX)}
threads=${THREADS:-2}
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/cases/dem/small.toml"
mkdir -p "$work"
variant() {  # name, [contact] lines
  sed -e "s/^name = \"small\"/name = \"$1\"/" -e 's/^stop_depth = "4 mm"/stop_depth = "3 mm"/' \
      -e "s/^\[particles\]/[contact]\n$2\n\n[particles]/" "$src" > "$work/$1.toml"
}
variant epsd3 'rolling_model = "epsd3"\ntwisting_model = "none"'
variant cdt 'rolling_model = "cdt"\ntwisting_model = "none"'
variant jiang 'rolling_model = "jiang"\ntwisting_model = "jiang"'
variant jiang_bond 'rolling_model = "jiang"\ntwisting_model = "jiang"\ncohesion = "2.1 kPa"'
rm -rf "$work/pack"
"$new" dem pack "$work/epsd3.toml" -o "$work/pack" --quiet
status=0
for m in epsd3 cdt jiang jiang_bond; do
  for side in old new; do
    bin=$old; [ "$side" = new ] && bin=$new
    rm -rf "$work/$side-$m"
    "$bin" dem penetrate "$work/$m.toml" --layer "$work/pack/layer.dump" -o "$work/$side-$m" \
      --threads "$threads" --quiet
  done
  if cmp -s "$work/old-$m/force_depth.csv" "$work/new-$m/force_depth.csv"; then
    echo "$m: identical ($(wc -l < "$work/new-$m/force_depth.csv") lines)"
  else
    echo "$m: DIFFERENT"; status=1
  fi
done
exit $status
