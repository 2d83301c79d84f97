#!/usr/bin/env bash
# Reach: the shipped goal-conditioned models (and the teachers they were distilled from) against
# random-restart damped least squares, on
# 1,000 pose goals per scene (tool poses of fresh free configurations, not the training data;
# and 1,000 position goals for the Panda's position model),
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
# Each run: its name (the results' prefix), scene, goal kind and shipped model (weights/M.postcard,
# M.int8.postcard and M-teacher.postcard): the pose models of both cells, and the Panda's
# position model on position goals.
runs="panda-shelf:panda-shelf:pose:panda-shelf.pose ur5-cell:ur5-cell:pose:ur5-cell.pose
panda-shelf-position:panda-shelf:position:panda-shelf.position"
for run in $runs; do
  IFS=: read -r name scene kind model <<<"$run"
  goals="$out/$name-goals.csv"
  "$ARMFLOW" goals --scene "scenes/$scene.toml" --kind "$kind" --n 1000 --seed 1 --out "$goals"
  "$ARMFLOW" info --json --weights "weights/$model.postcard" > "$out/$name-model-info.json"
  for seed in 0 1 2; do
    # The shipped one-step student, its quantised copy (what the firmware links), both at
    # their own solver, and the teacher it was distilled from at Euler x 8 (the reference).
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$model.postcard" \
      --goals "$goals" --seed "$seed" > "$out/$name-model-seed-$seed.json"
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$model.int8.postcard" \
      --goals "$goals" --seed "$seed" > "$out/$name-model-int8-seed-$seed.json"
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "weights/$model-teacher.postcard" \
      --goals "$goals" --solver euler --steps 8 --seed "$seed" > "$out/$name-teacher-euler-8-seed-$seed.json"
    for it in 10 30; do
      "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --baseline --iterations "$it" \
        --goals "$goals" --seed "$seed" > "$out/$name-baseline-$it-seed-$seed.json"
    done
  done
  echo "reach $name: done" >&2
done

# The Cortex-M4F image (QEMU, -icount shift=0): each run's first 100 goals, model and
# baseline, with the quantised model (the firmware's default) and with the f32 one.
for run in $runs; do
  IFS=: read -r name scene _ model <<<"$run"
  head -n 101 "$out/$name-goals.csv" > "$out/$name-goals-100.csv"
  for precision in int8 f32; do
    weights="weights/$model.postcard"
    [[ $precision == int8 ]] && weights="weights/$model.int8.postcard"
    ARMFLOW_IMAGE_SEED=7 ARMFLOW_SCENE="scenes/$scene.toml" \
      ARMFLOW_WEIGHTS="$weights" ARMFLOW_IMAGE_GOALS="$out/$name-goals-100.csv" \
      firmware-sim/qemu.sh --icount | grep '^{"reach"' > "$out/$name-m4-$precision.jsonl"
  done
  echo "reach $name on the Cortex-M4F: done" >&2
done

