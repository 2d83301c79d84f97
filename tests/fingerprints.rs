//! Every shipped weight file's samples, bit for bit, as recorded before the core held model
//! shapes at run time (commit f531bf6, when the host ran a list of compiled shapes): 3,000
//! samples from seed 11 through the single-sample path and through the batched path the CLI
//! runs, for the file's own solver and, for the unbaked files, four others. A change in any
//! bit of any sample changes its fingerprint. The URDF scenes' files, trained on a branch that
//! still compiled its shapes, were recorded there (`armflow sample --n 3000 --seed 11`); the
//! goal-conditioned `.pose` files when they were trained, with a fixed conditioning input; the
//! files of more than two joints retrained at 96 x 3 (2026-12-18) when they were trained; the
//! quantised `.pose.int8` files when they were first written (2026-12-18); the goal models'
//! teachers and the one-step students distilled from them (`.pose-teacher`, `.pose` and
//! `.pose.int8`, 2026-12-18) when they were trained, the teachers also at Euler x 8, the grid
//! their students' couplings were integrated on; teachers and students again when they were
//! retrained with a pose loss after the kinematics' `f32` sine (2026-12-25); eight-link's
//! quantised copy when it was first written (2026-12-25); the Panda's position-goal teacher,
//! student and its quantised copy (`.position-teacher`, `.position`, `.position.int8`) when
//! they were trained (2026-12-25).

use armflow_core::Solver;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::weights::LoadedWeights;
use std::path::Path;

/// (file, FNV-1a of the samples' bits with the file's own solver).
const RECORDED: &[(&str, u64)] = &[
    ("weights/cluttered.int8.postcard", 0xcdcad80776f0ef5a),
    ("weights/cluttered.postcard", 0xa30195d5bdaf3b86),
    ("weights/eight-link.int8.postcard", 0xca04c2dc15fcfe0c),
    ("weights/eight-link.postcard", 0xaa304fd0115f5d32),
    ("weights/four-link.int8.postcard", 0xf87e2e1e899db25a),
    ("weights/four-link.postcard", 0x54759161b21ef5b2),
    ("weights/iiwa-cell.int8.postcard", 0x11f6df3380e53d82),
    ("weights/iiwa-cell.postcard", 0xa1bc79385497d6ad),
    (
        "weights/one-gaussian-embedding.postcard",
        0xa3b8f3f10ac273e2,
    ),
    ("weights/one-gaussian.postcard", 0xa3b8f3f10ac273e2),
    ("weights/panda-shelf.int8.postcard", 0x22173e98ff72d571),
    ("weights/panda-shelf.pose.int8.postcard", 0x990d629ad96734b0),
    ("weights/panda-shelf.pose.postcard", 0x023d099df3565f9d),
    (
        "weights/panda-shelf.pose-teacher.postcard",
        0x54178c5cbf76858d,
    ),
    (
        "weights/panda-shelf.position.int8.postcard",
        0x8c10d76470276d79,
    ),
    ("weights/panda-shelf.position.postcard", 0x04ea0cd49ff75e0b),
    (
        "weights/panda-shelf.position-teacher.postcard",
        0x9030d8289a52e69f,
    ),
    ("weights/panda-shelf.postcard", 0x3e434ef67863c786),
    ("weights/panda-urdf.int8.postcard", 0x99f563493646a7d3),
    ("weights/panda-urdf.postcard", 0x890252a91708f9e7),
    (
        "weights/three-link-one-gaussian.postcard",
        0xf31be8d34fe56a86,
    ),
    ("weights/three-link.int8.postcard", 0x528a571952b8727f),
    ("weights/three-link.postcard", 0x9f4fa5dd9de8b02d),
    ("weights/two-link-embedding.postcard", 0xbee25e99802b46b8),
    ("weights/two-link.int8.postcard", 0x27242628a6a075f3),
    ("weights/two-link.postcard", 0xbee25e99802b46b8),
    ("weights/ur5-cell.int8.postcard", 0x109e5c6503f472eb),
    ("weights/ur5-cell.pose.int8.postcard", 0xeeb506a48106d2f7),
    ("weights/ur5-cell.pose.postcard", 0x1221631bffdc061b),
    ("weights/ur5-cell.pose-teacher.postcard", 0x825f7caf85d29abe),
    ("weights/ur5-cell.postcard", 0x45114d338a1b8568),
    ("weights/ur5-urdf.int8.postcard", 0x7a9bde1ea0b44177),
    ("weights/ur5-urdf.postcard", 0x3b0585a93adec9ab),
];

/// (unbaked file of [`RECORDED`], another solver and step count it is also run with, FNV-1a of
/// the samples' bits with them): each unbaked file with the same four others.
const RECORDED_OTHERS: &[(&str, Solver, u32, u64)] = &[
    (
        "weights/panda-shelf.pose-teacher.postcard",
        Solver::Euler,
        8,
        0xea74a010205fd817,
    ),
    (
        "weights/panda-shelf.position-teacher.postcard",
        Solver::Euler,
        8,
        0x17bffc456a42c91b,
    ),
    (
        "weights/ur5-cell.pose-teacher.postcard",
        Solver::Euler,
        8,
        0xa5b70ae5fe8c15ff,
    ),
    (
        "weights/one-gaussian-embedding.postcard",
        Solver::Euler,
        3,
        0x7875647fdec3f066,
    ),
    (
        "weights/one-gaussian-embedding.postcard",
        Solver::Heun,
        2,
        0x8e980b5138044ad8,
    ),
    (
        "weights/one-gaussian-embedding.postcard",
        Solver::Midpoint,
        5,
        0x865287be32eee24e,
    ),
    (
        "weights/one-gaussian-embedding.postcard",
        Solver::LinspaceEuler,
        7,
        0xa6c373d068c6d5a7,
    ),
    (
        "weights/two-link-embedding.postcard",
        Solver::Euler,
        3,
        0xa0ad78886016f6d4,
    ),
    (
        "weights/two-link-embedding.postcard",
        Solver::Heun,
        2,
        0x689e21aad0bd4245,
    ),
    (
        "weights/two-link-embedding.postcard",
        Solver::Midpoint,
        5,
        0x805171ac09f1ef16,
    ),
    (
        "weights/two-link-embedding.postcard",
        Solver::LinspaceEuler,
        7,
        0x2e3f2b9ddf058d9b,
    ),
];

const SAMPLES: usize = 3000;
const SEED: u64 = 11;

/// FNV-1a over the little-endian bytes of every value's bits.
fn fingerprint(values: impl IntoIterator<Item = f32>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

#[test]
fn every_shipped_file_samples_the_recorded_bits_single_and_batched() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for &(file, ..) in RECORDED_OTHERS {
        assert!(RECORDED.iter().any(|r| r.0 == file), "{file}");
    }
    let runs = RECORDED.iter().flat_map(|&(file, own)| {
        let others = RECORDED_OTHERS.iter().filter(move |r| r.0 == file);
        let others =
            others.map(|&(file, solver, steps, want)| (file, Some(solver), Some(steps), want));
        std::iter::once((file, None, None, own)).chain(others)
    });
    // Every drifted fingerprint is listed, not only the first.
    let mut drifted = Vec::new();
    for (file, solver, steps, want) in runs {
        let w = LoadedWeights::load(Some(&root.join(file))).unwrap();
        let s = w.sampler(solver, steps).unwrap();
        let cond = caller_cond(&w);
        let mut rng = Prng::seed_from_u64(SEED);
        let mut q = vec![0.0f32; w.joints()];
        let mut single = Vec::with_capacity(SAMPLES * w.joints());
        for _ in 0..SAMPLES {
            w.field.sample(&s, &mut rng, &cond, &mut q).unwrap();
            single.extend_from_slice(&q);
        }
        let batched = armflow_trainer::sampling::draw(&w, &s, &cond, SAMPLES, SEED).unwrap();
        let what = format!("{file} {solver:?} {steps:?}");
        for (path, got) in [
            ("single", fingerprint(single)),
            ("batched", fingerprint(batched)),
        ] {
            if got != want {
                drifted.push(format!(
                    "{path} path, {what}: {got:#018x}, recorded {want:#018x}"
                ));
            }
        }
    }
    assert!(drifted.is_empty(), "{}", drifted.join("\n"));
}

/// The caller's conditioning inputs a file is fingerprinted with: none for an unconditioned
/// model; for a goal-conditioned one the encoding of a fixed goal (`0.1, 0.2, ...`, one value
/// per input: not a real pose, but a fixed input is all a fingerprint needs).
fn caller_cond(w: &LoadedWeights) -> Vec<f32> {
    let a = w.arch();
    (0..a.cond - a.components)
        .map(|i| 0.1 * (i + 1) as f32)
        .collect()
}

#[test]
fn every_shipped_file_is_recorded() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<String> = std::fs::read_dir(root.join("weights"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".postcard"))
        .map(|n| format!("weights/{n}"))
        .collect();
    files.sort();
    for f in files {
        assert!(
            RECORDED.iter().any(|r| r.0 == f),
            "{f} has no recorded fingerprint"
        );
    }
}
