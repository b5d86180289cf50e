#!/bin/sh
# Renders a granpen study report in headless Chromium (Debian `chromium`) and checks the
# screenshot (bench/report_screenshot.py). Without arguments it first builds the report of a
# tiny DEM study (cases/study/tiny_dem.toml: two cones, dry and two C, about 10 s).
#   bench/report_screenshot.sh [REPORT.html] [SHOT.png]
# Needs: a built granpen (GRANPEN=path, default build-cmp/bin/granpen), chromium, python3.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
granpen=${GRANPEN:-$root/build-cmp/bin/granpen}
work=${TMPDIR:-/tmp}/granpen_report_screenshot
report=${1:-}
shot=${2:-$work/report.png}
mkdir -p "$work"
if [ -z "$report" ]; then
  # A DEM study of the tiny case: real DEM output, dry and wet, two cones, in seconds.
  sed "s#@CASE@#$root/cases/study/tiny_dem.toml#" > "$work/study.toml" <<'TOML'
[study]
name = "screenshot"
title = "tiny DEM study for the report rendering check"
slipline_n = 30
[cases.t30]
material = "spherical"
half_angle = "30 deg"
radius = "5 mm"
cohesion = ["0 Pa", "96 Pa", "400 Pa"]
dem_case = "@CASE@"
[cases.t60]
material = "spherical"
half_angle = "60 deg"
radius = "5 mm"
cohesion = ["0 Pa", "96 Pa", "400 Pa"]
dem_case = "@CASE@"
TOML
  "$granpen" compare "$work/study.toml" --out-dir "$work/out" --threads 1 --quiet
  report=$work/out/report.html
fi
python3 "$here/report_screenshot.py" "$report" "$shot"
echo "screenshot: $shot"
