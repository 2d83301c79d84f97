#!/usr/bin/env bash
# Batched host sampling alone: `cargo bench -p armflow-trainer --bench batch` (the shipped
# seed-scene model and a synthetic seven-joint one, every path and batch size, one thread),
# the same short measurement times as bench/run.sh. bench/report.py --batch renders its table,
# the one in the "Integer inference and batched host sampling" section of BENCHMARKS.md.
#
# Usage: bench/batch.sh    (about 4 minutes on two cores from a warm build)
# Env:   BATCH_OUT  where the log goes (default target/bench-report/batch)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${BATCH_OUT:-$(pwd)/target/bench-report/batch}"
mkdir -p "$out"
touch "$out/started.stamp"
cargo bench -j 2 -p armflow-trainer --bench batch -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot 2>&1 | tee "$out/batch.log"
python3 bench/report.py --batch "$out"
