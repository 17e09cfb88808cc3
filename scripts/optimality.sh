#!/usr/bin/env bash
# Issue 20's optimality table: `omnidrive retime` on the README's figure eight (401 poses) for
# four shipped robots, at the poses and at --rate 100 and 1000, margins 0 and 0.005, against an
# independent time-optimal solution of the same limits on a 20 000-point grid (REF, default
# /work/ref/retime: a TOPP-RA reference written from SPEC.md alone, enforcing every interval's
# limits at both ends; skipped without it — CI never runs this script).
#
#   scripts/optimality.sh            prints: robot margin rate duration ref excess% bound% check
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin omnidrive
bin=$PWD/target/release/omnidrive
ref=${REF:-/work/ref/retime}
py=${PYTHON:-$ref/.venv/bin/python}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bin" gen lemniscate --radius 1.5 --duration 8 --heading tangent -o "$dir/eight.csv"
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-12s %6s %5s %9s %9s %8s %6s %6s %7s\n' robot margin rate "retime s" "ref s" "excess" bound peak check
for robot in omni4 omni4_dc ftc_mecanum mecanum_frc; do
  for margin in 0 0.005; do
    if [ -x "$py" ] && [ -f "$ref/run.py" ]; then
      r=$(cd "$ref" && "$py" run.py "$OLDPWD/robots/$robot.yaml" "$dir/eight.csv" --margin "$margin" --grid 20000 --no-study \
          | "$py" -c 'import json,sys; print("%.6f" % json.load(sys.stdin)["duration"])')
    else
      r=-
    fi
    for rate in poses 100 1000; do
      args=(retime --robot "robots/$robot.yaml" "$dir/eight.csv" --margin "$margin" -o "$dir/out.csv")
      [ "$rate" = poses ] || args+=(--rate "$rate")
      line=$("$bin" "${args[@]}" 2>&1)
      d=$(tail -1 "$dir/out.csv" | cut -d, -f1)
      bound=$(sed -n 's/.*a limit binds on \([0-9]*\) %.*/\1/p' <<<"$line")
      peak=$(sed -n 's/.*highest \([0-9.]*\) %.*/\1/p' <<<"$line")
      if "$bin" check --robot "robots/$robot.yaml" "$dir/out.csv" >/dev/null 2>&1; then ok=pass; else ok=FAIL; fi
      excess=$([ "$r" = - ] && echo - || awk -v a="$d" -v b="$r" 'BEGIN {printf "%+.3f%%", 100 * (a / b - 1)}')
      printf '%-12s %6s %5s %9.4f %9s %8s %5s%% %5s%% %7s\n' "$robot" "$margin" "$rate" "$d" "$r" "$excess" "$bound" "$peak" "$ok"
    done
  done
done
