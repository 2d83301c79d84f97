//! Joint limits end to end: the weight file's limits extension, the decoder's refusals, and a
//! sampler that can never leave a limit.

mod common;

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arch, DecodeError, Limits, Sampler, Solver, format};
use common::{
    Small, assert_every_truncation_and_bit_flip_fails, decode_small, random_params, reseal,
    round_trip_small, small_arch,
};

fn limited_arch() -> Arch {
    Arch {
        limits: Limits::new(&[None, Some([-0.0698, 3.7525])]).unwrap(),
        ..small_arch()
    }
}

#[test]
fn limits_round_trip_and_planar_files_are_unchanged() {
    let arch = limited_arch();
    let (params, bytes, model) = round_trip_small(&arch, 4);
    assert_eq!(model.arch().limits.get(1), Some([-0.0698, 3.7525]));
    // Without limits the file has no extension: byte for byte what the encoder always wrote.
    let plain = format::encode(&small_arch(), &params).unwrap();
    // tag, length, mask, two bounds
    assert_eq!(plain.len() + 1 + 1 + 1 + 8, bytes.len());
    assert_eq!(
        format::read_header(&plain).unwrap().arch.limits,
        Limits::NONE
    );
}

#[test]
fn every_truncation_and_bit_flip_of_a_limited_file_is_an_error() {
    let good = format::encode(&limited_arch(), &random_params(&limited_arch(), 2)).unwrap();
    assert_every_truncation_and_bit_flip_fails(&good);
}

#[test]
fn bad_limits_behind_a_valid_crc_are_typed_errors() {
    let arch = limited_arch();
    let good = format::encode(&arch, &random_params(&arch, 2)).unwrap();
    let lo = (-0.0698f32).to_le_bytes();
    let at = good
        .windows(4)
        .position(|w| w == lo)
        .expect("the lower bound is in the file");
    let with = |lo: f32, hi: f32| {
        let mut b = good.clone();
        b[at..at + 4].copy_from_slice(&lo.to_le_bytes());
        b[at + 4..at + 8].copy_from_slice(&hi.to_le_bytes());
        decode_small(&reseal(b))
    };
    for (lo, hi) in [(1.0, 0.5), (f32::NAN, 1.0), (0.0, 20.0), (0.5, 0.5)] {
        let e = with(lo, hi).err().unwrap();
        assert!(
            matches!(e, DecodeError::BadLimits { joint: 1, .. }),
            "{lo} {hi}: {e}"
        );
        assert_eq!(e.code(), 12);
    }
    // The mask byte sits just before the bounds: a mask naming joint 2 of a 2-joint arch, or
    // none at all, is refused.
    for mask in [0b100u8, 0] {
        let mut b = good.clone();
        b[at - 1] = mask;
        let e = decode_small(&reseal(b)).err().unwrap();
        assert!(matches!(e, DecodeError::BadLimits { .. }), "{mask}: {e}");
    }
    assert!(with(-1.0, 1.0).is_ok());
}

#[test]
fn samples_never_leave_their_limits_and_periodic_joints_wrap() {
    // Large random weights push the latent far out: tanh saturates onto the bound, never past.
    let arch = limited_arch();
    let params: Vec<f32> = random_params(&arch, 11).iter().map(|w| 8.0 * w).collect();
    let model = Small::new(arch, params).unwrap();
    let sampler = Sampler::new(Solver::Euler, 8).unwrap();
    let mut rng = Prng::seed_from_u64(3);
    let mut on_bound = 0;
    for _ in 0..2_000 {
        let q: [f32; 2] = sampler.sample(&model, &mut rng, &[]).unwrap();
        assert!((-core::f32::consts::PI..core::f32::consts::PI).contains(&q[0]));
        assert!((-0.0698..=3.7525).contains(&q[1]), "{q:?}");
        on_bound += usize::from(q[1] == -0.0698 || q[1] == 3.7525);
    }
    assert!(arch.limits.contains(&[0.0, 3.7525]));
    assert!(!arch.limits.contains(&[0.0, 3.76]));
    // The same weights and seed give the same bits.
    let again: [f32; 2] = sampler
        .sample(&model, &mut Prng::seed_from_u64(3), &[])
        .unwrap();
    let first: [f32; 2] = sampler
        .sample(&model, &mut Prng::seed_from_u64(3), &[])
        .unwrap();
    assert_eq!(again.map(f32::to_bits), first.map(f32::to_bits));
    println!("{on_bound} of 2000 samples on a bound with weights scaled 8x");
}

#[test]
fn limited_features_are_tanh_and_the_latent() {
    let arch = limited_arch();
    let mut f = [0.0f32; 4];
    arch.write_features(&[0.5, 1.5], &mut f);
    assert_eq!(f, [libm::sinf(0.5), libm::tanhf(1.5), libm::cosf(0.5), 1.5]);
}
