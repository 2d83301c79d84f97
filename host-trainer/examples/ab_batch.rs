//! A/B: the batched exact path on the fixed-size and the run-time-shaped model, interleaved.
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{DynModel, Model, Sampler, Start, format};
use armflow_trainer::batch::{Arithmetic, Isa, integrate_with};
use std::time::Instant;

static SHIPPED: &[u8] = include_bytes!("../../weights/two-link.postcard");

fn main() {
    let h = format::read_header(SHIPPED).unwrap();
    let fixed: Model<Vec<f32>, 2, 8, 40, 0, 3> =
        format::decode(SHIPPED, vec![0.0; h.arch.param_count()]).unwrap();
    let dynamic: DynModel<Vec<f32>, 2> =
        format::decode(SHIPPED, vec![0.0; h.arch.param_count()]).unwrap();
    let sampler = Sampler::for_model(&h.arch).unwrap();
    let n = 256;
    let mut rng = Prng::seed_from_u64(1);
    let starts: Vec<Start<2>> = (0..n).map(|_| Sampler::start(&fixed, &mut rng)).collect();
    let mut out = vec![[0.0f32; 2]; n];
    let isa = Isa::detect();
    let reps = 200;
    let mut ratios = Vec::new();
    for _ in 0..15 {
        let t = Instant::now();
        for _ in 0..reps {
            integrate_with(
                isa,
                Arithmetic::Exact,
                &fixed,
                &sampler,
                &starts,
                &[],
                &mut out,
            )
            .unwrap();
        }
        let a = t.elapsed().as_secs_f64();
        let t = Instant::now();
        for _ in 0..reps {
            integrate_with(
                isa,
                Arithmetic::Exact,
                &dynamic,
                &sampler,
                &starts,
                &[],
                &mut out,
            )
            .unwrap();
        }
        let b = t.elapsed().as_secs_f64();
        ratios.push((b / a, (reps * n) as f64 / a, (reps * n) as f64 / b));
    }
    ratios.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap());
    let (r, fa, fb) = ratios[ratios.len() / 2];
    println!(
        "{}: dyn/fixed time ratio median {r:.3} (fixed {fa:.0}/s, dyn {fb:.0}/s)",
        isa.name()
    );
}
