//! `armflow quantize`: an `f32` weight file into a quantised one (format version 2); and the
//! description `armflow info` prints of a quantised file.

use crate::cli::QuantizeArgs;
use crate::error::input;
use crate::quantize::{Options, Report, quantize};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::quant::{self, QTensor};
use std::io::Write;

/// Quantises `args.weights` and writes the file atomically; returns the report.
pub fn run_quantize(args: &QuantizeArgs) -> Result<Report> {
    let w = LoadedWeights::load(args.weights.as_deref())?;
    let opts = Options {
        act_bits: args.act_bits,
        fold: !args.no_fold,
        calibration: args.calibration,
        seed: args.seed,
        headroom: args.headroom,
    };
    let (params, report) = quantize(&w, &opts)?;
    let bytes = quant::encode(&params)?;
    crate::io::write_atomic(&args.out, &bytes)?;
    Ok(report)
}

/// Runs `armflow quantize`.
pub fn run(args: &QuantizeArgs) -> Result<()> {
    let r = run_quantize(args)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    println!(
        "wrote {} ({} bytes, from {} bytes of f32)",
        args.out.display(),
        r.bytes,
        r.f32_bytes
    );
    println!(
        "int8 weights, {}-bit activations, first block {}; {} MACs per evaluation (f32: {})",
        r.act_bits,
        if r.folded {
            "folded into the input layer"
        } else {
            "kept"
        },
        r.macs_per_eval,
        r.f32_macs_per_eval
    );
    println!(
        "calibration: {} evaluations; velocity error RMS {:.3e} (velocity RMS {:.3e}), max {:.3e}",
        r.calibration_evals, r.velocity_rms_error, r.velocity_rms, r.velocity_max_error
    );
    Ok(())
}

/// Writes `armflow info`'s description of a quantised file: the header as for an `f32` file,
/// then the quantisation and every scale.
pub fn info_to(bytes: &[u8], name: &str, json: bool, out: &mut dyn Write) -> Result<()> {
    let l = quant::validate(bytes).map_err(|e| input(format!("{name}: {e}")))?;
    let q = l.quant;
    let a = q.arch;
    let f32s = |t: QTensor| -> Vec<f32> {
        (0..l.lens[t.index()])
            .map(|i| l.f32_at(bytes, t, i))
            .collect()
    };
    let c = a.channels as usize;
    let act = f32s(QTensor::ActScale);
    let hidden = f32s(QTensor::HiddenWeightScale);
    let input_w = f32s(QTensor::InputWeightScale);
    let out_w = f32s(QTensor::OutWeightScale);
    let components: Vec<(f32, Vec<f32>, Vec<f32>)> = {
        let (w, m, s) = (
            f32s(QTensor::ComponentWeights),
            f32s(QTensor::ComponentMeans),
            f32s(QTensor::ComponentScales),
        );
        let d = a.joints as usize;
        (0..w.len())
            .map(|k| {
                (
                    w[k],
                    m[k * d..(k + 1) * d].to_vec(),
                    s[k * d..(k + 1) * d].to_vec(),
                )
            })
            .collect()
    };
    let weight_bytes = [
        QTensor::InputWeight,
        QTensor::HiddenWeight,
        QTensor::OutWeight,
    ]
    .iter()
    .map(|t| l.lens[t.index()])
    .sum::<usize>();
    // Every file that validates runs ("supported": it decodes into this build's model).
    let supported = crate::model::decode(bytes).is_ok();
    if json {
        let j = serde_json::json!({
            "file": name,
            "file_bytes": l.header.file_len,
            "format_version": l.header.version,
            "crc32": format!("{:#010x}", l.header.crc),
            "checksum": "verified",
            "quantized": true,
            "weight_bits": quant::format::WEIGHT_BITS,
            "act_bits": q.act_bits,
            "folded": q.folded,
            "joints": a.joints,
            "components": components.iter().map(|r| serde_json::json!({
                "weight": r.0, "mean": r.1, "scale": r.2,
            })).collect::<Vec<_>>(),
            "channels": a.channels,
            "blocks": a.blocks,
            "hidden_layers": q.hidden(),
            "time_points": q.points(),
            "int8_weights": weight_bytes,
            "macs_per_eval": q.macs_per_eval(),
            "solver": a.solver.name(),
            "steps": a.steps,
            "nfe": a.solver.nfe(a.steps),
            "input_scale": f32s(QTensor::InputScale),
            "act_scale": act,
            "input_weight_scale": input_w,
            "hidden_weight_scale": hidden,
            "output_weight_scale": out_w,
            "supported": supported,
        });
        writeln!(out, "{j}")?;
        return Ok(());
    }
    let range = |v: &[f32]| {
        let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = v.iter().copied().fold(0.0f32, f32::max);
        format!("{lo:.3e} .. {hi:.3e}")
    };
    writeln!(
        out,
        "file            {} ({} bytes)",
        name, l.header.file_len
    )?;
    writeln!(
        out,
        "format          version {} (quantised), CRC-32 {:#010x} verified",
        l.header.version, l.header.crc
    )?;
    writeln!(
        out,
        "quantisation    int8 weights ({weight_bytes} bytes), {}-bit activations, int32 accumulators",
        q.act_bits
    )?;
    writeln!(
        out,
        "network         {} joints, periodic features, {} channels, {} hidden layers ({} blocks{}), relu",
        a.joints,
        c,
        q.hidden(),
        a.blocks,
        if q.folded {
            ", the first folded into the input layer"
        } else {
            ""
        }
    )?;
    writeln!(
        out,
        "components      {} (one column each in the input layer)",
        a.components
    )?;
    for (k, (w, m, s)) in components.iter().enumerate() {
        let f = |v: &[f32]| {
            let parts: Vec<String> = v.iter().map(|x| format!("{x:+.3}")).collect();
            parts.join(" ")
        };
        writeln!(
            out,
            "  {k:>3}  weight {w:.4}  mean [{}]  scale [{}]",
            f(m),
            f(s)
        )?;
    }
    writeln!(
        out,
        "time            baked table of {} time points",
        q.points()
    )?;
    writeln!(out, "input scale     {:?}", f32s(QTensor::InputScale))?;
    let acts: Vec<String> = act.iter().map(|s| format!("{s:.4e}")).collect();
    writeln!(
        out,
        "activation scale {} (input layer, then each hidden layer)",
        acts.join(", ")
    )?;
    writeln!(
        out,
        "weight scales   input {} per accumulator unit (C = {c})",
        range(&input_w)
    )?;
    for (i, layer) in hidden.chunks(c.max(1)).enumerate() {
        writeln!(out, "                hidden {i} {} (C = {c})", range(layer))?;
    }
    let outs: Vec<String> = out_w.iter().map(|s| format!("{s:.4e}")).collect();
    writeln!(out, "                output {}", outs.join(", "))?;
    writeln!(out, "MACs per eval   {}", q.macs_per_eval())?;
    writeln!(
        out,
        "default solver  {}, {} steps, {} network evaluations per sample",
        a.solver.name(),
        a.steps,
        a.solver.nfe(a.steps)
    )?;
    writeln!(
        out,
        "shape           (D={}, F={}, C={c}, H={}, K={}), {}",
        a.joints,
        q.features(),
        q.hidden(),
        a.components,
        if supported {
            "supported"
        } else {
            "does not decode"
        }
    )?;
    Ok(())
}
