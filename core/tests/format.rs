//! The weight file: round trips, every decode error, corruption of every kind.

mod common;

use armflow_core::{
    ArchError, DecodeError, InferenceError, Model, Sampler, Solver, VelocityField, crc, format,
    rng::{Prng, SeedableRng},
};
use common::{
    Small, assert_every_truncation_and_bit_flip_fails, decode_small, random_params, reseal,
    round_trip_small, small_arch,
};
use proptest::prelude::*;

fn small_file() -> Vec<u8> {
    format::encode(&small_arch(), &random_params(&small_arch(), 9)).unwrap()
}

#[test]
fn round_trip_keeps_every_bit() {
    let arch = small_arch();
    let (params, bytes, model) = round_trip_small(&arch, 9);
    assert_eq!(model.params(), &params[..]);
    let h = format::read_header(&bytes).unwrap();
    assert_eq!(h.file_len, bytes.len());
    assert_eq!(h.version, format::VERSION);
    // Decoding also works into a fixed-size array, as on a device.
    let mut storage = [0.0f32; 242];
    assert_eq!(arch.param_count(), storage.len());
    let m: Small<&mut [f32]> = format::decode(&bytes, &mut storage[..]).unwrap();
    assert_eq!(m.params(), &params[..]);
}

#[test]
fn every_decode_error_is_reachable() {
    let good = small_file();
    let wrong_magic = [b"XRMF", &good[4..]].concat();
    assert!(matches!(
        decode_small(&wrong_magic),
        Err(DecodeError::BadMagic { found }) if &found == b"XRMF"
    ));

    let mut v2 = good.clone();
    v2[4] = 2;
    assert_eq!(
        decode_small(&v2).unwrap_err(),
        DecodeError::UnsupportedVersion {
            found: 2,
            supported: 1
        }
    );

    assert_eq!(
        decode_small(&good[..good.len() - 1]).unwrap_err(),
        DecodeError::Truncated {
            expected: good.len(),
            found: good.len() - 1
        }
    );
    let longer = [&good[..], &[0]].concat();
    assert_eq!(
        decode_small(&longer).unwrap_err(),
        DecodeError::TrailingBytes {
            expected: good.len(),
            found: good.len() + 1
        }
    );

    let mut flipped = good.clone();
    flipped[40] ^= 0x10;
    assert!(matches!(
        decode_small(&flipped),
        Err(DecodeError::ChecksumMismatch { .. })
    ));

    // Header fields sit right after the 9-byte preamble: joints, cond, features, channels,
    // blocks, activation, residual.
    let mut bad_flag = good.clone();
    bad_flag[9 + 6] = 7;
    assert!(matches!(
        decode_small(&reseal(bad_flag)),
        Err(DecodeError::Malformed {
            what: "residual flag",
            ..
        })
    ));
    let mut bad_act = good.clone();
    bad_act[9 + 5] = 9;
    assert_eq!(
        decode_small(&reseal(bad_act)).unwrap_err(),
        DecodeError::Unsupported {
            field: "activation",
            value: 9
        }
    );

    let as_wrong_type: Result<Model<Vec<f32>, 2, 4, 16, 4, 2>, _> =
        format::decode(&good, vec![0.0; 242]);
    assert_eq!(
        as_wrong_type.unwrap_err(),
        DecodeError::ShapeMismatch {
            field: "channels",
            expected: 16,
            found: 8
        }
    );
    let short: Result<Small<Vec<f32>>, _> = format::decode(&good, vec![0.0; 10]);
    assert_eq!(
        short.unwrap_err(),
        DecodeError::StorageSize {
            expected: 242,
            found: 10
        }
    );

    let mut params = random_params(&small_arch(), 9);
    params[100] = 0.123_456_79;
    let mut bytes = format::encode(&small_arch(), &params).unwrap();
    let needle = 0.123_456_79f32.to_le_bytes();
    let at = bytes.windows(4).position(|w| w == needle).unwrap();
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    assert_eq!(
        decode_small(&reseal(bytes)).unwrap_err(),
        DecodeError::NonFinite {
            tensor: "blocks.weight",
            index: 20
        }
    );
    // Each error has a distinct code and a message.
    assert_ne!(
        DecodeError::Truncated {
            expected: 1,
            found: 0
        }
        .code(),
        DecodeError::TrailingBytes {
            expected: 1,
            found: 0
        }
        .code()
    );
}

#[test]
fn encode_refuses_what_decode_would() {
    let arch = small_arch();
    let mut params = random_params(&arch, 1);
    params[3] = f32::INFINITY;
    let e = format::encode(&arch, &params).unwrap_err();
    assert_eq!(
        e,
        ArchError::NonFinite {
            tensor: "in_proj.weight",
            index: 3
        }
    );
    // The same problem, met while decoding, is the decode error of the same name and message.
    assert_eq!(
        DecodeError::from(e),
        DecodeError::NonFinite {
            tensor: "in_proj.weight",
            index: 3
        }
    );
    assert_eq!(e.to_string(), DecodeError::from(e).to_string());
    assert!(matches!(
        format::encode(&arch, &params[..5]),
        Err(ArchError::StorageSize { .. })
    ));
}

#[test]
fn every_truncation_and_bit_flip_is_an_error() {
    let good = small_file();
    assert_every_truncation_and_bit_flip_fails(&good);
}

#[test]
fn crc_matches_the_standard_check_value() {
    assert_eq!(crc::crc32(b"123456789"), 0xCBF4_3926);
    assert_eq!(crc::crc32(b""), 0);
}

#[test]
fn seed_sized_model_decodes_without_overflowing_the_stack() {
    let arch = armflow_core::Arch::published();
    let params = random_params(&arch, 4);
    let bytes = format::encode(&arch, &params).unwrap();
    assert!(bytes.len() > 6_000_000);
    // Runs on a test thread (2 MiB of stack): the decoder's frame does not grow with the model.
    let model: Model<Vec<f32>, 2, 2, 512, 512, 5> =
        format::decode(&bytes, vec![0.0; arch.param_count()]).unwrap();
    let v = model.velocity(&[0.1, 0.2].into(), &[], 0.5).unwrap();
    assert!(v.iter().all(|a| a.is_finite()));
}

#[test]
fn baked_time_table_gives_identical_bits_on_its_grid() {
    let arch = small_arch();
    let model: Small<Vec<f32>> = Model::new(arch, random_params(&arch, 5)).unwrap();
    for solver in Solver::ALL {
        let (baked_arch, baked) = model.bake_time_table(solver, 6).unwrap();
        let bytes = format::encode(&baked_arch, &baked).unwrap();
        let table: Model<Vec<f32>, 2, 4, 8, 0, 2> =
            format::decode(&bytes, vec![0.0; baked_arch.param_count()]).unwrap();
        let sampler = Sampler::new(solver, 6).unwrap();
        let (mut a, mut b) = (Prng::seed_from_u64(3), Prng::seed_from_u64(3));
        for _ in 0..50 {
            let x: [f32; 2] = sampler.sample(&model, &mut a, &[]).unwrap();
            let y: [f32; 2] = sampler.sample(&table, &mut b, &[]).unwrap();
            assert_eq!(x.map(f32::to_bits), y.map(f32::to_bits), "{solver:?}");
        }
        assert_eq!(
            table.velocity(&[0.0, 0.0].into(), &[], 0.3).unwrap_err(),
            InferenceError::TimeNotInTable {
                t_bits: 0.3f32.to_bits()
            }
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = decode_small(&bytes);
        let _ = format::read_header(&bytes);
    }

    #[test]
    fn arbitrary_bytes_behind_a_valid_preamble_never_decode(
        tail in proptest::collection::vec(any::<u8>(), 0..1200)
    ) {
        let mut bytes = b"ARMF\x01".to_vec();
        bytes.extend_from_slice(&((tail.len() + 9) as u32).to_le_bytes());
        bytes.extend_from_slice(&tail);
        prop_assert!(decode_small(&bytes).is_err());
        // Even with a correct checksum the structure must still be valid to decode.
        if tail.len() >= 4 {
            let _ = decode_small(&reseal(bytes.clone()));
        }
    }
}

/// A goal-conditioned model: the goal extension round-trips, an unconditioned file writes
/// none, and a goal whose encoding does not fit the conditioning width or whose payload is
/// bad is refused.
#[test]
fn the_goal_extension_round_trips_and_is_checked() {
    use armflow_core::reach::{GoalEncoding, GoalKind};
    use armflow_core::{Arch, DynModel, model::Dyn};
    let goal = GoalEncoding {
        kind: GoalKind::Pose,
        base: [0.1, -0.2, 0.3],
        reach: 1.25,
    };
    let arch = Arch {
        cond: 9,
        goal: Some(goal),
        ..small_arch()
    };
    let params = random_params(&arch, 4);
    let bytes = format::encode(&arch, &params).unwrap();
    let h = format::read_header(&bytes).unwrap();
    assert_eq!(h.arch.goal, Some(goal));
    assert_eq!(h.skipped_extensions, 0);
    let model: DynModel<Vec<f32>, 2> =
        format::decode::<_, 2, Dyn>(&bytes, vec![0.0; params.len()]).unwrap();
    assert_eq!(model.arch(), &arch);
    // Without a goal the same weights give the bytes of a plain conditioned file.
    let plain = Arch { goal: None, ..arch };
    let plain_bytes = format::encode(&plain, &params).unwrap();
    assert!(plain_bytes.len() < bytes.len());
    assert_eq!(format::read_header(&plain_bytes).unwrap().arch.goal, None);
    // A position encoding on a 9-wide conditioning input does not fit.
    let wrong = Arch {
        goal: Some(GoalEncoding {
            kind: GoalKind::Position,
            ..goal
        }),
        ..arch
    };
    assert!(matches!(
        format::encode(&wrong, &params),
        Err(ArchError::Unsupported { .. })
    ));
    // A corrupt kind byte, resealed, is refused with its field named.
    let at = bytes
        .windows(4)
        .position(|w| w == 0.1f32.to_le_bytes())
        .unwrap()
        - 1;
    let mut bad = bytes.clone();
    bad[at] = 7;
    assert_eq!(
        format::read_header(&reseal(bad)).unwrap_err(),
        DecodeError::Unsupported {
            field: "goal kind",
            value: 7
        }
    );
    let mut bad = bytes;
    bad[at + 13..at + 17].copy_from_slice(&(-1.0f32).to_le_bytes());
    assert!(format::read_header(&reseal(bad)).is_err());
}

/// A varint padded with `0x80` bytes reads as the same number in postcard; the format takes
/// only the shortest form, so that no model has two files (the fuzz targets' round trip found
/// one: a `1` written `0x81 0x00`).
#[test]
fn a_varint_not_in_its_shortest_form_is_refused() {
    let good = small_file();
    assert_eq!(good[9], 2, "the joint count, the header's first field");
    for padded in [&[0x82u8, 0x00][..], &[0x82, 0x80, 0x00]] {
        let bad = reseal([&good[..9], padded, &good[10..]].concat());
        assert_eq!(
            decode_small(&bad).unwrap_err(),
            DecodeError::Malformed {
                offset: 9,
                what: "joint count"
            }
        );
    }
    // The same for a quantised file's header and for its tensor lengths' reader.
    let int8 = include_bytes!("../../weights/two-link.int8.postcard");
    assert_eq!(int8[9], 2);
    let bad = reseal([&int8[..9], &[0x82, 0x00], &int8[10..]].concat());
    assert!(matches!(
        armflow_core::quant::validate(&bad),
        Err(DecodeError::Malformed { offset: 9, .. })
    ));
}
