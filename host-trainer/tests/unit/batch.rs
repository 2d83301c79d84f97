//! Tests of `armflow_trainer::batch`.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arch, DynModel, Sampler, Solver, Start, TimeConditioning, format};
use armflow_trainer::batch::{Arithmetic, Batch, FUSED_TOLERANCE, Isa};

fn decode<const D: usize>(bytes: &[u8]) -> DynModel<Vec<f32>, D> {
    let arch = format::read_header(bytes).unwrap().arch;
    format::decode(bytes, vec![0.0; arch.param_count()]).unwrap()
}

/// Every instruction set this CPU has gives `integrate_start`'s bits for `n` starts.
fn check<const D: usize>(model: &DynModel<Vec<f32>, D>, sampler: Sampler, cond: &[f32], n: usize) {
    let mut rng = Prng::seed_from_u64(21);
    let starts: Vec<Start<D>> = (0..n).map(|_| Sampler::start(model, &mut rng)).collect();
    let single: Vec<[f32; D]> = starts
        .iter()
        .map(|s| sampler.integrate_start(model, s, cond, |_, _| {}).unwrap())
        .collect();
    let bits = |v: &[[f32; D]]| v.iter().flatten().map(|a| a.to_bits()).collect::<Vec<_>>();
    let limits = model.arch().limits;
    let mut fused_first: Option<Vec<[f32; D]>> = None;
    for isa in Isa::available() {
        let mut out = vec![[0.0f32; D]; n];
        let batch = Batch::new(model, &sampler, &starts, cond);
        batch
            .integrate_with(isa, Arithmetic::Exact, &mut out)
            .unwrap();
        assert_eq!(bits(&out), bits(&single), "{} {sampler:?}", isa.name());
        batch
            .integrate_with(isa, Arithmetic::Fused, &mut out)
            .unwrap();
        for (a, b) in out.iter().zip(&single) {
            for j in 0..D {
                let err = if limits.is_limited(j) {
                    (a[j] - b[j]).abs() / b[j].abs().max(1.0)
                } else {
                    armflow_core::angle::wrap(a[j] - b[j]).abs()
                };
                assert!(err <= FUSED_TOLERANCE, "{} {a:?} {b:?}", isa.name());
            }
        }
        // Fused arithmetic gives the same bits on every instruction set.
        match &fused_first {
            Some(f) => assert_eq!(bits(&out), bits(f), "fused, {}", isa.name()),
            None => fused_first = Some(out),
        }
    }
}

#[test]
fn every_instruction_set_gives_the_single_sample_bits() {
    let shipped = decode::<2>(include_bytes!("../../../weights/two-link.postcard"));
    check(
        &shipped,
        Sampler::for_model(shipped.arch()).unwrap(),
        &[],
        1000,
    );
    let embedded = decode::<2>(include_bytes!(
        "../../../weights/two-link-embedding.postcard"
    ));
    for solver in Solver::ALL {
        check(&embedded, Sampler::new(solver, 3).unwrap(), &[], 203);
    }
    let eight = decode::<8>(include_bytes!("../../../weights/eight-link.postcard"));
    check(&eight, Sampler::for_model(eight.arch()).unwrap(), &[], 301);
    // 7 joints, a time embedding, 3 conditioning inputs of the caller's, random weights.
    let arch = Arch {
        joints: 7,
        cond: 3,
        components: 0,
        time: TimeConditioning::Embedding {
            dim: 32,
            scale: 10_000.0,
        },
        ..*eight.arch()
    };
    let mut rng = Prng::seed_from_u64(4);
    let params = (0..arch.param_count())
        .map(|_| armflow_core::rng::uniform(&mut rng, -0.3, 0.3))
        .collect();
    let seven: DynModel<Vec<f32>, 7> = DynModel::new(arch, params).unwrap();
    check(
        &seven,
        Sampler::new(Solver::Heun, 2).unwrap(),
        &[0.5, 0.0, -1.0],
        77,
    );
}
