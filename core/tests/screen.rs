//! The collision screen: its file (round trip, every refusal a typed error) and its sampler
//! loop (the generator's draws are those of plain `sample` calls).

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::screen::{Screen, ScreenArch, ScreenFeatures, format};
use armflow_core::{
    Activation, Arch, DecodeError, Features, Limits, Model, Sampler, Solver, TimeConditioning,
};

fn arch() -> ScreenArch {
    ScreenArch {
        joints: 2,
        channels: 6,
        blocks: 2,
        features: ScreenFeatures::Periodic,
        activation: Activation::Relu,
        threshold: 0.25,
        candidates: 5,
    }
}

fn params(a: &ScreenArch) -> Vec<f32> {
    (0..a.param_count())
        .map(|i| ((i as f32) * 0.731).sin() * 0.8)
        .collect()
}

fn model() -> Model<Vec<f32>, 2, 4, 8, 4, 1> {
    let arch = Arch {
        joints: 2,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: 8,
        blocks: 1,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Embedding {
            dim: 4,
            scale: 10_000.0,
        },
        solver: Solver::Euler,
        steps: 4,
        limits: Limits::NONE,
        goal: None,
    };
    let p = (0..arch.param_count())
        .map(|i| ((i as f32) * 0.37).sin() * 0.5)
        .collect();
    Model::new(arch, p).unwrap()
}

#[test]
fn a_screen_file_round_trips() {
    let a = arch();
    let p = params(&a);
    let bytes = format::encode(&a, &p).unwrap();
    let header = format::read_header(&bytes).unwrap();
    assert_eq!(header.arch, a);
    assert_eq!(header.file_len, bytes.len());
    let mut storage = vec![0.0f32; a.param_count()];
    let s: Screen<_, 2> = format::decode(&bytes, &mut storage[..]).unwrap();
    assert_eq!(s.params(), &p[..]);
    let direct: Screen<_, 2> = Screen::new(a, p.clone()).unwrap();
    for q in [[0.0, 0.0], [1.0, -2.0], [3.1, 0.4]] {
        assert_eq!(
            s.score(&q).unwrap().to_bits(),
            direct.score(&q).unwrap().to_bits()
        );
    }
    assert_eq!(format::encode(&a, s.params()).unwrap(), bytes);
}

#[test]
fn every_bad_screen_file_is_a_typed_error() {
    let a = arch();
    let p = params(&a);
    let bytes = format::encode(&a, &p).unwrap();
    let mut storage = vec![0.0f32; a.param_count()];
    // Truncated, at every length.
    for len in 0..bytes.len() {
        assert!(format::decode::<_, 2>(&bytes[..len], &mut storage[..]).is_err());
    }
    // A flipped byte anywhere: the CRC (or the magic) catches it.
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0x10;
        assert!(
            format::decode::<_, 2>(&b, &mut storage[..]).is_err(),
            "byte {i}"
        );
    }
    // The wrong joint count for the type, the wrong storage, a flow model's file.
    assert!(matches!(
        format::decode::<_, 3>(&bytes, &mut storage[..]),
        Err(DecodeError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        format::decode::<_, 2>(&bytes, &mut storage[1..]),
        Err(DecodeError::StorageSize { .. })
    ));
    let flow = armflow_core::format::encode(model().arch(), model().params()).unwrap();
    assert!(matches!(
        format::read_header(&flow),
        Err(DecodeError::UnsupportedVersion {
            found: 1,
            supported: 3
        })
    ));
    assert!(matches!(
        armflow_core::format::read_header(&bytes),
        Err(DecodeError::UnsupportedVersion {
            found: 3,
            supported: 1
        })
    ));
    // Out-of-range fields and non-finite numbers are refused by the encoder as the decoder
    // would refuse them.
    for bad in [
        ScreenArch { channels: 0, ..a },
        ScreenArch { channels: 257, ..a },
        ScreenArch { candidates: 0, ..a },
        ScreenArch { joints: 9, ..a },
        ScreenArch { blocks: 17, ..a },
        ScreenArch {
            threshold: f32::NAN,
            ..a
        },
    ] {
        assert!(format::encode(&bad, &vec![0.0; bad.param_count()]).is_err());
    }
    let mut q = p.clone();
    q[7] = f32::INFINITY;
    assert!(format::encode(&a, &q).is_err());
    assert!(Screen::<_, 2>::new(a, q).is_err());
    let s: Screen<_, 2> = Screen::new(a, p).unwrap();
    assert!(s.score(&[f32::NAN, 0.0]).is_err());
}

#[test]
fn screened_sampling_draws_what_plain_sampling_draws() {
    let m = model();
    let sampler = Sampler::for_model(m.arch()).unwrap();
    // The threshold at the median score of the model's samples: about half pass.
    let probe: Screen<_, 2> = Screen::new(arch(), params(&arch())).unwrap();
    let mut rng = Prng::seed_from_u64(99);
    let mut scores: Vec<f32> = (0..201)
        .map(|_| {
            probe
                .score(&sampler.sample(&m, &mut rng, &[]).unwrap())
                .unwrap()
        })
        .collect();
    scores.sort_by(f32::total_cmp);
    let a = ScreenArch {
        threshold: scores[100],
        ..arch()
    };
    let s: Screen<_, 2> = Screen::new(a, params(&a)).unwrap();
    let (mut screened, mut plain) = (Prng::seed_from_u64(8), Prng::seed_from_u64(8));
    let mut candidates = Vec::new();
    let mut picked = Vec::new();
    let mut capped = 0;
    for _ in 0..300 {
        let one = s.sample(&sampler, &m, &mut screened, &[]).unwrap();
        assert!((1..=a.candidates).contains(&one.candidates));
        assert_eq!(one.passed, s.passes(&one.q).unwrap());
        capped += usize::from(!one.passed);
        for _ in 0..one.candidates {
            let q: [f32; 2] = sampler.sample(&m, &mut plain, &[]).unwrap();
            candidates.extend_from_slice(&q);
        }
        // The last candidate drawn is the one handed out.
        assert_eq!(&candidates[candidates.len() - 2..], &one.q[..]);
        picked.push(one);
    }
    // `pick` over the same candidates chooses the same ones.
    let mut k = 0;
    let used = s
        .pick(&candidates, |i, passed| {
            assert_eq!(&candidates[2 * i..2 * i + 2], &picked[k].q[..]);
            assert_eq!(passed, picked[k].passed);
            k += 1;
            true
        })
        .unwrap();
    assert_eq!((k, used), (300, candidates.len() / 2));
    assert!(capped > 0 && capped < 300, "{capped} capped");
}

#[test]
fn chain_features_are_the_link_directions_of_a_planar_chain() {
    use core::f32::consts::PI;
    let mut rng = Prng::seed_from_u64(5);
    let mut out = [0.0f32; 30];
    for d in 1..=8usize {
        assert_eq!(ScreenFeatures::Chain.width(d as u32) as usize, 4 * d - 2);
        for _ in 0..50 {
            let q: Vec<f32> = (0..d)
                .map(|_| armflow_core::rng::uniform(&mut rng, -PI, PI))
                .collect();
            assert_eq!(ScreenFeatures::Chain.write(&q, &mut out), 4 * d - 2);
            // The periodic part is the periodic features' bits.
            let mut periodic = [0.0f32; 16];
            assert_eq!(ScreenFeatures::Periodic.write(&q, &mut periodic), 2 * d);
            assert_eq!(out[..2 * d], periodic[..2 * d]);
            // Each angle's sine and cosine within the integer sine's error of the exact ones,
            // then those of q1 + .. + qk, k = 2..D (the sum rounded in f32 besides).
            for (j, &a) in q.iter().enumerate() {
                assert!((out[j] as f64 - (a as f64).sin()).abs() <= 5e-5);
                assert!((out[d + j] as f64 - (a as f64).cos()).abs() <= 5e-5);
            }
            let mut sum = q[0] as f64;
            for k in 1..d {
                sum += q[k] as f64;
                let (s, c) = (out[2 * d + k - 1], out[3 * d - 1 + k - 1]);
                assert!((s as f64 - sum.sin()).abs() < 1e-4, "d {d} k {k}");
                assert!((c as f64 - sum.cos()).abs() < 1e-4, "d {d} k {k}");
            }
        }
    }
    // Too short an output: nothing written.
    assert_eq!(ScreenFeatures::Chain.write(&[0.1, 0.2], &mut out[..5]), 0);
}

#[test]
fn a_chain_screen_round_trips_and_an_unknown_feature_code_is_refused() {
    let a = ScreenArch {
        joints: 3,
        features: ScreenFeatures::Chain,
        ..arch()
    };
    assert_eq!(a.input_width(), 10);
    let p = params(&a);
    let bytes = format::encode(&a, &p).unwrap();
    assert_eq!(format::read_header(&bytes).unwrap().arch, a);
    let s: Screen<_, 3> = Screen::new(a, p.clone()).unwrap();
    let periodic = ScreenArch {
        features: ScreenFeatures::Periodic,
        ..a
    };
    assert_ne!(periodic.param_count(), a.param_count());
    assert!(s.score(&[0.3, -0.2, 1.0]).unwrap().is_finite());
    // The features byte follows the block count: magic (4), version, length (4), joints,
    // channels, blocks.
    let at = 4 + 1 + 4 + 3;
    assert_eq!(bytes[at], ScreenFeatures::Chain.code());
    let mut bad = bytes[..bytes.len() - 4].to_vec();
    bad[at] = 7;
    let crc = armflow_core::crc::crc32(&bad);
    bad.extend_from_slice(&crc.to_le_bytes());
    assert!(matches!(
        format::read_header(&bad),
        Err(DecodeError::Unsupported {
            field: "screen features",
            value: 7
        })
    ));
}

#[test]
fn two_rows_a_pass_give_the_bits_of_a_dot_a_row() {
    use armflow_core::model::dense::{dot, dot2};
    let mut rng = Prng::seed_from_u64(17);
    for n in 0..100usize {
        let v = |rng: &mut Prng| -> Vec<f32> {
            (0..n)
                .map(|_| armflow_core::rng::uniform(rng, -3.0, 3.0))
                .collect()
        };
        let (a, b, x) = (v(&mut rng), v(&mut rng), v(&mut rng));
        let (da, db) = dot2(&a, &b, &x);
        assert_eq!(da.to_bits(), dot(&a, &x).to_bits(), "n {n}");
        assert_eq!(db.to_bits(), dot(&b, &x).to_bits(), "n {n}");
    }
}
