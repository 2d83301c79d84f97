//! The sampler: determinism, cost in network evaluations, accuracy of each solver.

mod common;

use armflow_core::{
    InferenceError, Model, Sampler, Solver, Velocity, VelocityField,
    rng::{Prng, SeedableRng},
};
use common::{random_params, small_arch};
use core::cell::Cell;
use nalgebra::SVector;

/// v(x, t) = a x, counting its evaluations: the exact flow is x0 * e^(a t).
struct Linear {
    a: f32,
    calls: Cell<u32>,
}

impl VelocityField<2> for Linear {
    fn velocity(&self, x: &SVector<f32, 2>, _: &[f32], _: f32) -> Velocity<2> {
        self.calls.set(self.calls.get() + 1);
        Ok(x * self.a)
    }
}

#[test]
fn the_same_seed_gives_the_same_bits() {
    let arch = small_arch();
    let model: Model<_, 2, 4, 8, 4, 2> = Model::new(arch, random_params(&arch, 1)).unwrap();
    for solver in Solver::ALL {
        let s = Sampler::new(solver, 5).unwrap();
        let mut a = [[0.0f32; 2]; 64];
        let mut b = [[0.0f32; 2]; 64];
        s.sample_into(&model, &mut Prng::seed_from_u64(42), &[], &mut a)
            .unwrap();
        s.sample_into(&model, &mut Prng::seed_from_u64(42), &[], &mut b)
            .unwrap();
        assert_eq!(
            a.map(|q| q.map(f32::to_bits)),
            b.map(|q| q.map(f32::to_bits))
        );
        // A batch is the same as one call after another.
        let mut rng = Prng::seed_from_u64(42);
        for q in &a {
            let one: [f32; 2] = s.sample(&model, &mut rng, &[]).unwrap();
            assert_eq!(one.map(f32::to_bits), q.map(f32::to_bits));
        }
        assert!(
            a.iter()
                .flatten()
                .all(|x| (-core::f32::consts::PI..core::f32::consts::PI).contains(x))
        );
    }
}

#[test]
fn cost_is_the_documented_number_of_evaluations() {
    for solver in Solver::ALL {
        for steps in [1, 2, 7] {
            let f = Linear {
                a: 0.5,
                calls: Cell::new(0),
            };
            let s = Sampler::new(solver, steps).unwrap();
            s.integrate(&f, [0.1, 0.2], &[]).unwrap();
            assert_eq!(f.calls.get(), s.nfe());
            assert_eq!(s.nfe(), solver.nfe(steps));
        }
    }
}

#[test]
fn second_order_solvers_are_more_accurate() {
    let exact = 0.1 * 0.5f32.exp();
    let err = |solver| {
        let f = Linear {
            a: 0.5,
            calls: Cell::new(0),
        };
        let q = Sampler::new(solver, 8)
            .unwrap()
            .integrate(&f, [0.1, 0.0], &[])
            .unwrap();
        (q[0] - exact).abs()
    };
    let (euler, mid, heun) = (err(Solver::Euler), err(Solver::Midpoint), err(Solver::Heun));
    assert!(euler > 1e-3, "{euler}");
    assert!(
        mid < euler / 20.0 && heun < euler / 20.0,
        "{euler} {mid} {heun}"
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    assert_eq!(
        Sampler::new(Solver::Euler, 0),
        Err(InferenceError::ZeroSteps)
    );
    let arch = small_arch();
    let model: Model<_, 2, 4, 8, 4, 2> = Model::new(arch, random_params(&arch, 1)).unwrap();
    assert_eq!(
        model.velocity(&[0.0, 0.0].into(), &[1.0], 0.0),
        Err(InferenceError::CondLength {
            expected: 0,
            found: 1
        })
    );
    assert_eq!(
        model.velocity(&[f32::NAN, 0.0].into(), &[], 0.0),
        Err(InferenceError::NonFinite)
    );
    let blow_up = Linear {
        a: 1e30,
        calls: Cell::new(0),
    };
    assert_eq!(
        Sampler::new(Solver::Euler, 4)
            .unwrap()
            .integrate(&blow_up, [1.0, 1.0], &[]),
        Err(InferenceError::NonFinite)
    );
}
