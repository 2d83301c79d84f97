//! Weight files: the shipped default, loading any supported file, the placeholder generator and
//! choosing a sampler for a model.

use crate::error::input;
use crate::model::HostModel;
use crate::train::{PRESET_BLOCKS, PRESET_CHANNELS, PRESET_EMBEDDING};
use anyhow::Result;
use armflow_core::format::{self, Header};
use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{Activation, Arch, Features, Sampler, Solver, TimeConditioning};
use std::path::Path;

/// The default weights, built into the binary (used when `--weights` is absent).
pub const DEFAULT_WEIGHTS: &[u8] = include_bytes!("../../weights/two-link.postcard");
/// The training loss curve of [`DEFAULT_WEIGHTS`] (`step,loss` CSV), built into the binary.
pub const DEFAULT_LOSS: &str = include_str!("../../weights/two-link.postcard.loss.csv");

/// A decoded weight file.
pub struct LoadedWeights {
    /// The file name, or `default weights (built in)`.
    pub name: String,
    /// The checked header.
    pub header: Header,
    /// The model.
    pub field: Box<dyn HostModel>,
}

impl LoadedWeights {
    /// Decodes `bytes`, naming `name` in every error.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self> {
        let (header, field) =
            crate::model::decode(bytes).map_err(|e| input(format!("{name}: {e}")))?;
        Ok(Self {
            name: name.to_string(),
            header,
            field,
        })
    }

    /// Loads the file at `path`, or the built-in default when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Self> {
        match path {
            None => Self::from_bytes(DEFAULT_WEIGHTS, "default weights (built in)"),
            Some(p) => Self::from_bytes(&crate::io::read(p)?, &p.display().to_string()),
        }
    }

    /// The architecture.
    pub fn arch(&self) -> &Arch {
        self.field.arch()
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.arch().joints as usize
    }

    /// Refuses a scene whose joint count differs from the model's.
    pub fn check_scene(&self, scene: &crate::scene::LoadedScene) -> Result<()> {
        if scene.joints() != self.joints() {
            return Err(input(format!(
                "{} has {} joints but the model {} has {}",
                scene.name,
                scene.joints(),
                self.name,
                self.joints()
            )));
        }
        if scene.check.limits() != self.arch().limits {
            return Err(input(format!(
                "{} and the model {} declare different joint limits (train the model on this scene)",
                scene.name, self.name
            )));
        }
        Ok(())
    }

    /// The conditioning input that selects a component's field at `x`: the one-hot code of
    /// `component`, or of the component whose centre is nearest `x` on the torus when `None`;
    /// empty for a model without a component table.
    pub fn component_code(&self, x: &[f32], component: Option<usize>) -> Vec<f32> {
        let Some(table) = self.field.components() else {
            return Vec::new();
        };
        let nearest = || {
            (0..table.len())
                .map(|k| {
                    let d2: f32 = table
                        .mean(k)
                        .iter()
                        .zip(x)
                        .map(|(&m, &q)| armflow_core::angle::diff(m, q).powi(2))
                        .sum();
                    (k, d2)
                })
                .fold((0, f32::INFINITY), |b, c| if c.1 < b.1 { c } else { b })
                .0
        };
        let k = component.unwrap_or_else(nearest);
        let mut code = vec![0.0; table.len()];
        if let Some(c) = code.get_mut(k) {
            *c = 1.0;
        }
        code
    }

    /// The caller's conditioning inputs for this model from an optional `--cond`: none for a
    /// model whose conditioning input is its component code alone (`--cond` is refused
    /// there), exactly as many as the rest of its input otherwise.
    pub fn cond(&self, given: Option<&[f32]>) -> Result<Vec<f32>> {
        let a = self.arch();
        let want = (a.cond - a.components) as usize;
        match given {
            None if want == 0 => Ok(Vec::new()),
            None => Err(input(format!(
                "{}: the model takes {want} conditioning inputs beyond its component code; give them with --cond",
                self.name
            ))),
            Some(c) if c.len() == want => Ok(c.to_vec()),
            Some(c) => Err(input(format!(
                "--cond gives {} values but the model {} takes {want}",
                c.len(),
                self.name
            ))),
        }
    }

    /// The times of a baked time table, or `None` for a model with an embedding.
    pub fn table_times(&self) -> Option<&[f32]> {
        self.field.table_times()
    }

    /// The sampler for optional `--solver` / `--steps` overrides of the header's defaults.
    ///
    /// For a model with a baked time table, refuses a combination that evaluates the field at
    /// a time the table does not hold (the core would fail on the first sample).
    pub fn sampler(&self, solver: Option<Solver>, steps: Option<u32>) -> Result<Sampler> {
        let arch = self.arch();
        let solver = solver.unwrap_or(arch.solver);
        let steps = steps.unwrap_or(arch.steps);
        let sampler = Sampler::new(solver, steps).map_err(|e| input(format!("--steps: {e}")))?;
        if let Err(e) = self.field.check_grid(solver, steps) {
            return Err(input(format!(
                "{}: the time table was baked for {} with {} steps; {} with {} steps lacks a time it needs ({e})",
                self.name,
                arch.solver.name(),
                arch.steps,
                solver.name(),
                steps,
            )));
        }
        Ok(sampler)
    }
}

/// The loss curve's path for a weight file: `<weights>.loss.csv`.
pub fn loss_path(weights: &Path) -> std::path::PathBuf {
    let mut s = weights.as_os_str().to_owned();
    s.push(".loss.csv");
    std::path::PathBuf::from(s)
}

/// Parses a solver name as the command line spells it.
pub fn parse_solver(s: &str) -> Result<Solver, String> {
    Solver::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Solver::ALL.iter().map(|v| v.name()).collect();
        format!("unknown solver `{s}`; expected one of {}", names.join(", "))
    })
}

/// A random-weight file of the 2-joint preset, its time table baked for `steps` Euler steps (see
/// [`random_preset`]): for tests, and for trying the toolchain without training.
pub fn placeholder(seed: u64, steps: u32) -> Result<Vec<u8>> {
    random_preset(2, seed, steps)
}

/// A weight file of the `joints`-joint preset shape (periodic features) with random weights
/// (`PyTorch`'s default initialisation, drawn from `seed`), its time table baked for `steps`
/// Euler steps: for tests and placeholders.
pub fn random_preset(joints: u32, seed: u64, steps: u32) -> Result<Vec<u8>> {
    let arch = Arch {
        joints,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: PRESET_CHANNELS,
        blocks: PRESET_BLOCKS,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Embedding {
            dim: PRESET_EMBEDDING,
            scale: 10_000.0,
        },
        solver: Solver::Euler,
        steps,
        limits: armflow_core::Limits::NONE,
        goal: None,
    };
    let (c, f) = (PRESET_CHANNELS as usize, arch.input_width() as usize);
    let e = PRESET_EMBEDDING as usize;
    let fan_ins = [f, f, e, e, c, c, c, c];
    // A preset without a component table has exactly the eight network tensors.
    let mut rng = Prng::seed_from_u64(seed);
    let mut params = Vec::with_capacity(arch.param_count());
    for ((_, len), fan_in) in arch.tensors().zip(fan_ins) {
        let bound = 1.0 / (fan_in as f32).sqrt();
        params.extend((0..len).map(|_| uniform(&mut rng, -bound, bound)));
    }
    let (baked, params) = crate::model::from_params(arch, params)?.bake(Solver::Euler, steps)?;
    Ok(format::encode(&baked, &params)?)
}
