#!/usr/bin/env bash
# Long, instrumented fuzz runs of the targets in fuzz/ (cargo-fuzz / libFuzzer on the stable
# toolchain: `--sanitizer none` needs no nightly flag). The target bodies are in crates/exsets-fuzz-targets/src/fuzz/;
# crates/exsets-fuzz-targets/tests/fuzz_replay.rs replays them uninstrumented, and that replay is what CI runs.
#
#   scripts/fuzz.sh                 every target, each until 1,000,000 runs or 30 minutes
#   scripts/fuzz.sh 60 rbf hull     only these targets, at most 60 s each
#
# Each run prints libFuzzer's final stats; a summary line per target goes to
# fuzz/logs/summary.txt. A crash leaves its input in fuzz/artifacts/<target>/: copy it to
# fuzz/regressions/<target>/<what-it-was> and add a named test in crates/exsets-fuzz-targets/tests/fuzz_replay.rs.
# New corpus entries go to fuzz/corpus/<target>/ (ignored by git; delete it when done).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

seconds=${1:-1800}
shift || true
if [ "$#" -gt 0 ]; then
    targets=("$@")
else
    targets=(examples_file model_file rbf hull sets warp)
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked --version 0.13.2
fi
# One thread per fuzzer: set learning and batch evaluation use rayon.
export RAYON_NUM_THREADS=1

nice -n 10 cargo fuzz build --sanitizer none

mkdir -p logs
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    dict=()
    case "$t" in *_file) dict=(-dict=json.dict) ;; esac
    start=$(date +%s)
    status=0
    nice -n 15 cargo fuzz run --sanitizer none "$t" "corpus/$t" "regressions/$t" -- \
        -runs=1000000 -max_total_time="$seconds" -max_len=4096 -timeout=10 \
        -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 "${dict[@]}" \
        >"logs/$t.log" 2>&1 || status=$?
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "logs/$t.log" | tail -n 1)
    line="$t: ${runs:-?} runs in $(($(date +%s) - start)) s, exit $status"
    echo "$line" | tee -a logs/summary.txt
    if [ "$status" -ne 0 ]; then
        tail -n 40 "logs/$t.log"
        exit "$status"
    fi
done
