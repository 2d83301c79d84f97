//! `armflow velocity`: the core's v(x, t) at configurations from a CSV.

use crate::cli::VelocityArgs;
use crate::error::input;
use crate::weights::LoadedWeights;
use anyhow::Result;
use std::io::Write;

/// Runs `armflow velocity` with output to `out`.
pub fn run_to(args: &VelocityArgs, out: &mut dyn Write) -> Result<()> {
    let w = LoadedWeights::load(args.weights.as_deref())?;
    if let Some(times) = w.table_times()
        && !times.iter().any(|s| s.to_bits() == args.t.to_bits())
    {
        let shown: Vec<String> = times.iter().take(8).map(|t| format!("{t}")).collect();
        return Err(input(format!(
            "--t {}: {} has a baked time table; available times are {}{} ({} in all)",
            args.t,
            w.name,
            shown.join(", "),
            if times.len() > 8 { ", ..." } else { "" },
            times.len()
        )));
    }
    let d = w.joints();
    let k = w.field.components().map_or(0, |t| t.len());
    if let Some(c) = args.component
        && c >= k
    {
        return Err(input(if k == 0 {
            format!("--component {c}: {} has no component table", w.name)
        } else {
            format!("--component {c}: {} has components 0 to {}", w.name, k - 1)
        }));
    }
    let cond = w.cond(crate::cli::Cond::values(&args.cond))?;
    let flat = crate::csv::read_configs_from(args.input.as_deref(), d)?;
    let mut v = Vec::with_capacity(flat.len());
    for x in flat.chunks_exact(d) {
        let mut input = w.component_code(x, args.component);
        input.extend_from_slice(&cond);
        v.extend(w.field.velocity(x, &input, args.t)?);
    }
    crate::csv::write_rows(out, &crate::csv::header("theta", d), &v, d)
}

/// Runs `armflow velocity` to stdout.
pub fn run(args: &VelocityArgs) -> Result<()> {
    crate::io::to_stdout(|out| run_to(args, out))
}
