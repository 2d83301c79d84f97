#!/usr/bin/env bash
# Screening: a collision screen (`armflow screen`, its threshold chosen by measurement) for
# every shipped unconditioned model, then each model evaluated without and with it, f32 and
# int8, three sampling seeds of 10,000 samples, in one run. bench/report.py --screen renders
# the results as the "Screening" section of BENCHMARKS.md.
#
# Usage: bench/screen.sh    (about 8 minutes on two cores)
# Env:   SCREEN_OUT  where the results go (default target/bench-report/screen)
#        ARMFLOW     the CLI (default target/release/armflow, built first)
#        SHIP=1      also copy each screen whose chosen threshold keeps the fidelity bound to
#                    weights/STEM.screen (the shipped files)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${SCREEN_OUT:-$root/target/bench-report/screen}"
mkdir -p "$out"
source bench/cli.sh
use_armflow
# scene file : weight stem
pairs="seed:two-link three-link:three-link four-link:four-link eight-link:eight-link cluttered:cluttered panda-shelf:panda-shelf ur5-cell:ur5-cell iiwa-cell:iiwa-cell"
for pair in $pairs; do
  scene="${pair%%:*}"; stem="${pair##*:}"
  s="$out/$stem.screen"
  /usr/bin/time -f "%e" -o "$out/$stem-screen-seconds.txt" \
    "$ARMFLOW" screen --json --scene "scenes/$scene.toml" --weights "weights/$stem.postcard" --out "$s" > "$out/$stem-screen.json"
  for kind in f32 int8; do
    w="weights/$stem.postcard"
    [[ $kind == int8 ]] && w="weights/$stem.int8.postcard"
    [[ -f $w ]] || continue
    "$ARMFLOW" eval --json --scene "scenes/$scene.toml" --weights "$w" --seeds 0,1,2 > "$out/$stem-$kind-plain.json"
    "$ARMFLOW" eval --json --scene "scenes/$scene.toml" --weights "$w" --seeds 0,1,2 --screen "$s" > "$out/$stem-$kind-screened.json"
  done
  if [[ "${SHIP:-0}" == 1 ]] && python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["fidelity_kept"] else 1)' "$out/$stem-screen.json"; then
    cp "$s" "weights/$stem.screen"
  fi
  echo "screen $stem: done" >&2
done
