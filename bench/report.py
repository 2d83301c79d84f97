#!/usr/bin/env python3
"""Writes BENCHMARKS.md (to stdout) from the raw results bench/run.sh leaves in one directory.

Usage: bench/report.py OUT_DIR > BENCHMARKS.md    (Python 3, standard library only)
       bench/report.py --capacity CAPACITY_DIR      (the capacity section alone)
       bench/report.py --reach REACH_DIR            (the reach section alone)
       bench/report.py --screen SCREEN_DIR          (the screening section alone)
       bench/report.py --pose-loss POSE_LOSS_DIR    (the pose-loss section alone)
       bench/report.py --architecture ARCH_DIR      (the architecture section alone)

Reads OUT_DIR/machine.txt, OUT_DIR/criterion.log (the `armflow-bench {json}` lines),
OUT_DIR/eval/*.json (`armflow eval --json`), OUT_DIR/m4/*.json (`firmware-sim/qemu.sh`), and
criterion's own results under target/criterion (only those written by this run, except the
optional seed-shape batch of 1,000, which is shown with its date when it is older).
"""

import json
import os
import sys
from datetime import datetime, timezone

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROWS = [("euler", k) for k in (1, 2, 4, 8, 16, 100)] + [
    (s, k) for s in ("midpoint", "heun") for k in (2, 4, 8)
]
# The seed's figures, quoted rather than measured here (training its shape the seed's way takes
# about 45 minutes, more than the 10 minutes a benchmark run may spend).
SEED_PUBLISHED = "96.2% free at 100 Euler steps; 1,578,498 parameters (2 -> 512 x 5 -> 2, dim_t 512)"
SEED_RERUN = [
    ("seed code re-run elsewhere, 100k steps (45 min)", "linspace-euler", 100, "90.7%", "0.180", "0.109"),
    ("seed code re-run elsewhere", "linspace-euler", 10, "88.3%", "", ""),
    ("seed code re-run elsewhere", "linspace-euler", 5, "77.5%", "", ""),
]


def table_head(w, titles, align):
    """Writes a Markdown table's header: the line of `titles` ("| a | b |"), then the rule under
    it, one letter of `align` a column: l left-aligned, r right-aligned."""
    assert len(align) == titles.count(" | ") + 1, titles
    w(titles)
    w("|" + "".join({"l": "---|", "r": "---:|"}[a] for a in align))


def load_json(path):
    """A JSON file; an `armflow eval --seeds` summary comes back shaped as one run's report
    whose figures are the means over the seeds, with `seeds` and the free rate's
    `free_rate_range` beside them."""
    with open(path) as f:
        d = json.load(f)
    if isinstance(d, dict) and "runs" in d and d["runs"]:
        return mean_report(d)
    return d


def mean_report(summary):
    """The report of `armflow eval --seeds` as one run's: every figure the mean over the seeds
    (a pair summary's worst pair is the first seed's), the free rate's range beside it."""
    runs = summary["runs"]
    mean = lambda xs: sum(xs) / len(xs)
    r = json.loads(json.dumps(runs[0]))
    for key in ("free_rate", "uniform_free_rate", "tv", "tv_floor", "coverage", "coverage_floor",
                "sample_seconds"):
        r[key] = mean([x[key] for x in runs])
    if r.get("pairs"):
        for side in ("model", "floor"):
            for key in ("mean_tv", "worst_tv", "coverage"):
                r["pairs"][side][key] = mean([x["pairs"][side][key] for x in runs])
    r["seeds"] = summary["seeds"]
    r["free_rate_range"] = [summary["free_rate"]["min"], summary["free_rate"]["max"]]
    return r


def free_cell(e):
    """A report's free rate as a table shows it: the mean over seeds with their range when it
    is a summary (`99.37% (99.22-99.55)`), else the one run's."""
    rng = e.get("free_rate_range")
    if rng:
        return f"{100 * e['free_rate']:.2f}% ({100 * rng[0]:.2f}-{100 * rng[1]:.2f})"
    return f"{100 * e['free_rate']:.2f}%"


def machine(out):
    facts = {}
    with open(os.path.join(out, "machine.txt")) as f:
        for line in f:
            k, _, v = line.rstrip("\n").partition("=")
            facts[k] = v.strip()
    return facts


def criterion(out, target="target"):
    """{full_id: (mean ns, throughput dict, fresh?, mtime)} for every criterion result."""
    since = os.path.getmtime(os.path.join(out, "started.stamp"))
    base = os.path.join(ROOT, target, "criterion")
    found = {}
    for dirpath, _, files in os.walk(base):
        if os.path.basename(dirpath) != "new" or "benchmark.json" not in files:
            continue
        meta = load_json(os.path.join(dirpath, "benchmark.json"))
        est_path = os.path.join(dirpath, "estimates.json")
        est = load_json(est_path)
        mtime = os.path.getmtime(est_path)
        found[meta["full_id"]] = {
            "ns": est["mean"]["point_estimate"],
            "lo": est["mean"]["confidence_interval"]["lower_bound"],
            "hi": est["mean"]["confidence_interval"]["upper_bound"],
            "throughput": meta.get("throughput") or {},
            "fresh": mtime >= since,
            "mtime": mtime,
        }
    return found


def counted(out):
    """The bench's `armflow-bench {json}` lines, by sampler name."""
    rows = {}
    with open(os.path.join(out, "criterion.log")) as f:
        for line in f:
            if line.startswith("armflow-bench "):
                d = json.loads(line[len("armflow-bench "):])
                rows[d["sampler"]] = d
    return rows


def fmt_ns(ns):
    if ns >= 1e9:
        return f"{ns / 1e9:.2f} s"
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} µs"
    return f"{ns:.1f} ns"


def fmt_int(v):
    return f"{v:,}" if v is not None else "n/a"


def bench_lines(path):
    """The JSON objects of a bench log's `armflow-bench {json}` lines (none when it is missing)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [
            json.loads(line[len("armflow-bench "):])
            for line in f
            if line.startswith("armflow-bench ")
        ]


def spatial_section(out, get):
    """The spatial-arm section's lines: criterion results through `get`, the counted lines of
    OUT/spatial.log and the evals in OUT/spatial/."""
    p = []
    w = p.append
    # --- spatial arms ----------------------------------------------------------------------
    spatial_counted = {
        (d["sampler"], d["scene"]): d for d in bench_lines(os.path.join(out, "spatial.log"))
    }
    sdir = os.path.join(out, "spatial")
    sev = {}
    if os.path.isdir(sdir):
        for fn in os.listdir(sdir):
            if fn.endswith(".json"):
                sev[fn[:-5]] = load_json(os.path.join(sdir, fn))
    if spatial_counted or sev:
        w("## Spatial arms: the shipped UR5 and Panda models against uniform rejection")
        w("")
        w(
            "`cargo bench -p armflow-trainer --bench spatial` (one thread, the CLI's own loaded "
            "scene and model): one exact check (capsules, boxes, self pairs, limits; the mean over "
            "1,024 uniform draws, colliding ones stop early), a valid configuration by uniform "
            "rejection with that check, and one from the shipped model validated the same way "
            "(redrawn until free). Checks and network evaluations per valid configuration are "
            "counted over 5,000 valid configurations outside the timed loops."
        )
        w("")
        table_head(w, "| scene | sampler | checks per valid | ns per check | network evaluations per valid | time per valid | vs rejection |", "llrrrrr")
        for scene in ("ur5-cell", "panda-shelf"):
            check = get(f"spatial/one collision check, {scene}")
            rej = get(f"spatial/uniform rejection per valid, {scene}")
            mod = get(f"spatial/model + validation per valid, {scene}")
            for label, key, r in (
                ("uniform rejection", "uniform rejection", rej),
                ("shipped model + validation", "model + validation", mod),
            ):
                c = spatial_counted.get((key, scene), {})
                t = fmt_ns(r["ns"]) if r else "not measured"
                ratio = f"{r['ns'] / rej['ns']:.1f}x" if (r and rej) else ""
                w(
                    f"| {scene} | {label} | {c.get('checks_per_valid', float('nan')):.3f} | "
                    f"{check['ns']:.0f} | {c.get('nfe_per_valid', 0):.2f} | {t} | {ratio} |"
                    if check
                    else f"| {scene} | {label} | | | | {t} | |"
                )
        w("")
        w(
            "Quality against evaluations (`armflow eval --scene S --weights W [--solver euler "
            "--steps K] --seeds 0,1,2`, 10,000 samples a seed): free rate (the mean over the seeds, "
            "their range in brackets), then the pair figures as distances from "
            "their floors (mean and worst TV of the 16 x 16 pair histograms, pooled coverage); "
            "samples outside a limit are counted too (0 by construction). `iiwa-cell` is the "
            "held-out arm: scene built once from KUKA's published parameters and trained with "
            "the defaults, untuned."
        )
        w("")
        table_head(w, "| scene (uniform free) | evaluations | free | mean pair TV | worst pair TV | pair coverage | outside limits |", "llrrrrr")
        for scene in ("ur5-cell", "panda-shelf", "iiwa-cell"):
            for key, label in [(f"{scene}-euler-{k}", f"{k} (Euler)") for k in (1, 2, 4, 8)] + [
                (f"{scene}-default", None)
            ]:
                r = sev.get(key)
                if not r:
                    continue
                if label is None:
                    label = f"{r['nfe']} (shipped default, {r['solver']} x {r['steps']})"
                pr = r.get("pairs") or {}
                mo, fl = pr.get("model", {}), pr.get("floor", {})
                w(
                    f"| {scene} ({100 * r['uniform_free_rate']:.1f}%) | {label} | {free_cell(r)} | "
                    f"{mo.get('mean_tv', 0) - fl.get('mean_tv', 0):+.4f} | {mo.get('worst_tv', 0) - fl.get('worst_tv', 0):+.4f} | "
                    f"{mo.get('coverage', 0) - fl.get('coverage', 0):+.4f} | {r.get('outside_limits', 0)} |"
                )
        w("")
    return p


def int8_section(out, get, peak_gmac):
    """The integer-inference section's lines: the QEMU reports and evals in OUT/int8/, the
    batch bench's criterion results through `get` and its `armflow-bench` lines in
    OUT/batch.log."""
    p = []
    w = p.append
    idir = os.path.join(out, "int8")
    if not os.path.isdir(idir):
        return p
    rep = {}
    for fn in os.listdir(idir):
        if fn.endswith(".json"):
            rep[fn[:-5]] = load_json(os.path.join(idir, fn))
    w("## Integer inference and batched host sampling")
    w("")
    e8, e32 = rep.get("eval-int8"), rep.get("eval-f32")
    if e8 and e32:
        w(
            "Quality on the seed scene (`armflow eval --seeds 0,1,2`, "
            f"{e8.get('n', 10000):,} samples, 8 evaluations): int8 (`weights/two-link.int8.postcard`) "
            f"{free_cell(e8)} free, TV {e8['tv']:.4f}; the f32 model it was quantised from "
            f"{free_cell(e32)}, TV {e32['tv']:.4f} (means over sampling seeds, ranges in brackets)."
        )
        w("")
    w(
        "Images under QEMU (`firmware-sim/qemu.sh --icount`, seed 7, 1,000 ticks; SysTick counts "
        "instructions): the model's draw, one exact check, and uniform rejection with the same "
        "check per valid configuration, measured in the same image. The model's cost per valid "
        "configuration is (draw + check) / first-try valid rate."
    )
    w("")
    table_head(w, "| image | build | instructions per sample | per check | model per valid | rejection per valid | flash bytes | static RAM + peak stack |", "llrrrrrr")
    for key, label, build in (
        ("seed-m4", "seed, Cortex-M4F", "`firmware` (size)"),
        ("seed-m4-speed", "seed, Cortex-M4F", "`firmware-speed` (`--speed`)"),
        ("cluttered-m4", "cluttered, Cortex-M4F", "`firmware` (size)"),
        # Every other scene bench/run.sh images with its int8 file.
        *((f"{n}-m4", f"{n}, Cortex-M4F", "`firmware` (size)")
          for n in ("three-link", "four-link", "eight-link", "panda-shelf", "ur5-cell", "iiwa-cell")),
        ("seed-m0", "seed, Cortex-M0", "`firmware-speed` (`--m0`)"),
        ("cluttered-m0", "cluttered, Cortex-M0", "`firmware-speed` (`--m0`)"),
    ):
        r = rep.get(key)
        if not r or "instructions_per_sample" not in r:
            continue
        s_, c_ = r["instructions_per_sample"], r["instructions_per_check"]
        rate = r.get("first_try_valid_rate") or 1
        w(
            f"| {label} | {build} | {s_:,} | {c_:,} | {round((s_ + c_) / rate):,} | "
            f"{r['rejection_instructions_per_valid']:,} | {r['flash_bytes']:,} | "
            f"{r['ram_bytes']:,} + {r['stack_peak_bytes']:,} |"
        )
    w("")
    p.extend(batch_section(out, get, peak_gmac))
    q8, q32 = get("sample/int8"), get("sample/f32")
    if q8 and q32:
        w(
            "The int8 model on the host, one sample at a time (`cargo bench -p armflow-core "
            f"--bench quant`): {1e9 / q8['ns']:,.0f} samples/s, against {1e9 / q32['ns']:,.0f} "
            "for the f32 model through the same single-sample path."
        )
        w("")
    return p


# Multiply-accumulates per cycle and core at the f32 FMA peak, by the instruction set the batch
# benchmark detected: two FMA ports of 16 lanes (AVX-512) or 8 (AVX2), one MAC a lane a cycle.
FMA_MACS_PER_CYCLE = {"avx512": 32, "avx2": 16}


def batch_section(out, get, peak_gmac=None):
    """The host batch table of `cargo bench -p armflow-trainer --bench batch` (its log in
    `out/batch.log`): samples per second by path and batch size, against one at a time. The
    peak defaults to the detected instruction set's at the clock of /proc/cpuinfo."""
    p = []
    w = p.append
    dev = {d["model"]: d for d in bench_lines(os.path.join(out, "batch.log"))}
    d = dev.get("shipped two-link")
    if not d:
        return p
    if peak_gmac is None:
        mhz = 0.0
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("cpu MHz"):
                    mhz = float(line.split(":")[1])
                    break
        peak_gmac = FMA_MACS_PER_CYCLE.get(d["isa"], 8) * mhz / 1000 or None
        peak_name = f"one core's {d['isa'].upper()} FMA peak ({peak_gmac:.1f} GMAC/s at the nominal clock)"
    else:
        peak_name = "the machine section's AVX-512 peak"
    w(
        "Host, one thread (`cargo bench -p armflow-trainer --bench batch`): samples per second "
        f"of the shipped seed-scene model ({d['macs_per_sample']:,} multiply-accumulates per "
        f"sample, {d['nfe']} evaluations; instruction set detected: {d['isa']}). `exact` paths "
        "give `Sampler::sample`'s bits; `fused` (one FMA per product) and the GEMM crate "
        f"differ by rounding (largest deviation seen: fused {d['max_dev_fused']:.2e}, "
        f"matrixmultiply {d['max_dev_matrixmultiply']:.2e}). The `run-time` rows hold the "
        "model's shape as read from its file (`DynModel`), which is what `armflow sample` and "
        "`eval` run; the others the fixed-size type firmware links. "
        f"The share of the FMA peak counts 2 flops a multiply-accumulate against {peak_name}."
    )
    w("")
    table_head(w, "| path | batch 16 | 64 | 256 | 1,024 | vs single at 256 | share of FMA peak at 256 |", "lrrrrrr")
    single = get("host batch shipped two-link/single/256")
    for path in ("single", "core baseline", "dispatch avx2 exact", "dispatch avx512 exact",
                 "dispatch avx2 fused", "dispatch avx512 fused", "run-time single",
                 "run-time dispatch avx2 exact", "run-time dispatch avx512 exact",
                 "matrixmultiply"):
        cells, at256 = [], None
        for n in (16, 64, 256, 1024):
            r = get(f"host batch shipped two-link/{path}/{n}")
            if r:
                rate = n / (r["ns"] * 1e-9)
                cells.append(f"{rate:,.0f}")
                if n == 256:
                    at256 = rate
            else:
                cells.append("")
        if at256 is None:
            continue
        ratio = f"{at256 * single['ns'] * 1e-9 / 256:.1f}x" if single else ""
        share = f"{100 * at256 * d['macs_per_sample'] / (peak_gmac * 1e9):.1f}%" if peak_gmac else ""
        w(f"| {path} | {' | '.join(cells)} | {ratio} | {share} |")
    w("")
    return p


CAPACITY_BASE = (3, 200000, 20000)


def complete_points(sweep):
    """A bench sweep's complete points under `sweep` (directories with a `done` file naming
    the point), sorted: (directory, the point's fields split at `:`)."""
    if not os.path.isdir(sweep):
        return
    for name in sorted(os.listdir(sweep)):
        d = os.path.join(sweep, name)
        done = os.path.join(d, "done")
        if os.path.isfile(done):
            yield d, open(done).read().strip().removeprefix("point=").split(":")


def seed_runs(d, stem):
    """The result files `{stem}-seed-{s}.json` under `d` that exist, for seeds 0 to 7."""
    files = (os.path.join(d, f"{stem}-seed-{s}.json") for s in range(8))
    return [load_json(f) for f in files if os.path.isfile(f)]


def seed_figures(d, precisions):
    """The `{prec}-euler-{k}-seed-{s}.json` evaluations under `d` averaged over their seeds:
    {(k, prec): (mean free, lo, hi, tv_excess, coverage_deficit, seeds)} (pair figures on arms
    of more than two joints), with the last set of runs read."""
    figs, runs = {}, []
    for k in (1, 2, 4, 8):
        for prec in precisions:
            runs = seed_runs(d, f"{prec}-euler-{k}")
            if not runs:
                continue

            def pick(r, flat, pair, side):
                if r.get("pairs"):
                    return r["pairs"][side][pair]
                return r[flat + ("_floor" if side == "floor" else "")]

            free = [r["free_rate"] for r in runs]
            tv = sum(pick(r, "tv", "mean_tv", "model") - pick(r, "tv", "mean_tv", "floor") for r in runs) / len(runs)
            cov = sum(pick(r, "coverage", "coverage", "floor") - pick(r, "coverage", "coverage", "model") for r in runs) / len(runs)
            figs[(k, prec)] = (sum(free) / len(free), min(free), max(free), tv, cov, len(runs))
    return figs, runs


def fmt_free(f):
    """A free-rate figure of `seed_figures` as "mean% (lo-hi)"."""
    if f is None:
        return ""
    return f"{100 * f[0]:.2f}% ({100 * f[1]:.2f}-{100 * f[2]:.2f})"


ARCHITECTURE_FORMS = ("plain", "residual", "film", "norm", "film+norm", "no-ot", "one-gaussian")


def architecture_section(d):
    """The "Architecture" section: the trainer's architecture example, the core's network
    against residual, FiLM and normalised blocks."""
    p = []
    w = p.append
    w("## Architecture: residual blocks, FiLM and normalisation; the recipe's levers")
    w("")
    w(
        "`cargo run --release -p armflow-trainer --example architecture -- target/architecture` "
        "trains each form of the hidden blocks on the same data with the same recipe (`armflow "
        "train --channels 96 --blocks 3 --data 200000 --steps 20000 --margin M`, M 0.02 planar "
        "and 0.05 m spatial, the default component table) and samples the trained network on "
        "the host at 1, 2, 4 and 8 Euler steps with sampling seeds 0, 1 and 2 (10,000 samples "
        "each, measured as `armflow eval` measures). Forms: `plain` is the core's network (`h = "
        "act(W h + b)`, the time embedding's projection added to the input projection once: "
        "what `armflow train` ships); `residual` adds each block's output to its input; `film` "
        "(residual) conditions every block on time by a scale and shift of its input, `(1 + "
        "gamma(t)) h + beta(t)`, instead of the one addition; `norm` (residual) normalises each "
        "block's input per row (zero mean, unit variance); `film+norm` both. Only `plain` and "
        "`residual` have a weight format; the other forms are measured here first. The last two "
        "rows of a scene are the plain network without one lever of the recipe: `no-ot` pairs "
        "noise and data independently (`--ot-chunk 1`), `one-gaussian` starts from one "
        "Gaussian (`--components 1`). Free rates "
        "are the mean over the seeds with their range; TV and coverage the seeds' mean distance "
        "from their floors (pair figures)."
    )
    w("")
    points = []
    for pd, (scene, form) in complete_points(d):
        train = load_json(os.path.join(pd, "train.json"))
        figs, runs = seed_figures(pd, ("f32",))
        points.append((scene, ARCHITECTURE_FORMS.index(form) if form in ARCHITECTURE_FORMS else 99, form, train, figs, runs))
    if not points:
        w("No architecture results in `target/architecture`: run the `architecture` example.")
        return p
    table_head(w, "| scene | form | parameters | train s | free 1 eval | free 2 | free 4 | free 8 | TV - floor (8) | coverage - floor (8) | uniform |", "llrrrrrrrrr")
    for scene, _, form, train, figs, runs in sorted(points):
        f8 = figs.get((8, "f32"))
        tv = "" if f8 is None else f"{f8[3]:+.4f}"
        cov = "" if f8 is None else f"{-f8[4]:+.4f}"
        uni = f"{100 * runs[0]['uniform_free_rate']:.1f}%" if runs else ""
        w(
            f"| {scene} | {form} | {fmt_int(train.get('params'))} | {train.get('wall_seconds', 0):.0f} | "
            f"{fmt_free(figs.get((1, 'f32')))} | {fmt_free(figs.get((2, 'f32')))} | "
            f"{fmt_free(figs.get((4, 'f32')))} | {fmt_free(f8)} | {tv} | {cov} | {uni} |"
        )
    w("")
    return p


def capacity_points(cap):
    """The complete points of bench/capacity.sh under `cap`, each with its figures averaged
    over the sampling seeds: {(nfe, precision): (mean, lo, hi, tv_excess, coverage_deficit, seeds)}."""
    points = []
    for d, (scene, c, l, data, steps) in complete_points(cap):
        train = load_json(os.path.join(d, "train.json"))
        info = os.path.join(d, "int8-info.json")
        int8_bytes = load_json(info).get("file_bytes") if os.path.isfile(info) else None
        figs, runs = seed_figures(d, ("f32", "int8"))
        points.append({
            "scene": scene, "shape": (int(c), int(l), int(data), int(steps)),
            "params": train.get("params"), "seconds": train.get("wall_seconds"),
            "int8_bytes": int8_bytes, "uniform": runs[0].get("uniform_free_rate") if runs else None,
            "figs": figs,
        })
    points.sort(key=lambda pt: (pt["scene"], pt["shape"]))
    return points


def pose_loss_section(d):
    """The "Reach: the pose loss" section: bench/pose-loss.sh's sweep as a table (the figure is
    drawn by the trainer's pose_loss_figure example)."""
    p = []
    w = p.append
    w("## Reach: the pose loss's trade-off")
    w("")
    w(
        "`bench/pose-loss.sh` trains the goal models' one-step students (`armflow train --goal "
        "pose --channels 64 --steps 100000 --margin 0 --reflow weights/<scene>.pose-teacher.postcard "
        "--one-step [--pose-loss W --pose-rotation R]`) over a grid of weights and draws each "
        "on the 1,000 goals of the Reach section with sampling seeds 0, 1 and 2 (`reach --json`, "
        "the default budget), beside random restarts on the same goals "
        "(`ARMFLOW_BENCH_POSE_LOSS=1 bench/run.sh` runs it; it resumes where it stopped). "
        "Valid per draw is the mean over the seeds with their range; spread is the kept "
        "solutions' mean pairwise distance over random restarts'; drawn error the candidates' "
        "medians before refinement. Figure: `bench/pose-loss.png` (`cargo run --release -p "
        "armflow-trainer --example pose_loss_figure -- target/pose-loss`)."
    )
    w("")
    points = []
    for pd, (scene, wt, rt) in complete_points(d):
        runs, base = seed_runs(pd, "reach"), seed_runs(d, f"{scene}-baseline")
        if runs and base:
            train = load_json(os.path.join(pd, "train.json"))
            points.append((scene, float(rt), float(wt), runs, base, train))
    if not points:
        w("No pose-loss results in `target/pose-loss`: run `bench/pose-loss.sh`.")
        return p
    w("![pose loss](bench/pose-loss.png)")
    w("")
    table_head(w, "| scene | pose loss | rotation weight | valid per draw | goals solved | drawn error (median) | spread / random restarts' | train s |", "lrrrrrrr")

    def mean(rs, k):
        return sum(r[k] for r in rs) / len(rs)

    for scene, rt, wt, runs, base, train in sorted(points, key=lambda t: (t[0], t[2] != 0, t[1], t[2])):
        v = [r["valid_per_draw"] for r in runs]
        spread = mean(runs, "mean_pairwise_distance_rad") / mean(base, "mean_pairwise_distance_rad")
        w(
            f"| {scene} | {'none' if wt == 0 else f'{wt:g}'} | {'' if wt == 0 else f'{rt:g}'} | "
            f"{100 * sum(v) / len(v):.1f}% ({100 * min(v):.1f}-{100 * max(v):.1f}) | "
            f"{100 * mean(runs, 'solved') / mean(runs, 'goals'):.1f}% | "
            f"{1000 * mean(runs, 'raw_position_error_median_m'):.0f} mm, "
            f"{mean(runs, 'raw_rotation_error_median_rad') * 57.29578:.0f} deg | "
            f"{spread:.2f}x | {train.get('wall_seconds', 0):.0f} |"
        )
    w("")
    return p


def capacity_section(cap):
    """The "Capacity" section: bench/capacity.sh's sweep as a table (the figure is drawn by the
    trainer's capacity_figure example)."""
    p = []
    w = p.append
    w("## Capacity: quality against width, depth, data and steps")
    w("")
    points = capacity_points(cap)
    w(
        "`bench/capacity.sh` trains each point (`armflow train --channels C --blocks L --data N "
        "--steps T --int8 --margin M --solver euler --sample-steps 8`, M 0.02 planar and "
        "0.05 m spatial), then "
        "evaluates the f32 and the int8 file at 1, 2, 4 and 8 Euler steps with sampling seeds "
        "0, 1 and 2 (10,000 samples each; `ARMFLOW_BENCH_CAPACITY=1 bench/run.sh` runs it "
        "first; it resumes where it stopped; its 22 points took 44 minutes together on this "
        "2-core machine). Every point is trained by the trainer's own gradient (the grid was "
        "re-run whole on 2026-12-25: its 60,000- and 200,000-step points gave the same figures "
        "as before, bit for bit; its 20,000-step points at 3 and 6 blocks, until then trained "
        "with candle, moved by 0.7 points at most). `train s` is the "
        "whole `train` command: data, components and OT pairing, then the steps. "
        "Free rates are the mean over the seeds with their range; TV and coverage are the "
        "seeds' mean distance from their floors (pair figures on arms of more than two joints). "
        "Figure: `bench/capacity.png` "
        "(`cargo run --release -p armflow-trainer --example capacity_figure -- target/capacity`)."
    )
    w("")
    if not points:
        w("No capacity results in `target/capacity`: run `bench/capacity.sh`.")
        return p
    w("![capacity](bench/capacity.png)")
    w("")
    table_head(w, "| scene | channels x blocks | data | steps | parameters | int8 bytes | train s | free 1 eval | free 2 | free 8 | int8 free 8 | TV - floor (8) | coverage - floor (8) | uniform |", "llrrrrrrrrrrrr")

    for pt in points:
        c, l, data, steps = pt["shape"]
        f = pt["figs"]
        f8 = f.get((8, "f32"))
        tv = "" if f8 is None else f"{f8[3]:+.4f}"
        cov = "" if f8 is None else f"{-f8[4]:+.4f}"
        uni = "" if pt["uniform"] is None else f"{100 * pt['uniform']:.1f}%"
        w(
            f"| {pt['scene']} | {c} x {l} | {data:,} | {steps:,} | {fmt_int(pt['params'])} | "
            f"{fmt_int(pt['int8_bytes'])} | {pt['seconds']:.0f} | {fmt_free(f.get((1, 'f32')))} | "
            f"{fmt_free(f.get((2, 'f32')))} | {fmt_free(f8)} | {fmt_free(f.get((8, 'int8')))} | "
            f"{tv} | {cov} | {uni} |"
        )
    w("")
    return p


def ceiling_section(ceil):
    """The "Ceiling" section: bench/ceiling.sh's measurements of where the colliding samples
    are, per model."""
    p = []
    w = p.append
    w("## Ceiling: where the colliding samples are")
    w("")
    w(
        "`bench/ceiling.sh` runs the trainer's `ceiling` example (`cargo run --release -p "
        "armflow-trainer --example ceiling -- SCENE W K`) on shipped models and on the largest "
        "points of the capacity sweep: 10,000 samples at Euler x K (8; the shipped four-link "
        "file at its own Euler x 2) with each of sampling seeds "
        "0, 1 and 2 (the means are shown). Depth: how far the colliding samples go into what "
        "they hit (the exact check's signed clearance, negated; metres on a spatial arm), the "
        "median and 90th percentile, beside the same for the collisions among 10,000 uniform "
        "draws. Gap: the C-space distance (radians, periodic joints wrapped) from each colliding "
        "sample to its nearest neighbour among 50,000 rejection samples of the free space; the "
        "free spacing is that distance for fresh free samples, the resolution at which the "
        "reference sees the free space, and `within` is the share of the model's collisions "
        "closer to free space than the median spacing. Collisions that are shallow and within "
        "the spacing are a blur of the free space's boundary; deep ones as far out as uniform "
        "draws' are mass where there is no free space."
    )
    w("")
    if not os.path.isdir(ceil):
        w("Not run: `bench/ceiling.sh`.")
        return p
    rows = []
    for fn in sorted(os.listdir(ceil)):
        if fn.endswith(".json"):
            rows.append((fn[:-5], load_json(os.path.join(ceil, fn))))
    if not rows:
        w("Not run: `bench/ceiling.sh`.")
        return p
    table_head(w, "| model | free | depth, model (median / p90) | depth, uniform | gap, model (median / p90) | gap, uniform | free spacing (median) | within the spacing |", "lrrrrrrr")
    q = lambda d: f"{d['median']:.3f} / {d['p90']:.3f}"
    for name, r in rows:
        free = [s["free_rate"] for s in r["seeds"]]
        w(
            f"| {name} | {100 * r['free_rate']:.2f}% ({100 * min(free):.2f}-{100 * max(free):.2f}) | "
            f"{q(r['model_depth'])} | {q(r['uniform_depth'])} | {q(r['model_gap'])} | "
            f"{q(r['uniform_gap'])} | {r['free_spacing']['median']:.3f} | "
            f"{100 * r['within_spacing']:.1f}% |"
        )
    w("")
    return p


def reach_section(reach):
    """The "Reach" section: bench/reach.sh's model and baseline runs, per scene."""
    p = []
    w = p.append
    w("## Reach: collision-free IK solutions for a tool pose or point")
    w("")
    w(
        "`bench/reach.sh`: 1,000 pose goals per scene (`armflow goals --n 1000 --seed 1`, tool "
        "poses of fresh free configurations), and 1,000 position goals (`--kind position`, their "
        "tool points alone) for the Panda's position model (rows \"panda-shelf, position\"), each given a budget of 16 draws and up to 8 "
        "solutions; every candidate is refined by the core's damped least squares (tolerance "
        "1 mm and 1 degree) and checked exactly. Model rows draw from the shipped "
        "goal-conditioned file (a one-step student, and its int8 copy); teacher rows from the "
        "wider model it was distilled from, at Euler x 8; baseline rows start from uniform draws inside the limits "
        "(random-restart damped least squares, the same code). Mean over sampling seeds 0, 1, 2, "
        "range in brackets; microseconds are wall time of drawing, refining and checking on one "
        "thread, per valid draw."
    )
    w("")
    if not os.path.isdir(reach):
        w("Not run: `bench/reach.sh`.")
        return p
    table_head(w, "| scene | starts | evaluations | iterations | valid per draw | goals solved | raw error (median) | us per valid solution | spread (rad) |", "llrrrrrrr")

    def runs(prefix):
        return seed_runs(reach, prefix)

    def stat(rs, key, scale=1.0, fmt="{:.1f}"):
        v = [r[key] * scale for r in rs if r.get(key) is not None]
        if not v:
            return ""
        return (fmt + " ({}-{})").format(sum(v) / len(v), fmt.format(min(v)), fmt.format(max(v)))

    runs_of = (("panda-shelf", "panda-shelf"), ("ur5-cell", "ur5-cell"),
               ("panda-shelf-position", "panda-shelf, position"))
    for scene, label in runs_of:
        info = os.path.join(reach, f"{scene}-model-info.json")
        nfe = str(load_json(info)["nfe"]) if os.path.isfile(info) else ""
        rows = [(f"{scene}-model", "model", nfe, "10"), (f"{scene}-model-int8", "model, int8", nfe, "10")]
        rows += [(f"{scene}-teacher-euler-8", "teacher", "8", "10")]
        rows += [(f"{scene}-baseline-{it}", "baseline", "", str(it)) for it in (10, 30)]
        for prefix, starts, nfe, it in rows:
            rs = runs(prefix)
            if not rs:
                continue
            raw = ""
            if starts.startswith(("model", "teacher")):
                mm = sum(r["raw_position_error_median_m"] for r in rs) / len(rs) * 1e3
                raw = f"{mm:.0f} mm"
                if rs[0].get("goal_kind") != "position":
                    deg = sum(r["raw_rotation_error_median_rad"] for r in rs) / len(rs) * 57.29578
                    raw += f", {deg:.0f} deg"
            solved = [r["solved"] / r["goals"] for r in rs]
            w(
                f"| {label} | {starts} | {nfe} | {it} | {stat(rs, 'valid_per_draw', 100, '{:.1f}')}% | "
                f"{100 * sum(solved) / len(solved):.1f}% | {raw} | {stat(rs, 'us_per_valid_solution')} | "
                f"{stat(rs, 'mean_pairwise_distance_rad', 1, '{:.2f}')} |"
            )
    w("")
    images = [(label, kind, os.path.join(reach, f"{scene}-m4-{kind}.jsonl"))
              for scene, label in runs_of for kind in ("int8", "f32")]
    images = [(scene, kind, [json.loads(line) for line in open(f) if line.strip()])
              for scene, kind, f in images if os.path.isfile(f)]
    if images:
        w("On the Cortex-M4F image (`firmware-sim/qemu.sh --icount`, QEMU `-icount shift=0`, "
          "the weights in flash, each scene's first 100 goals, image seed 7), bit for bit the "
          "host's solutions with the same file (`tests/firmware.rs`: the Panda's int8 files), with "
          "the quantised model (`weights/<scene>.pose.int8.postcard`, `.position.int8` for position "
          "goals, the firmware's default) and "
          "with the f32 one:")
        w("")
        table_head(w, "| scene | weights | starts | goals solved | valid per draw | refinement iterations | instructions per valid solution | worst request (instructions) | flash bytes |", "lllrrrrrr")
        for scene, kind, rows in images:
            for r in rows:
                w(f"| {scene} | {kind} | {r['reach']} | {r['solved']} of {r['goals']} | {100 * r['valid_draws'] / max(r['draws'], 1):.1f}% | "
                  f"{r['iterations']:,} | {r['instructions_per_valid_solution']:,} | {r['worst_request_instructions']:,} | "
                  f"{rows[-1].get('flash_bytes', 0):,} |")
        w("")
        for scene, kind, rows in images:
            if len(rows) == 2 and rows[0]["instructions_per_valid_solution"]:
                ratio = rows[1]["instructions_per_valid_solution"] / rows[0]["instructions_per_valid_solution"]
                w(f"{scene}, {kind} model: {ratio:.2f}x fewer instructions per valid solution than "
                  "random restarts.")
        w("")
    return p


def main():
    out = sys.argv[1]
    m = machine(out)
    cr = criterion(out)
    crn = criterion(out, os.path.join("target", "bench-native"))
    cnt = counted(out)
    started = open(os.path.join(out, "started")).read().strip()

    def get(full_id, allow_stale=False, native=False):
        r = (crn if native else cr).get(full_id)
        if r is None or (not r["fresh"] and not allow_stale):
            return None
        return r

    mhz = float(m.get("cpu_mhz") or 0)
    ghz = mhz / 1000
    # AVX-512: two 512-bit FMA ports (Skylake-SP Gold/Platinum and later Xeons), 16 f32 lanes
    # each, one fused multiply-add (= 1 MAC = 2 flops) per lane per cycle.
    peak_macs_per_cycle = FMA_MACS_PER_CYCLE["avx512"]
    peak_gmac = peak_macs_per_cycle * ghz
    sse_gmac = 2 * 4 / 2 * ghz  # baseline x86-64: SSE2, no FMA: a MAC is a mul and an add

    p = []
    w = p.append
    w("# Benchmarks")
    w("")
    w("Regenerate every number below with one command, from the workspace root:")
    w("")
    w("```sh")
    w("bench/run.sh")
    w("```")
    w("")
    w(
        f"Generated {started} at commit `{m.get('commit', '?')}` by `bench/run.sh` "
        "(raw results in `target/bench-report/`). Criterion ran with short measurement times "
        "(`--warm-up-time 0.5 --measurement-time 1`) on a shared, noisy two-core machine: "
        "compare figures within this one run, not across runs or machines."
    )
    w("")
    w("## Machine")
    w("")
    table_head(w, "| | |", "ll")
    w(f"| CPU (`lscpu` model name) | {m.get('model_name')} |")
    w(f"| cores | {m.get('cpus')} ({m.get('threads_per_core')} thread per core); every benchmark is single-threaded |")
    w(f"| clock (`/proc/cpuinfo` cpu MHz, the TSC rate) | {mhz:.0f} MHz |")
    w(f"| AVX-512 | {'present: ' + m['avx512'] if m.get('avx512') else 'absent'} |")
    w(f"| FMA | {'present' if m.get('fma') == '1' else 'absent'} |")
    w(f"| virtualised | {'yes (hypervisor flag)' if m.get('hypervisor') == '1' else 'no'} |")
    w(f"| caches (`lscpu`, totals over the cores) | {m.get('caches', '?')} |")
    w(f"| rustc | {m.get('rustc')} |")
    w(f"| QEMU | {m.get('qemu')} |")
    w("")

    # --- Host sampling -------------------------------------------------------------------
    ship = cnt.get("shipped", {})
    single = cnt.get("one-gaussian", {})
    seedc = cnt.get("seed-shape", {})
    ship_eval = get("one network evaluation/shipped mixture 40x3/MACs")
    seed_eval = get("one network evaluation/seed 512x5/MACs")
    w("## Host: the core, one thread")
    w("")
    w(
        "`cargo bench -p armflow-core --bench sampler` (criterion; `core/benches/sampler.rs`). "
        "The shipped model is `weights/two-link.postcard` itself (a mixture of 4 components, 3 drawn; "
        "C = 40, L = 3, periodic features, ReLU, time table baked for midpoint x 4); the previous release's "
        "one-Gaussian model (C = 48) is `weights/one-gaussian.postcard`; the seed-shaped model is 2 -> 512 x 5 -> 2 "
        "with a 512-wide time embedding and random weights (its speed does not depend on the "
        "values), run with the seed's solver (Euler on linspace, 100 steps)."
    )
    w("")
    table_head(w, "| model | solver | network evaluations per sample | MACs per evaluation | batch | time per sample | samples/s | time per sample, `target-cpu=native` build |", "llrrrrrr")
    sample_rows = [
        ("shipped mixture 40x3", "midpoint 4", ship, "sample/shipped mixture 40x3, midpoint 4, batch 1", 1),
        ("one Gaussian 48x3 (previous release)", "midpoint 4", single, "sample/one Gaussian 48x3, midpoint 4, batch 1", 1),
        ("shipped mixture 40x3", "midpoint 4", ship, "sample/shipped mixture 40x3, midpoint 4, batch 1000", 1000),
        ("seed shape 512x5", "linspace-euler 100", seedc, "sample seed shape/512x5, linspace-euler 100, batch 1", 1),
        ("seed shape 512x5", "linspace-euler 100", seedc, "sample seed shape/512x5, linspace-euler 100, batch 1000", 1000),
    ]
    notes = []
    for name, solver, c, bid, batch in sample_rows:
        r = get(bid, allow_stale=True)
        if r is None:
            w(f"| {name} | {solver} | {c.get('nfe_per_draw', '?')} | {fmt_int(c.get('macs_per_eval'))} | {batch:,} | not run (`ARMFLOW_BENCH_FULL=1`, adds ~7 min) | | |")
            continue
        per = r["ns"] / batch
        mark = ""
        if not r["fresh"]:
            when = datetime.fromtimestamp(r["mtime"], timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
            mark = " *"
            notes.append(
                f"\\* from an earlier run ({when}, `ARMFLOW_BENCH_FULL=1`), not this one: "
                "compare it with the other rows with care."
            )
        rn = get(bid, native=True)
        nat = fmt_ns(rn["ns"] / batch) if rn else "not run"
        w(f"| {name} | {solver} | {c.get('nfe_per_draw', '?')} | {fmt_int(c.get('macs_per_eval'))} | {batch:,} | {fmt_ns(per)}{mark} | {1e9 / per:,.0f} | {nat} |")
    w("")
    for n_ in notes:
        w(n_)
        w("")
    w(
        "`Sampler::sample_into` is a loop over `Sampler::sample`, so a batch costs the same per "
        "sample as batch 1 (no batching across samples: one configuration is a matrix-vector "
        "product chain, not a matrix-matrix one)."
    )
    w("")

    w("### One network evaluation against the f32 FMA peak")
    w("")
    table_head(w, "| model | build | MACs per evaluation | time per evaluation | ns per MAC | GMAC/s | fraction of one core's AVX-512 peak |", "llrrrrr")
    ship_nat = get("one network evaluation/shipped mixture 40x3/MACs", native=True)
    seed_nat = get("one network evaluation/seed 512x5/MACs", native=True)
    for name, c, r in (
        ("shipped mixture 40x3 | default target", ship, ship_eval),
        ("one Gaussian 48x3 | default target", single, get("one network evaluation/one Gaussian 48x3/MACs")),
        ("seed shape 512x5 | default target", seedc, seed_eval),
        ("shipped mixture 40x3 | `-C target-cpu=native`", ship, ship_nat),
        ("seed shape 512x5 | `-C target-cpu=native`", seedc, seed_nat),
    ):
        if r is None:
            w(f"| {name} | | not measured | | | |")
            continue
        macs = c.get("macs_per_eval") or r["throughput"].get("Elements")
        gmac = macs / r["ns"]
        w(f"| {name} | {macs:,} | {fmt_ns(r['ns'])} | {r['ns'] / macs:.3f} | {gmac:.2f} | {100 * gmac / peak_gmac:.1f}% |")
    w("")
    w(
        f"**How the peak is derived** (theoretical, per core): AVX-512 with two 512-bit FMA units "
        f"(as on Skylake-SP Gold/Platinum and later Xeons; a part with one unit has half this), "
        f"16 f32 lanes each, one fused multiply-add (1 MAC = 2 flops) per lane per cycle: "
        f"2 x 16 x 2 = 64 flops/cycle = {peak_macs_per_cycle} MACs/cycle, times the "
        f"{ghz:.2f} GHz nominal clock (`cpu MHz` in `/proc/cpuinfo`, the TSC rate; the real "
        f"turbo clock of this virtual machine is not visible, and AVX-512 licence clocks are "
        f"usually lower) = **{peak_gmac:.1f} GMAC/s = {2 * peak_gmac:.1f} GFLOP/s per core**."
    )
    w("")
    w(
        f"The bench is built for the default target (`x86_64-unknown-linux-gnu`, baseline "
        f"x86-64: SSE2, no FMA, no AVX; the workspace sets no `target-cpu`), so the compiled "
        f"core cannot issue an AVX-512 or FMA instruction at all: its own ceiling is two 4-lane "
        f"SSE ports with a separate multiply and add per MAC, about {sse_gmac:.1f} GMAC/s "
        f"({100 * sse_gmac / peak_gmac:.1f}% of the AVX-512 peak). The fraction above is "
        f"against the machine's peak, as asked. The `-C target-cpu=native` rows are the same "
        f"bench built for this CPU (AVX-512 and FMA allowed; separate target directory "
        f"`target/bench-native`), to show what the compiler makes of the same code when it may "
        f"use them: what ships is the default build."
    )
    w("")

    if seed_eval and ship_eval:
        sb = 4 * seedc.get("macs_per_eval", 0)
        hb = 4 * ship.get("macs_per_eval", 0)
        w(
            f"Why so far from the peak: one sample is a chain of matrix-vector products (every "
            f"weight is used once per evaluation, 1 MAC per 4 bytes loaded), so the core is bound "
            f"by moving weights, not by FMA throughput. The seed shape's weights ({sb / 1e6:.1f} MB "
            f"of f32 per evaluation) do not fit in a core's L2 (see the caches above) and stream from L3 at about "
            f"{sb / seed_eval['ns']:.1f} GB/s (default build) here; the shipped model's "
            f"({hb / 1e3:.1f} kB) sit in L1, and there the short (48-wide) dot products and "
            f"their horizontal sums, not the multiply-adds, set the pace "
            f"({hb / ship_eval['ns']:.1f} GB/s from L1)."
        )
        w("")

    # --- Valid configurations --------------------------------------------------------------
    w("## Valid configurations: the model against uniform rejection sampling")
    w("")
    w(
        "Uniform rejection draws q uniformly from [-pi, pi)^2 and runs the same exact collision "
        "test (`Scene::is_free`) until one is free; the model sampler with validation draws "
        "from the shipped model and checks each draw once, redrawing when it collides. "
        "Collision checks per valid configuration were counted over 20,000 valid configurations "
        "per sampler (outside the timed loops); the times are criterion means of one valid "
        "configuration."
    )
    w("")
    table_head(w, "| sampler | scene | free share of its draws | collision checks per valid configuration | time per valid configuration | vs rejection on the same scene |", "llrrrr")
    rej_seed = get("valid configuration/uniform rejection, seed scene")
    rej_clut = get("valid configuration/uniform rejection, cluttered scene")
    mod_seed = get("valid configuration/shipped model + validation, seed scene")
    for name, scene, key, r, base in (
        ("uniform rejection", "seed (3 circles)", "rejection seed", rej_seed, rej_seed),
        ("uniform rejection", "cluttered (26 circles)", "rejection cluttered", rej_clut, rej_clut),
        ("shipped model + validation", "seed (3 circles)", "shipped validated seed", mod_seed, rej_seed),
    ):
        c = cnt.get(key, {})
        cpv = c.get("checks_per_valid")
        share = f"{100 / cpv:.1f}%" if cpv else "?"
        t = fmt_ns(r["ns"]) if r else "not measured"
        ratio = f"{r['ns'] / base['ns']:.1f}x" if r and base else ""
        w(f"| {name} | {scene} | {share} | {cpv:.3f} | {t} | {ratio} |")
    chk = get("valid configuration/one collision check, cluttered scene")
    w("")
    w(
        "The timed model row is the seed scene's. The model's cost does not depend on the "
        "scene's clutter except through the checks: one check per draw, "
        f"{cnt.get('shipped validated seed', {}).get('checks_per_valid', float('nan')):.3f} per valid "
        "configuration here, and 1 / (its free rate) on another scene: about 1.1 for the "
        "cluttered scene's model (`weights/cluttered.postcard`, 90% free, see the components "
        "table below) against 19.9 for uniform rejection there."
        + (f" One collision check on the cluttered scene costs {fmt_ns(chk['ns'])}." if chk else "")
    )
    w("")

    k1 = get("dense 64x64/nalgebra view tr_mul")
    k2 = get("dense 64x64/plain loop, one accumulator per row")
    if k1 and k2:
        w("### The dense kernel (64 x 64 matrix-vector)")
        w("")
        n1 = get("dense 64x64/nalgebra view tr_mul", native=True)
        n2 = get("dense 64x64/plain loop, one accumulator per row", native=True)
        table_head(w, "| kernel | time | GMAC/s | time, `target-cpu=native` | GMAC/s, `target-cpu=native` |", "lrrrr")
        for name, r, rn in (("nalgebra view `tr_mul` (what the core uses)", k1, n1), ("plain loop, one accumulator per row", k2, n2)):
            nat = f"{fmt_ns(rn['ns'])} | {4096 / rn['ns']:.2f}" if rn else "not run | "
            w(f"| {name} | {fmt_ns(r['ns'])} | {4096 / r['ns']:.2f} | {nat} |")
        w("")
        w(f"nalgebra is {k2['ns'] / k1['ns']:.1f}x faster than the plain loop in this run.")
        w("")

    # --- Quality versus cost ---------------------------------------------------------------
    evals = {}
    for name in os.listdir(os.path.join(out, "eval")):
        evals[name[:-5]] = load_json(os.path.join(out, "eval", name))
    seeds_used = evals.get("shipped", {}).get("seeds") or [0]
    seeds_text = ", ".join(str(x) for x in seeds_used)
    m4 = {}
    for name in os.listdir(os.path.join(out, "m4")):
        try:
            m4[name[:-5]] = load_json(os.path.join(out, "m4", name))
        except json.JSONDecodeError:
            pass
    n_eval = next(iter(evals.values()))["n"] if evals else 0
    ns_eval = ship_eval["ns"] if ship_eval else None
    w("## Quality versus cost on the seed scene")
    w("")
    w(
        f"`armflow eval --json --seeds 0,1,2 --weights weights/two-link-embedding.postcard --solver S --steps K "
        f"--n {n_eval}` per row (the shipped model before baking: its time embedding allows any "
        f"solver and step count; baking `midpoint 4` from it gives `weights/two-link.postcard` byte "
        f"for byte), and the shipped file itself. Free = collision-free rate, the mean over "
        f"sampling seeds {seeds_text} (their range in brackets; TV and coverage are means too); TV = total-variation distance to uniform-on-free-space samples, against "
        f"its floor (the TV of an exact sampler of the same size); coverage = share of free "
        f"grid cells reached, against that of an exact sampler of the same size. Host cost = network evaluations x the "
        f"shipped model's ns per evaluation above (one thread); M4 = instructions per sample "
        f"of that baked blob on the Cortex-M4F image (next section)."
    )
    w("")
    table_head(w, "| weights | solver | steps | network evaluations | free (range over seeds) | TV | TV floor | coverage | exact sampler's coverage | host cost per sample | M4 instructions per sample |", "llrrlrrrrrr")

    def qrow(label, key, m4key):
        e = evals.get(key)
        if e is None:
            w(f"| {label} | | | | not measured | | | | | | |")
            return
        host = fmt_ns(e["nfe"] * ns_eval) if ns_eval else ""
        ins = m4.get(m4key, {}).get("instructions_per_sample")
        w(
            f"| {label} | {e['solver']} | {e['steps']} | {e['nfe']} | {free_cell(e)} "
            f"| {e['tv']:.3f} | {e['tv_floor']:.3f} | "
            f"{e['coverage']:.3f} | {e['coverage_floor']:.3f} | {host} | {fmt_int(ins)} |"
        )

    qrow("`two-link.postcard` (shipped)", "shipped", "shipped")
    for s, k in ROWS:
        qrow("`two-link-embedding.postcard` (mixture)", f"{s}-{k}", f"{s}-{k}")
    for s, k in ROWS:
        qrow("`one-gaussian-embedding.postcard` (previous release)", f"single-{s}-{k}", "")
    for label, s, k, free, tv, floor in SEED_RERUN:
        w(f"| seed shape, {label} | {s} | {k} | {k} | {free} | {tv} | {floor} | | | | |")
    w(f"| seed shape, as published | euler | 100 | 100 | 96.2% | | | | | | |")
    w("")
    w(
        "The seed-shaped model trained the seed's way does not fit in the 10 minutes a "
        "benchmark may train (the seed's own code took about 45 minutes for its 100k steps when measured elsewhere, "
        "not on this machine), so its rows are quoted, not measured by this script: the seed's published "
        f"figure ({SEED_PUBLISHED}), and a re-run of the seed's code measured elsewhere "
        "(TV 0.180 against a floor of 0.109 at 100 steps). Its cost per sample, had it run: "
    )
    if seed_eval:
        w(
            f"100 evaluations x {fmt_ns(seed_eval['ns'])} = {fmt_ns(100 * seed_eval['ns'])} on "
            "this host (one thread, from the evaluation benchmark above)."
        )
    w("")

    # --- Components per scene ----------------------------------------------------------------
    sdir = os.path.join(out, "scenes")
    if os.path.isdir(sdir):
        sc = {n[:-5]: load_json(os.path.join(sdir, n)) for n in os.listdir(sdir) if n.endswith(".json")}
        w("## Mixture components: every shipped scene at 1, 2, 4 and 8 evaluations")
        w("")
        w(
            "`armflow eval --json --seeds 0,1,2 --scene scenes/NAME.toml --weights weights/NAME.postcard "
            f"--solver euler --steps K --n {n_eval}` (and the file's own default solver) for every "
            "shipped scene model. Each cell is the collision-free rate, then TV and coverage as "
            "differences from their floors (an exact sampler of the same size): TV above its floor "
            "by that much, coverage below (negative) or above its floor. The previous release's "
            "one-Gaussian models are the rows marked so."
        )
        w("")
        table_head(w, "| scene | model | components (pieces found) | 1 evaluation | 2 | 4 | 8 | file default (evaluations) | weight bytes |", "llllllllr")

        def cell(e):
            if e is None:
                return "not in its table"
            return (
                f"{free_cell(e)}; TV {e['tv'] - e['tv_floor']:+.3f}, "
                f"cov {e['coverage'] - e['coverage_floor']:+.4f}"
            )

        for name in ("seed", "three-link", "four-link", "eight-link", "cluttered"):
            info = sc.get(f"{name}-info")
            if info is None:
                continue
            comps = info.get("components") or []
            drawn = sum(1 for c in comps if c["weight"] > 0)
            label = f"{len(comps)} ({drawn} drawn)" if comps else "1 (no table)"
            d = sc.get(f"{name}-default")
            dflt = f"{cell(d)} ({d['nfe']})" if d else "not measured"
            cells = " | ".join(cell(sc.get(f"{name}-euler-{k}")) for k in (1, 2, 4, 8))
            w(f"| {name} | `{info['file']}` | {label} | {cells} | {dflt} | {info['file_bytes']:,} |")
        for name, key, label in (
            ("seed", "single-euler-{k}", "`one-gaussian-embedding.postcard`"),
            ("three-link", "three-link-single-euler-{k}", "`three-link-one-gaussian.postcard`"),
        ):
            src = evals if name == "seed" else sc
            cells = " | ".join(cell(src.get(key.format(k=k))) for k in (1, 2, 4, 8))
            w(f"| {name} | {label} (previous release) | 1 (no table) | {cells} | | |")
        w("")

    p.extend(spatial_section(out, get))
    p.extend(int8_section(out, get, peak_gmac))

    # --- Cortex-M4F ------------------------------------------------------------------------
    w("## Cortex-M4F (QEMU mps2-an386, `-icount shift=0`)")
    w("")
    w(
        "Each blob is embedded with `ARMFLOW_WEIGHTS=<blob> firmware-sim/qemu.sh --icount` "
        "(flash-resident weights, the image's default); the blobs are baked from "
        "`weights/two-link-embedding.postcard` with `armflow bake --solver S --steps K`. SysTick "
        "counts instructions at `-icount shift=0`, quantised to 40 instructions; "
        "`instructions_per_sample` is the image's mean over its ticks' draws, measurement "
        "overhead removed. Ticks run: 1,000 for the shipped blob, 300 for the others, 60 for "
        "100 steps (the figure is a mean per sample; fewer ticks keep QEMU short)."
    )
    w("")
    table_head(w, "| blob | solver | steps | network evaluations | instructions per sample | instructions per evaluation | first-try valid rate | flash bytes | stack peak bytes |", "llrrrrrrr")
    keys = ["shipped", "single-shipped"] + [f"{s}-{k}" for s, k in ROWS]
    for key in keys:
        r = m4.get(key)
        if key == "shipped":
            label, s, k = "`two-link.postcard` (shipped, mixture)", "midpoint", 4
        elif key == "single-shipped":
            label, s, k = "`one-gaussian.postcard` (previous release)", "midpoint", 4
        else:
            s, k = key.split("-")
            label = "baked"
        if r is None or r.get("instructions_per_sample") is None:
            w(f"| {label} | {s} | {k} | | not measured | | | | |")
            continue
        nfe = r.get("nfe_per_sample")
        ips = r["instructions_per_sample"]
        w(
            f"| {label} | {s} | {k} | {nfe} | {ips:,} | {ips / nfe:,.0f} | "
            f"{100 * r.get('first_try_valid_rate', 0):.1f}% | {fmt_int(r.get('flash_bytes'))} | {fmt_int(r.get('stack_peak_bytes'))} |"
        )
    w("")
    w(
        "Instructions, not cycles: QEMU does not model the M4's pipeline, so multiply these by "
        "the core's cycles per instruction for a time (the `vfma.f32` loop is close to one per "
        "cycle on a real M4F with zero-wait-state memory)."
    )
    w("")
    p.extend(reach_section(os.path.join(out, "reach")))
    p.extend(screen_section(os.path.join(out, "screen")))
    p.extend(pose_loss_section(os.environ.get("POSE_LOSS_OUT", os.path.join(ROOT, "target", "pose-loss"))))
    p.extend(capacity_section(os.environ.get("CAPACITY_OUT", os.path.join(ROOT, "target", "capacity"))))
    p.extend(ceiling_section(os.environ.get("CEILING_OUT", os.path.join(ROOT, "target", "ceiling"))))
    p.extend(architecture_section(os.environ.get("ARCHITECTURE_OUT", os.path.join(ROOT, "target", "architecture"))))
    w("## CI")
    w("")
    w(
        "`.ci/run` neither runs nor builds the benchmarks: its `cargo clippy --workspace "
        "--all-targets` type-checks them (`cargo bench -p armflow-core --no-run` builds them). "
        "How long CI takes, and what it builds, is measured by hand and kept below this line "
        "(the script does not time builds)."
    )
    print("\n".join(p))


SCREEN_SCENES = [
    ("seed", "two-link"), ("three-link", "three-link"), ("four-link", "four-link"),
    ("eight-link", "eight-link"), ("cluttered", "cluttered"), ("panda-shelf", "panda-shelf"),
    ("ur5-cell", "ur5-cell"), ("iiwa-cell", "iiwa-cell"),
]


def screen_section(d):
    """The "Screening" section: bench/screen.sh's screens and each model with and without one."""
    p = []
    w = p.append
    w("## Screening: a collision classifier in front of the sampler")
    w("")
    w(
        "`bench/screen.sh`: for each shipped model, `armflow screen` trains a collision screen "
        "(64 x 2, 32 x 2 on the seed scene and three-link where it passes as many free samples, ReLU, chain features on a planar arm and periodic ones on a spatial one, 400,000 labelled configurations, half uniform and half the model's own "
        "samples, 10,000 steps; its probability threshold chosen on 40,000 fresh model samples as "
        "the highest of 0.1-0.9 whose passed samples keep the TV and coverage within 0.02 of "
        "their floors, or within 0.005 of the checked model samples' (those that pass the exact "
        "check: what a controller that checks every sample hands on without a screen) where "
        "those are further off already, the worst of three sets of 10,000; a scene where none "
        "does ships no screen), then `armflow eval --seeds 0,1,2` (10,000 samples a seed) runs the model "
        "without it and with it (`--screen`, at most 8 candidates a sample). Free rate: mean over "
        "the three seeds, range in brackets; TV and coverage are the pair figures on more than "
        "two joints, each minus its floor; the plain figures count every sample, the colliding "
        "ones too, whose cells next to the obstacles lift the coverage (the checked samples' "
        "figures are in the last table). Cost: network evaluations and screen scores per "
        "sample handed out, in multiply-accumulates."
    )
    w("")
    table_head(
        w,
        "| scene | weights | screen (params, p) | free, plain | free, screened | "
        "TV - floor, plain / screened | cov. - floor, plain / screened | "
        "candidates per sample | MACs per sample, plain / screened |",
        "lllrrllrr",
    )
    def spread(s):
        return f"{100 * s['mean']:.2f}% ({100 * s['min']:.2f}-{100 * s['max']:.2f})"
    for scene, stem in SCREEN_SCENES:
        sj = os.path.join(d, f"{stem}-screen.json")
        if not os.path.exists(sj):
            continue
        sr = json.load(open(sj))
        for kind in ("f32", "int8"):
            pj = os.path.join(d, f"{stem}-{kind}-plain.json")
            qj = os.path.join(d, f"{stem}-{kind}-screened.json")
            try:
                a, b = json.load(open(pj)), json.load(open(qj))
            except (OSError, ValueError):
                continue
            run = b["runs"][0]
            nfe = run["nfe"]
            sc = run["screen"]
            c = b["candidates_per_sample"]["mean"]
            plain_macs = nfe * sc["model_macs"]
            screened_macs = c * (nfe * sc["model_macs"] + sc["macs"])
            w(
                f"| {scene} | {kind} | {sr['params']:,}, {sr['threshold']} | {spread(a['free_rate'])} | "
                f"{spread(b['free_rate'])} | {a['tv_above_floor']['mean']:+.4f} / {b['tv_above_floor']['mean']:+.4f} | "
                f"{a['coverage_above_floor']['mean']:+.4f} / {b['coverage_above_floor']['mean']:+.4f} | "
                f"{c:.3f} | {plain_macs:,.0f} / {screened_macs:,.0f} |"
            )
    w("")
    m4 = []
    for scene, stem in SCREEN_SCENES:
        try:
            a = json.load(open(os.path.join(d, f"{stem}-m4-plain.json")))
            b = json.load(open(os.path.join(d, f"{stem}-m4-screened.json")))
        except (OSError, ValueError):
            continue
        m4.append((scene, a, b))
    if m4:
        w(
            "On the Cortex-M4F (`ARMFLOW_SCREEN=weights/S.screen ARMFLOW_SCENE=... "
            "ARMFLOW_WEIGHTS=weights/S.int8.postcard firmware-sim/qemu.sh --icount`, seed 7, 1,000 "
            "ticks, QEMU `-icount shift=0`; the int8 model, the screen in `f32` from flash): "
            "instructions per valid configuration handed on (every tick hands one on), the loop "
            "without and with the screen, beside uniform rejection with the same exact check."
        )
        w("")
        table_head(
            w,
            "| scene | first draw free, plain / screened | candidates per tick | checks per tick | "
            "instructions per valid, plain / screened | uniform rejection | flash, plain / screened |",
            "lrrrrrr",
        )
        for scene, a, b in m4:
            t = b["ticks"]
            w(
                f"| {scene} | {100 * a['first_try_valid_rate']:.1f}% / {100 * b['first_try_valid_rate']:.1f}% | "
                f"{b['samples_drawn'] / t:.3f} | {b['collision_checks'] / t:.3f} | "
                f"{a['instructions_per_tick_mean']:,} / {b['instructions_per_tick_mean']:,} | "
                f"{a['rejection_instructions_per_valid']:,} | {a['flash_bytes']:,} / {b['flash_bytes']:,} |"
            )
        w("")
    w("The screens themselves (`armflow screen --json`, judged on 20,000 fresh uniform draws and 40,000 fresh model samples):")
    w("")
    table_head(
        w,
        "| scene | training s | accuracy, uniform | accuracy, model samples | "
        "model samples free | checked model samples, TV / cov. - floor | "
        "kept / kept free at the chosen p | kept, TV / cov. - floor |",
        "lrrrrlll",
    )
    for scene, stem in SCREEN_SCENES:
        sj = os.path.join(d, f"{stem}-screen.json")
        if not os.path.exists(sj):
            continue
        sr = json.load(open(sj))
        row = next((t for t in sr["thresholds"] if t["threshold"] == sr["threshold"]), None)
        kept = f"{100 * row['kept']:.1f}% / {100 * row['kept_free']:.2f}%" if row else ""
        kept_fid = (
            f"{row['tv_above_floor']:+.4f} / {-row['coverage_below_floor']:+.4f}" if row else ""
        )
        checked = (
            f"{sr['checked_tv_above_floor']:+.4f} / {-sr['checked_coverage_below_floor']:+.4f}"
            if "checked_tv_above_floor" in sr
            else ""
        )
        shipped = "" if sr["fidelity_kept"] else " (not shipped: outside the bound)"
        w(
            f"| {scene}{shipped} | {sr['train_seconds']:.0f} | {100 * sr['uniform_accuracy']:.2f}% | "
            f"{100 * sr['model_accuracy']:.2f}% | {100 * sr['model_free']:.2f}% | {checked} | "
            f"{kept} | {kept_fid} |"
        )
    w("")
    return p


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--capacity":
        print("\n".join(capacity_section(sys.argv[2])))
    elif len(sys.argv) == 3 and sys.argv[1] == "--ceiling":
        print("\n".join(ceiling_section(sys.argv[2])))
    elif len(sys.argv) == 3 and sys.argv[1] == "--reach":
        print("\n".join(reach_section(sys.argv[2])))
    elif len(sys.argv) == 3 and sys.argv[1] == "--batch":
        cr = criterion(sys.argv[2])

        def fresh(full_id):
            r = cr.get(full_id)
            return r if r and r["fresh"] else None

        print("\n".join(batch_section(sys.argv[2], fresh)))
    elif len(sys.argv) == 3 and sys.argv[1] == "--screen":
        print("\n".join(screen_section(sys.argv[2])))
    elif len(sys.argv) == 3 and sys.argv[1] == "--pose-loss":
        print("\n".join(pose_loss_section(sys.argv[2])))
    elif len(sys.argv) == 3 and sys.argv[1] == "--architecture":
        print("\n".join(architecture_section(sys.argv[2])))
    else:
        main()
