#!/usr/bin/env bash
# The table of the last `cargo bench -p pislerp-benches --bench estimator` run: criterion's median
# time per step (ns) for each estimator, and each one's time relative to pi-slerp in the same
# precision (how many times pi-slerp's step it takes: > 1 means pi-slerp is faster).
# Needs jq. Usage: benches/estimator_table.sh [GROUP]   (default `estimator_step`, the MEMS-gyro
# flight; `estimator_step_table1_gyro`: the flight with the paper's Table 1 gyro)
set -euo pipefail
cd "$(dirname "$0")/.."
target="$(cargo metadata --format-version 1 --no-deps | jq -r .target_directory)"
dir="$target/criterion/${1:-estimator_step}"
ns_per_step() {
    local d="$dir/$1/new"
    local median elements
    median="$(jq .median.point_estimate "$d/estimates.json")"
    elements="$(jq .throughput.Elements "$d/benchmark.json")"
    awk -v m="$median" -v e="$elements" 'BEGIN { printf "%.1f", m / e }'
}
printf '| %-25s | %14s | %17s |\n' "estimator" "median ns/step" "x pi-slerp's time"
printf '|%s|%s|%s|\n' "---------------------------" "---------------:" "------------------:"
for p in f32 f64; do
    ours="$(ns_per_step "pi-slerp-$p")"
    for name in gyro-only pi-slerp pi-slerp-every-sample pi-slerp-paper mahony madgwick ahrs-madgwick ahrs-mahony vqf-6axis imu-fusion; do
        [ -d "$dir/$name-$p" ] || continue
        t="$(ns_per_step "$name-$p")"
        printf '| %-25s | %14s | %17s |\n' "$name-$p" "$t" "$(awk -v t="$t" -v o="$ours" 'BEGIN { printf "%.2f", t / o }')"
    done
done
