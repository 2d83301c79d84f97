#!/usr/bin/env bash
# Reach: the shipped goal-conditioned models (and the teachers they were distilled from) against
# random-restart damped least squares, on
# 1,000 pose goals per scene (tool poses of fresh free configurations, not the training data),
# the same refinement, check and budget, three sampling seeds. bench/report.py renders the
# results as the "Reach" section of BENCHMARKS.md.
#
# Usage: bench/reach.sh    (1 to 3 minutes on two cores, QEMU included; bench/run.sh runs it)
# Env:   REACH_OUT   where the results go (default target/bench-report/reach)
#        ARMFLOW     the CLI (default target/release/armflow, built first)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${REACH_OUT:-$root/target/bench-report/reach}"
mkdir -p "$out"
source bench/cli.sh
use_armflow
for scene in panda-shelf ur5-cell; do
  goals="$out/$scene-goals.csv"
  "$ARMFLOW" goals --scene "scenes/$scene.toml" --n 1000 --seed 1 --out "$goals"
  "$ARMFLOW" info --json --weights "weights/$scene.pose.postcard" > "$out/$scene-model-info.json"
  for seed in 0 1 2; do
    # The shipped one-step student, its quantised copy (what the firmware links), both at
    # their own solver, and the teacher it was distilled from at Euler x 8 (the reference).
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$scene.pose.postcard" \
      --goals "$goals" --seed "$seed" > "$out/$scene-model-seed-$seed.json"
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$scene.pose.int8.postcard" \
      --goals "$goals" --seed "$seed" > "$out/$scene-model-int8-seed-$seed.json"
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$scene.pose-teacher.postcard" \
      --goals "$goals" --solver euler --steps 8 --seed "$seed" > "$out/$scene-teacher-euler-8-seed-$seed.json"
    for it in 10 30; do
      "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --baseline --iterations "$it" \
        --goals "$goals" --seed "$seed" > "$out/$scene-baseline-$it-seed-$seed.json"
    done
  done
  echo "reach $scene: done" >&2
done

# The Cortex-M4F image (QEMU, -icount shift=0): each scene's first 100 goals, model and
# baseline, with the quantised model (the firmware's default) and with the f32 one.
for scene in panda-shelf ur5-cell; do
  head -n 101 "$out/$scene-goals.csv" > "$out/$scene-goals-100.csv"
  for kind in int8 f32; do
    weights="weights/$scene.pose.postcard"
    [[ $kind == int8 ]] && weights="weights/$scene.pose.int8.postcard"
    ARMFLOW_IMAGE_SEED=7 ARMFLOW_SCENE="scenes/$scene.toml" \
      ARMFLOW_WEIGHTS="$weights" ARMFLOW_IMAGE_GOALS="$out/$scene-goals-100.csv" \
      firmware-sim/qemu.sh --icount | grep '^{"reach"' > "$out/$scene-m4-$kind.jsonl"
  done
  echo "reach $scene on the Cortex-M4F: done" >&2
done

