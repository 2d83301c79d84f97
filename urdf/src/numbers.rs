//! The numbers an import takes on its command line: `--tool x,y,z` and `--package NAME=DIR`.

use std::path::PathBuf;

/// A point `x,y,z`: three finite numbers separated by commas (spaces around them allowed).
///
/// # Errors
/// Not three numbers, or one that is not finite; the message says which.
///
/// ```
/// use armflow_urdf::numbers::point;
/// assert_eq!(point("0, 0,0.1"), Ok([0.0, 0.0, 0.1]));
/// assert!(point("0,0").unwrap_err().contains("three"));
/// assert!(point("0,0,inf").unwrap_err().contains("finite"));
/// ```
pub fn point(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("`{s}`: expected three numbers x,y,z"));
    };
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip([x, y, z]) {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("`{s}`: `{p}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("`{s}`: `{p}` is not finite"));
        }
        *o = v;
    }
    Ok(out)
}

/// A package mapping `NAME=DIR`.
///
/// # Errors
/// No `=`, or an empty name or folder.
///
/// ```
/// use armflow_urdf::numbers::package;
/// assert_eq!(package("robots=../shared/urdf").unwrap().0, "robots");
/// assert!(package("robots").is_err());
/// ```
pub fn package(s: &str) -> Result<(String, PathBuf), String> {
    match s.split_once('=') {
        Some((name, dir)) if !name.is_empty() && !dir.is_empty() => {
            Ok((name.to_string(), PathBuf::from(dir)))
        }
        _ => Err(format!("`{s}`: expected NAME=DIR")),
    }
}
