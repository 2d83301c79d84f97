//! The run-time-shaped models against the fixed-size ones, bit for bit: for shapes no earlier
//! build compiled (24 and 96 channels, 0, 2 and 6 blocks, 3 and 12 components, a conditioning
//! width of 9, residual and not, a time embedding and a baked table), random weights, inputs
//! and seeds, `DynModel` gives `Model`'s velocities, samples and batched samples; the same for
//! the quantised models.

mod common;

use armflow_core::model::{Fixed, Lanes, Shape};
use armflow_core::quant::{self, QuantArch, QuantParams};
use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{
    Activation, Arch, DynModel, Features, Limits, ModelInner, Sampler, Solver, Tensor,
    TimeConditioning, VelocityField,
};
use proptest::prelude::*;

/// A test architecture: `joints` joints, `components` of them a component code and `extra`
/// conditioning inputs of the caller's, `time` points of a baked table (0: an 8-wide
/// embedding).
#[allow(clippy::too_many_arguments)]
fn arch(
    joints: u32,
    components: u32,
    extra: u32,
    channels: u32,
    blocks: u32,
    residual: bool,
    time: u32,
    limits: Limits,
) -> Arch {
    Arch {
        joints,
        cond: components + extra,
        components,
        features: Features::Periodic,
        channels,
        blocks,
        activation: if residual {
            Activation::Silu
        } else {
            Activation::Relu
        },
        residual,
        time: if time == 0 {
            TimeConditioning::Embedding {
                dim: 8,
                scale: 10_000.0,
            }
        } else {
            TimeConditioning::Table { points: time }
        },
        solver: Solver::Euler,
        steps: if time == 0 { 3 } else { time },
        limits,
        goal: None,
    }
}

/// Weights from `seed` in `[-0.5, 0.5)`, a valid component table, and for a baked table the
/// Euler grid's times `k / P`.
fn params(a: &Arch, seed: u64) -> Vec<f32> {
    let mut p = common::random_params(a, seed);
    let mut rng = Prng::seed_from_u64(seed ^ 0x5eed);
    let k = a.components as usize;
    let set = |p: &mut [f32], role, f: &mut dyn FnMut(usize) -> f32| {
        if let Some(r) = a.tensor_range(role) {
            for (i, v) in p[r].iter_mut().enumerate() {
                *v = f(i);
            }
        }
    };
    set(&mut p, Tensor::ComponentWeights, &mut |_| 1.0 / k as f32);
    set(&mut p, Tensor::ComponentMeans, &mut |_| {
        uniform(&mut rng, -3.0, 3.0)
    });
    set(&mut p, Tensor::ComponentScales, &mut |_| {
        uniform(&mut rng, 0.2, 1.0)
    });
    if let TimeConditioning::Table { points } = a.time {
        set(&mut p, Tensor::TableTimes, &mut |i| {
            i as f32 / points as f32
        });
    }
    p
}

/// The fixed-size model of shape `Z` and the run-time one over the same weights give the same
/// bits: velocities at random inputs, samples one by one, and batched samples.
fn same_bits<Z: Shape, const D: usize>(a: Arch, seed: u64) {
    let p = params(&a, seed);
    let fixed: ModelInner<Vec<f32>, D, Z> = ModelInner::new(a, p.clone()).unwrap();
    let dynamic: DynModel<Vec<f32>, D> = DynModel::new(a, p).unwrap();
    let extra = (a.cond - a.components) as usize;
    let mut rng = Prng::seed_from_u64(seed);
    let cond: Vec<f32> = (0..extra).map(|_| uniform(&mut rng, -1.0, 1.0)).collect();
    let mut full = vec![0.0f32; a.cond as usize];
    full[a.components as usize..].copy_from_slice(&cond);
    if a.components > 0 {
        full[seed as usize % a.components as usize] = 1.0;
    }
    let t = if matches!(a.time, TimeConditioning::Table { .. }) {
        0.0
    } else {
        uniform(&mut rng, 0.0, 1.0)
    };
    for _ in 0..20 {
        let x = nalgebra::SVector::<f32, D>::from_fn(|_, _| uniform(&mut rng, -7.0, 7.0));
        let (u, v) = (
            fixed.velocity(&x, &full, t).unwrap(),
            dynamic.velocity(&x, &full, t).unwrap(),
        );
        assert_eq!(bits(u.as_slice()), bits(v.as_slice()), "velocity {a:?}");
    }
    let s = Sampler::for_model(&a).unwrap();
    let (mut one, mut two, mut many) = ([[0.0f32; D]; 37], [[0.0f32; D]; 37], [[0.0f32; D]; 37]);
    s.sample_into(&fixed, &mut Prng::seed_from_u64(seed), &cond, &mut one)
        .unwrap();
    s.sample_into(&dynamic, &mut Prng::seed_from_u64(seed), &cond, &mut two)
        .unwrap();
    s.sample_batch(
        &dynamic,
        &mut Prng::seed_from_u64(seed),
        &cond,
        &mut many,
        Lanes::<8>,
    )
    .unwrap();
    assert_eq!(bits(one.as_flattened()), bits(two.as_flattened()), "{a:?}");
    assert_eq!(bits(one.as_flattened()), bits(many.as_flattened()), "{a:?}");
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn run_time_shapes_give_the_fixed_size_bits(seed in any::<u64>(), case in 0usize..7) {
        let limited = Limits::new(&[None, Some([-1.0, 2.0]), None]).unwrap();
        match case {
            0 => same_bits::<Fixed<4, 24, 8, 2>, 2>(arch(2, 0, 0, 24, 2, false, 0, Limits::NONE), seed),
            1 => same_bits::<Fixed<15, 96, 0, 6>, 3>(arch(3, 3, 6, 96, 6, false, 4, limited), seed),
            2 => same_bits::<Fixed<8, 8, 8, 0>, 4>(arch(4, 0, 0, 8, 0, false, 0, Limits::NONE), seed),
            3 => same_bits::<Fixed<16, 12, 0, 1>, 2>(arch(2, 12, 0, 12, 1, true, 3, Limits::NONE), seed),
            4 => same_bits::<Fixed<30, 40, 0, 3>, 7>(arch(7, 16, 0, 40, 3, false, 8, Limits::NONE), seed),
            5 => same_bits::<Fixed<13, 3, 8, 2>, 2>(arch(2, 0, 9, 3, 2, true, 0, Limits::NONE), seed),
            _ => same_bits::<Fixed<17, 33, 0, 4>, 4>(arch(4, 9, 0, 33, 4, true, 2, Limits::NONE), seed),
        }
    }
}

/// A quantised file of the given shape with random integer weights (valid scales, a table of
/// `k` components, 16-bit activations, the first block folded or not).
fn quantised(
    joints: usize,
    channels: usize,
    blocks: u32,
    k: usize,
    folded: bool,
    seed: u64,
) -> Vec<u8> {
    let a = Arch {
        joints: joints as u32,
        cond: k as u32,
        components: k as u32,
        features: Features::Periodic,
        channels: channels as u32,
        blocks,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Table { points: 3 },
        solver: Solver::Euler,
        steps: 3,
        limits: Limits::NONE,
        goal: None,
    };
    let q = QuantArch {
        arch: a,
        act_bits: 16,
        folded,
    };
    let mut rng = Prng::seed_from_u64(seed);
    let (d, f, c, h, p) = (joints, 2 * joints, channels, q.hidden() as usize, 3);
    let mut i8s = |n: usize| -> Vec<i8> {
        (0..n)
            .map(|_| (uniform(&mut rng, -127.0, 127.0)) as i8)
            .collect()
    };
    let input_weight = i8s(c * f);
    let hidden_weight = i8s(h * c * c);
    let output_weight = i8s(d * c);
    let mut rng = Prng::seed_from_u64(seed ^ 1);
    let mut ints = |n: usize| -> Vec<i32> {
        (0..n)
            .map(|_| uniform(&mut rng, -1e6, 1e6) as i32)
            .collect()
    };
    let input_table = ints(p * c);
    let input_components = ints(k * c);
    let hidden_bias = ints(h * c);
    let mut rng = Prng::seed_from_u64(seed ^ 2);
    let mut reals = |n: usize, lo: f32, hi: f32| -> Vec<f32> {
        (0..n).map(|_| uniform(&mut rng, lo, hi)).collect()
    };
    let params = QuantParams {
        quant: q,
        times: vec![0.0, 1.0 / 3.0, 2.0 / 3.0],
        input_scale: vec![1.0 / 32767.0; f],
        input_weight,
        input_weight_scale: reals(c, 1e-6, 2e-6),
        input_table,
        input_components,
        hidden_weight,
        hidden_weight_scale: reals(h * c, 1e-6, 2e-6),
        hidden_bias,
        act_scale: vec![0.01; h + 1],
        output_weight,
        output_weight_scale: reals(d, 1e-3, 2e-3),
        output_bias: reals(d, -0.1, 0.1),
        component_weights: vec![1.0 / k.max(1) as f32; k],
        component_means: reals(k * d, -3.0, 3.0),
        component_scales: reals(k * d, 0.2, 1.0),
    };
    quant::encode(&params).unwrap()
}

/// The fixed-size quantised model of shape `Z` and the run-time one over the same file give
/// the same samples bit for bit.
fn quant_same_bits<Z: quant::QuantShape, const D: usize>(bytes: &[u8], seed: u64) {
    let fixed: quant::QuantInner<_, D, Z> = quant::decode(bytes).unwrap();
    let dynamic: quant::DynQuantModel<_, D> = quant::decode(bytes).unwrap();
    assert_eq!(fixed.multipliers(), dynamic.multipliers());
    let s = Sampler::for_model(fixed.arch()).unwrap();
    let (mut one, mut two) = ([[0.0f32; D]; 29], [[0.0f32; D]; 29]);
    s.sample_into(&fixed, &mut Prng::seed_from_u64(seed), &[], &mut one)
        .unwrap();
    s.sample_into(&dynamic, &mut Prng::seed_from_u64(seed), &[], &mut two)
        .unwrap();
    assert_eq!(bits(one.as_flattened()), bits(two.as_flattened()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn quantised_run_time_shapes_give_the_fixed_size_bits(seed in any::<u64>(), case in 0usize..4) {
        match case {
            0 => quant_same_bits::<quant::Fixed<4, 24, 1, 3>, 2>(&quantised(2, 24, 2, 3, true, seed), seed),
            1 => quant_same_bits::<quant::Fixed<6, 96, 6, 12>, 3>(&quantised(3, 96, 6, 12, false, seed), seed),
            2 => quant_same_bits::<quant::Fixed<14, 42, 3, 0>, 7>(&quantised(7, 42, 4, 0, true, seed), seed),
            _ => quant_same_bits::<quant::Fixed<8, 7, 2, 5>, 4>(&quantised(4, 7, 2, 5, false, seed), seed),
        }
    }
}
