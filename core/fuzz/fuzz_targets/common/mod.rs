//! What every decoder target does with the bytes it builds: decode into the run-time-shaped
//! model of the file's joint count (both versions), check the `f32` round trip, and sample.

use armflow_core::model::Lanes;
use armflow_core::quant::{self, DynQuantModel};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{DynModel, Sampler, Solver, crc, format};

/// Largest parameter count a target decodes (a valid header may declare far more).
const MAX_PARAMS: usize = 1 << 18;

/// `data` with its first 9 bytes replaced by the magic, version `v` and a length, resealed.
pub fn resealed(version: u8, data: &[u8]) -> Vec<u8> {
    let mut bytes = b"ARMF".to_vec();
    bytes.push(version);
    bytes.extend_from_slice(&[0; 4]);
    bytes.extend_from_slice(data.get(9..).unwrap_or(&[]));
    seal(bytes)
}

/// Appends the length and CRC-32 a file of these bytes needs.
pub fn seal(mut bytes: Vec<u8>) -> Vec<u8> {
    if bytes.len() < 9 {
        return bytes;
    }
    let len = (bytes.len() + 4) as u32;
    bytes[5..9].copy_from_slice(&len.to_le_bytes());
    let c = crc::crc32(&bytes);
    bytes.extend_from_slice(&c.to_le_bytes());
    bytes
}

/// Decodes `bytes` with both decoders and samples whatever decodes.
pub fn decode_and_sample(bytes: &[u8]) {
    if let Ok(h) = format::read_header(bytes) {
        if h.arch.param_count() <= MAX_PARAMS {
            match h.arch.joints {
                2 => f32_model::<2>(bytes),
                3 => f32_model::<3>(bytes),
                5 => f32_model::<5>(bytes),
                8 => f32_model::<8>(bytes),
                _ => {}
            }
        }
    }
    if let Ok(h) = format::read_quantized_header(bytes) {
        match h.arch.joints {
            2 => quant_model::<2>(bytes),
            4 => quant_model::<4>(bytes),
            7 => quant_model::<7>(bytes),
            _ => {}
        }
    }
}

/// A sampler the model accepts: its own, or the shortest Euler grid.
fn sampler(check: impl Fn(Sampler) -> bool, own: Sampler) -> Option<Sampler> {
    [Some(own), Sampler::new(Solver::Euler, 1).ok(), Sampler::new(Solver::Midpoint, 2).ok()]
        .into_iter()
        .flatten()
        .find(|&s| check(s))
}

fn f32_model<const D: usize>(bytes: &[u8]) {
    let Ok(h) = format::read_header(bytes) else {
        return;
    };
    let Ok(m) = format::decode::<_, D, armflow_core::model::Dyn>(bytes, vec![0.0f32; h.arch.param_count()]) else {
        return;
    };
    let m: DynModel<Vec<f32>, D> = m;
    let again = format::encode(m.arch(), m.params()).unwrap();
    if h.skipped_extensions == 0 {
        assert_eq!(again, bytes);
    } else {
        // Optional extensions a reader does not know are skipped (FORMAT.md) and not written
        // back: the re-encoded file is the same model without them.
        let h2 = format::read_header(&again).unwrap();
        assert_eq!((h2.arch, h2.skipped_extensions), (h.arch, 0));
        let m2: DynModel<Vec<f32>, D> =
            format::decode(&again[..], vec![0.0f32; h.arch.param_count()]).unwrap();
        assert!(m2.params().iter().zip(m.params()).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
    let own = Sampler::new(m.arch().solver, m.arch().steps.min(4)).unwrap();
    let Some(s) = sampler(|s| m.check_grid(s.solver(), s.steps()).is_ok(), own) else {
        return;
    };
    let cond = vec![0.25f32; (m.arch().cond - m.arch().components) as usize];
    let mut one = [[0.0f32; D]; 9];
    let mut many = [[0.0f32; D]; 9];
    let a = s.sample_into(&m, &mut Prng::seed_from_u64(3), &cond, &mut one);
    let b = s.sample_batch(&m, &mut Prng::seed_from_u64(3), &cond, &mut many, Lanes::<4>);
    if a.is_ok() && b.is_ok() {
        for (p, q) in one.iter().flatten().zip(many.iter().flatten()) {
            assert_eq!(p.to_bits(), q.to_bits());
            assert!(p.is_finite());
        }
    }
}

fn quant_model<const D: usize>(bytes: &[u8]) {
    let Ok(m) = quant::decode::<_, D, quant::Dyn>(bytes) else {
        return;
    };
    let m: DynQuantModel<&[u8], D> = m;
    let own = Sampler::new(m.arch().solver, m.arch().steps.min(4)).unwrap();
    let Some(s) = sampler(|s| m.check_grid(s.solver(), s.steps()).is_ok(), own) else {
        return;
    };
    // The caller's conditioning inputs a goal-conditioned file takes (none otherwise).
    let cond = vec![0.25f32; (m.arch().cond - m.arch().components) as usize];
    let mut out = [[0.0f32; D]; 5];
    if s.sample_into(&m, &mut Prng::seed_from_u64(5), &cond, &mut out).is_ok() {
        assert!(out.iter().flatten().all(|v| v.is_finite()));
    }
}
