#!/usr/bin/env bash
# The pose loss's trade-off: the goal models' one-step students (64 x 3, 100,000 steps, from
# the shipped teachers) trained with `train --pose-loss W --pose-rotation R` over a grid of
# weights, each drawn on the 1,000 reach goals of bench/reach.sh (three sampling seeds), beside
# random restarts on the same goals. bench/report.py --pose-loss renders the table and
# `cargo run --release -p armflow-trainer --example pose_loss_figure` draws the figure
# (bench/pose-loss.png): valid draws against the solutions' spread, and the drawn error.
#
# Usage: bench/pose-loss.sh [POINT ...]   (POINT is scene:W:R, W = 0 for no pose loss; without
#        arguments the grid below, both scenes at once on two cores; a complete point is
#        skipped, so an interrupted sweep resumes)
# Cost, measured on the 2-core machine the project is developed on: a point's training is 60 s
# without the loss and 70-140 s with it, the whole grid about 12 minutes.
# Env:   POSE_LOSS_OUT   where the results go (default target/pose-loss)
#        ARMFLOW         the CLI (default target/release/armflow, built first)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${POSE_LOSS_OUT:-$root/target/pose-loss}"
mkdir -p "$out"
source bench/cli.sh
use_armflow

grid_for() { # scene
  local s="$1"
  echo "$s:0:0.05 $s:0.1:0.05 $s:0.3:0.05 $s:1:0.05 $s:3:0.05 $s:0.3:0.01 $s:0.3:0.25"
}

goals() { # scene: the goals of bench/reach.sh, and random restarts on them
  local scene="$1" g="$out/$1-goals.csv" seed
  [[ -f "$g" ]] || "$ARMFLOW" goals --scene "scenes/$scene.toml" --n 1000 --seed 1 --out "$g"
  for seed in 0 1 2; do
    local f="$out/$scene-baseline-seed-$seed.json"
    [[ -f "$f" ]] && continue
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --baseline --goals "$g" \
      --seed "$seed" > "$f.part"
    mv "$f.part" "$f"
  done
}

point() { # scene:W:R
  local scene w r dir seed
  IFS=: read -r scene w r <<<"$1"
  dir="$out/$scene-w$w-r$r"
  [[ -f "$dir/done" ]] && return 0
  mkdir -p "$dir"
  local loss=()
  [[ "$w" != 0 ]] && loss=(--pose-loss "$w" --pose-rotation "$r")
  "$ARMFLOW" train --json --scene "scenes/$scene.toml" --goal pose --channels 64 \
    --steps 100000 --margin 0 --reflow "weights/$scene.pose-teacher.postcard" --one-step \
    "${loss[@]}" --out "$dir/student.postcard" > "$dir/train.json" 2> "$dir/train.log"
  for seed in 0 1 2; do
    "$ARMFLOW" reach --json --scene "scenes/$scene.toml" --weights "$dir/student.postcard" \
      --goals "$out/$scene-goals.csv" --seed "$seed" > "$dir/reach-seed-$seed.json"
  done
  echo "point=$1" > "$dir/done"
  echo "pose loss $1: done" >&2
}

sweep() { # points...
  local p
  for p in "$@"; do
    goals "${p%%:*}"
    point "$p"
  done
}

if [[ $# -gt 0 ]]; then
  sweep "$@"
else
  # shellcheck disable=SC2046
  sweep $(grid_for panda-shelf) &
  # shellcheck disable=SC2046
  sweep $(grid_for ur5-cell) &
  wait
fi
