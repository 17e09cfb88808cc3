#!/usr/bin/env bash
# Benchmark of `omnidrive retime` (SPEC 11) against `omnidrive convert` on the same paths.
#
#   scripts/bench_retime.sh [RUNS]     (default 5 runs per size; the median is printed)
#
# Generates the README's figure eight (`omnidrive gen lemniscate --radius 1.5 --duration 8
# --heading tangent`) at 1 000, 10 000 and 100 000 samples, retimes it for robots/omni4.yaml
# (speed and torque limits) and robots/omni4_dc.yaml (DC motors, battery, traction), and
# converts the same file with the same robot. Prints the median wall and CPU time, peak memory,
# and retime/convert. Needs GNU time (/usr/bin/time). States the machine's load first: the
# numbers mean little on a loaded machine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --bin omnidrive --example retime_solver
bin=target/release/omnidrive
solver=target/release/examples/retime_solver

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# run CMD…: prints "wall_seconds peak_kib cpu_seconds"; the wall time from a nanosecond clock
# (GNU time's own has 10 ms steps, too coarse for the small paths), memory and CPU from GNU time.
measure() {
  local t0 t1
  t0=$(date +%s%N)
  /usr/bin/time -f "%M %U %S" -o "$dir/time" "$@" >/dev/null 2>&1
  t1=$(date +%s%N)
  awk -v w="$(( t1 - t0 ))" '{printf "%.4f %s %s\n", w / 1e9, $1, $2 + $3}' "$dir/time"
}

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '\n%-16s %8s %-8s %10s %9s %9s %8s\n' robot samples program "median s" "CPU s" "peak MiB" "ratio"
for robot in robots/omni4.yaml robots/omni4_dc.yaml; do
  for n in 1000 10000 100000; do
    "$bin" gen lemniscate --radius 1.5 --duration 8 --heading tangent --rate $((n / 8)) -o "$dir/path.csv"
    : > "$dir/retime"; : > "$dir/convert"
    for _ in $(seq "$runs"); do
      measure "$bin" retime -q --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" >> "$dir/retime"
      measure "$bin" convert --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" >> "$dir/convert"
    done
    rt=$(awk '{print $1}' "$dir/retime" | median); cv=$(awk '{print $1}' "$dir/convert" | median)
    for p in retime convert; do
      w=$(awk '{print $1}' "$dir/$p" | median); c=$(awk '{print $3}' "$dir/$p" | median)
      m=$(awk '{print $2}' "$dir/$p" | median | awk '{printf "%.1f", $1/1024}')
      ratio=$([ "$p" = retime ] && awk -v a="$rt" -v b="$cv" 'BEGIN {printf "%.2f", a / (b > 0 ? b : 0.001)}' || echo "")
      printf '%-16s %8d %-8s %10s %9s %9s %8s\n' "$(basename "$robot")" "$n" "$p" "$w" "$c" "$m" "$ratio"
    done
  done
done

# Against toppra (optional; needs Python with toppra and the independent reference's modules,
# REF=/work/ref/retime by default; skipped without them — CI never runs this script).
# Same path and grid: the figure eight with N poses is retimed on N grid points (N ≥ 400,
# so the grid is the poses themselves), and toppra (seidel solver, canonical constraint
# coefficients, speed and torque boxes of the reference's omni4.yaml, the same robot for
# both) gets the same poses and N grid points. Product: the whole process (read, solve,
# verify, uniform slowdown, write), median of RUNS; toppra: compute_parameterization alone,
# best of 3. Solver to solver: the product's passes alone (examples/retime_solver.rs: the
# backward and forward passes of the first solution, best of 20; its set-up, the grid, the
# wheel terms and, without motors, every point's limits as lines, apart, as toppra's constructor
# takes its constraint coefficients) against toppra's compute_parameterization (its constraint
# set-up apart).
ref=${REF:-/work/ref/retime}
if python3 -c "import toppra, numpy" 2>/dev/null && [ -f "$ref/toppra_ref.py" ]; then
  printf '\n%-10s %10s %10s %10s %14s %14s %8s %8s\n' gridpoints "retime s" "passes s" "set-up s" "toppra solve s" "toppra dur s" "process" "solver"
  for n in 1000 10000; do
    "$bin" gen lemniscate --radius 1.5 --duration 8 --heading tangent --rate $((n / 8)) -o "$dir/path.csv"
    : > "$dir/retime"
    for _ in $(seq "$runs"); do
      # Nanosecond wall clock: GNU time's 10 ms steps are too coarse here.
      start=$(date +%s%N)
      "$bin" retime -q --robot "$ref/robots/omni4.yaml" "$dir/path.csv" -o "$dir/out.csv"
      echo "$(( $(date +%s%N) - start ))" | awk '{printf "%.4f\n", $1 / 1e9}' >> "$dir/retime"
    done
    rt=$(median < "$dir/retime")
    read -r _ _ _ setup _ passes _ _ < <("$solver" "$ref/robots/omni4.yaml" "$dir/path.csv" 20)
    tp=$(cd "$ref" && python3 - "$dir/path.csv" <<'PY'
import sys, numpy as np
from model import Robot
from pathgeom import read_poses, Path
import toppra_ref as TR
rb = Robot("robots/omni4.yaml")
wm = [w.max_speed for w in rb.wheels]; tm = [w.max_torque for w in rb.wheels]
t, q = read_poses(sys.argv[1])
P = Path(q, rb.rho)
best, dur = np.inf, 0.0
for _ in range(3):
    solve, dur = 0.0, 0.0
    for seg in P.segments:
        d, _, s = TR.solve(rb, seg, len(seg.sk) - 1, wm, tm, mode="canonical")
        solve += s; dur += d
    best = min(best, solve)
print(f"{best:.4f} {dur:.4f}")
PY
)
    ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.1f", a / (b > 0 ? b : 1e-6)}'; }
    printf '%-10d %10s %10s %10s %14s %14s %8s %8s\n' "$n" "$rt" "$passes" "$setup" ${tp% *} ${tp#* } \
      "$(ratio "${tp% *}" "$rt")" "$(ratio "${tp% *}" "$passes")"
  done
else
  echo; echo "toppra comparison skipped (no python3 with toppra, or no reference at $ref)"
fi
