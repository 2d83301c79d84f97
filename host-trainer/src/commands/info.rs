//! `armflow info`: a weight file's header and what it costs to run.

use crate::cli::InfoArgs;
use crate::error::input;
use crate::weights::DEFAULT_WEIGHTS;
use anyhow::Result;
use armflow_core::format::Header;
use armflow_core::mixture::Components;
use armflow_core::{Arch, Tensor, TimeConditioning, format};
use std::io::Write;

/// Writes the description of the weights named by `args` to `out`.
pub fn run_to(args: &InfoArgs, out: &mut dyn Write) -> Result<()> {
    // The header alone: a file of an unsupported shape is still described.
    let (bytes, name) = read_named(args)?;
    if crate::model::is_quantized(&bytes) {
        return crate::commands::quantize::info_to(&bytes, &name, args.json, out);
    }
    let d = Description::read(&bytes, name)?;
    if args.json {
        writeln!(out, "{}", d.json())?;
        return Ok(());
    }
    d.write_file_lines(out)?;
    d.write_network_lines(out)
}

/// The bytes of the weights `args` names, and the name to print for them.
fn read_named(args: &InfoArgs) -> Result<(Vec<u8>, String)> {
    Ok(match args.weights.as_ref().or(args.file.as_ref()) {
        Some(p) => (crate::io::read(p)?, p.display().to_string()),
        None => (
            DEFAULT_WEIGHTS.to_vec(),
            "default weights (built in)".to_string(),
        ),
    })
}

/// `fields` (a JSON object) with what `armflow info --json` says of every weight file first:
/// its name, length, format version and checksum.
pub(crate) fn file_json(
    name: &str,
    h: &Header,
    mut fields: serde_json::Value,
) -> serde_json::Value {
    if let Some(map) = fields.as_object_mut() {
        map.insert("file".into(), name.into());
        map.insert("file_bytes".into(), h.file_len.into());
        map.insert("format_version".into(), h.version.into());
        map.insert("crc32".into(), format!("{:#010x}", h.crc).into());
        map.insert("checksum".into(), "verified".into());
    }
    fields
}

/// What `armflow info` says of an `f32` weight file, read from its header (and its component
/// table, if it has one).
struct Description {
    name: String,
    h: Header,
    /// `(D=…, F=…, C=…, E=…, L=…)`.
    shape: String,
    /// Whether the whole file decodes into a model this build runs.
    supported: bool,
    table: Option<Table>,
    /// The time conditioning in words.
    time: String,
    time_json: serde_json::Value,
    /// One entry per joint: `None` for a periodic joint, `[lo, hi]` for a limited one.
    limits: Vec<Option<[f32; 2]>>,
}

impl Description {
    /// Reads the header of `bytes` and what follows from it; `name` prefixes any error.
    fn read(bytes: &[u8], name: String) -> Result<Self> {
        let h = format::read_header(bytes).map_err(|e| input(format!("{name}: {e}")))?;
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
        let supported = crate::model::decode(bytes).is_ok();
        let table = component_table(bytes, &h).map_err(|e| input(format!("{name}: {e}")))?;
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
        let limits = (0..a.joints as usize).map(|j| a.limits.get(j)).collect();
        Ok(Self {
            name,
            h,
            shape,
            supported,
            table,
            time,
            time_json,
            limits,
        })
    }

    /// The description as one JSON object (`--json`).
    fn json(&self) -> serde_json::Value {
        let (h, a) = (&self.h, &self.h.arch);
        let fields = serde_json::json!({
            "skipped_extensions": h.skipped_extensions,
            "joints": a.joints,
            "cond": a.cond,
            "goal": a.goal.map(|g| serde_json::json!({
                "kind": g.kind.name(),
                "base": g.base,
                "reach": g.reach,
            })),
            "components": self.table.as_ref().map(Table::json),
            "features": a.features.name(),
            "limits": self.limits,
            "input_width": a.input_width(),
            "channels": a.channels,
            "blocks": a.blocks,
            "activation": a.activation.name(),
            "residual": a.residual,
            "time": self.time_json,
            "param_count": a.param_count(),
            "macs_per_eval": a.macs_per_eval(),
            "solver": a.solver.name(),
            "steps": a.steps,
            "nfe": a.solver.nfe(a.steps),
            "shape": self.shape,
            "supported": self.supported,
        });
        file_json(&self.name, h, fields)
    }

    /// The text lines about the file and what the network is conditioned on: file, format,
    /// joints, limits, conditioning, components.
    fn write_file_lines(&self, out: &mut dyn Write) -> Result<()> {
        let (h, a) = (&self.h, &self.h.arch);
        writeln!(out, "file            {} ({} bytes)", self.name, h.file_len)?;
        writeln!(
            out,
            "format          version {}, CRC-32 {:#010x} verified, {} optional extensions skipped",
            h.version, h.crc, h.skipped_extensions
        )?;
        writeln!(out, "joints          {}", a.joints)?;
        if a.limits.is_none() {
            writeln!(out, "limits          none (every joint periodic)")?;
        } else {
            let list: Vec<String> = self
                .limits
                .iter()
                .enumerate()
                .map(|(j, l)| match l {
                    Some([lo, hi]) => format!("q{} [{lo:+.4}, {hi:+.4}]", j + 1),
                    None => format!("q{} periodic", j + 1),
                })
                .collect();
            writeln!(out, "limits          {} (tanh-mapped)", list.join(", "))?;
        }
        match &a.goal {
            None => writeln!(out, "conditioning    {}", a.cond)?,
            Some(g) => writeln!(
                out,
                "conditioning    {} (a {} goal: position from [{:.4}, {:.4}, {:.4}] over a reach of {:.4}{})",
                a.cond,
                g.kind.name(),
                g.base[0],
                g.base[1],
                g.base[2],
                g.reach,
                if g.kind == armflow_core::reach::GoalKind::Pose {
                    ", then two rotation columns"
                } else {
                    ""
                }
            )?,
        }
        match &self.table {
            None => writeln!(out, "components      none (one standard Gaussian)")?,
            Some(t) => {
                let drawn = t.rows.iter().filter(|r| r.0 > 0.0).count();
                writeln!(
                    out,
                    "components      {} ({drawn} with positive weight; one-hot code in the first {} conditioning inputs)",
                    t.rows.len(),
                    t.rows.len()
                )?;
                t.write_rows(out)?;
            }
        }
        Ok(())
    }

    /// The text lines about the network and its cost: features to shape.
    fn write_network_lines(&self, out: &mut dyn Write) -> Result<()> {
        let a = &self.h.arch;
        writeln!(
            out,
            "features        {} (input width {})",
            a.features.name(),
            a.input_width()
        )?;
        writeln!(out, "channels        {}", a.channels)?;
        writeln!(out, "blocks          {}", a.blocks)?;
        writeln!(out, "activation      {}", a.activation.name())?;
        writeln!(out, "residual        {}", a.residual)?;
        writeln!(out, "time            {}", self.time)?;
        writeln!(out, "parameters      {}", a.param_count())?;
        write_cost_lines(out, a.macs_per_eval(), a)?;
        writeln!(
            out,
            "shape           {}, {}",
            self.shape,
            supported_word(self.supported)
        )?;
        Ok(())
    }
}

/// `info`'s lines on what a sample costs: `macs` per network evaluation, and the default
/// solver of `a` with its evaluations per sample.
pub(crate) fn write_cost_lines(out: &mut dyn Write, macs: usize, a: &Arch) -> Result<()> {
    writeln!(out, "MACs per eval   {macs}")?;
    writeln!(
        out,
        "default solver  {}, {} steps, {} network evaluations per sample",
        a.solver.name(),
        a.steps,
        a.solver.nfe(a.steps)
    )?;
    Ok(())
}

/// The last word of `info`'s shape line.
pub(crate) fn supported_word(supported: bool) -> &'static str {
    if supported {
        "supported"
    } else {
        "does not decode"
    }
}

/// A component table read from a file: `(weight, mean, scale)` per component.
pub(crate) struct Table {
    /// `(weight, mean, scale)` per component.
    pub(crate) rows: Vec<(f32, Vec<f32>, Vec<f32>)>,
}

impl Table {
    /// The table as `info --json` gives it: one object per component.
    pub(crate) fn json(&self) -> Vec<serde_json::Value> {
        self.rows
            .iter()
            .map(|r| serde_json::json!({"weight": r.0, "mean": r.1, "scale": r.2}))
            .collect()
    }

    /// One indented text line per component: its weight, mean and scale.
    pub(crate) fn write_rows(&self, out: &mut dyn Write) -> Result<()> {
        let f = |v: &[f32]| {
            let parts: Vec<String> = v.iter().map(|x| format!("{x:+.3}")).collect();
            parts.join(" ")
        };
        for (k, (w, m, s)) in self.rows.iter().enumerate() {
            writeln!(
                out,
                "  {k:>3}  weight {w:.4}  mean [{}]  scale [{}]",
                f(m),
                f(s)
            )?;
        }
        Ok(())
    }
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
