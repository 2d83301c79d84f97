//! The batch path against the single-sample path: `Sampler::sample_batch` and
//! `Model::velocity_lanes` give the bits of `Sampler::sample_into` and `velocity`, for plain,
//! mixture, limited and baked models, every solver and several block widths, and leave the
//! generator where repeated `sample` calls leave it.
//!
//! The models hold their sizes at run time (`DynModel`), but for one shipped file held in a
//! fixed-size `Model` as firmware holds it: both run the same arithmetic (`tests/shapes.rs`
//! checks them against each other bit for bit), and every fixed shape is another copy of the
//! whole batch path to compile.

mod common;

use armflow_core::model::{LANES, Lanes, Shape};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{
    Activation, Arch, DynModel, Features, InferenceError, Limits, Model, ModelInner, Sampler,
    Solver, Start, TimeConditioning, VelocityField, format,
};
use common::{random_params, small_arch};
use rand_core::Rng;

/// Samples per check: not a multiple of any block width, so every run has a partial block.
const N: usize = 45;

/// `arch` with a component table of `k` components (weights, centres, scales) and `extra`
/// conditioning inputs of the caller's.
fn with_table(arch: Arch, k: u32, extra: u32, seed: u64) -> (Arch, Vec<f32>) {
    let arch = Arch {
        cond: k + extra,
        components: k,
        ..arch
    };
    let mut p = random_params(&arch, seed);
    let (d, k) = (arch.joints as usize, k as usize);
    let table = p.len() - k * (1 + 2 * d);
    for (i, w) in p[table..table + k].iter_mut().enumerate() {
        *w = (i + 1) as f32;
    }
    let sum: f32 = p[table..table + k].iter().sum();
    for w in &mut p[table..table + k] {
        *w /= sum;
    }
    for (i, m) in p[table + k..table + k + k * d].iter_mut().enumerate() {
        *m = ((i as f32) * 1.3).sin() * 3.0;
    }
    for (i, s) in p[table + k + k * d..].iter_mut().enumerate() {
        *s = 0.1 + 0.05 * (i % 7) as f32;
    }
    (arch, p)
}

/// Asserts that `sample_batch` at several block widths gives `sample_into`'s bits and leaves
/// the generator in the same state, for `sampler`.
fn same_as_single<S, Z: Shape, const D: usize>(
    model: &ModelInner<S, D, Z>,
    sampler: Sampler,
    cond: &[f32],
    what: &str,
) where
    S: AsRef<[f32]>,
{
    let mut one = vec![[0.0f32; D]; N];
    let mut rng_one = Prng::seed_from_u64(9);
    sampler
        .sample_into(model, &mut rng_one, cond, &mut one)
        .unwrap();
    let after = rng_one.next_u64();
    let bits = |v: &[[f32; D]]| -> Vec<u32> { v.iter().flatten().map(|a| a.to_bits()).collect() };
    let check = |many: &[[f32; D]], mut rng: Prng, width: usize| {
        assert_eq!(bits(many), bits(&one), "{what}: {sampler:?}, {width} lanes");
        assert_eq!(rng.next_u64(), after, "{what}: generator, {width} lanes");
    };
    let mut many = vec![[0.0f32; D]; N];
    let mut rng = Prng::seed_from_u64(9);
    sampler
        .sample_batch(model, &mut rng, cond, &mut many, Lanes::<1>)
        .unwrap();
    check(&many, rng, 1);
    let mut rng = Prng::seed_from_u64(9);
    sampler
        .sample_batch(model, &mut rng, cond, &mut many, Lanes::<3>)
        .unwrap();
    check(&many, rng, 3);
    let mut rng = Prng::seed_from_u64(9);
    sampler
        .sample_batch(model, &mut rng, cond, &mut many, Lanes::DEFAULT)
        .unwrap();
    check(&many, rng, LANES);
    let mut rng = Prng::seed_from_u64(9);
    sampler
        .sample_batch(model, &mut rng, cond, &mut many, Lanes::<16>)
        .unwrap();
    check(&many, rng, 16);
}

fn every_solver<S, Z: Shape, const D: usize>(model: &ModelInner<S, D, Z>, cond: &[f32], what: &str)
where
    S: AsRef<[f32]>,
{
    for (solver, steps) in [
        (Solver::Euler, 4),
        (Solver::LinspaceEuler, 5),
        (Solver::Midpoint, 3),
        (Solver::Heun, 2),
    ] {
        same_as_single(model, Sampler::new(solver, steps).unwrap(), cond, what);
    }
}

#[test]
fn plain_models_match_bit_for_bit_with_every_solver() {
    // Periodic features (a dot of length 4), SiLU, residual, a 4-wide embedding.
    let arch = small_arch();
    let m: DynModel<_, 2> = DynModel::new(arch, random_params(&arch, 1)).unwrap();
    every_solver(&m, &[], "small");
    // Raw features (length 2 and 3), ReLU, no residual, 12 channels (8 and a tail of 4), 6-wide
    // embedding.
    let raw = Arch {
        features: Features::Raw,
        activation: Activation::Relu,
        residual: false,
        channels: 12,
        time: TimeConditioning::Embedding {
            dim: 6,
            scale: 1000.0,
        },
        ..small_arch()
    };
    let m: DynModel<_, 2> = DynModel::new(raw, random_params(&raw, 2)).unwrap();
    every_solver(&m, &[], "raw 2");
    let raw3 = Arch { joints: 3, ..raw };
    let m: DynModel<_, 3> = DynModel::new(raw3, random_params(&raw3, 3)).unwrap();
    every_solver(&m, &[], "raw 3");
    // Seven joints: a dot of length 14 (8 and a tail of 6), 20 channels.
    let seven = Arch {
        joints: 7,
        channels: 20,
        ..small_arch()
    };
    let m: DynModel<_, 7> = DynModel::new(seven, random_params(&seven, 4)).unwrap();
    every_solver(&m, &[], "seven");
}

#[test]
fn every_tail_of_a_dot_gives_the_single_sample_bits() {
    // 8 to 15 channels: the hidden layers' dots have 0 to 7 products past their last run of
    // eight, each summed by its own straight-line run.
    for channels in 8..16 {
        let arch = Arch {
            channels,
            ..small_arch()
        };
        let m: DynModel<_, 2> =
            DynModel::new(arch, random_params(&arch, u64::from(channels))).unwrap();
        let what = format!("{channels} channels");
        same_as_single(&m, Sampler::new(Solver::Midpoint, 2).unwrap(), &[], &what);
    }
}

#[test]
fn mixture_models_match_with_the_code_and_the_callers_inputs() {
    let (arch, p) = with_table(small_arch(), 3, 0, 5);
    let m: DynModel<_, 2> = DynModel::new(arch, p).unwrap();
    assert!(m.component_table().is_some());
    every_solver(&m, &[], "mixture");
    // Two inputs of the caller's behind the code, one of them zero (skipped, as the single
    // path skips it).
    let (arch, p) = with_table(small_arch(), 3, 2, 6);
    let m: DynModel<_, 2> = DynModel::new(arch, p).unwrap();
    every_solver(&m, &[0.7, 0.0], "mixture + cond");
    // Conditioning inputs without a table.
    let arch = Arch {
        cond: 2,
        ..small_arch()
    };
    let m: DynModel<_, 2> = DynModel::new(arch, random_params(&arch, 7)).unwrap();
    every_solver(&m, &[-0.25, 1.5], "cond, no table");
}

#[test]
fn limited_and_baked_models_match() {
    let limited = Arch {
        limits: Limits::new(&[None, Some([-0.0698, 3.7525])]).unwrap(),
        ..small_arch()
    };
    let (arch, p) = with_table(limited, 4, 0, 8);
    let m: DynModel<_, 2> = DynModel::new(arch, p).unwrap();
    every_solver(&m, &[], "limited mixture");
    for (solver, steps) in [
        (Solver::Euler, 4),
        (Solver::LinspaceEuler, 5),
        (Solver::Midpoint, 4),
        (Solver::Heun, 3),
    ] {
        let (baked_arch, baked) = m.bake_time_table(solver, steps).unwrap();
        let b: DynModel<_, 2> = DynModel::new(baked_arch, baked).unwrap();
        same_as_single(&b, Sampler::new(solver, steps).unwrap(), &[], "baked");
        // A grid the table lacks is the same error both ways.
        let wrong = Sampler::new(solver, steps + 1).unwrap();
        let mut out = [[0.0f32; 2]; 5];
        let e1 = wrong.sample_into(&b, &mut Prng::seed_from_u64(1), &[], &mut out);
        let e2 = wrong.sample_batch(
            &b,
            &mut Prng::seed_from_u64(1),
            &[],
            &mut out,
            Lanes::DEFAULT,
        );
        assert_eq!(e1, e2);
        assert!(matches!(e2, Err(InferenceError::TimeNotInTable { .. })));
    }
}

#[test]
fn shipped_weights_match_at_their_defaults_and_on_their_grid() {
    let bytes = include_bytes!("../../weights/two-link.postcard");
    let arch = format::read_header(bytes).unwrap().arch;
    let m: DynModel<_, 2> = format::decode(bytes, vec![0.0; arch.param_count()]).unwrap();
    same_as_single(&m, Sampler::for_model(m.arch()).unwrap(), &[], "two-link");
    let bytes = include_bytes!("../../weights/two-link-embedding.postcard");
    let arch = format::read_header(bytes).unwrap().arch;
    let m: Model<_, 2, 8, 40, 32, 3> =
        format::decode(bytes, vec![0.0; arch.param_count()]).unwrap();
    every_solver(&m, &[], "two-link embedding");
    let bytes = include_bytes!("../../weights/eight-link.postcard");
    let arch = format::read_header(bytes).unwrap().arch;
    let m: DynModel<_, 8> = format::decode(bytes, vec![0.0; arch.param_count()]).unwrap();
    same_as_single(&m, Sampler::for_model(m.arch()).unwrap(), &[], "eight-link");
}

#[test]
fn velocity_lanes_is_velocity_lane_by_lane() {
    let (arch, p) = with_table(small_arch(), 3, 1, 10);
    let m: DynModel<_, 2> = DynModel::new(arch, p).unwrap();
    let x = [[0.5f32, -3.0, 2.0, 0.0, 7.5], [-0.5, 0.25, 1.0, 3.0, -9.0]];
    // Lane 4's index is past the table: no bit of the code is set, as `integrate_start` does.
    let ks = [0usize, 2, 1, 2, 5];
    let v = m.velocity_lanes(&x, Some(&ks), &[0.3], 0.4).unwrap();
    for s in 0..5 {
        let mut full = [0.0f32; 4];
        if let Some(c) = full.get_mut(ks[s]).filter(|_| ks[s] < 3) {
            *c = 1.0;
        }
        full[3] = 0.3;
        let one = m.velocity(&[x[0][s], x[1][s]].into(), &full, 0.4).unwrap();
        assert_eq!(
            [v[0][s].to_bits(), v[1][s].to_bits()],
            [one[0].to_bits(), one[1].to_bits()]
        );
    }
    // The single path's errors, in its order.
    assert_eq!(
        m.velocity_lanes(&x, Some(&ks), &[], 0.4),
        Err(InferenceError::CondLength {
            expected: 4,
            found: 3
        })
    );
    assert_eq!(
        m.velocity_lanes(&x, Some(&ks), &[f32::NAN], 0.4),
        Err(InferenceError::NonFinite)
    );
    let mut bad = x;
    bad[1][3] = f32::INFINITY;
    assert_eq!(
        m.velocity_lanes(&bad, Some(&ks), &[0.3], 0.4),
        Err(InferenceError::NonFinite)
    );
    assert_eq!(
        m.velocity_lanes(&x, Some(&ks), &[0.3], f32::NAN),
        Err(InferenceError::NonFinite)
    );
}

#[test]
fn integrate_batch_takes_the_starts_of_sample_and_mixed_blocks() {
    let (arch, p) = with_table(small_arch(), 3, 0, 11);
    let m: DynModel<_, 2> = DynModel::new(arch, p).unwrap();
    let s = Sampler::new(Solver::Midpoint, 3).unwrap();
    let mut rng = Prng::seed_from_u64(12);
    let mut starts: Vec<Start<2>> = (0..20).map(|_| Sampler::start(&m, &mut rng)).collect();
    let single: Vec<[f32; 2]> = starts
        .iter()
        .map(|st| s.integrate_start(&m, st, &[], |_, _| {}).unwrap())
        .collect();
    let mut out = vec![[0.0f32; 2]; 20];
    s.integrate_batch(&m, &starts, &[], &mut out, Lanes::DEFAULT)
        .unwrap();
    assert_eq!(out, single);
    // A block a quarter full or less goes one by one: the same bits.
    s.integrate_batch(&m, &starts[..3], &[], &mut out[..3], Lanes::<16>)
        .unwrap();
    assert_eq!(out, single);
    // A start without a component among ones with: the model then needs the caller to pass
    // the whole conditioning input, so this block fails exactly as `integrate_start` does.
    starts[3].component = None;
    let e = s.integrate_batch(&m, &starts, &[], &mut out, Lanes::DEFAULT);
    assert_eq!(
        e.unwrap_err(),
        s.integrate_start(&m, &starts[3], &[], |_, _| {})
            .unwrap_err()
    );
}
