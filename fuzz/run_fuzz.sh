#!/usr/bin/env bash
# Runs every fuzz target of BUILD (default build-fuzz) for RUNS executions (default 1e6) on its
# seed corpus, one job at a time; new corpus entries go to a scratch folder (the kept corpus
# stays small), crashing inputs to fuzz/crashes/<target>/. Prints one line per target:
#   <target> <executions> <seconds> <status>
# FUZZ_MAX_TIME=SECONDS also stops each target after that long (libFuzzer -max_total_time; the
# line then shows the executions actually run). FUZZ_TIMEOUT=SECONDS (default 10) is the limit
# above which one input counts as a hang; it is wall time, so raise it where the fuzzer may be
# paused (SIGSTOP) by someone else's timing runs. Not run in CI (docs/reliability.md describes the targets
# and their findings).
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-build-fuzz}
runs=${2:-1000000}
shift 2 2>/dev/null || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(toml_reader material csv dem_case dump checkpoint snapshot resume study force_csv)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  [ -x "$exe" ] || exe="$build/bin/fuzz_$t"
  if [ ! -x "$exe" ]; then echo "$t - - not-built"; continue; fi
  mkdir -p "$work/$t" "$here/crashes/$t"
  start=$(date +%s)
  max_len=4096
  case $t in checkpoint|snapshot) max_len=16384 ;; resume) max_len=32768 ;; esac
  limit=()
  [ -n "${FUZZ_MAX_TIME:-}" ] && limit=(-max_total_time="$FUZZ_MAX_TIME")
  "$exe" -runs="$runs" "${limit[@]}" -max_len=$max_len -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$here/crashes/$t/" "$work/$t" "$here/corpus/$t" > "$work/$t.log" 2>&1
  rc=$?
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || echo "?")
  status=ok
  [ $rc -eq 0 ] || status="FAILED(rc=$rc; see $here/crashes/$t/)"
  echo "$t $execs $secs $status"
  [ $rc -eq 0 ] || tail -40 "$work/$t.log" >&2
done
