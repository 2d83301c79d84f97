#!/usr/bin/env bash
# Regenerates BENCHMARKS.md: the core's criterion benchmarks on the host (short measurement
# times), the quality-versus-cost table of the seed-scene model under every solver and step
# count offered, the Cortex-M4F instructions per sample of each of those (QEMU, -icount), and
# the report itself (bench/report.py, Python 3 standard library only).
#
# Usage: bench/run.sh            (about 15 minutes on two cores from a warm host build, 2026-12-18)
# Env:   ARMFLOW_BENCH_FULL=1    also time the seed-shaped model at batch 1,000 (adds ~7 min)
#        ARMFLOW_BENCH_CAPACITY=1  run the capacity sweep first (bench/capacity.sh, ~45 minutes);
#                                its results (target/capacity) are reported whenever present
#        ARMFLOW_BENCH_CEILING=1   measure where the models' collisions are (bench/ceiling.sh,
#                                ~10 min); its results (target/ceiling) are reported whenever present
#        ARMFLOW_BENCH_POSE_LOSS=1 sweep the goal students' pose loss (bench/pose-loss.sh, ~12
#                                min); its results (target/pose-loss) are reported whenever present
#        ARMFLOW_BENCH_ARCHITECTURE=1 train and measure the block forms and the recipe's levers
#                                (the trainer's `architecture` example, ~30 min); its results
#                                (target/architecture) are reported whenever present
#        BENCH_OUT               where the raw results go (default target/bench-report)
#        BENCH_N                 samples per quality row (default 10000)
#        BENCH_SEEDS             sampling seeds every quality row is the mean of (default 0,1,2)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${BENCH_OUT:-$root/target/bench-report}"
n="${BENCH_N:-10000}"
seeds="${BENCH_SEEDS:-0,1,2}"
rm -rf "$out"
mkdir -p "$out/blobs" "$out/eval" "$out/m4"
date -u +%Y-%m-%dT%H:%M:%SZ > "$out/started"
touch "$out/started.stamp"
start=$(date +%s)
stamp() { echo "== $1 ($(( $(date +%s) - start )) s)" >&2; }

embedding=weights/two-link-embedding.postcard
shipped=weights/two-link.postcard
# The one-Gaussian model of the previous release (no component table), for the component rows.
single=weights/one-gaussian-embedding.postcard
# Every shipped scene model, for the per-scene component table: scene:weights.
scenes=(seed:weights/two-link.postcard three-link:weights/three-link.postcard
        four-link:weights/four-link.postcard eight-link:weights/eight-link.postcard
        cluttered:weights/cluttered.postcard)
# Low evaluation counts (a table baked for midpoint x 4 holds k/8, so all four; one baked for
# Euler x 2 holds 0 and 1/2, so Euler x 1 and x 2: eval_low skips the rest).
low=(euler:1 euler:2 euler:4 euler:8)
# Every (solver, steps) the table offers.
rows=(euler:1 euler:2 euler:4 euler:8 euler:16 euler:100
      midpoint:2 midpoint:4 midpoint:8 heun:2 heun:4 heun:8)

stamp "build the CLI and the benches"
cargo build --release -j 2 -p armflow-trainer
cargo bench --no-run -j 2 -p armflow-core --bench sampler
armflow="$root/target/release/armflow"

stamp "host benchmarks (criterion)"
cargo bench -j 2 -p armflow-core --bench sampler -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot 2>&1 | tee "$out/criterion.log"

stamp "host benchmarks again, built for this CPU (-C target-cpu=native: AVX-512, FMA)"
# A separate target directory, so the shared one keeps its default-target artefacts.
CARGO_TARGET_DIR="$root/target/bench-native" RUSTFLAGS="-C target-cpu=native" \
  cargo bench -j 2 -p armflow-core --bench sampler -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot \
  '^(one network evaluation|sample|dense)' 2>&1 | tee "$out/criterion-native.log"

stamp "quality versus cost on the seed scene (n = $n per row, seeds $seeds)"
"$armflow" eval --json --seeds "$seeds" --weights "$shipped" --n "$n" > "$out/eval/shipped.json"
for r in "${rows[@]}"; do
  s="${r%%:*}" k="${r##*:}"
  "$armflow" eval --json --seeds "$seeds" --weights "$embedding" --solver "$s" --steps "$k" --n "$n" \
    > "$out/eval/$s-$k.json"
done

for r in "${rows[@]}"; do
  s="${r%%:*}" k="${r##*:}"
  "$armflow" eval --json --seeds "$seeds" --weights "$single" --solver "$s" --steps "$k" --n "$n" \
    > "$out/eval/single-$s-$k.json"
done

stamp "components: every shipped scene model at 1, 2, 4, 8 evaluations (n = $n per row)"
mkdir -p "$out/scenes"
eval_low() { # dir scene weights prefix: each of the low counts, into dir/prefix-solver-steps.json
  local dir="$1" scene="$2" w="$3" prefix="$4" r s k
  for r in "${low[@]}"; do
    s="${r%%:*}" k="${r##*:}"
    # A table baked for fewer time points (Euler x 2 holds 0 and 1/2) does not hold every
    # count: the eval refuses it in one line, and the report leaves the cell out.
    if "$armflow" eval --json --seeds "$seeds" --scene "scenes/$scene.toml" --weights "$w" --solver "$s" --steps "$k" \
      --n "$n" > "$dir/$prefix-$s-$k.json.tmp" 2> "$dir/$prefix-$s-$k.err"; then
      mv "$dir/$prefix-$s-$k.json.tmp" "$dir/$prefix-$s-$k.json"
    else
      rm -f "$dir/$prefix-$s-$k.json.tmp" "$dir/$prefix-$s-$k.json"
    fi
  done
}
eval_scene() { # dir scene weights: the weights' own solver, then eval_low, named after the scene
  local dir="$1" scene="$2" w="$3"
  "$armflow" eval --json --seeds "$seeds" --scene "scenes/$scene.toml" --weights "$w" --n "$n" \
    > "$dir/$scene-default.json"
  eval_low "$dir" "$scene" "$w" "$scene"
}
for sc in "${scenes[@]}"; do
  name="${sc%%:*}" w="${sc##*:}"
  "$armflow" info --json "$w" > "$out/scenes/$name-info.json"
  eval_scene "$out/scenes" "$name" "$w"
done
eval_low "$out/scenes" three-link weights/three-link-one-gaussian.postcard three-link-single

stamp "spatial arms: one check, rejection vs the model per valid configuration (criterion)"
cargo bench -j 2 -p armflow-trainer --bench spatial -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot 2>&1 | tee "$out/spatial.log"

stamp "spatial arms: quality against evaluations (n = $n per row)"
mkdir -p "$out/spatial"
for name in ur5-cell panda-shelf iiwa-cell; do
  w="weights/$name.postcard"
  [[ -f "$w" ]] || continue
  eval_scene "$out/spatial" "$name" "$w"
done

stamp "int8 and batched sampling: host rates, quality, Cortex-M4F and M0 images"
mkdir -p "$out/int8"
cargo bench -j 2 -p armflow-core --bench quant -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot 2>&1 | tee "$out/quant.log"
cargo bench -j 2 -p armflow-trainer --bench batch -- \
  --warm-up-time 0.5 --measurement-time 1 --noplot 2>&1 | tee "$out/batch.log"
"$armflow" eval --json --seeds "$seeds" --weights weights/two-link.int8.postcard --n "$n" > "$out/int8/eval-int8.json"
"$armflow" eval --json --seeds "$seeds" --weights "$shipped" --n "$n" > "$out/int8/eval-f32.json"
image() { # name scene blob qemu.sh-options...
  local name="$1" scene="$2" blob="$3"
  shift 3
  ARMFLOW_SCENE="$scene" ARMFLOW_WEIGHTS="$blob" firmware-sim/qemu.sh --icount "$@" \
    | tail -n 1 > "$out/int8/$name.json"
  echo "int8 $name: $(grep -o '"instructions_per_sample":[0-9]*' "$out/int8/$name.json")" >&2
}
image seed-m4 scenes/seed.toml weights/two-link.int8.postcard
image seed-m4-speed scenes/seed.toml weights/two-link.int8.postcard --speed
image seed-m0 scenes/seed.toml weights/two-link.int8.postcard --m0
image cluttered-m4 scenes/cluttered.toml weights/cluttered.int8.postcard
image cluttered-m0 scenes/cluttered.toml weights/cluttered.int8.postcard --m0
# Every other scene shipped with an int8 file, on the Cortex-M4F (model against rejection per
# valid configuration, measured in the same image).
for name in three-link four-link eight-link panda-shelf ur5-cell iiwa-cell; do
  [[ -f "weights/$name.int8.postcard" ]] || continue
  image "$name-m4" "scenes/$name.toml" "weights/$name.int8.postcard"
done

stamp "Cortex-M4F instructions per sample (QEMU -icount)"
m4() { # name blob ticks
  local line
  line="$(ARMFLOW_WEIGHTS="$2" ARMFLOW_IMAGE_TICKS="$3" firmware-sim/qemu.sh --icount | tail -n 1)"
  echo "$line" > "$out/m4/$1.json"
  echo "m4 $1: $(grep -o '"instructions_per_sample":[0-9]*' <<<"$line")" >&2
}
m4 shipped "$root/$shipped" 1000
m4 single-shipped "$root/weights/one-gaussian.postcard" 1000
for r in "${rows[@]}"; do
  s="${r%%:*}" k="${r##*:}"
  blob="$out/blobs/$s-$k.postcard"
  "$armflow" bake --weights "$embedding" --solver "$s" --steps "$k" --out "$blob" >&2
  # Fewer ticks for the long integrations keep QEMU under a minute; the figure is a mean.
  ticks=300
  [[ $k -ge 100 ]] && ticks=60
  m4 "$s-$k" "$blob" "$ticks"
done

stamp "machine facts"
{
  echo "model_name=$(lscpu | sed -n 's/^Model name: *//p')"
  echo "cpus=$(nproc)"
  echo "threads_per_core=$(lscpu | sed -n 's/^Thread(s) per core: *//p')"
  echo "cpu_mhz=$(sed -n 's/^cpu MHz[^:]*: *//p' /proc/cpuinfo | head -n 1)"
  echo "avx512=$(grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep '^avx512' | sort -u | tr '\n' ' ')"
  echo "fma=$(grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -cx fma)"
  echo "hypervisor=$(grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -cx hypervisor)"
  echo "caches=$(lscpu | sed -n 's/^\(L[0-9a-z]* cache\): *\(.*\)/\1 \2/p' | paste -sd ';' | sed 's/;/; /g')"
  echo "rustc=$(rustc -V)"
  echo "qemu=$(qemu-system-arm --version | head -n 1)"
  echo "commit=$(git rev-parse --short HEAD)"
} > "$out/machine.txt"

stamp "reach: goal-conditioned models against random-restart damped least squares"
REACH_OUT="$out/reach" ARMFLOW="$armflow" bench/reach.sh
SCREEN_OUT="$out/screen" ARMFLOW="$armflow" bench/screen.sh

capacity="${CAPACITY_OUT:-$root/target/capacity}"
if [[ "${ARMFLOW_BENCH_CAPACITY:-0}" == 1 ]]; then
  stamp "capacity sweep (bench/capacity.sh: about 45 minutes; resumes where it stopped)"
  CAPACITY_OUT="$capacity" ARMFLOW="$armflow" bench/capacity.sh
fi
if [[ -d "$capacity" ]]; then
  stamp "capacity figure"
  cargo run --release -j 2 -p armflow-trainer --example capacity_figure -- "$capacity" bench/capacity.png
fi

ceiling="${CEILING_OUT:-$root/target/ceiling}"
if [[ "${ARMFLOW_BENCH_CEILING:-0}" == 1 ]]; then
  stamp "ceiling: where the collisions are (bench/ceiling.sh)"
  CEILING_OUT="$ceiling" CAPACITY_OUT="$capacity" bench/ceiling.sh
fi

pose_loss="${POSE_LOSS_OUT:-$root/target/pose-loss}"
if [[ "${ARMFLOW_BENCH_POSE_LOSS:-0}" == 1 ]]; then
  stamp "pose loss sweep (bench/pose-loss.sh: about 12 minutes; resumes where it stopped)"
  POSE_LOSS_OUT="$pose_loss" ARMFLOW="$armflow" bench/pose-loss.sh
fi
if [[ -d "$pose_loss" ]]; then
  stamp "pose loss figure"
  cargo run --release -j 2 -p armflow-trainer --example pose_loss_figure -- "$pose_loss" bench/pose-loss.png
fi

architecture="${ARCHITECTURE_OUT:-$root/target/architecture}"
if [[ "${ARMFLOW_BENCH_ARCHITECTURE:-0}" == 1 ]]; then
  stamp "architecture: block forms and the recipe's levers (about 30 minutes; resumes where it stopped)"
  cargo run --release -j 2 -p armflow-trainer --example architecture -- "$architecture"
fi

stamp "report"
CAPACITY_OUT="$capacity" CEILING_OUT="$ceiling" POSE_LOSS_OUT="$pose_loss" ARCHITECTURE_OUT="$architecture" \
  python3 bench/report.py "$out" > BENCHMARKS.md
stamp "wrote BENCHMARKS.md"
