#!/usr/bin/env bash
# Batch conversion speed-up (issue 5): 8 files of 200k samples converted with -j 1 and -j 2.
#   scripts/bench_batch.sh [RUNS]    (default 3 alternated runs; median wall times)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
dir=${BENCH_DIR:-$(mktemp -d)}
mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --bin omnidrive --example gen_path
bin=target/release
files=()
for k in 1 2 3 4 5 6 7 8; do
  "$bin/examples/gen_path" 200000 > "$dir/path$k.csv"
  files+=("$dir/path$k.csv")
done
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
: > "$dir/j1"; : > "$dir/j2"
for _ in $(seq "$runs"); do
  for j in 1 2; do
    rm -rf "$dir/out"
    /usr/bin/time -f "%e" -o "$dir/t" "$bin/omnidrive" convert --robot robots/mecanum.yaml \
      --out-dir "$dir/out" -j "$j" --quiet "${files[@]}"
    cat "$dir/t" >> "$dir/j$j"
  done
done
t1=$(median < "$dir/j1"); t2=$(median < "$dir/j2")
echo "8 files x 200000 samples: -j 1 ${t1} s, -j 2 ${t2} s, ratio $(echo "$t1 $t2" | awk '{printf "%.2f", $1/$2}') (median of $runs)"
