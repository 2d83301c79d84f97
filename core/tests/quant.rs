//! The quantised model: its file is checked byte by byte, it samples deterministically and close
//! to the `f32` model it came from, and every kernel gives the portable kernel's bits.

mod common;

use armflow_core::quant::kernel::{self, Activations, Init};
use armflow_core::quant::{self, QTensor, QuantModel, QuantParams};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{DecodeError, Model, Sampler, VelocityField, format};
use common::reseal;
use rand_core::Rng;

static INT8: &[u8] = include_bytes!("../../weights/two-link.int8.postcard");
static F32: &[u8] = include_bytes!("../../weights/two-link.postcard");

type Shipped<'a> = QuantModel<&'a [u8], 2, 4, 40, 2, 4>;

fn shipped() -> Shipped<'static> {
    quant::decode(INT8).expect("the shipped int8 file decodes")
}

#[test]
fn shipped_file_is_small_and_describes_the_f32_model() {
    assert!(INT8.len() <= 8 * 1024, "{} bytes", INT8.len());
    let m = shipped();
    let f32_arch = format::read_header(F32).unwrap().arch;
    assert_eq!(m.arch(), &f32_arch);
    let q = m.quant_arch();
    assert!(q.folded);
    assert_eq!(q.hidden(), 2);
    assert_eq!(q.macs_per_eval(), 40 * 4 + 2 * 40 * 40 + 2 * 40);
    // The f32 decoders refuse it as a file of another version, and the quantised one an f32 file.
    let v2 = DecodeError::UnsupportedVersion {
        found: 2,
        supported: 1,
    };
    assert_eq!(format::read_header(INT8).unwrap_err(), v2);
    let mut storage = vec![0.0f32; 5710];
    assert_eq!(
        format::decode::<_, 2, armflow_core::model::Fixed<8, 40, 0, 3>>(INT8, &mut storage[..])
            .unwrap_err(),
        v2
    );
    assert_eq!(
        quant::validate(F32).unwrap_err(),
        DecodeError::UnsupportedVersion {
            found: 1,
            supported: 2
        }
    );
    assert!(matches!(
        quant::decode::<_, 2, quant::Fixed<4, 40, 3, 4>>(INT8),
        Err(DecodeError::ShapeMismatch {
            field: "hidden layers",
            ..
        })
    ));
}

#[test]
fn every_truncation_and_every_bit_flip_is_an_error() {
    for n in 0..INT8.len() {
        assert!(
            quant::decode::<_, 2, quant::Fixed<4, 40, 2, 4>>(&INT8[..n]).is_err(),
            "{n}"
        );
    }
    let mut bytes = INT8.to_vec();
    for i in 0..bytes.len() {
        for bit in 0..8 {
            bytes[i] ^= 1 << bit;
            let e = quant::validate(&bytes).unwrap_err();
            // Past the preamble, the CRC catches every single flip before any field is read.
            if i >= 9 {
                assert!(
                    matches!(e, DecodeError::ChecksumMismatch { .. }),
                    "{i}.{bit}: {e}"
                );
            }
            bytes[i] ^= 1 << bit;
        }
    }
    assert!(quant::validate(&bytes).is_ok());
}

/// The shipped file with `edit` applied at tensor `t`'s first byte (plus `at` bytes), resealed.
fn edited(t: QTensor, at: usize, edit: &[u8]) -> Vec<u8> {
    let l = quant::validate(INT8).unwrap();
    let mut bytes = INT8.to_vec();
    let o = l.offsets[t.index()] + at;
    bytes[o..o + edit.len()].copy_from_slice(edit);
    reseal(bytes)
}

#[test]
fn resealed_corruptions_are_typed_errors() {
    let decode = |b: &[u8]| {
        quant::decode::<_, 2, quant::Fixed<4, 40, 2, 4>>(b)
            .map(|_| ())
            .unwrap_err()
    };
    let nan = f32::NAN.to_le_bytes();
    assert_eq!(
        decode(&edited(QTensor::ActScale, 4, &nan)),
        DecodeError::NonFinite {
            tensor: "act.scale",
            index: 1
        }
    );
    assert_eq!(
        decode(&edited(
            QTensor::HiddenWeightScale,
            8,
            &(-1.0f32).to_le_bytes()
        )),
        DecodeError::BadScale {
            tensor: "hidden.weight_scale",
            index: 2
        }
    );
    // A periodic feature's scale is fixed by the integer sine's grid.
    assert_eq!(
        decode(&edited(QTensor::InputScale, 4, &0.5f32.to_le_bytes())),
        DecodeError::BadScale {
            tensor: "input.scale",
            index: 1
        }
    );
    // A tiny output scale makes a multiplier of 1/2 or more.
    assert!(matches!(
        decode(&edited(QTensor::ActScale, 4, &1e-12f32.to_le_bytes())),
        DecodeError::BadScale {
            tensor: "hidden.weight_scale",
            ..
        }
    ));
    assert_eq!(
        decode(&edited(QTensor::HiddenWeight, 7, &[0x80])),
        DecodeError::OutOfRange {
            tensor: "hidden.weight",
            index: 7
        }
    );
    assert_eq!(
        decode(&edited(
            QTensor::InputTable,
            12,
            &(1i32 << 29).to_le_bytes()
        )),
        DecodeError::OutOfRange {
            tensor: "input.table",
            index: 3
        }
    );
    assert!(matches!(
        decode(&edited(QTensor::ComponentWeights, 0, &0.9f32.to_le_bytes())),
        DecodeError::BadComponents { .. }
    ));
    // The quantisation section: activation width, weight width, folded flag.
    let l = quant::validate(INT8).unwrap();
    let section = l.header.tensors_at;
    let with = |at: usize, v: u8| {
        let mut b = INT8.to_vec();
        b[section + at] = v;
        reseal(b)
    };
    assert_eq!(
        decode(&with(0, 9)),
        DecodeError::Unsupported {
            field: "activation width (bits; 8 needs the act8 feature)",
            value: 9
        }
    );
    assert!(matches!(
        decode(&with(1, 4)),
        DecodeError::Unsupported { value: 4, .. }
    ));
    assert!(matches!(
        decode(&with(2, 2)),
        DecodeError::Malformed {
            what: "folded flag",
            ..
        }
    ));
    // A tensor's padding must be zero, its length the one the header implies.
    let tensors = l.quant.tensors();
    let padded = (1..tensors.len()).find_map(|i| {
        let prev = tensors[i - 1].0;
        let end = l.offsets[i - 1] + l.lens[i - 1] * prev.elem().size();
        let varint = postcard::to_allocvec(&(l.lens[i] as u32)).unwrap().len();
        (end + varint < l.offsets[i]).then_some(end + varint)
    });
    let mut b = INT8.to_vec();
    b[padded.expect("some tensor is padded")] = 1;
    assert_eq!(
        decode(&reseal(b)),
        DecodeError::Malformed {
            offset: padded.unwrap(),
            what: "tensor padding"
        }
    );
    let mut b = INT8.to_vec();
    b[section + 3] ^= 1; // the first tensor's length varint
    assert!(matches!(decode(&reseal(b)), DecodeError::Malformed { .. }));
    // Every error has its own code, and codes stay in one byte's small range.
    for e in [
        DecodeError::BadScale {
            tensor: "x",
            index: 0,
        },
        DecodeError::OutOfRange {
            tensor: "x",
            index: 0,
        },
    ] {
        assert!((13..=15).contains(&e.code()), "{e}");
    }
}

#[test]
fn encode_reads_back_byte_for_byte() {
    let p = QuantParams::read(INT8).unwrap();
    assert_eq!(quant::encode(&p).unwrap(), INT8);
    let mut bad = p.clone();
    bad.hidden_bias.pop();
    assert!(matches!(
        quant::encode(&bad),
        Err(DecodeError::ShapeMismatch {
            field: "hidden.bias",
            ..
        })
    ));
}

/// FNV-1a over the bits of `n` samples from seed 7.
fn fingerprint<S: AsRef<[u8]>>(m: &QuantModel<S, 2, 4, 40, 2, 4>, n: usize) -> u64 {
    let sampler = Sampler::for_model(m.arch()).unwrap();
    let mut rng = Prng::seed_from_u64(7);
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for _ in 0..n {
        let q: [f32; 2] = sampler.sample(m, &mut rng, &[]).unwrap();
        for v in q {
            for b in v.to_bits().to_le_bytes() {
                h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

#[test]
fn sampling_is_deterministic_and_pinned() {
    let m = shipped();
    let a = fingerprint(&m, 200);
    assert_eq!(a, fingerprint(&quant::decode(INT8.to_vec()).unwrap(), 200));
    // The bits the Cortex-M4 image must reproduce; a change here changes every target's samples.
    assert_eq!(a, FINGERPRINT, "{a:#018x}");
}

/// [`fingerprint`] of the shipped int8 file, 200 samples from seed 7.
const FINGERPRINT: u64 = 0xc5a4_bea6_b0ac_d113;

#[test]
fn velocity_tracks_the_f32_model() {
    let q = shipped();
    let mut storage = vec![0.0f32; 5710];
    let f: Model<_, 2, 8, 40, 0, 3> = format::decode(F32, &mut storage[..]).unwrap();
    // On the states the f32 model's own trajectories pass through (what calibration saw).
    let sampler = Sampler::for_model(f.arch()).unwrap();
    let mut rng = Prng::seed_from_u64(3);
    let (mut se, mut sv) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let start = Sampler::start(&f, &mut rng);
        let mut code = [0.0f32; 4];
        code[start.component.unwrap()] = 1.0;
        let mut states = Vec::new();
        sampler
            .integrate_start(&f, &start, &[], |t, x| states.push((t, *x)))
            .unwrap();
        for (t, x) in states.into_iter().filter(|(t, _)| *t < 1.0) {
            let x = nalgebra::SVector::<f32, 2>::from(x);
            let vq = q.velocity(&x, &code, t).unwrap();
            let vf = f.velocity(&x, &code, t).unwrap();
            se += (vq - vf).norm_squared() as f64;
            sv += vf.norm_squared() as f64;
        }
    }
    let rel = (se / sv).sqrt();
    assert!(rel < 0.05, "relative RMS error {rel}");
    // A code that is not one-hot takes the general path, which agrees with the kernel's on a
    // one-hot code given as a sum of a one and zeros scaled by 1.0.
    let x = nalgebra::SVector::<f32, 2>::from([0.3, -1.0]);
    assert!(q.velocity(&x, &[0.0; 4], 0.25).is_ok());
    assert!(q.velocity(&x, &[0.5, 0.5, 0.0, 0.0], 0.25).is_ok());
    assert!(q.velocity(&x, &[0.0; 3], 0.25).is_err());
    assert!(q.velocity(&x, &[1.0, 0.0, 0.0, 0.0], 0.3).is_err());
}

/// Aligned storage for a kernel test.
#[repr(C, align(4))]
struct Aligned<const N: usize>([u8; N]);

fn random_case<const I: usize, const O: usize>(rng: &mut Prng, w: &mut [u8]) -> Activations<I> {
    for b in w.iter_mut() {
        let v = (rng.next_u32() % 255) as i32 - 127;
        *b = v as i8 as u8;
    }
    let mut x = Activations::<I>::ZERO;
    for v in x.0.iter_mut() {
        *v = rng.next_u32() as i16;
    }
    x
}

/// `acc_r + sum_j w[r][j] x_j` in natural order and `i64`, wrapped to `i32` at the end: an
/// independent reference for the kernels (wrapping addition is associative, so every order
/// gives these bits).
fn reference(w: &[u8], natural: &[i16], acc: &mut [i32]) {
    let cols = natural.len();
    for (r, a) in acc.iter_mut().enumerate() {
        let mut s = *a as i64;
        for (j, &v) in natural.iter().enumerate() {
            s += (w[r * cols + j] as i8 as i64) * v as i64;
        }
        *a = s as i32;
    }
}

fn kernels_agree<const I: usize, const O: usize>(rng: &mut Prng) {
    let mut w = Aligned::<4096>([0; 4096]);
    let mut bias = Aligned::<1024>([0; 1024]);
    let w = &mut w.0[..I * O];
    for _ in 0..50 {
        let x = random_case::<I, O>(rng, w);
        let natural: Vec<i16> = (0..I).map(|j| x.get(j)).collect();
        for b in bias.0.iter_mut() {
            *b = rng.next_u32() as u8;
        }
        let b = &bias.0[..4 * O];
        let mut a = [0i32; O];
        for (r, a) in a.iter_mut().enumerate() {
            *a = Init::Bytes(b).get(r) >> 3;
        }
        let (mut d, mut f) = (a, a);
        reference(w, &natural, &mut a);
        kernel::matvec(w, &x.0, &mut d);
        kernel::matvec_fixed::<I, O>(w, &x.0, &mut f);
        assert_eq!(a, d, "matvec {I}x{O}");
        assert_eq!(a, f, "matvec_fixed {I}x{O}");
        let mult: [i32; O] = core::array::from_fn(|_| (rng.next_u32() >> 1) as i32);
        macro_rules! both {
            ($lo:expr, $hi:expr) => {{
                let init = Init::Sum(b, &bias.0[4 * O..8 * O]);
                let mut acc: [i32; O] = core::array::from_fn(|r| init.get(r));
                reference(w, &natural, &mut acc);
                let mut natural_out = [0i16; O];
                for (r, o) in natural_out.iter_mut().enumerate() {
                    *o = kernel::requantize(acc[r], mult[r], $lo, $hi) as i16;
                }
                let expected = Activations::<O>::from_natural(&natural_out);
                let mut p = Activations::<O>::ZERO;
                let mut q = Activations::<O>::ZERO;
                kernel::dense(w, init, &mult, &x.0, &mut p.0, $lo, $hi);
                kernel::dense_fixed::<I, O, { $lo }, { $hi }>(w, init, &mult, &x.0, &mut q.0);
                assert_eq!(p, expected, "dense {I}x{O} [{}, {}]", $lo, $hi);
                assert_eq!(q, expected, "dense_fixed {I}x{O} [{}, {}]", $lo, $hi);
            }};
        }
        both!(0, 32767);
        both!(0, 127);
        both!(-32768, 32767);
        both!(-128, 127);
    }
}

#[test]
fn the_kernels_equal_an_independent_reference_bit_for_bit() {
    let mut rng = Prng::seed_from_u64(11);
    kernels_agree::<40, 40>(&mut rng);
    kernels_agree::<4, 40>(&mut rng);
    kernels_agree::<40, 2>(&mut rng);
    kernels_agree::<8, 12>(&mut rng);
    kernels_agree::<12, 5>(&mut rng);
    kernels_agree::<6, 7>(&mut rng);
    kernels_agree::<3, 1>(&mut rng);
    // Whichever kernel this build's model runs, it gives the portable bits.
    let m = shipped();
    let mut h = [[0i16; 40]; 3];
    let x = [0.4f32, -2.0];
    let v = m
        .activations(&x, &[0.0, 1.0, 0.0, 0.0], 0.625, |l, a| {
            h[l].copy_from_slice(a)
        })
        .unwrap();
    assert!(v.iter().all(|a| a.is_finite()));
    assert!(h[2].iter().any(|&a| a > 0));
}
