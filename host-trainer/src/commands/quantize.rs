//! `armflow quantize`: an `f32` weight file into a quantised one (format version 2); and the
//! description `armflow info` prints of a quantised file.

use crate::cli::QuantizeArgs;
use crate::commands::info::{Table, supported_word, write_cost_lines};
use crate::error::input;
use crate::quantize::{Options, Report, calibration_goals, quantize};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::quant::{self, Layout, QTensor};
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
    let goals = match (&args.scene, w.arch().goal) {
        (Some(path), Some(_)) => {
            let scene = crate::scene::LoadedScene::load(Some(path))?;
            calibration_goals(&scene, w.arch(), opts.calibration, opts.seed)?
        }
        (None, Some(_)) => {
            return Err(input(format!(
                "{}: a goal-conditioned model is calibrated on goals: give --scene",
                w.name
            )));
        }
        (Some(_), None) => {
            return Err(input(format!(
                "{}: --scene is for goal-conditioned models (this one takes no goal)",
                w.name
            )));
        }
        (None, None) => Vec::new(),
    };
    let (params, report) = quantize(&w, &opts, &goals)?;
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
    let d = Description::read(bytes, name)?;
    if json {
        writeln!(out, "{}", d.json())?;
        return Ok(());
    }
    d.write_network_lines(out)?;
    d.write_scale_lines(out)
}

/// What `armflow info` says of a quantised file: its checked layout and the `f32` tensors
/// (scales and component table) read out of it.
struct Description<'a> {
    name: &'a str,
    l: Layout,
    input_scale: Vec<f32>,
    act: Vec<f32>,
    input_w: Vec<f32>,
    hidden: Vec<f32>,
    out_w: Vec<f32>,
    components: Table,
    /// Bytes of int8 weights, all layers together.
    weight_bytes: usize,
    /// Whether the file decodes into this build's model.
    supported: bool,
}

impl<'a> Description<'a> {
    /// Checks `bytes` and reads what the description shows; `name` prefixes any error.
    fn read(bytes: &[u8], name: &'a str) -> Result<Self> {
        let l = quant::validate(bytes).map_err(|e| input(format!("{name}: {e}")))?;
        let f32s = |t: QTensor| -> Vec<f32> {
            (0..l.lens[t.index()])
                .map(|i| l.f32_at(bytes, t, i))
                .collect()
        };
        let d = l.quant.arch.joints as usize;
        let (w, m, s) = (
            f32s(QTensor::ComponentWeights),
            f32s(QTensor::ComponentMeans),
            f32s(QTensor::ComponentScales),
        );
        let components = Table {
            rows: (0..w.len())
                .map(|k| {
                    (
                        w[k],
                        m[k * d..(k + 1) * d].to_vec(),
                        s[k * d..(k + 1) * d].to_vec(),
                    )
                })
                .collect(),
        };
        let weight_bytes = [
            QTensor::InputWeight,
            QTensor::HiddenWeight,
            QTensor::OutWeight,
        ]
        .iter()
        .map(|t| l.lens[t.index()])
        .sum::<usize>();
        Ok(Self {
            name,
            l,
            input_scale: f32s(QTensor::InputScale),
            act: f32s(QTensor::ActScale),
            input_w: f32s(QTensor::InputWeightScale),
            hidden: f32s(QTensor::HiddenWeightScale),
            out_w: f32s(QTensor::OutWeightScale),
            components,
            weight_bytes,
            // Every file that validates runs ("supported": it decodes into this build's model).
            supported: crate::model::decode(bytes).is_ok(),
        })
    }

    /// The description as one JSON object (`--json`).
    fn json(&self) -> serde_json::Value {
        let (h, q) = (&self.l.header, &self.l.quant);
        let a = &q.arch;
        let fields = serde_json::json!({
            "quantized": true,
            "weight_bits": quant::format::WEIGHT_BITS,
            "act_bits": q.act_bits,
            "folded": q.folded,
            "joints": a.joints,
            "components": self.components.json(),
            "channels": a.channels,
            "blocks": a.blocks,
            "hidden_layers": q.hidden(),
            "time_points": q.points(),
            "int8_weights": self.weight_bytes,
            "macs_per_eval": q.macs_per_eval(),
            "solver": a.solver.name(),
            "steps": a.steps,
            "nfe": a.solver.nfe(a.steps),
            "input_scale": self.input_scale,
            "act_scale": self.act,
            "input_weight_scale": self.input_w,
            "hidden_weight_scale": self.hidden,
            "output_weight_scale": self.out_w,
            "supported": self.supported,
        });
        super::info::file_json(self.name, h, fields)
    }

    /// The text lines about the file and the network: file, format, quantisation, network,
    /// components, time.
    fn write_network_lines(&self, out: &mut dyn Write) -> Result<()> {
        let (h, q) = (&self.l.header, &self.l.quant);
        let a = &q.arch;
        writeln!(out, "file            {} ({} bytes)", self.name, h.file_len)?;
        writeln!(
            out,
            "format          version {} (quantised), CRC-32 {:#010x} verified",
            h.version, h.crc
        )?;
        writeln!(
            out,
            "quantisation    int8 weights ({} bytes), {}-bit activations, int32 accumulators",
            self.weight_bytes, q.act_bits
        )?;
        writeln!(
            out,
            "network         {} joints, periodic features, {} channels, {} hidden layers ({} blocks{}), relu",
            a.joints,
            a.channels,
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
        self.components.write_rows(out)?;
        writeln!(
            out,
            "time            baked table of {} time points",
            q.points()
        )?;
        Ok(())
    }

    /// The text lines about the scales and the cost: input, activation and weight scales,
    /// MACs, solver, shape.
    fn write_scale_lines(&self, out: &mut dyn Write) -> Result<()> {
        let q = &self.l.quant;
        let a = &q.arch;
        let c = a.channels as usize;
        let range = |v: &[f32]| {
            let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = v.iter().copied().fold(0.0f32, f32::max);
            format!("{lo:.3e} .. {hi:.3e}")
        };
        let exps = |v: &[f32]| {
            let parts: Vec<String> = v.iter().map(|s| format!("{s:.4e}")).collect();
            parts.join(", ")
        };
        writeln!(out, "input scale     {:?}", self.input_scale)?;
        writeln!(
            out,
            "activation scale {} (input layer, then each hidden layer)",
            exps(&self.act)
        )?;
        writeln!(
            out,
            "weight scales   input {} per accumulator unit (C = {c})",
            range(&self.input_w)
        )?;
        for (i, layer) in self.hidden.chunks(c.max(1)).enumerate() {
            writeln!(out, "                hidden {i} {} (C = {c})", range(layer))?;
        }
        writeln!(out, "                output {}", exps(&self.out_w))?;
        write_cost_lines(out, q.macs_per_eval(), a)?;
        writeln!(
            out,
            "shape           (D={}, F={}, C={c}, H={}, K={}), {}",
            a.joints,
            q.features(),
            q.hidden(),
            a.components,
            supported_word(self.supported)
        )?;
        Ok(())
    }
}
