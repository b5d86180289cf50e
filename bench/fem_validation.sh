#!/usr/bin/env bash
# Finite-element cross-check against the slip-line solver: the comparison table, the convergence
# of the limit load under mesh refinement, and 1 vs 2 MPI processes.
# Usage: bench/fem_validation.sh BUILD_DIR [OUT_DIR]   (default OUT_DIR docs/validation/fem)
# Writes results.csv, convergence.csv, timing.csv; docs/validation/fem.md discusses them.
set -euo pipefail
build=${1:?usage: bench/fem_validation.sh BUILD_DIR [OUT_DIR]}
out=${2:-docs/validation/fem}
exe="$build/bin/granpen"
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
get() { "$py" -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

# Common FE settings: a = 1 m, E = 1000 c (Tresca) or 1000 q (phi = 30 deg).
tresca="--youngs-modulus 1MPa --poisson-ratio 0.49 --cohesion 1kPa --phi 0deg --radius 1m"
fric="--youngs-modulus 1MPa --poisson-ratio 0.3 --cohesion 0Pa --phi 30deg --psi 30deg --surcharge 1kPa --radius 1m"

echo "case,geometry,base,phi_deg,slipline_Pa,fem_Pa,fem_over_slipline,elements,dofs,increments,newton,plateau,seconds" > "$out/results.csv"
row() {  # name geometry base phi fe_flags field_flags
  local name=$1 geom=$2 base=$3 phi=$4 fe=$5 field=$6 sym
  [[ $geom == strip ]] && sym=plane_strain || sym=axisymmetric
  "$exe" field --geometry "$geom" --base "$base" $field --n 100 --json "$work/sl.json" > /dev/null
  "$exe" fem --symmetry "$sym" --base "$base" $fe --quiet --json "$work/fe.json"
  local sl fe_p
  sl=$(get "$work/sl.json" average_pressure_Pa)
  fe_p=$(get "$work/fe.json" limit_pressure_Pa)
  echo "$name,$geom,$base,$phi,$sl,$fe_p,$("$py" -c "print(f'{$fe_p/$sl:.4f}')"),$(get "$work/fe.json" mesh | "$py" -c "import sys,ast; m=ast.literal_eval(sys.stdin.read()); print(m['elements'], m['dofs'], sep=',')"),$(get "$work/fe.json" increments),$(get "$work/fe.json" newton_iterations),$(get "$work/fe.json" plateau),$(get "$work/fe.json" seconds)" | tee -a "$out/results.csv"
}
row strip_tresca_smooth strip smooth 0 "$tresca --displacement 0.05m --increments 25" "--phi 0deg --cohesion 1kPa --radius 1m"
row strip_tresca_rough strip rough 0 "$tresca --displacement 0.05m --increments 25" "--phi 0deg --cohesion 1kPa --radius 1m"
row circle_tresca_smooth circle smooth 0 "$tresca --displacement 0.05m --increments 25" "--phi 0deg --cohesion 1kPa --radius 1m"
row circle_tresca_rough circle rough 0 "$tresca --displacement 0.05m --increments 25" "--phi 0deg --cohesion 1kPa --radius 1m"
row strip_phi30_smooth strip smooth 30 "$fric --extent-r 8m --extent-z 5m --displacement 0.3m --increments 30" "--phi 30deg --surcharge 1kPa --radius 1m"
row strip_phi30_rough strip rough 30 "$fric --extent-r 8m --extent-z 5m --displacement 0.3m --increments 30" "--phi 30deg --surcharge 1kPa --radius 1m"
row strip_phi30_weight_smooth strip smooth 30 "$fric --unit-weight 10kN/m3 --extent-r 8m --extent-z 5m --displacement 1.2m --increments 60" "--phi 30deg --surcharge 1kPa --unit-weight 10kN/m3 --radius 1m"
row circle_phi30_smooth circle smooth 30 "$fric --extent-r 6m --extent-z 5m --displacement 0.3m --increments 30" "--phi 30deg --surcharge 1kPa --radius 1m"
row circle_phi30_rough circle rough 30 "$fric --extent-r 6m --extent-z 5m --displacement 0.3m --increments 30" "--phi 30deg --surcharge 1kPa --radius 1m"

# Convergence of the Shield circle under refinement (h_edge and h_far halved together).
echo "h_edge_m,h_far_m,elements,dofs,limit_over_c,newton,seconds" > "$out/convergence.csv"
for k in 0.08:1.6 0.04:0.8 0.02:0.4 0.01:0.2; do
  he=${k%%:*} hf=${k##*:}
  "$exe" fem --symmetry axisymmetric $tresca --h-edge ${he}m --h-far ${hf}m --displacement 0.05m \
    --increments 25 --quiet --json "$work/cv.json"
  echo "$he,$hf,$(get "$work/cv.json" mesh | "$py" -c "import sys,ast; m=ast.literal_eval(sys.stdin.read()); print(m['elements'], m['dofs'], sep=',')"),$(get "$work/cv.json" N_c_equivalent),$(get "$work/cv.json" newton_iterations),$(get "$work/cv.json" seconds)" | tee -a "$out/convergence.csv"
done

# 1 vs 2 processes, the same axisymmetric collapse analysis (h_edge = 0.02 m).
echo "processes,limit_pressure_Pa,newton,seconds,linear_solver" > "$out/timing.csv"
for np in 1 2; do
  mpirun --allow-run-as-root --oversubscribe -np $np "$exe" fem --symmetry axisymmetric $tresca \
    --h-edge 0.02m --h-far 0.4m --displacement 0.05m --increments 25 --quiet --json "$work/np.json"
  echo "$np,$(get "$work/np.json" limit_pressure_Pa),$(get "$work/np.json" newton_iterations),$(get "$work/np.json" seconds),$(get "$work/np.json" linear_solver)" | tee -a "$out/timing.csv"
done
