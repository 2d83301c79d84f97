//! The share of uniform configurations that are free in spatial scenes, and what the others hit
//! first: the figures the scene files' header comments quote.
//!
//! ```sh
//! cargo run --release -p armflow-scene-file --example free_fraction            # the shipped three
//! cargo run --release -p armflow-scene-file --example free_fraction -- scenes/ur5-cell.toml 1000000
//! ```
//!
//! Also prints, for every non-adjacent link pair, how often it collides over the same draws
//! with nothing skipped, and whether it collides at q = 0: a pair in contact in more than 95%
//! of draws, or at q = 0, is a candidate for `self_collision.skip` (two links that share a
//! joint point through a zero-length link always touch).

use armflow_core::rng::{Prng, SeedableRng};
use armflow_scene_file::spatial::Contact;
use armflow_scene_file::{SpatialSpec, read_spatial};
use std::path::{Path, PathBuf};

fn main() {
    if let Err(e) = run() {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let draws: u32 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(100_000);
    let mut files: Vec<PathBuf> = args
        .iter()
        .filter(|a| a.parse::<u32>().is_err())
        .map(PathBuf::from)
        .collect();
    if files.is_empty() {
        let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
        for name in ["ur5-cell", "panda-shelf", "iiwa-cell"] {
            files.push(scenes.join(format!("{name}.toml")));
        }
    }
    for file in files {
        let spec = read_spatial(&file)?;
        report(&file, &spec, draws)?;
    }
    Ok(())
}

fn report(file: &Path, spec: &SpatialSpec, draws: u32) -> Result<(), Box<dyn std::error::Error>> {
    let census = spec.census(draws, 0)?;
    let pct = |n: u32| 100.0 * f64::from(n) / f64::from(draws);
    println!(
        "{}: {} joints, {} links, {} obstacles; {draws} draws, seed 0: free {:.2}%",
        file.display(),
        spec.joints(),
        spec.links(),
        spec.obstacles.len(),
        100.0 * census.free_fraction()
    );
    let (mut limits, mut obstacles, mut selfs) = (0, vec![0u32; spec.obstacles.len()], 0);
    for &(c, n) in &census.first_contacts {
        match c {
            Contact::Limit { .. } => limits += n,
            Contact::Obstacle { obstacle, .. } => obstacles[obstacle] += n,
            Contact::SelfPair { .. } => selfs += n,
        }
    }
    println!("  first contact: limits {:.2}%", pct(limits));
    for (k, &n) in obstacles.iter().enumerate() {
        println!("  first contact: obstacles[{k}] {:.2}%", pct(n));
    }
    println!("  first contact: self pairs {:.2}%", pct(selfs));
    for &(c, n) in &census.first_contacts {
        if let Contact::SelfPair { a, b } = c {
            println!("    self pair [{a}, {b}] {:.2}%", pct(n));
        }
    }

    // Every non-adjacent pair, nothing skipped: how often each collides at all.
    let bare = SpatialSpec {
        skip: Vec::new(),
        obstacles: Vec::new(),
        ..spec.clone()
    };
    let check = bare.build_dyn()?;
    let links = check.links();
    let mut hits = vec![vec![0u32; links]; links];
    let mut rng = Prng::seed_from_u64(0);
    let mut q = vec![0.0; check.joints()];
    for _ in 0..draws {
        check.uniform(&mut rng, &mut q);
        check.for_each_contact(&q, &mut |c| {
            if let Contact::SelfPair { a, b } = c {
                hits[a][b] += 1;
            }
        });
    }
    let mut at_zero = vec![vec![false; links]; links];
    check.for_each_contact(&vec![0.0; check.joints()], &mut |c| {
        if let Contact::SelfPair { a, b } = c {
            at_zero[a][b] = true;
        }
    });
    println!("  self pairs with nothing skipped (share of draws in contact; at q = 0):");
    for a in 0..links {
        for b in a + 2..links {
            let skipped = spec
                .skip
                .iter()
                .any(|&[i, j]| (i, j) == (a, b) || (j, i) == (a, b));
            println!(
                "    [{a}, {b}] {:6.2}%{}{}",
                pct(hits[a][b]),
                if at_zero[a][b] { "  at q = 0" } else { "" },
                if skipped {
                    "  (skipped in the file)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}
