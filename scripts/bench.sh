#!/usr/bin/env bash
# Benchmark of every omnidrive command (issues 4 and 15).
#
#   scripts/bench.sh [RUNS]        (default 5 alternated runs; 3 at 10M samples and for retime)
#
# 1. convert against the I/O floor at 1M and 10M samples: pose paths from examples/gen_path.rs,
#    the 4-wheel mecanum robot (mass and rolling resistance: torques on), file in, file out;
#    the floor (examples/io_floor.rs) is the csv crate in, 4 numbers parsed, 9 shortest-form
#    numbers out per row, no physics.
# 2. Every command at 1M rows, the runs alternated: convert with the default rule and with
#    --window 31 --order 3 on a uniform grid; the default rule and --window 7 on a non-uniform
#    grid (gen_path ... jittered); check and retime on a path, odometry, plot and diff on
#    convert's output, gen writing 1M samples. Prints the median wall time, CPU time, peak
#    resident memory at 1M and at 100k rows (equal: bounded), and the ratios of issue 15.
# 3. Peak memory of convert at 10M samples for every input form, default and --window 31.
# The machine's load average is printed before and after: the numbers mean little on a loaded
# machine. Needs GNU time (/usr/bin/time). Scratch files go to $BENCH_DIR (default a temporary
# folder; BENCH_DIR=/dev/shm/omnidrive-bench takes the disk out of the timing), removed at the
# end. CPU s is user + system time, summed over threads.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
few=$(( runs < 3 ? runs : 3 ))
dir=${BENCH_DIR:-$(mktemp -d)}
mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --bin omnidrive --example gen_path --example io_floor
bin=target/release
od=$bin/omnidrive
robot=robots/mecanum.yaml

# median of the numbers on stdin
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# run CMD…: prints "wall_seconds peak_kib cpu_seconds"
measure() { /usr/bin/time -f "%e %M %U %S" -o "$dir/time" "$@" >/dev/null; awk '{print $1, $2, $3 + $4}' "$dir/time"; }
ratio() { echo "$1 $2" | awk '{printf "%.2f", $1/$2}'; }
load() { echo "load average $(cut -d' ' -f1-3 /proc/loadavg)"; }

echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "rustc: $(rustc --version)"
echo "before: $(load)"

printf '\n%-8s %-8s %10s %12s %9s %10s %8s\n' samples program "median s" "rows/s" "MB/s in" "peak MiB" "CPU s"
for n in 1000000 10000000; do
  r=$runs
  [ "$n" -gt 1000000 ] && r=$few
  "$bin/examples/gen_path" "$n" > "$dir/path.csv"
  mb=$(stat -c %s "$dir/path.csv" | awk '{print $1/1e6}')
  : > "$dir/convert"; : > "$dir/floor"
  for _ in $(seq "$r"); do
    measure "$od" convert --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" >> "$dir/convert"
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

# Every command. Inputs of n rows in $dir/$n/: uniform and jittered pose paths, convert's
# output of the uniform one (and a copy for diff), gen's figure eight for retime.
inputs() {
  local d=$dir/$1 rate=$(( $1 / 20000 ))
  mkdir -p "$d"
  "$bin/examples/gen_path" "$1" > "$d/u.csv"
  "$bin/examples/gen_path" "$1" jittered > "$d/j.csv"
  "$od" convert --robot "$robot" "$d/u.csv" -o "$d/wheels.csv"
  cp "$d/wheels.csv" "$d/wheels2.csv"
  "$od" gen lemniscate --radius 1.5 --duration 20000 --rate "$rate" --heading tangent -o "$d/eight.csv"
}
names=(convert convert-w31 convert-jit convert-w7-jit check odometry plot diff gen retime)
command_of() {
  local d=$dir/$2
  case $1 in
    convert) echo "$od convert --robot $robot $d/u.csv -o $d/out.csv" ;;
    convert-w31) echo "$od convert --robot $robot $d/u.csv -o $d/out.csv --window 31 --order 3" ;;
    convert-jit) echo "$od convert --robot $robot $d/j.csv -o $d/out.csv" ;;
    convert-w7-jit) echo "$od convert --robot $robot $d/j.csv -o $d/out.csv --window 7" ;;
    check) echo "$od check --robot $robot $d/u.csv" ;;
    odometry) echo "$od odometry --robot $robot $d/wheels.csv -o $d/out.csv" ;;
    plot) echo "$od plot $d/wheels.csv -o $d/out.svg" ;;
    diff) echo "$od diff --quiet $d/wheels.csv $d/wheels2.csv" ;;
    gen) echo "$od gen lemniscate --radius 1.5 --duration 20000 --rate $(( $2 / 20000 )) --heading tangent -o $d/out.csv" ;;
    retime) echo "$od retime -q --robot robots/omni4.yaml $d/eight.csv -o $d/out.csv" ;;
  esac
}
inputs 1000000
inputs 100000
for name in "${names[@]}"; do : > "$dir/$name"; done
for k in $(seq "$runs"); do
  for name in "${names[@]}"; do
    [ "$name" = retime ] && [ "$k" -gt "$few" ] && continue
    # shellcheck disable=SC2046
    measure $(command_of "$name" 1000000) >> "$dir/$name"
  done
done
printf '\nevery command, 1M rows (median of %s alternated runs, retime %s); peak memory at 1M and 100k rows:\n' "$runs" "$few"
printf '%-15s %9s %8s %10s %10s %10s\n' command "median s" "CPU s" "/convert" "MiB at 1M" "at 100k"
declare -A wall
for name in "${names[@]}"; do
  wall[$name]=$(cut -d' ' -f1 "$dir/$name" | median)
  c=$(cut -d' ' -f3 "$dir/$name" | median)
  m=$(cut -d' ' -f2 "$dir/$name" | sort -g | tail -1)
  # shellcheck disable=SC2046
  small=$(measure $(command_of "$name" 100000) | cut -d' ' -f2)
  printf '%-15s %9.2f %8.2f %10s %10.1f %10.1f\n' "$name" "${wall[$name]}" "$c" "$(ratio "${wall[$name]}" "${wall[convert]}")" \
    "$(echo "$m" | awk '{print $1/1024}')" "$(echo "$small" | awk '{print $1/1024}')"
done
echo "issue 15: --window 31 --order 3 / default (uniform) = $(ratio "${wall[convert-w31]}" "${wall[convert]}") (target <= 1.3)"
echo "issue 15: --window 7 / default (both non-uniform) = $(ratio "${wall[convert-w7-jit]}" "${wall[convert-jit]}"), / default uniform = $(ratio "${wall[convert-w7-jit]}" "${wall[convert]}") (target <= 2)"
echo "issue 15: odometry / convert = $(ratio "${wall[odometry]}" "${wall[convert]}") (target <= 1.4)"
echo "after: $(load)"

printf '\npeak resident memory, 10M samples:\n'
for form in pose twist body; do
  "$bin/examples/gen_path" 10000000 "$form" > "$dir/path.csv"
  for extra in "" "--window 31 --order 3"; do
    # shellcheck disable=SC2086
    m=$(measure "$od" convert --robot "$robot" "$dir/path.csv" -o "$dir/out.csv" $extra | cut -d' ' -f2)
    printf '  %-6s %-22s %6.1f MiB\n' "$form" "${extra:-default}" "$(echo "$m" | awk '{print $1/1024}')"
  done
done
echo "end: $(load)"
