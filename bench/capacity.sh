#!/usr/bin/env bash
# The capacity curve: how the model's quality moves with its width, depth, training data and
# optimiser steps, on four scenes, in f32 and in int8, at 1, 2, 4 and 8 network evaluations,
# each figure over three sampling seeds. bench/report.py renders what it writes as the
# "Capacity" section of BENCHMARKS.md; `cargo run --release -p armflow-trainer --example
# capacity_figure` draws the figure.
#
# Usage: bench/capacity.sh [POINT ...]
#   POINT is scene:channels:blocks:data:steps (for example four-link:96:3:200000:20000); without
#   arguments the grid below runs. A point whose results are complete is skipped, so an
#   interrupted sweep resumes where it stopped.
# Env:   CAPACITY_OUT   where the results go (default target/capacity)
#        CAPACITY_N     samples per evaluation (default 10000)
#        ARMFLOW        the CLI to use (default: target/release/armflow, built first)
#
# Every point is baked for Euler x 8, whose time grid holds those of 1, 2 and 4 steps too (the
# cheapest solver `train` would choose may not: a table for Euler x 2 cannot serve Euler x 4).
#
# Cost, measured on the 2-core machine the project is developed on (2026-12-25, two or three
# points at a time): the whole `train` of four-link at 96 x 3, 200k configurations and 20,000
# steps 42 s (73 s at 60,000 steps, 188 s at 200,000; 1M configurations 268 s, mostly data
# and OT pairing); the 24 evaluations of a point 8-15 s on a planar arm, 15-30 s on a spatial
# one; the 22 points of the grid 44 minutes together.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${CAPACITY_OUT:-$root/target/capacity}"
n="${CAPACITY_N:-10000}"
mkdir -p "$out"

source bench/cli.sh
use_armflow

# scene:channels:blocks:data:steps. Width at 3 blocks on every scene; depth, data and steps
# around the 96-channel point on one planar and one spatial scene.
grid=(
  four-link:48:3:200000:20000 four-link:96:3:200000:20000 four-link:192:3:200000:20000
  panda-shelf:48:3:200000:20000 panda-shelf:96:3:200000:20000 panda-shelf:192:3:200000:20000
  eight-link:48:3:200000:20000 eight-link:192:3:200000:20000
  iiwa-cell:48:3:200000:20000 iiwa-cell:192:3:200000:20000
  four-link:96:4:200000:20000 panda-shelf:96:4:200000:20000
  four-link:96:6:200000:20000 panda-shelf:96:6:200000:20000
  four-link:96:3:60000:20000 panda-shelf:96:3:60000:20000
  four-link:96:3:1000000:20000 panda-shelf:96:3:1000000:20000
  four-link:96:3:200000:60000 panda-shelf:96:3:200000:60000 four-link:96:3:200000:200000
  eight-link:96:3:200000:20000
)
points=("$@")
[[ ${#points[@]} -gt 0 ]] || points=("${grid[@]}")

evaluate() { # dir scene weights prefix
  local dir="$1" scene="$2" w="$3" prefix="$4" k s
  for k in 1 2 4 8; do
    for s in 0 1 2; do
      "$ARMFLOW" eval --json --scene "scenes/$scene.toml" --weights "$w" --solver euler \
        --steps "$k" --seed "$s" --n "$n" > "$dir/$prefix-euler-$k-seed-$s.json.part"
      mv "$dir/$prefix-euler-$k-seed-$s.json.part" "$dir/$prefix-euler-$k-seed-$s.json"
    done
  done
}

total=${#points[@]}
i=0
for p in "${points[@]}"; do
  i=$((i + 1))
  IFS=: read -r scene c l data steps <<<"$p"
  name="$scene-c$c-b$l-d$data-s$steps"
  dir="$out/$name"
  if [[ -f "$dir/done" ]]; then
    echo "[$i/$total] $name: done before, skipped" >&2
    continue
  fi
  mkdir -p "$dir"
  t0=$(date +%s)
  echo "[$i/$total] $name: training" >&2
  # The sweep's clearance margin is fixed, so that its points differ in capacity alone: the
  # defaults of the first points, 0.02 on a planar arm and 0.05 m on a spatial one (`train`
  # now chooses a margin on held-out data when none is given).
  # Spatial as the scene parser decides it: a `convention` key or `[[arm.joints]]`.
  margin=0.02
  grep -Eq '^(convention *=|\[\[arm\.joints\]\])' "scenes/$scene.toml" && margin=0.05
  "$ARMFLOW" train --json --int8 --scene "scenes/$scene.toml" --channels "$c" --blocks "$l" \
    --data "$data" --steps "$steps" --margin "$margin" --solver euler --sample-steps 8 \
    --out "$dir/w.postcard" > "$dir/train.json.part"
  mv "$dir/train.json.part" "$dir/train.json"
  echo "[$i/$total] $name: evaluating (trained in $(( $(date +%s) - t0 )) s)" >&2
  evaluate "$dir" "$scene" "$dir/w.postcard" f32
  evaluate "$dir" "$scene" "$dir/w.int8.postcard" int8
  "$ARMFLOW" info --json --weights "$dir/w.int8.postcard" > "$dir/int8-info.json"
  echo "point=$p" > "$dir/done"
  echo "[$i/$total] $name: $(( $(date +%s) - t0 )) s" >&2
done
