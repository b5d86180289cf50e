#!/usr/bin/env bash
# Regenerates the validation and WG-MALT-link tables of docs/theory/slip-line.md with
# `granpen field`. Usage: bench/slipline_tables.sh [path/to/granpen] [n]   (about a minute)
set -euo pipefail
G=${1:-build/bin/granpen}
N=${2:-100}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
get() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval(sys.argv[1]))" "$2"; }
run() {  # label, args...
  local label=$1; shift
  "$G" field "$@" --json "$tmp/r.json" > /dev/null 2> "$tmp/err" || { echo "| $label | failed: $(cat "$tmp/err") |"; return; }
  printf '| %s | %s | %s | %s | %s |\n' "$label" \
    "$(get "$tmp/r.json" "'%.5f' % d['N_c'] if d['inputs']['cohesion_Pa']>0 and d['inputs']['surcharge_Pa']==0 else ('%.5f' % d['N_q'] if d['N_gamma'] is None else '%.4f' % d['N_gamma'])")" \
    "$(get "$tmp/r.json" "'%.5f' % (d['convergence']['richardson_Pa']/(d['inputs']['cohesion_Pa'] if d['inputs']['cohesion_Pa']>0 else d['inputs']['surcharge_Pa'])) if 'convergence' in d and d['N_gamma'] is None else '-'")" \
    "$(get "$tmp/r.json" "'%.2f' % d['observed_order'] if d['observed_order'] is not None else '-'")" \
    "$(get "$tmp/r.json" "'yes' if d['folded'] else 'no'")"
}
echo "Validation (n = $N; value = N_c, N_q or N_gamma as labelled; Richardson from n, 2n, 4n)"
echo "| case | granpen | Richardson | order | folded |"
echo "|---|---|---|---|---|"
run "strip smooth Tresca N_c" --geometry strip --phi 0 --cohesion 1Pa --radius 1m --n "$N"
run "strip rough Tresca N_c" --geometry strip --base rough --phi 0 --cohesion 1Pa --radius 1m --n "$N"
run "strip smooth phi=30 N_q" --geometry strip --phi 30deg --surcharge 1Pa --radius 1m --n "$N"
run "circle smooth Tresca N_c" --geometry circle --phi 0 --cohesion 1Pa --radius 1m --n "$N" --convergence
run "circle rough Tresca N_c" --geometry circle --base rough --phi 0 --cohesion 1Pa --radius 1m --n "$N" --convergence
run "strip rough phi=30 lambda=1 (q=1, gamma B=1) N_gamma(lambda)" --geometry strip --base rough --phi 30deg --surcharge 1Pa --unit-weight 0.5N/m3 --radius 1m --n "$N" --convergence
for phi in 10 20 30; do
  run "circle smooth phi=$phi N_q" --geometry circle --phi ${phi}deg --surcharge 1Pa --radius 1m --n "$N" --convergence
  run "circle rough phi=$phi N_q" --geometry circle --base rough --phi ${phi}deg --surcharge 1Pa --radius 1m --n "$N" --convergence
done
for phi in 20 30; do
  for geo in strip circle; do
    for base in smooth rough; do
      run "$geo $base phi=$phi N_gamma (lambda->0)" --geometry $geo --base $base --phi ${phi}deg --unit-weight 1N/m3 --radius 0.5m --n "$N"
    done
  done
done
echo
echo "WG-MALT link (n = $N, Richardson-extrapolated K_phi from n, 2n, 4n; K_c = (K_phi - 1) cot phi)"
echo "| material | phi | mu_og | Theta | surface | K_phi slip-line | K_phi closed | ratio | K_c slip-line | K_c closed | folded |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for mat in "SPHERICAL 21 0.27" "ANGULAR 30 0.30"; do
  set -- $mat
  for th in 15 30 45 60 75; do
    "$G" field --geometry cone --half-angle ${th}deg --wall-friction $3 --phi ${2}deg --surcharge 1Pa \
      --radius 1m --n "$N" --convergence --json "$tmp/c.json" > /dev/null 2>&1
    get "$tmp/c.json" "'| $1 | $2 | $3 | $th | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s |' % ('stagnant cone' if d['rigid_zone'] else 'cone face', d['convergence']['richardson_Pa'], d['wgmalt_link']['K_phi_closed_form'], d['convergence']['richardson_Pa']/d['wgmalt_link']['K_phi_closed_form'], (d['convergence']['richardson_Pa']-1)/__import__('math').tan($2*__import__('math').pi/180), d['wgmalt_link']['K_c_closed_form'], 'yes' if d['folded'] or d['convergence']['folded'] else 'no')"
  done
done
