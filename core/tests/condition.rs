//! Fixing a model's conditioning inputs ([`Condition`]): the fixed field gives the model's
//! velocities and samples bit for bit, for the shipped goal models (`f32` and int8, both shape
//! types), for inputs that make the whole input a one-hot code, and with a component table.

use armflow_core::model::Dyn;
use armflow_core::quant::{self, DynQuantModel, QuantModel};
use armflow_core::reach::{Goal, GoalEncoding};
use armflow_core::rng::{Prng, SeedableRng, uniform01};
use armflow_core::{Condition, DynModel, InferenceError, Sampler, VelocityField, format};
use nalgebra::SVector;

static POSE_INT8: &[u8] = include_bytes!("../../weights/panda-shelf.pose.int8.postcard");
static POSE_F32: &[u8] = include_bytes!("../../weights/panda-shelf.pose.postcard");
static MIXTURE_INT8: &[u8] = include_bytes!("../../weights/two-link.int8.postcard");

/// A pose goal's encoding for a random tool point and orientation.
fn random_goal(rng: &mut Prng, encoding: &GoalEncoding) -> [f32; 9] {
    let mut u = || 2.0 * uniform01(rng) - 1.0;
    let p = [0.6 * u(), 0.6 * u(), 0.3 + 0.5 * u()];
    let q = [u(), u(), u(), u()];
    let n = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    let goal = Goal::pose(p, q.map(|v| v / n)).unwrap();
    let mut cond = [0.0f32; 9];
    encoding.encode(&goal, &mut cond).unwrap();
    cond
}

/// `field` fixed to `cond` against `field` given `cond`: the same velocity bits at `n` random
/// points and the table's times, and the same samples.
fn same_bits<V: Condition<7>>(field: &V, cond: &[f32], times: &[f32], rng: &mut Prng) {
    let fixed = field.condition(cond).unwrap();
    for _ in 0..20 {
        let x = SVector::<f32, 7>::from_fn(|_, _| 4.0 * uniform01(rng) - 2.0);
        for &t in times {
            let a = field.velocity(&x, cond, t).unwrap();
            let b = fixed.velocity(&x, &[], t).unwrap();
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "t = {t}");
        }
    }
    assert_eq!(fixed.limits(), field.limits());
}

#[test]
fn a_fixed_goal_gives_the_models_bits() {
    let mut rng = Prng::seed_from_u64(17);
    let fixed: QuantModel<&[u8], 7, 14, 64, 2, 0> = quant::decode(POSE_INT8).unwrap();
    let any: DynQuantModel<&[u8], 7> = quant::decode(POSE_INT8).unwrap();
    let header = format::read_header(POSE_F32).unwrap();
    let f32_model: DynModel<Vec<f32>, 7> =
        format::decode::<_, 7, Dyn>(POSE_F32, vec![0.0; header.arch.param_count()]).unwrap();
    let encoding = any.arch().goal.unwrap();
    let times: Vec<f32> = (0..8).map(|i| any.table_time(i)).collect();
    let sampler = Sampler::for_model(any.arch()).unwrap();
    for _ in 0..25 {
        let cond = random_goal(&mut rng, &encoding);
        same_bits(&fixed, &cond, &times, &mut rng);
        same_bits(&any, &cond, &times, &mut rng);
        same_bits(&f32_model, &cond, &times, &mut rng);
        let seed = uniform01(&mut rng).to_bits().into();
        let plain: [f32; 7] = sampler
            .sample(&any, &mut Prng::seed_from_u64(seed), &cond)
            .unwrap();
        let held = any.condition(&cond).unwrap();
        let again: [f32; 7] = sampler
            .sample(&held, &mut Prng::seed_from_u64(seed), &[])
            .unwrap();
        assert_eq!(plain.map(f32::to_bits), again.map(f32::to_bits));
    }
    // Inputs that make the whole input a one-hot code (added exactly, not through `f32`), all
    // zeros, and inputs far outside the training range.
    let mut one_hot = [0.0f32; 9];
    one_hot[4] = 1.0;
    for cond in [
        one_hot,
        [0.0; 9],
        [1e6; 9],
        [-3e5, 2e5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 7.0],
    ] {
        same_bits(&any, &cond, &times, &mut rng);
        same_bits(&fixed, &cond, &times, &mut rng);
    }
}

#[test]
fn a_component_model_keeps_its_code_and_table() {
    let model: DynQuantModel<&[u8], 2> = quant::decode(MIXTURE_INT8).unwrap();
    let fixed = model.condition(&[]).unwrap();
    assert_eq!(
        fixed.components().map(|c| c.len()),
        model.components().map(|c| c.len())
    );
    let sampler = Sampler::for_model(model.arch()).unwrap();
    let mut a = [[0.0f32; 2]; 64];
    let mut b = [[0.0f32; 2]; 64];
    sampler
        .sample_into(&model, &mut Prng::seed_from_u64(9), &[], &mut a)
        .unwrap();
    sampler
        .sample_into(&fixed, &mut Prng::seed_from_u64(9), &[], &mut b)
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let model: DynQuantModel<&[u8], 7> = quant::decode(POSE_INT8).unwrap();
    assert_eq!(
        model.condition(&[0.0; 8]).err(),
        Some(InferenceError::CondLength {
            expected: 9,
            found: 8
        })
    );
    let mut cond = [0.1f32; 9];
    cond[3] = f32::NAN;
    assert_eq!(
        model.condition(&cond).err(),
        Some(InferenceError::NonFinite)
    );
    // The fixed field takes a code only: here none.
    let fixed = model.condition(&[0.1; 9]).unwrap();
    let x = SVector::<f32, 7>::zeros();
    let t = model.table_time(0);
    assert_eq!(
        fixed.velocity(&x, &[1.0], t).err(),
        Some(InferenceError::CondLength {
            expected: 0,
            found: 1
        })
    );
}
