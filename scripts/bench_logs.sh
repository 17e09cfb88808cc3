#!/usr/bin/env bash
# Benchmark of the robot-log readers (issue 23): the same N samples read from a log and from
# CSV, by the same command, alternated.
#
#   scripts/bench_logs.sh [RUNS] [N]      (default 5 runs of 1 000 000 samples)
#
# examples/gen_log.rs writes the samples as logs and as CSV with the very same numbers (whole
# microsecond times). Timed, release build, median wall time of RUNS alternated runs:
# 1. convert (robots/mecanum.yaml) of a pose path: a WPILib data log with one struct:Pose2d
#    entry (decoded through its schema) against t,x,y,phi CSV;
# 2. odometry of four encoders and a gyro: five double entries of a data log (interpolation
#    on the first one's clock) against the same six CSV columns;
# 3. odometry of wheel speeds: a ROS 2 bag of sensor_msgs/JointState (omnidrive's own writer)
#    against the same CSV;
# 4. reading alone (examples/read_rows.rs): the rows of case 2, read on one thread through
#    the reader a command uses (the log's first pass and its decoding and alignment, or the
#    CSV parser), every number summed, nothing converted or written.
# Peak resident memory (the most of the runs) and the median CPU time (user + sys) are printed
# beside each. The timed runs write their output to /dev/null (standard output): what is
# timed is the reading and the conversion, not the disk's writeback, which made the times of
# runs writing 100 MB each vary by a fifth. Needs GNU time (/usr/bin/time). Scratch files
# go to $BENCH_DIR (default a temporary folder), removed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
n=${2:-1000000}
dir=${BENCH_DIR:-$(mktemp -d)}
mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --bin omnidrive --example gen_log --example read_rows
od=target/release/omnidrive
target/release/examples/gen_log "$n" "$dir"

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
measure() { /usr/bin/time -f "%e %M %U %S" -o "$dir/time" "$@" >/dev/null; cat "$dir/time"; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "$n samples; files: $(cd "$dir" && ls -l --block-size=K pose.* wheels.* speeds.csv | awk '{printf "%s %s; ", $NF, $5}')"

pose_map="x=/Odometry/Robot,y=/Odometry/Robot,phi=/Odometry/Robot"
wheel_map="pos_fl=/Drive/FL/Position,pos_fr=/Drive/FR/Position,pos_rl=/Drive/RL/Position,pos_rr=/Drive/RR/Position,gyro=/Gyro/Yaw"
bag_map="omega_fl=/omnidrive/wheels.fl,omega_fr=/omnidrive/wheels.fr,omega_rl=/omnidrive/wheels.rl,omega_rr=/omnidrive/wheels.rr"
robot=robots/mecanum.yaml

# Same output from both, before any timing: the log is read as the CSV is.
"$od" convert -r $robot "$dir/pose.csv" -o "$dir/a.csv"
"$od" convert -r $robot "$dir/pose.wpilog" --map "$pose_map" -o "$dir/b.csv"
cmp "$dir/a.csv" "$dir/b.csv"
"$od" odometry -r $robot "$dir/wheels.csv" -o "$dir/a.csv"
"$od" odometry -r $robot "$dir/wheels.wpilog" --map "$wheel_map" -o "$dir/b.csv"
cmp "$dir/a.csv" "$dir/b.csv"
"$od" odometry -r $robot "$dir/speeds.csv" -o "$dir/a.csv"
"$od" odometry -r $robot "$dir/wheels.mcap" --map "$bag_map" --log-time -o "$dir/b.csv"
cmp "$dir/a.csv" "$dir/b.csv"
echo "outputs identical from the logs and from CSV (cmp)"

bench() {
  local label=$1 csv_cmd=$2 log_cmd=$3
  : > "$dir/csv.t"; : > "$dir/log.t"
  for _ in $(seq "$runs"); do
    measure $csv_cmd >> "$dir/csv.t"
    measure $log_cmd >> "$dir/log.t"
  done
  local c l cm lm cc lc
  c=$(cut -d' ' -f1 "$dir/csv.t" | median); l=$(cut -d' ' -f1 "$dir/log.t" | median)
  cm=$(cut -d' ' -f2 "$dir/csv.t" | sort -g | tail -1); lm=$(cut -d' ' -f2 "$dir/log.t" | sort -g | tail -1)
  cc=$(awk '{print $3 + $4}' "$dir/csv.t" | median); lc=$(awk '{print $3 + $4}' "$dir/log.t" | median)
  printf "%-34s CSV %6.3f s %7.1f MiB   log %6.3f s %7.1f MiB   log/CSV %.2f   CPU (user+sys) CSV %.2f s log %.2f s\n" \
    "$label" "$c" "$(echo "$cm/1024" | bc -l)" "$l" "$(echo "$lm/1024" | bc -l)" "$(echo "$l/$c" | bc -l)" "$cc" "$lc"
}
bench "convert, Pose2d struct (.wpilog)" \
  "$od convert -r $robot $dir/pose.csv" \
  "$od convert -r $robot $dir/pose.wpilog --map $pose_map"
bench "odometry, 5 doubles (.wpilog)" \
  "$od odometry -r $robot $dir/wheels.csv" \
  "$od odometry -r $robot $dir/wheels.wpilog --map $wheel_map"
bench "odometry, JointState (.mcap)" \
  "$od odometry -r $robot $dir/speeds.csv" \
  "$od odometry -r $robot $dir/wheels.mcap --map $bag_map --log-time"
# The same rows and the same sum from both, before timing them.
rows=target/release/examples/read_rows
[ "$("$rows" csv "$dir/wheels.csv" | cut -d, -f1-2)" = "$("$rows" log "$dir/wheels.wpilog" "$wheel_map" | cut -d, -f1-2)" ]
bench "reading alone, 5 doubles (.wpilog)" \
  "$rows csv $dir/wheels.csv" \
  "$rows log $dir/wheels.wpilog $wheel_map"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
