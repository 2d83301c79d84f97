//! `armflow info`: a weight file's header and what it costs to run.

use crate::cli::InfoArgs;
use crate::error::input;
use crate::weights::DEFAULT_WEIGHTS;
use anyhow::Result;
use armflow_core::format::Header;
use armflow_core::mixture::Components;
use armflow_core::{Tensor, TimeConditioning, format};
use std::io::Write;

/// Writes the description of the weights named by `args` to `out`.
pub fn run_to(args: &InfoArgs, out: &mut dyn Write) -> Result<()> {
    // The header alone: a file of an unsupported shape is still described.
    let (bytes, name) = match args.weights.as_ref().or(args.file.as_ref()) {
        Some(p) => (crate::io::read(p)?, p.display().to_string()),
        None => (
            DEFAULT_WEIGHTS.to_vec(),
            "default weights (built in)".to_string(),
        ),
    };
    if crate::model::is_quantized(&bytes) {
        return crate::commands::quantize::info_to(&bytes, &name, args.json, out);
    }
    let h = format::read_header(&bytes).map_err(|e| input(format!("{name}: {e}")))?;
    let a = h.arch;
    let shape = format!(
        "(D={}, F={}, C={}, E={}, L={})",
        a.joints,
        a.input_width(),
        a.channels,
        a.time_dim(),
        a.blocks
    );
    // The header alone may be fine where a tensor is not: "supported" means the whole file
    // decodes into a model this build runs (every shape the format admits).
    let supported = crate::model::decode(&bytes).is_ok();
    let features = a.features.name();
    let table = component_table(&bytes, &h).map_err(|e| input(format!("{name}: {e}")))?;
    let (time, time_json) = match a.time {
        TimeConditioning::Embedding { dim, scale } => (
            format!("sinusoidal embedding, dim {dim}, scale {scale}"),
            serde_json::json!({"kind": "embedding", "dim": dim, "scale": scale}),
        ),
        TimeConditioning::Table { points } => (
            format!("baked table of {points} time points"),
            serde_json::json!({"kind": "table", "points": points}),
        ),
    };
    let nfe = a.solver.nfe(a.steps);
    // One entry per joint: `null` for a periodic joint, `[lo, hi]` for a limited one.
    let limits: Vec<Option<[f32; 2]>> = (0..a.joints as usize).map(|j| a.limits.get(j)).collect();
    if args.json {
        let j = serde_json::json!({
            "file": name,
            "file_bytes": h.file_len,
            "format_version": h.version,
            "crc32": format!("{:#010x}", h.crc),
            "checksum": "verified",
            "skipped_extensions": h.skipped_extensions,
            "joints": a.joints,
            "cond": a.cond,
            "components": table.as_ref().map(|t| t.rows.iter().map(|r| serde_json::json!({
                "weight": r.0, "mean": r.1, "scale": r.2,
            })).collect::<Vec<_>>()),
            "features": features,
            "limits": limits,
            "input_width": a.input_width(),
            "channels": a.channels,
            "blocks": a.blocks,
            "activation": a.activation.name(),
            "residual": a.residual,
            "time": time_json,
            "param_count": a.param_count(),
            "macs_per_eval": a.macs_per_eval(),
            "solver": a.solver.name(),
            "steps": a.steps,
            "nfe": nfe,
            "shape": shape,
            "supported": supported,
        });
        writeln!(out, "{j}")?;
        return Ok(());
    }
    writeln!(out, "file            {} ({} bytes)", name, h.file_len)?;
    writeln!(
        out,
        "format          version {}, CRC-32 {:#010x} verified, {} optional extensions skipped",
        h.version, h.crc, h.skipped_extensions
    )?;
    writeln!(out, "joints          {}", a.joints)?;
    if a.limits.is_none() {
        writeln!(out, "limits          none (every joint periodic)")?;
    } else {
        let list: Vec<String> = limits
            .iter()
            .enumerate()
            .map(|(j, l)| match l {
                Some([lo, hi]) => format!("q{} [{lo:+.4}, {hi:+.4}]", j + 1),
                None => format!("q{} periodic", j + 1),
            })
            .collect();
        writeln!(out, "limits          {} (tanh-mapped)", list.join(", "))?;
    }
    writeln!(out, "conditioning    {}", a.cond)?;
    match &table {
        None => writeln!(out, "components      none (one standard Gaussian)")?,
        Some(t) => {
            let drawn = t.rows.iter().filter(|r| r.0 > 0.0).count();
            writeln!(
                out,
                "components      {} ({drawn} with positive weight; one-hot code in the first {} conditioning inputs)",
                t.rows.len(),
                t.rows.len()
            )?;
            for (k, (w, m, s)) in t.rows.iter().enumerate() {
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
        }
    }
    writeln!(
        out,
        "features        {features} (input width {})",
        a.input_width()
    )?;
    writeln!(out, "channels        {}", a.channels)?;
    writeln!(out, "blocks          {}", a.blocks)?;
    writeln!(out, "activation      {}", a.activation.name())?;
    writeln!(out, "residual        {}", a.residual)?;
    writeln!(out, "time            {time}")?;
    writeln!(out, "parameters      {}", a.param_count())?;
    writeln!(out, "MACs per eval   {}", a.macs_per_eval())?;
    writeln!(
        out,
        "default solver  {}, {} steps, {nfe} network evaluations per sample",
        a.solver.name(),
        a.steps
    )?;
    writeln!(
        out,
        "shape           {shape}, {}",
        if supported {
            "supported"
        } else {
            "does not decode"
        }
    )?;
    Ok(())
}

/// A component table read from a file: `(weight, mean, scale)` per component.
struct Table {
    rows: Vec<(f32, Vec<f32>, Vec<f32>)>,
}

/// Reads the component table of a file, if it has one, with the core's reader and checks.
fn component_table(bytes: &[u8], h: &Header) -> Result<Option<Table>> {
    let a = h.arch;
    if a.components == 0 {
        return Ok(None);
    }
    let mut params = vec![0.0f32; a.param_count()];
    format::read_params(bytes, h, &mut params)?;
    a.check_params(&params)?;
    let part = |role| a.tensor_range(role).map_or(&[][..], |r| &params[r]);
    let t = Components::new(
        a.joints as usize,
        part(Tensor::ComponentWeights),
        part(Tensor::ComponentMeans),
        part(Tensor::ComponentScales),
    )?;
    let rows = (0..t.len())
        .map(|k| (t.weights()[k], t.mean(k).to_vec(), t.scale(k).to_vec()))
        .collect();
    Ok(Some(Table { rows }))
}

/// Runs `armflow info` to stdout.
pub fn run(args: &InfoArgs) -> Result<()> {
    let mut out = std::io::stdout().lock();
    run_to(args, &mut out)
}
