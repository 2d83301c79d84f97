//! Rejection sampling of collision-free configurations with the core's check, with a bounded
//! number of draws.

use crate::scene::DynCheck;
use anyhow::{Result, bail};
use armflow_core::rng::Prng;

/// Draws allowed per requested configuration before giving up.
pub const MAX_DRAWS_PER_SAMPLE: u64 = 200;
/// Draws after which the observed acceptance rate is trusted enough to give up early.
const EARLY_VERDICT_DRAWS: u64 = 20_000;

/// What a rejection sampler keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rejection {
    /// Keep only collision-free configurations whose
    /// [`margin_clearance`](DynCheck::margin_clearance) exceeds this margin (none: every
    /// free one).
    pub margin: Option<f32>,
}

impl Rejection {
    /// Whether configuration `q` of `scene` is kept: collision-free, and clear by the margin
    /// when there is one.
    pub fn keeps(&self, scene: &dyn DynCheck, q: &[f32]) -> bool {
        match self.margin {
            None => scene.is_free(q),
            // The exact check too: a margin clearance may leave pairs out.
            Some(m) => scene.margin_clearance(q) > m && scene.is_free(q),
        }
    }
}

/// `n` configurations drawn uniformly and kept when collision-free (and clear by the margin),
/// flat (`n * joints` values), in draw order; `progress` is called with the count kept so far.
///
/// Gives up after [`MAX_DRAWS_PER_SAMPLE`]` * n` draws, or earlier when the acceptance rate seen
/// over the first draws could not reach `n` within that budget, with an error that gives the
/// accepted share seen.
pub fn rejection_sample(
    scene: &dyn DynCheck,
    n: usize,
    rng: &mut Prng,
    opts: Rejection,
    mut progress: impl FnMut(usize),
) -> Result<Vec<f32>> {
    let d = scene.joints();
    let mut out = vec![0.0f32; n * d];
    let budget = MAX_DRAWS_PER_SAMPLE
        .saturating_mul(n as u64)
        .max(EARLY_VERDICT_DRAWS);
    let (mut kept, mut draws) = (0usize, 0u64);
    let mut q = vec![0.0f32; d];
    let every = crate::progress::tick_every(n);
    while kept < n {
        if draws >= budget {
            bail!(give_up(kept, draws, n, opts));
        }
        if draws == EARLY_VERDICT_DRAWS && (kept as f64 / draws as f64) * (budget as f64) < n as f64
        {
            bail!(give_up(kept, draws, n, opts));
        }
        scene.uniform(rng, &mut q);
        draws += 1;
        if opts.keeps(scene, &q) {
            out[kept * d..(kept + 1) * d].copy_from_slice(&q);
            kept += 1;
            if kept % every == 0 {
                progress(kept);
            }
        }
    }
    Ok(out)
}

fn give_up(kept: usize, draws: u64, n: usize, opts: Rejection) -> String {
    let what = match opts.margin {
        None => "collision-free".to_string(),
        Some(m) => format!("clearance above {m}"),
    };
    format!(
        "rejection sampling gave up: {kept} of {draws} uniform draws ({:.4}%) were {what}, too few to collect {n} within {} draws",
        100.0 * kept as f64 / draws as f64,
        MAX_DRAWS_PER_SAMPLE
            .saturating_mul(n as u64)
            .max(EARLY_VERDICT_DRAWS)
    )
}

/// Share of `draws` uniform configurations that are collision-free (the uniform baseline).
pub fn uniform_free_share(
    scene: &dyn DynCheck,
    draws: usize,
    rng: &mut Prng,
    mut progress: impl FnMut(usize),
) -> f64 {
    let mut q = vec![0.0f32; scene.joints()];
    let mut free = 0usize;
    let every = crate::progress::tick_every(draws);
    for i in 0..draws {
        scene.uniform(rng, &mut q);
        free += usize::from(scene.is_free(&q));
        if (i + 1) % every == 0 {
            progress(i + 1);
        }
    }
    free as f64 / draws.max(1) as f64
}
