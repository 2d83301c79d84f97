//! The component table and the conditioning input: files with and without a table, sampling
//! from a mixture, bad tables as typed errors, and the unchanged bits of version-1 files.

mod common;

use armflow_core::{
    Arch, ArchError, DecodeError, InferenceError, Model, Sampler, Solver, Tensor, Velocity,
    VelocityField, format,
    rng::{Prng, SeedableRng},
};
use common::{random_params, reseal, small_arch};
use nalgebra::SVector;

/// `small_arch` with a three-component table: `F = 4 + 3`.
fn mixture_arch() -> Arch {
    Arch {
        cond: 3,
        components: 3,
        ..small_arch()
    }
}

type Mix<S> = Model<S, 2, 7, 8, 4, 2>;

const WEIGHTS: [f32; 3] = [0.5, 0.2, 0.3];
const MEANS: [f32; 6] = [2.0, -1.0, -2.5, 3.0, 0.0, 0.5];
const SCALES: [f32; 6] = [0.1, 0.2, 0.3, 0.1, 0.05, 0.5];

/// Random network weights with a valid table in the last three tensors.
fn mixture_params() -> Vec<f32> {
    let arch = mixture_arch();
    let mut p = random_params(&arch, 4);
    let table = p.len() - 15;
    p[table..table + 3].copy_from_slice(&WEIGHTS);
    p[table + 3..table + 9].copy_from_slice(&MEANS);
    p[table + 9..].copy_from_slice(&SCALES);
    p
}

fn decode_mix(bytes: &[u8]) -> Result<Mix<Vec<f32>>, DecodeError> {
    format::decode(bytes, vec![0.0; mixture_arch().param_count()])
}

/// FNV-style fingerprint of the bits of `n` samples.
fn fingerprint<V: VelocityField<2>>(field: &V, s: Sampler, rng: &mut Prng, n: usize) -> u64 {
    let mut h = 0u64;
    for _ in 0..n {
        let q: [f32; 2] = s.sample(field, rng, &[]).unwrap();
        for v in q {
            h = h
                .wrapping_mul(0x0100_0000_01b3)
                .wrapping_add(u64::from(v.to_bits()));
        }
    }
    h
}

#[test]
fn version_one_files_give_the_bits_they_gave_before_components() {
    // Fingerprints recorded with the core before the component table existed (same weights,
    // seed, solver and steps): a file without a table must sample exactly as it did.
    let bytes = include_bytes!("../../weights/one-gaussian.postcard");
    let m: Model<_, 2, 4, 48, 0, 3> = format::decode(bytes, vec![0.0f32; 7786]).unwrap();
    assert!(m.component_table().is_none());
    let mut rng = Prng::seed_from_u64(7);
    let s = Sampler::for_model(m.arch()).unwrap();
    let first: [f32; 2] = s.sample(&m, &mut Prng::seed_from_u64(7), &[]).unwrap();
    assert_eq!(
        [first[0].to_bits(), first[1].to_bits()],
        [0xc049_0714, 0x3fdb_5224]
    );
    assert_eq!(fingerprint(&m, s, &mut rng, 1000), 0x7f54_f964_66c7_1570);
    let bytes = include_bytes!("../../weights/one-gaussian-embedding.postcard");
    let e: Model<_, 2, 4, 48, 32, 3> = format::decode(bytes, vec![0.0f32; 8978]).unwrap();
    let heun = Sampler::new(Solver::Heun, 5).unwrap();
    assert_eq!(fingerprint(&e, heun, &mut rng, 1000), 0xc7c7_0854_99cd_b5b0);
}

#[test]
fn a_table_round_trips_and_is_declared_by_an_extension() {
    let arch = mixture_arch();
    let params = mixture_params();
    let bytes = format::encode(&arch, &params).unwrap();
    let h = format::read_header(&bytes).unwrap();
    assert_eq!(h.arch.components, 3);
    assert_eq!(h.skipped_extensions, 0);
    let m = decode_mix(&bytes).unwrap();
    assert_eq!(m.params(), &params[..]);
    let t = m.component_table().unwrap();
    assert_eq!((t.len(), t.weights()), (3, &WEIGHTS[..]));
    assert_eq!(t.mean(1), &MEANS[2..4]);
    assert_eq!(t.scale(2), &SCALES[4..6]);
    let roles: Vec<Tensor> = arch.tensors().map(|(r, _)| r).collect();
    assert_eq!(roles.len(), 11);
    assert_eq!(
        roles[8..],
        [
            Tensor::ComponentWeights,
            Tensor::ComponentMeans,
            Tensor::ComponentScales
        ]
    );
    // A file without a table writes no extension: the preamble bytes of version 1.
    let plain = format::encode(&small_arch(), &random_params(&small_arch(), 4)).unwrap();
    assert_eq!(format::read_header(&plain).unwrap().arch.components, 0);
}

#[test]
fn sampling_draws_components_in_proportion_and_starts_at_their_centres() {
    /// A field that does not move: the sample is its wrapped start.
    struct Still<'a>(&'a Mix<Vec<f32>>);
    impl VelocityField<2> for Still<'_> {
        fn velocity(&self, _: &SVector<f32, 2>, cond: &[f32], _: f32) -> Velocity<2> {
            assert_eq!(
                cond.iter().filter(|&&c| c == 1.0).count(),
                1,
                "one-hot code"
            );
            assert_eq!(cond.len(), 3);
            Ok(SVector::zeros())
        }
        fn components(&self) -> Option<armflow_core::mixture::Components<'_>> {
            self.0.component_table()
        }
    }
    let m = decode_mix(&format::encode(&mixture_arch(), &mixture_params()).unwrap()).unwrap();
    let s = Sampler::new(Solver::Euler, 2).unwrap();
    let mut rng = Prng::seed_from_u64(11);
    let mut counts = [0usize; 3];
    for _ in 0..20_000 {
        let start = Sampler::start(&Still(&m), &mut rng);
        let k = start.component.unwrap();
        counts[k] += 1;
        let q = s
            .integrate_start(&Still(&m), &start, &[], |_, _| {})
            .unwrap();
        for j in 0..2 {
            let d = armflow_core::angle::diff(MEANS[2 * k + j], q[j]).abs();
            assert!(d < 6.0 * SCALES[2 * k + j], "component {k} joint {j}: {d}");
        }
    }
    for (k, &w) in WEIGHTS.iter().enumerate() {
        assert!(
            (counts[k] as f32 / 20_000.0 - w).abs() < 0.015,
            "{counts:?}"
        );
    }
    // The real network: deterministic, and batch = repeated singles.
    let a = fingerprint(&m, s, &mut Prng::seed_from_u64(5), 200);
    assert_eq!(a, fingerprint(&m, s, &mut Prng::seed_from_u64(5), 200));
    let mut batch = [[0.0f32; 2]; 200];
    s.sample_into(&m, &mut Prng::seed_from_u64(5), &[], &mut batch)
        .unwrap();
    let mut rng = Prng::seed_from_u64(5);
    for q in batch {
        assert_eq!(q, s.sample(&m, &mut rng, &[]).unwrap());
    }
}

#[test]
fn the_conditioned_input_is_the_dense_product_of_features_and_code() {
    let arch = mixture_arch();
    let params = mixture_params();
    let m = decode_mix(&format::encode(&arch, &params).unwrap()).unwrap();
    // Compare with a model that has the same weights but no table, given the code explicitly
    // as caller conditioning: the same network, the same numbers within rounding.
    let plain_arch = Arch {
        components: 0,
        ..arch
    };
    let n = plain_arch.param_count();
    let plain: Mix<Vec<f32>> = Model::new(plain_arch, params[..n].to_vec()).unwrap();
    let x = SVector::from([0.3f32, -1.2]);
    for k in 0..3 {
        let mut code = [0.0f32; 3];
        code[k] = 1.0;
        let a = m.velocity(&x, &code, 0.25).unwrap();
        let b = plain.velocity(&x, &code, 0.25).unwrap();
        assert_eq!(a, b, "same path for the same inputs");
        // And the f64 reference of the first layer through the whole net would differ only by
        // rounding; check that the code matters at all.
        let mut other = [0.0f32; 3];
        other[(k + 1) % 3] = 1.0;
        assert_ne!(a, m.velocity(&x, &other, 0.25).unwrap());
    }
    // Dense conditioning (not one-hot) goes through the same input: a reference in f64.
    let c = [0.25f32, -0.5, 2.0];
    let v = plain.velocity(&x, &c, 0.5).unwrap();
    let expected = reference_velocity(&plain_arch, &params[..n], &[0.3, -1.2], &c, 0.5);
    for (a, b) in v.iter().zip(expected) {
        assert!(
            (f64::from(*a) - b).abs() < 1e-4 * (1.0 + b.abs()),
            "{a} vs {b}"
        );
    }
    assert_eq!(
        m.velocity(&x, &[], 0.5),
        Err(InferenceError::CondLength {
            expected: 3,
            found: 0
        })
    );
}

/// The network of `small_arch` shapes in f64 (SiLU, residual, embedding), from its definition.
fn reference_velocity(arch: &Arch, p: &[f32], x: &[f32], c: &[f32], t: f32) -> Vec<f64> {
    let (d, f, ch, l) = (2usize, 7usize, 8usize, 2usize);
    let mut at = 0;
    let mut take = |len: usize| {
        let s: Vec<f64> = p[at..at + len].iter().map(|&v| f64::from(v)).collect();
        at += len;
        s
    };
    let (w_in, b_in, w_t, b_t) = (take(ch * f), take(ch), take(ch * 4), take(ch));
    let (w_b, b_b, w_o, b_o) = (take(l * ch * ch), take(l * ch), take(d * ch), take(d));
    let input: Vec<f64> = [x[0].sin(), x[1].sin(), x[0].cos(), x[1].cos()]
        .iter()
        .map(|&v| f64::from(v))
        .chain(c.iter().map(|&v| f64::from(v)))
        .collect();
    let mut freqs = [0.0f32; 4];
    armflow_core::time::frequencies(4, 10_000.0, &mut freqs);
    let mut emb = [0.0f32; 4];
    armflow_core::time::embed(t, 10_000.0, &freqs, &mut emb);
    let _ = arch;
    let lin = |w: &[f64], b: &[f64], v: &[f64], o: usize| -> Vec<f64> {
        (0..o)
            .map(|i| b[i] + (0..v.len()).map(|j| w[i * v.len() + j] * v[j]).sum::<f64>())
            .collect()
    };
    let e: Vec<f64> = emb.iter().map(|&v| f64::from(v)).collect();
    let mut h: Vec<f64> = lin(&w_in, &b_in, &input, ch)
        .iter()
        .zip(lin(&w_t, &b_t, &e, ch))
        .map(|(a, b)| a + b)
        .collect();
    for k in 0..l {
        let z = lin(&w_b[k * ch * ch..], &b_b[k * ch..], &h, ch);
        for (hv, zv) in h.iter_mut().zip(z) {
            *hv += zv / (1.0 + (-zv).exp());
        }
    }
    lin(&w_o, &b_o, &h, d)
}

#[test]
fn bad_tables_are_typed_decode_errors() {
    let arch = mixture_arch();
    let table = arch.param_count() - 15;
    let with = |edit: &dyn Fn(&mut Vec<f32>)| {
        let mut p = mixture_params();
        edit(&mut p);
        p
    };
    let code_of = |p: Vec<f32>| format::encode(&arch, &p).unwrap_err();
    // Weights that do not sum to 1.
    let e = code_of(with(&|p| p[table] = 0.4));
    assert!(matches!(e, ArchError::BadComponents { .. }), "{e}");
    assert!(e.to_string().contains("sum to 1"), "{e}");
    // A negative weight (the sum still 1).
    let e = code_of(with(&|p| {
        p[table] = 0.8;
        p[table + 1] = -0.1;
    }));
    assert!(
        matches!(e, ArchError::BadComponents { index: 1, .. }),
        "{e}"
    );
    // A non-finite centre, a zero scale, a centre out of range.
    let e = code_of(with(&|p| p[table + 4] = f32::NAN));
    assert_eq!(
        e,
        ArchError::NonFinite {
            tensor: "components.mean",
            index: 1
        }
    );
    let e = code_of(with(&|p| p[table + 12] = 0.0));
    assert!(
        matches!(e, ArchError::BadComponents { index: 1, .. }),
        "{e}"
    );
    let e = code_of(with(&|p| p[table + 3] = 4.0));
    assert!(e.to_string().contains("outside"), "{e}");
    // More components than conditioning inputs.
    let wide = Arch {
        components: 4,
        ..arch
    };
    assert!(matches!(
        wide.validate(),
        Err(ArchError::Unsupported { .. })
    ));

    // The same checks on decode, reached behind a resealed CRC: write a file with a bad sum by
    // hand-editing the last weight bytes of a good one.
    let good = format::encode(&arch, &mixture_params()).unwrap();
    let mut bad = good.clone();
    // From the end: CRC, scales (varint 6 + 24 bytes), centres (the same), weights (3 + 12).
    let at = bad.len() - 4 - 25 - 25 - 13;
    assert_eq!(bad[at], 3, "the weights tensor's length varint");
    bad[at + 1..at + 5].copy_from_slice(&0.9f32.to_le_bytes());
    assert!(matches!(
        decode_mix(&reseal(bad)),
        Err(DecodeError::BadComponents { .. })
    ));
    // K = 0 in the extension, and a duplicate extension.
    let h = format::read_header(&good).unwrap();
    let ext = find(&good, &[1, 1, 1, 3]).expect("count 1, tag 1, length 1, K 3");
    let mut zero = good.clone();
    zero[ext + 3] = 0;
    assert!(matches!(
        format::read_header(&reseal(zero)),
        Err(DecodeError::BadComponents { .. })
    ));
    let mut twice = good.clone();
    twice[ext] = 2;
    twice.splice(ext + 4..ext + 4, [1, 1, 3]);
    assert!(matches!(
        format::read_header(&reseal(twice)),
        Err(DecodeError::Unsupported {
            field: "extension tag",
            value: 1
        })
    ));
    assert!(h.tensors_at > ext);
    // Every truncation and every bit flip of a mixture file is refused.
    for cut in 0..good.len() {
        assert!(decode_mix(&good[..cut]).is_err());
    }
    for i in 0..good.len() * 8 {
        let mut b = good.clone();
        b[i / 8] ^= 1 << (i % 8);
        assert!(decode_mix(&b).is_err(), "bit {i}");
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}
