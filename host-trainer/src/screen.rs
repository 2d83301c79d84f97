//! Collision screens on the host: loading a screen file (any joint count, through the core's
//! decoder) and drawing screened samples, bit-identical with the core's
//! [`Screen::sample`] on one generator stream, with the candidates integrated in batches.

use crate::error::input;
use crate::weights::LoadedWeights;
use anyhow::{Context, Result};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::screen::{Screen, ScreenArch, format};
use armflow_core::{InferenceError, Sampler};
use std::path::Path;

/// A screen of some joint count behind a slice interface.
trait HostScreen: Send + Sync {
    fn arch(&self) -> &ScreenArch;
    fn params(&self) -> &[f32];
    fn score(&self, q: &[f32]) -> Result<f32>;
    fn pick(
        &self,
        candidates: &[f32],
        pick: &mut dyn FnMut(usize, bool) -> bool,
    ) -> Result<usize, InferenceError>;
}

impl<const D: usize> HostScreen for Screen<Vec<f32>, D> {
    fn arch(&self) -> &ScreenArch {
        Self::arch(self)
    }

    fn params(&self) -> &[f32] {
        Self::params(self)
    }

    fn score(&self, q: &[f32]) -> Result<f32> {
        let x: [f32; D] = q.try_into().map_err(|_| {
            anyhow::anyhow!(
                "a configuration of {} values for a screen of {D} joints",
                q.len()
            )
        })?;
        Ok(Self::score(self, &x)?)
    }

    fn pick(
        &self,
        candidates: &[f32],
        pick: &mut dyn FnMut(usize, bool) -> bool,
    ) -> Result<usize, InferenceError> {
        Self::pick(self, candidates, pick)
    }
}

/// A decoded screen file.
pub struct LoadedScreen {
    /// The file name.
    pub name: String,
    inner: Box<dyn HostScreen>,
}

/// The core's screen for `D` joints over `params`.
fn boxed<const D: usize>(
    arch: ScreenArch,
    params: Vec<f32>,
) -> Result<Box<dyn HostScreen>, armflow_core::DecodeError> {
    Ok(Box::new(Screen::<Vec<f32>, D>::new(arch, params)?))
}

impl LoadedScreen {
    /// Decodes `bytes`, naming `name` in every error.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self> {
        let fail = |e: armflow_core::DecodeError| input(format!("{name}: {e}"));
        let header = format::read_header(bytes).map_err(fail)?;
        let arch = header.arch;
        let mut params = vec![0.0f32; arch.param_count()];
        format::read_params(bytes, &header, &mut params).map_err(fail)?;
        macro_rules! boxed {
            ($($d:literal)*) => {
                match arch.joints {
                    $($d => boxed::<$d>(arch, params).map_err(fail)?,)*
                    other => return Err(input(format!("{name}: a screen of {other} joints"))),
                }
            };
        }
        let inner = boxed!(1 2 3 4 5 6 7 8);
        Ok(Self {
            name: name.to_string(),
            inner,
        })
    }

    /// Its architecture.
    pub fn arch(&self) -> &ScreenArch {
        self.inner.arch()
    }

    /// The parameters, in file order.
    pub fn params(&self) -> &[f32] {
        self.inner.params()
    }

    /// Loads the screen file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        Self::from_bytes(&crate::io::read(path)?, &path.display().to_string())
    }

    /// A screen built from trained parameters (checked as a decoded one is).
    pub fn from_params(arch: ScreenArch, params: Vec<f32>, name: &str) -> Result<Self> {
        let bytes = format::encode(&arch, &params).map_err(|e| input(format!("{name}: {e}")))?;
        Self::from_bytes(&bytes, name)
    }

    /// The same screen with probability threshold `p` (strictly between 0 and 1).
    pub fn with_threshold(self, p: f64) -> Result<Self> {
        let arch = ScreenArch {
            threshold: crate::train::screen::logit(p),
            ..*self.arch()
        };
        Self::from_params(arch, self.params().to_vec(), &self.name)
    }

    /// Refuses a model whose joint count differs from the screen's.
    pub fn check_weights(&self, w: &LoadedWeights) -> Result<()> {
        if self.arch().joints as usize != w.joints() {
            return Err(input(format!(
                "{}: a screen for {} joints cannot screen {} ({} joints)",
                self.name,
                self.arch().joints,
                w.name,
                w.joints()
            )));
        }
        Ok(())
    }

    /// The score (a logit) of one configuration.
    pub fn score(&self, q: &[f32]) -> Result<f32> {
        self.inner.score(q)
    }

    /// The scores of configurations `q` (flat), on every core.
    pub fn scores(&self, q: &[f32]) -> Result<Vec<f32>> {
        let d = self.arch().joints as usize;
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
        let per = (q.len() / d).div_ceil(threads).max(1) * d;
        std::thread::scope(|s| {
            let handles: Vec<_> = q
                .chunks(per)
                .map(|chunk| {
                    s.spawn(move || {
                        chunk
                            .chunks_exact(d)
                            .map(|x| self.score(x))
                            .collect::<Result<Vec<f32>>>()
                    })
                })
                .collect();
            let parts = crate::sampling::join_all(handles, "screening")?;
            Ok(parts.concat())
        })
    }
}

/// Screened samples: the configurations, the candidates drawn and how many samples passed.
#[derive(Clone, Debug, Default)]
pub struct ScreenedDraw {
    /// The samples, flat.
    pub q: Vec<f32>,
    /// Candidates drawn and integrated for them.
    pub candidates: usize,
    /// Samples the screen passed (the others are the last of their cap's candidates).
    pub passed: usize,
}

/// `n` screened samples of `w` with `sampler` and `cond`, from `Prng::seed_from_u64(seed)`:
/// bit for bit what `n` calls of the core's [`Screen::sample`] on that stream give. The
/// candidates are drawn in chunks in stream order and integrated in batches
/// ([`crate::sampling`]); the screen then picks from them as the core's loop would.
pub fn draw_screened(
    w: &LoadedWeights,
    sampler: &Sampler,
    cond: &[f32],
    screen: &LoadedScreen,
    n: usize,
    seed: u64,
) -> Result<ScreenedDraw> {
    let d = w.joints();
    let mut rng = Prng::seed_from_u64(seed);
    let mut out = ScreenedDraw {
        q: Vec::with_capacity(n * d),
        ..ScreenedDraw::default()
    };
    // Candidates of a sample not yet completed, carried into the next chunk.
    let mut pending: Vec<f32> = Vec::new();
    let mut rate = 1.25f64;
    while out.q.len() < n * d {
        let need = n - out.q.len() / d;
        let chunk = (need as f64 * rate).ceil() as usize + 16;
        let (fresh, _) = crate::sampling::draw_from(w, sampler, cond, chunk, &mut rng)?;
        pending.extend_from_slice(&fresh);
        let (q, passed) = (&mut out.q, &mut out.passed);
        let used = screen
            .inner
            .pick(&pending, &mut |i, ok| {
                q.extend_from_slice(&pending[i * d..(i + 1) * d]);
                *passed += usize::from(ok);
                q.len() < n * d
            })
            .context("screening a candidate")?;
        out.candidates += used;
        pending.drain(..used * d);
        let done = (out.q.len() / d).max(1);
        rate = (out.candidates as f64 / done as f64).max(1.0) * 1.05;
    }
    Ok(out)
}
