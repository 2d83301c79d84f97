//! Configuration CSV files: a `theta1,...,thetaN` header, then one configuration per line.

use crate::error::input;
use anyhow::Result;
use std::io::{BufRead, Write};

/// The header line of `d` angle columns: `theta1,...,thetaD`.
pub fn header(prefix: &str, d: usize) -> String {
    let cols: Vec<String> = (1..=d).map(|i| format!("{prefix}{i}")).collect();
    cols.join(",")
}

/// Reads configurations of `d` values each, flat; `name` (the file or `stdin`) starts every
/// error, which names the line.
///
/// A first line that does not parse as numbers is taken as a header and must have `d` columns
/// too; blank lines are skipped.
pub fn read_configs(reader: impl BufRead, d: usize, name: &str) -> Result<Vec<f32>> {
    let mut out = Vec::new();
    let mut first = true;
    for (i, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| input(format!("{name}: line {}: cannot read: {e}", i + 1)))?;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != d {
            return Err(input(format!(
                "{name}: line {}: expected {d} columns (one per joint), found {}",
                i + 1,
                fields.len()
            )));
        }
        let parsed: Result<Vec<f32>, _> = fields.iter().map(|f| f.parse::<f32>()).collect();
        match parsed {
            Ok(v) => {
                if let Some(j) = v.iter().position(|a| !a.is_finite()) {
                    return Err(input(format!(
                        "{name}: line {}: column {} is not finite",
                        i + 1,
                        j + 1
                    )));
                }
                out.extend(v);
            }
            Err(_) if first => {}
            Err(_) => {
                let j = fields
                    .iter()
                    .position(|f| f.parse::<f32>().is_err())
                    .unwrap_or(0);
                return Err(input(format!(
                    "{name}: line {}: column {} is not a number: `{}`",
                    i + 1,
                    j + 1,
                    fields[j]
                )));
            }
        }
        first = false;
    }
    Ok(out)
}

/// Reads configurations from `path`, or stdin when `None`.
pub fn read_configs_from(path: Option<&std::path::Path>, d: usize) -> Result<Vec<f32>> {
    match path {
        Some(p) => {
            let f = std::fs::File::open(p)
                .map_err(|e| input(format!("{}: cannot read: {e}", p.display())))?;
            read_configs(std::io::BufReader::new(f), d, &p.display().to_string())
        }
        None => read_configs(std::io::stdin().lock(), d, "stdin"),
    }
}

/// Writes rows of `d` values under a header, each value printed so it reads back bit-exactly.
pub fn write_rows(w: &mut dyn Write, head: &str, flat: &[f32], d: usize) -> Result<()> {
    writeln!(w, "{head}")?;
    let mut line = String::new();
    for row in flat.chunks_exact(d) {
        line.clear();
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            line.push_str(&format!("{v:e}"));
        }
        writeln!(w, "{line}")?;
    }
    Ok(())
}
