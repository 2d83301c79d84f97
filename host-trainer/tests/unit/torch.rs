//! Tests of `armflow_trainer::torch`.

use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{Features, Solver, TimeConditioning, VelocityField, format};
use armflow_trainer::error::exit_code;
use armflow_trainer::torch::{SEED_TIME_SCALE, f16_to_f32, import, import_to_weights};
use safetensors::Dtype;
use safetensors::tensor::TensorView;

const C: usize = 32;
const DT: usize = 16;
const L: usize = 5;

/// A seed-shaped model's tensors, random, with `rename` and `reshape` applied for the
/// failure cases.
fn tensors(layer: &str) -> Vec<(String, Vec<usize>, Vec<f32>)> {
    let mut rng = Prng::seed_from_u64(42);
    let mut r = |n: usize, fan_in: usize| -> Vec<f32> {
        let b = 1.0 / (fan_in as f32).sqrt();
        (0..n).map(|_| uniform(&mut rng, -b, b)).collect()
    };
    let mut v = vec![
        ("in_proj.weight".into(), vec![C, 2], r(C * 2, 2)),
        ("in_proj.bias".into(), vec![C], r(C, 2)),
        ("t_proj.weight".into(), vec![C, DT], r(C * DT, DT)),
        ("t_proj.bias".into(), vec![C], r(C, DT)),
        ("out_proj.weight".into(), vec![2, C], r(2 * C, C)),
        ("out_proj.bias".into(), vec![2], r(2, C)),
    ];
    for i in 0..L {
        v.push((
            format!("blocks.{i}.{layer}.weight"),
            vec![C, C],
            r(C * C, C),
        ));
        v.push((format!("blocks.{i}.{layer}.bias"), vec![C], r(C, C)));
    }
    v
}

fn file(ts: &[(String, Vec<usize>, Vec<f32>)]) -> Vec<u8> {
    let bytes: Vec<(String, Vec<usize>, Vec<u8>)> = ts
        .iter()
        .map(|(k, s, d)| {
            (
                k.clone(),
                s.clone(),
                d.iter().flat_map(|v| v.to_le_bytes()).collect(),
            )
        })
        .collect();
    let views: Vec<(String, TensorView<'_>)> = bytes
        .iter()
        .map(|(k, s, d)| {
            (
                k.clone(),
                TensorView::new(Dtype::F32, s.clone(), d).unwrap(),
            )
        })
        .collect();
    safetensors::serialize(views, None).unwrap()
}

fn get<'a>(ts: &'a [(String, Vec<usize>, Vec<f32>)], key: &str) -> &'a [f32] {
    &ts.iter().find(|t| t.0 == key).unwrap().2
}

/// `W x + b` in f64 for a row-major `[out, in]` weight.
fn linear(w: &[f32], b: &[f32], x: &[f64]) -> Vec<f64> {
    b.iter()
        .enumerate()
        .map(|(o, &bo)| {
            let row = &w[o * x.len()..(o + 1) * x.len()];
            bo as f64 + row.iter().zip(x).map(|(&a, &b)| a as f64 * b).sum::<f64>()
        })
        .collect()
}

/// The seed's forward pass in f64, with the time embedding computed in f32 as `PyTorch` does.
fn reference(ts: &[(String, Vec<usize>, Vec<f32>)], layer: &str, x: [f32; 2], t: f32) -> Vec<f64> {
    let mut freqs = [0.0f32; DT];
    armflow_core::time::frequencies(DT, SEED_TIME_SCALE, &mut freqs);
    let mut emb = [0.0f32; DT];
    armflow_core::time::embed(t, SEED_TIME_SCALE, &freqs, &mut emb);
    let emb: Vec<f64> = emb.iter().map(|&v| v as f64).collect();
    let xin: Vec<f64> = x.iter().map(|&v| v as f64).collect();
    let a = linear(get(ts, "in_proj.weight"), get(ts, "in_proj.bias"), &xin);
    let b = linear(get(ts, "t_proj.weight"), get(ts, "t_proj.bias"), &emb);
    let mut h: Vec<f64> = a.iter().zip(&b).map(|(p, q)| p + q).collect();
    for i in 0..L {
        let w = get(ts, &format!("blocks.{i}.{layer}.weight"));
        let bb = get(ts, &format!("blocks.{i}.{layer}.bias"));
        h = linear(w, bb, &h).into_iter().map(|v| v.max(0.0)).collect();
    }
    linear(get(ts, "out_proj.weight"), get(ts, "out_proj.bias"), &h)
}

#[test]
fn imported_model_matches_the_seed_forward() {
    for layer in ["linear", "0"] {
        let ts = tensors(layer);
        let (arch, bytes) = import_to_weights(&file(&ts), "seed.safetensors").unwrap();
        assert_eq!(arch.features, Features::Raw);
        assert_eq!(arch.solver, Solver::LinspaceEuler);
        assert_eq!(arch.steps, 100);
        assert_eq!(
            arch.time,
            TimeConditioning::Embedding {
                dim: DT as u32,
                scale: 10_000.0
            }
        );
        let model = format::decode::<_, 2, armflow_core::model::Fixed<2, C, DT, L>>(
            &bytes,
            vec![0.0; arch.param_count()],
        )
        .unwrap();
        let mut rng = Prng::seed_from_u64(9);
        for k in 0..50 {
            let x = [uniform(&mut rng, -3.0, 3.0), uniform(&mut rng, -3.0, 3.0)];
            let t = k as f32 / 49.0;
            let v = model.velocity(&x.into(), &[], t).unwrap();
            let r = reference(&ts, layer, x, t);
            let err = ((v[0] as f64 - r[0]).powi(2) + (v[1] as f64 - r[1]).powi(2)).sqrt();
            let norm = (r[0] * r[0] + r[1] * r[1]).sqrt().max(1e-6);
            assert!(err / norm < 1e-5, "x {x:?} t {t}: {v:?} vs {r:?}");
        }
    }
}

#[test]
fn other_dtypes_convert() {
    assert_eq!(f16_to_f32(0x3c00), 1.0);
    assert_eq!(f16_to_f32(0xc000), -2.0);
    assert_eq!(f16_to_f32(0x0001), 2f32.powi(-24));
    assert_eq!(f16_to_f32(0x7bff), 65504.0);
    assert!(f16_to_f32(0x7c00).is_infinite());
}

fn import_err(ts: &[(String, Vec<usize>, Vec<f32>)]) -> String {
    let e = import(&file(ts), "seed.safetensors").unwrap_err();
    assert_eq!(exit_code(&e), 2);
    e.to_string()
}

#[test]
fn wrong_keys_and_shapes_are_named() {
    let mut ts = tensors("linear");
    ts.retain(|t| t.0 != "t_proj.bias");
    assert_eq!(
        import_err(&ts),
        "seed.safetensors: missing tensor `t_proj.bias` ([channels])"
    );
    let mut ts = tensors("linear");
    let i = ts
        .iter()
        .position(|t| t.0 == "blocks.3.linear.weight")
        .unwrap();
    ts[i] = (
        "blocks.3.linear.weight".into(),
        vec![C, C + 1],
        vec![0.0; C * (C + 1)],
    );
    assert_eq!(
        import_err(&ts),
        "seed.safetensors: tensor `blocks.3.linear.weight` has shape [32, 33], expected [32, 32] ([channels, channels])"
    );
    let mut ts = tensors("linear");
    let i = ts.iter().position(|t| t.0 == "out_proj.weight").unwrap();
    ts[i] = ("out_proj.weight".into(), vec![3, C], vec![0.0; 3 * C]);
    assert!(import_err(&ts).contains("`out_proj.weight` has shape [3, 32], expected [2, 32]"));
    let mut ts = tensors("linear");
    ts.push(("head.weight".into(), vec![2], vec![0.0; 2]));
    assert!(import_err(&ts).starts_with("seed.safetensors: unexpected tensor `head.weight`"));
    let mut ts = tensors("linear");
    ts.push(("blocks.1.extra.weight".into(), vec![C, C], vec![0.0; C * C]));
    assert!(import_err(&ts).contains("block 1 must hold exactly one linear map"));
    let mut ts = tensors("linear");
    ts.retain(|t| !t.0.starts_with("blocks.2."));
    assert!(import_err(&ts).contains("missing tensors `blocks.2.*`"));
    let e = import(b"garbage", "x.safetensors").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("x.safetensors: not a safetensors file")
    );
}
