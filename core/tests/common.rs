//! Helpers shared by the core's integration tests.
#![allow(dead_code)]

use armflow_core::{
    Activation, Arch, DecodeError, Features, Model, Solver, TimeConditioning, crc, format,
    rng::{Prng, SeedableRng, uniform},
};

/// A small periodic architecture: shape (2, 4, 8, 4, 2).
pub fn small_arch() -> Arch {
    Arch {
        joints: 2,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: 8,
        blocks: 2,
        activation: Activation::Silu,
        residual: true,
        time: TimeConditioning::Embedding {
            dim: 4,
            scale: 10_000.0,
        },
        solver: Solver::Heun,
        steps: 4,
        limits: armflow_core::Limits::NONE,
        goal: None,
    }
}

/// The model type of [`small_arch`].
pub type Small<S> = Model<S, 2, 4, 8, 4, 2>;

/// Decodes a weight file of [`small_arch`]'s shape into fresh storage.
pub fn decode_small(bytes: &[u8]) -> Result<Small<Vec<f32>>, DecodeError> {
    format::decode(bytes, vec![0.0; small_arch().param_count()])
}

/// Asserts that every truncation of the weight file `good`, and every flip of one of its bits,
/// fails to decode as [`Small`].
pub fn assert_every_truncation_and_bit_flip_fails(good: &[u8]) {
    for len in 0..good.len() {
        assert!(decode_small(&good[..len]).is_err(), "truncated to {len}");
    }
    let mut bytes = good.to_vec();
    for i in 0..bytes.len() {
        for bit in 0..8 {
            bytes[i] ^= 1 << bit;
            assert!(
                decode_small(&bytes).is_err(),
                "flip of bit {bit} of byte {i}"
            );
            bytes[i] ^= 1 << bit;
        }
    }
}

/// Deterministic weights of the right length for `arch`, scaled like a fresh initialisation.
pub fn random_params(arch: &Arch, seed: u64) -> Vec<f32> {
    let mut rng = Prng::seed_from_u64(seed);
    (0..arch.param_count())
        .map(|_| uniform(&mut rng, -0.5, 0.5))
        .collect()
}

/// Encodes `arch` with [`random_params`] of `seed`, decodes the file as [`Small`] and asserts
/// that the architecture came back: (the parameters, the file, the model).
pub fn round_trip_small(arch: &Arch, seed: u64) -> (Vec<f32>, Vec<u8>, Small<Vec<f32>>) {
    let params = random_params(arch, seed);
    let bytes = format::encode(arch, &params).unwrap();
    let model = decode_small(&bytes).unwrap();
    assert_eq!(model.arch(), arch);
    (params, bytes, model)
}

/// Rewrites a weight file's length field and CRC after an edit, so a test reaches the checks
/// behind them.
pub fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    bytes.truncate(bytes.len() - 4);
    let len = (bytes.len() + 4) as u32;
    bytes[5..9].copy_from_slice(&len.to_le_bytes());
    let c = crc::crc32(&bytes);
    bytes.extend_from_slice(&c.to_le_bytes());
    bytes
}
