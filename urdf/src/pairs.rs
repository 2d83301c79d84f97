//! Self-collision pairs: the SRDF's disabled pairs, and the pairs the fitted capsules touch in
//! every one of [`DRAWS`] uniform draws.

use crate::error::ImportError;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::spatial::Contact;
use armflow_scene_file::SpatialSpec;
use std::collections::BTreeMap;
use std::path::Path;

/// Uniform draws a pair must touch in every one of to be skipped.
pub const DRAWS: u32 = 10_000;

/// The generator seed of those draws.
pub const SEED: u64 = 0;

/// An SRDF `<disable_collisions>` pair.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Disabled {
    /// The two links.
    pub links: [String; 2],
    /// Its `reason`, if any.
    pub reason: Option<String>,
}

/// The `<disable_collisions>` pairs of the SRDF at `path`.
///
/// # Errors
/// A file that cannot be read or is not XML, or a pair without `link1` or `link2`.
pub fn read_srdf(path: &Path) -> Result<Vec<Disabled>, ImportError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ImportError::new(&file, "srdf", format!("cannot read: {e}")))?;
    parse_srdf(&text, &file)
}

/// The `<disable_collisions>` pairs of SRDF text; `file` names it in errors.
///
/// # Errors
/// As [`read_srdf`].
pub fn parse_srdf(text: &str, file: &str) -> Result<Vec<Disabled>, ImportError> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| ImportError::new(file, "srdf", format!("not XML: {e}")))?;
    doc.descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
        .enumerate()
        .map(|(i, n)| {
            let link = |key: &str| {
                n.attribute(key).map(str::to_string).ok_or_else(|| {
                    ImportError::new(
                        file,
                        format!("disable_collisions {i}"),
                        format!("has no {key}"),
                    )
                })
            };
            Ok(Disabled {
                links: [link("link1")?, link("link2")?],
                reason: n.attribute("reason").map(str::to_string),
            })
        })
        .collect()
}

/// How often each non-adjacent link pair of `spec` (its skip list ignored) touches in
/// [`DRAWS`] uniform draws, by link pair `(a, b)`, `a < b`.
///
/// # Errors
/// When the core refuses the scene (which an importer's own scene never is).
pub fn contact_counts(spec: &SpatialSpec) -> Result<BTreeMap<(usize, usize), u32>, ImportError> {
    let bare = SpatialSpec {
        skip: Vec::new(),
        obstacles: Vec::new(),
        ..spec.clone()
    };
    let check = bare
        .build_dyn()
        .map_err(|e| ImportError::new("scene", "self_collision", e.to_string()))?;
    let mut counts = BTreeMap::new();
    let mut rng = Prng::seed_from_u64(SEED);
    let mut q = vec![0.0; check.joints()];
    for _ in 0..DRAWS {
        check.uniform(&mut rng, &mut q);
        check.for_each_contact(&q, &mut |c| {
            if let Contact::SelfPair { a, b } = c {
                *counts.entry((a, b)).or_insert(0) += 1;
            }
        });
    }
    Ok(counts)
}
