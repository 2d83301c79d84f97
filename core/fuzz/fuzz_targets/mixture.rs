//! The component table's paths: a valid mixture file whose extension count `K` and table values
//! the fuzzer rewrites (then resealed, so the checks behind the CRC are reached), and arbitrary
//! bytes behind a valid preamble decoded into mixture shapes; whatever decodes is sampled.
#![no_main]

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{
    Activation, Arch, Features, Model, Sampler, Solver, TimeConditioning, crc, format,
};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

type Mix = Model<Vec<f32>, 2, 7, 8, 0, 1>;

fn arch() -> Arch {
    Arch {
        joints: 2,
        cond: 3,
        components: 3,
        features: Features::Periodic,
        channels: 8,
        blocks: 1,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Table { points: 2 },
        solver: Solver::Euler,
        steps: 2,
        limits: armflow_core::Limits::NONE,
        goal: None,
    }
}

/// A valid file: small weights, table times 0 and 0.5, an even three-component table.
fn template() -> &'static [u8] {
    static FILE: OnceLock<Vec<u8>> = OnceLock::new();
    FILE.get_or_init(|| {
        let a = arch();
        let mut p: Vec<f32> = (0..a.param_count()).map(|i| (i % 7) as f32 * 0.01).collect();
        let t = a.tensor_range(armflow_core::Tensor::TableTimes).unwrap();
        p[t.start] = 0.0;
        p[t.start + 1] = 0.5;
        let w = a.tensor_range(armflow_core::Tensor::ComponentWeights).unwrap();
        p[w.clone()].copy_from_slice(&[0.25, 0.25, 0.5]);
        let s = a.tensor_range(armflow_core::Tensor::ComponentScales).unwrap();
        p[s].fill(0.3);
        format::encode(&a, &p).unwrap()
    })
}

fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let len = (bytes.len() + 4) as u32;
    bytes[5..9].copy_from_slice(&len.to_le_bytes());
    let c = crc::crc32(&bytes);
    bytes.extend_from_slice(&c.to_le_bytes());
    bytes
}

fn sample_some(bytes: &[u8], seed: u64) {
    let Ok(h) = format::read_header(bytes) else {
        return;
    };
    let n = h.arch.param_count().min(1 << 16);
    if let Ok(m) = format::decode::<_, 2, armflow_core::model::Fixed<7, 8, 0, 1>>(bytes, vec![0.0; n]) {
        let m: Mix = m;
        assert_eq!(format::encode(m.arch(), m.params()).unwrap(), bytes);
        let mut rng = Prng::seed_from_u64(seed);
        for steps in [1, 2] {
            if let Ok(s) = Sampler::new(Solver::Euler, steps) {
                for _ in 0..4 {
                    if let Ok(q) = s.sample::<_, _, 2>(&m, &mut rng, &[]) {
                        assert!(q.iter().all(|a| a.is_finite()));
                    }
                }
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let seed = data.iter().fold(0u64, |h, &b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
    // 1. The template with K and the table's bytes rewritten.
    if let Some((&k, rest)) = data.split_first() {
        let good = template();
        let mut bytes = good[..good.len() - 4].to_vec();
        // The table is the last 3 + 1 + 12 + 1 + 24 + 1 + 24 bytes (varint lengths + floats).
        let table = bytes.len() - 63;
        for (b, &v) in bytes[table..].iter_mut().zip(rest) {
            *b = v;
        }
        if let Some(at) = bytes.windows(4).position(|w| w == [1, 1, 1, 3]) {
            bytes[at + 3] = k;
        }
        sample_some(&reseal(bytes), seed);
    }
    // 2. Arbitrary bytes behind a valid preamble.
    if data.len() >= 9 {
        let mut bytes = b"ARMF\x01".to_vec();
        bytes.extend_from_slice(&[0; 4]);
        bytes.extend_from_slice(&data[9..]);
        sample_some(&reseal(bytes), seed);
    }
});
