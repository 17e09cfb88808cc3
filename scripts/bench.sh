#!/usr/bin/env bash
# Benchmark of `omnidrive convert` against the I/O floor (issue 4).
#
#   scripts/bench.sh [RUNS]        (default 5 alternated runs at 1M samples, 3 at 10M)
#
# Generates 1M- and 10M-sample pose paths (examples/gen_path.rs), converts them with the
# 4-wheel mecanum robot (mass and rolling resistance: torques on), file in, file out, and times
# in the same run the I/O floor (examples/io_floor.rs: csv crate in, 4 numbers parsed, 9
# shortest-form numbers out per row, no physics). Prints median wall time, rows/s, input MB/s,
# the convert/floor ratio and peak resident memory; then peak memory for every input form and
# --window 31. Needs GNU time (/usr/bin/time). Scratch files go to $BENCH_DIR (default a
# temporary folder; BENCH_DIR=/dev/shm/omnidrive-bench takes the disk out of the timing),
# removed at the end. CPU s is user + system time, summed over threads.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
dir=${BENCH_DIR:-$(mktemp -d)}
mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --bin omnidrive --example gen_path --example io_floor
bin=target/release
robot=robots/mecanum.yaml

# median of the numbers on stdin
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# run CMD…: prints "wall_seconds peak_kib cpu_seconds"
measure() { /usr/bin/time -f "%e %M %U %S" -o "$dir/time" "$@" >/dev/null; awk '{print $1, $2, $3 + $4}' "$dir/time"; }

echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "rustc: $(rustc --version)"
printf '\n%-8s %-8s %10s %12s %9s %10s %8s\n' samples program "median s" "rows/s" "MB/s in" "peak MiB" "CPU s"
for n in 1000000 10000000; do
  r=$runs
  [ "$n" -gt 1000000 ] && r=$(( runs < 3 ? runs : 3 ))
  "$bin/examples/gen_path" "$n" > "$dir/path.csv"
  mb=$(stat -c %s "$dir/path.csv" | awk '{print $1/1e6}')
  : > "$dir/convert"; : > "$dir/floor"
  for _ in $(seq "$r"); do
    measure "$bin/omnidrive" convert --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" >> "$dir/convert"
    measure "$bin/examples/io_floor" "$dir/path.csv" "$dir/floor.csv" >> "$dir/floor"
  done
  for prog in convert floor; do
    t=$(cut -d' ' -f1 "$dir/$prog" | median)
    m=$(cut -d' ' -f2 "$dir/$prog" | sort -g | tail -1)
    c=$(cut -d' ' -f3 "$dir/$prog" | median)
    printf '%-8s %-8s %10.3f %12.0f %9.1f %10.1f %8.2f\n' "$n" "$prog" "$t" "$(echo "$n $t" | awk '{print $1/$2}')" \
      "$(echo "$mb $t" | awk '{print $1/$2}')" "$(echo "$m" | awk '{print $1/1024}')" "$c"
  done
  tc=$(cut -d' ' -f1 "$dir/convert" | median); tf=$(cut -d' ' -f1 "$dir/floor" | median)
  echo "$n samples: convert/floor = $(echo "$tc $tf" | awk '{printf "%.3f", $1/$2}') (median of $r alternated runs)"
done

printf '\npeak resident memory, 10M samples:\n'
for form in pose twist body; do
  "$bin/examples/gen_path" 10000000 "$form" > "$dir/path.csv"
  for extra in "" "--window 31 --order 3"; do
    # shellcheck disable=SC2086
    m=$(measure "$bin/omnidrive" convert --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" $extra | cut -d' ' -f2)
    printf '  %-6s %-22s %6.1f MiB\n' "$form" "${extra:-default}" "$(echo "$m" | awk '{print $1/1024}')"
  done
done
