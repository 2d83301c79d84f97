//! The command line: one `Args` struct per subcommand, and [`Command`] listing them.
//!
//! Adding a subcommand takes one variant in [`Command`], its `Args` struct, a module with a
//! `run` function, and one arm in `main.rs`'s match.

use crate::components::Method;
use crate::weights::parse_solver;
use armflow_core::Solver;
use armflow_core::arch::{MAX_BLOCKS, MAX_CHANNELS, MAX_COMPONENTS};
use armflow_core::reach::{Goal, GoalKind, Refine};
use armflow_core::screen::ScreenFeatures;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Most configurations one command draws (keeps memory bounded: 8 joints of f32 each).
pub const MAX_N: usize = 50_000_000;

/// Parses a sample count from 0 to [`MAX_N`].
fn parse_n(s: &str) -> Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|e| format!("`{s}` is not a count: {e}"))?;
    if n > MAX_N {
        return Err(format!("at most {MAX_N} samples, got {n}"));
    }
    Ok(n)
}

/// Parses a count from 1 to [`MAX_N`] (an optimiser's steps: zero would train nothing).
fn parse_positive(s: &str) -> Result<usize, String> {
    match parse_n(s)? {
        0 => Err("must be at least 1".into()),
        n => Ok(n),
    }
}

/// Parses a count in `lo..=hi`, naming the range in the error.
fn parse_in(s: &str, lo: u32, hi: u32) -> Result<u32, String> {
    match s.parse::<u32>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("`{s}`: expected a whole number from {lo} to {hi}")),
    }
}

fn parse_channels(s: &str) -> Result<u32, String> {
    parse_in(s, 1, MAX_CHANNELS)
}

fn parse_blocks(s: &str) -> Result<u32, String> {
    parse_in(s, 0, MAX_BLOCKS)
}

/// A teacher's solver steps for `--reflow-steps`: 1 to 1,024.
fn parse_reflow_steps(s: &str) -> Result<u32, String> {
    parse_in(s, 1, 1024)
}

/// Parses a loss weight: a finite number from 0 to 1,000.
fn parse_weight(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(w) if (0.0..=1000.0).contains(&w) => Ok(w),
        _ => Err(format!("`{s}`: expected a number from 0 to 1000")),
    }
}

/// The caller's conditioning inputs, as `--cond` gives them: comma-separated finite numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Cond(pub Vec<f32>);

/// Parses `--goal`: `x,y,z,qx,qy,qz,qw` (a pose) or `x,y,z` (a position).
fn parse_goal(s: &str) -> Result<Goal, String> {
    let v = s
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f32>()
                .map_err(|_| format!("`{v}` is not a number"))
        })
        .collect::<Result<Vec<f32>, String>>()?;
    let goal = match v[..] {
        [x, y, z] => Goal::position([x, y, z]),
        [x, y, z, qx, qy, qz, qw] => Goal::pose([x, y, z], [qx, qy, qz, qw]),
        _ => {
            return Err(format!(
                "{} numbers: a goal is x,y,z,qx,qy,qz,qw (a pose) or x,y,z (a position)",
                v.len()
            ));
        }
    };
    goal.map_err(|e| e.to_string())
}

/// Parses `--cond`.
fn parse_cond(s: &str) -> Result<Cond, String> {
    s.split(',')
        .map(|v| match v.trim().parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(format!("`{v}` is not a finite number")),
        })
        .collect::<Result<Vec<f32>, String>>()
        .map(Cond)
}

impl Cond {
    /// The values of an optional `--cond`.
    pub fn values(c: &Option<Self>) -> Option<&[f32]> {
        c.as_ref().map(|c| c.0.as_slice())
    }
}

/// What `--components` asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ComponentCount {
    /// The measured default: [`AUTO_COMPONENTS`] components by [`AUTO_METHOD`].
    Auto,
    /// A count from 1 (one Gaussian, no table) to [`MAX_COMPONENTS`].
    Count(usize),
}

/// Most components `--components auto` trains with.
pub const AUTO_COMPONENTS: usize = 32;
/// The method `--components auto` finds them with.
pub const AUTO_METHOD: Method = Method::Auto;

fn parse_components(s: &str) -> Result<ComponentCount, String> {
    if s == "auto" {
        return Ok(ComponentCount::Auto);
    }
    match s.parse::<usize>() {
        Ok(k) if (1..=MAX_COMPONENTS as usize).contains(&k) => Ok(ComponentCount::Count(k)),
        _ => Err(format!(
            "`{s}`: expected auto or a count from 1 (one Gaussian) to {MAX_COMPONENTS}"
        )),
    }
}

fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        format!("unknown method `{s}`; expected one of {}", names.join(", "))
    })
}

/// Flow-matching sampler of collision-free robot-arm configurations.
#[derive(Debug, Parser)]
#[command(name = "armflow", version, about)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The main job on the shipped defaults: sample, validate, compare with the seed, plot.
    Demo(DemoArgs),
    /// Train a velocity field on a scene and export its weights.
    Train(TrainArgs),
    /// Draw configurations from a model (CSV, radians, wrapped to [-pi, pi)).
    Sample(SampleArgs),
    /// Evaluate a model on a scene: free rate, distribution distance, coverage, time.
    Eval(EvalArgs),
    /// Draw the PNG figures of a model on a scene.
    Plot(PlotArgs),
    /// Convert the seed's torch model (a safetensors file) into armflow's weight format.
    ImportTorch(ImportTorchArgs),
    /// Bake a model's time embedding into a table for one solver and step count.
    Bake(BakeArgs),
    /// Check configurations against a scene: free flag and signed clearance.
    Check(CheckArgs),
    /// Print a weight file's header.
    Info(InfoArgs),
    /// Print the model's velocity v(x, t) at configurations.
    Velocity(VelocityArgs),
    /// Quantise a model: int8 weights, integer layers (weight format version 2).
    Quantize(QuantizeArgs),
    /// Train a collision screen for a scene: a classifier that sends samples it predicts to
    /// collide back for another draw (a screen file, format version 3)
    Screen(ScreenArgs),
    /// Import a robot's URDF (and SRDF) as a spatial scene: its chain, capsules fitted to its
    /// collision meshes, its disabled pairs (built with `--features urdf`).
    ImportUrdf(ImportUrdfArgs),
    /// Forward kinematics: the tool frame (or every capsule) of configurations from a CSV.
    Fk(FkArgs),
    /// Collision-free IK solutions for tool goals: draw (a goal-conditioned model, or uniform
    /// starts with --baseline), refine by damped least squares, check, keep several.
    Reach(ReachArgs),
    /// Write tool goals (poses or positions) of fresh collision-free configurations as CSV.
    Goals(GoalsArgs),
}

/// `armflow reach`.
#[derive(Debug, Clone, Args)]
pub struct ReachArgs {
    /// Scene file (a spatial arm).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// A goal-conditioned model (`armflow train --goal`); optional with `--baseline`.
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// Goals: a CSV with the header `x,y,z,qx,qy,qz,qw` (pose goals: metres and a unit
    /// quaternion, world frame) or `x,y,z` (position goals).
    #[arg(long, value_name = "G.csv")]
    pub goals: PathBuf,
    /// Valid solutions kept per goal, 1 to 64 (each at least 0.05 rad from every other).
    #[arg(long, default_value_t = 8, value_parser = parse_solutions)]
    pub solutions: usize,
    /// Candidates drawn per goal at most, 1 to 100,000.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub draws: u32,
    /// Damped-least-squares iterations per candidate at most, 0 to 10,000.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    pub iterations: u32,
    /// Position tolerance, metres.
    #[arg(long, default_value_t = 1e-3, value_parser = parse_tolerance)]
    pub position_tolerance: f32,
    /// Rotation tolerance, degrees.
    #[arg(long, default_value_t = 1.0, value_parser = parse_tolerance)]
    pub rotation_tolerance: f32,
    /// Damping of the damped least squares (metres, or radians on the rotation rows).
    #[arg(long, default_value_t = Refine::default().damping, value_parser = parse_tolerance)]
    pub damping: f32,
    /// The largest change of any joint in one refinement step, radians.
    #[arg(long, default_value_t = Refine::default().max_step, value_parser = parse_tolerance)]
    pub max_step: f32,
    /// Uniform starts inside the limits instead of model samples: random-restart damped least
    /// squares, with the same refinement, check and budget.
    #[arg(long)]
    pub baseline: bool,
    /// Kept solutions as CSV: `goal,theta1,...,thetaD` (goal = the 0-based row of the goals).
    #[arg(long, value_name = "O.csv")]
    pub out: Option<PathBuf>,
    /// Seed of the draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// ODE solver of the model's draws (default: the weight file's).
    #[arg(long, value_parser = parse_solver)]
    pub solver: Option<Solver>,
    /// ODE steps of the model's draws (default: the weight file's).
    #[arg(long, value_name = "K")]
    pub steps: Option<u32>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Parses a solution count: 1 to 64.
fn parse_solutions(s: &str) -> Result<usize, String> {
    parse_in(s, 1, 64).map(|v| v as usize)
}

/// Parses a tolerance: a finite number above zero.
fn parse_tolerance(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}`: expected a finite number above zero")),
    }
}

/// `armflow goals`.
#[derive(Debug, Clone, Args)]
pub struct GoalsArgs {
    /// Scene file (a spatial arm).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// Goals to write: the tool goals of this many fresh collision-free configurations.
    #[arg(long, default_value_t = 1000, value_parser = parse_positive)]
    pub n: usize,
    /// pose or position.
    #[arg(long, default_value = "pose", value_parser = parse_goal_kind)]
    pub kind: GoalKind,
    /// Seed of the configurations (a stream of its own: not the training data's).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The goal CSV to write (default: stdout).
    #[arg(long, value_name = "G.csv")]
    pub out: Option<PathBuf>,
}

/// `armflow import-urdf`, in a build without the `urdf` feature: any arguments, refused with
/// a one-line error that says how to build it.
#[cfg(not(feature = "urdf"))]
#[derive(Debug, Clone, Args)]
pub struct ImportUrdfArgs {
    /// The arguments of a build with the importer (`--features urdf`).
    #[arg(
        trailing_var_arg = true,
        allow_hyphen_values = true,
        value_name = "ARGS"
    )]
    pub args: Vec<std::ffi::OsString>,
}

/// `armflow import-urdf`.
#[cfg(feature = "urdf")]
#[derive(Debug, Clone, Args)]
pub struct ImportUrdfArgs {
    /// The robot's URDF.
    #[arg(value_name = "ROBOT.urdf")]
    pub urdf: PathBuf,
    /// The link the chain starts at: the scene's world frame.
    #[arg(long, value_name = "B")]
    pub base_link: String,
    /// The link the chain ends at.
    #[arg(long, value_name = "T")]
    pub tip_link: String,
    /// Resolve `package://NAME/...` mesh paths under DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR", value_parser = armflow_urdf::numbers::package)]
    pub packages: Vec<(String, PathBuf)>,
    /// An SRDF (as `MoveIt` writes it) whose `<disable_collisions>` pairs are not checked.
    #[arg(long, value_name = "ROBOT.srdf")]
    pub srdf: Option<PathBuf>,
    /// A tool point in the tip link's frame, metres.
    #[arg(long, value_name = "x,y,z", value_parser = armflow_urdf::numbers::point, allow_hyphen_values = true)]
    pub tool: Option<[f64; 3]>,
    /// Capsules per link fitted to meshes and boxes: 1, or 2 where two are much tighter.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub capsules_per_link: u8,
    /// The scene file to write.
    #[arg(long, value_name = "SCENE.toml")]
    pub out: PathBuf,
}

/// `armflow fk`.
#[derive(Debug, Clone, Args)]
pub struct FkArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// Configurations CSV (default: stdin).
    #[arg(long, value_name = "Q.csv")]
    pub input: Option<PathBuf>,
    /// Print every capsule in the world frame instead of the tool frame.
    #[arg(long)]
    pub capsules: bool,
}

/// Which model and how to integrate it: shared by the sampling commands.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Weight file (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// Seed of all randomness.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// ODE steps (default: the weight file's).
    #[arg(long, value_name = "K")]
    pub steps: Option<u32>,
    /// ODE solver: euler, midpoint, heun or linspace-euler (default: the weight file's).
    #[arg(long, value_parser = parse_solver)]
    pub solver: Option<Solver>,
    /// The model's conditioning inputs beyond its component code, comma-separated (for a
    /// model that takes some; the shipped ones take none).
    #[arg(long, value_name = "C1,C2,...", value_parser = parse_cond, allow_hyphen_values = true)]
    pub cond: Option<Cond>,
}

/// `armflow demo`.
#[derive(Debug, Clone, Args)]
pub struct DemoArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// Weight file (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// Number of model samples evaluated.
    #[arg(long, default_value_t = 10_000, value_parser = parse_n)]
    pub n: usize,
    /// Sampling seeds: every figure is reported as the mean and range over them (one seed
    /// overstates or understates a free rate by a few tenths of a point); the figures show the
    /// first seed's samples.
    #[arg(long, alias = "seed", value_name = "S1,S2,...", value_delimiter = ',', num_args = 1.., default_value = "0,1,2")]
    pub seeds: Vec<u64>,
    /// Directory for the PNG figures and `report.json` (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out_dir: PathBuf,
}

/// `armflow train`.
#[derive(Debug, Clone, Args)]
pub struct TrainArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// The weight file to write; the loss curve goes beside it as `<out>.loss.csv`.
    #[arg(long, value_name = "W.postcard", default_value = "armflow.postcard")]
    pub out: PathBuf,
    /// Optimiser steps (default: 100,000 for two joints, 60,000 for more).
    #[arg(long, value_parser = parse_positive)]
    pub steps: Option<usize>,
    /// Noise-data pairs per step.
    #[arg(long, default_value_t = 256, value_parser = parse_positive)]
    pub batch: usize,
    /// Hidden width, 1 to 1024 (default: for two joints 40 with a component table and 48
    /// without, for more joints 96).
    #[arg(long, value_parser = parse_channels)]
    pub channels: Option<u32>,
    /// Hidden blocks, 0 to 64.
    #[arg(long, default_value_t = 3, value_parser = parse_blocks)]
    pub blocks: u32,
    /// Peak learning rate (warm-up, then cosine decay).
    #[arg(long, default_value_t = 3e-3)]
    pub lr: f64,
    /// Seed of all randomness.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Collision-free configurations to rejection-sample as training data (default: 60,000 for
    /// two joints, 200,000 for more).
    #[arg(long, value_parser = parse_n)]
    pub data: Option<usize>,
    /// Also sample this many configurations that training never sees, and report the trained
    /// network's loss on them beside its loss on as many training ones (0: none).
    #[arg(long, default_value_t = 0, value_parser = parse_n)]
    pub held_out: usize,
    /// Keep only training configurations whose clearance exceeds this (0: every free one);
    /// default: chosen on held-out data, the largest of 0.02, 0.01, 0.005, 0 (planar) or 0.05,
    /// 0.02, 0.01, 0 metres (spatial) whose data stay within 0.01 of the TV and coverage
    /// floors.
    #[arg(long)]
    pub margin: Option<f32>,
    /// Mixture components the sampler starts from: `auto` (one per connected piece of the free
    /// space, or 16 k-means clusters when it is one piece), or a count from 1 (one Gaussian, no
    /// table) to 64 found by `--component-method` (the one-hot code of the drawn component is
    /// the model's conditioning input, as wide as the table).
    #[arg(long, default_value = "auto", value_parser = parse_components)]
    pub components: ComponentCount,
    /// How an explicit `--components K` finds them: auto, pieces, kmeans or pieces+kmeans.
    #[arg(long, default_value = "auto", value_parser = parse_method)]
    pub component_method: Method,
    /// Each component's starting noise is its data's spread times this factor.
    #[arg(long, default_value_t = 1.0)]
    pub spread: f32,
    /// Pairs per exact optimal-transport assignment (1: independent pairing, as in the seed).
    #[arg(long, default_value_t = 512, value_parser = parse_n)]
    pub ot_chunk: usize,
    /// Solver the exported time table is baked for (euler, midpoint, heun, linspace-euler);
    /// with neither this nor `--sample-steps`, the cheapest solver whose samples match the
    /// best candidate's, measured on fresh samples after training (`armflow bake` without
    /// `--solver` measures the same way). Either alone: midpoint, 4 steps for the other.
    #[arg(long, value_parser = parse_solver)]
    pub solver: Option<Solver>,
    /// Solver steps the exported time table is baked for (see `--solver`).
    #[arg(long)]
    pub sample_steps: Option<u32>,
    /// Export the time embedding itself instead of a baked table (any solver, more work).
    #[arg(long)]
    pub no_bake: bool,
    /// Also write the model quantised (int8 weights, `armflow quantize`'s defaults) beside it,
    /// as `<out>` with `.int8` before its extension. Post-training quantisation: it measured
    /// within the free-rate and TV bounds on the seed scene, so no quantisation-aware training.
    #[arg(long)]
    pub int8: bool,
    /// Train a goal-conditioned model for `armflow reach` (spatial scenes): `pose` (the tool
    /// point and the last frame's orientation) or `position` (the tool point). Each training
    /// configuration is paired with its own tool goal, which becomes the conditioning input;
    /// no components and no OT pairing (both would pair across goals).
    #[arg(long, value_parser = parse_goal_kind)]
    pub goal: Option<GoalKind>,
    /// Reflow: train on a coupling made by this trained model (the teacher, an `f32` file of the
    /// same scene and goal kind, without components) instead of fresh noise: each training
    /// configuration's start is integrated by the teacher (`--reflow-steps` Euler steps) and
    /// paired with the end, refined onto the configuration's goal for a goal model and kept
    /// when valid there (collision-free, for a model without goals), else with the
    /// configuration itself. The student's straight paths then need one or two evaluations.
    #[arg(long, value_name = "TEACHER.postcard")]
    pub reflow: Option<PathBuf>,
    /// With `--reflow`: train the field at t = 0 only and bake it for one Euler step (the
    /// teacher's map in one evaluation, all of the network's capacity on it).
    #[arg(long, requires = "reflow")]
    pub one_step: bool,
    /// The teacher's Euler steps for `--reflow`.
    #[arg(long, default_value_t = 8, value_parser = parse_reflow_steps, requires = "reflow")]
    pub reflow_steps: u32,
    /// With `--one-step` and `--goal`: the weight of a pose loss beside the distillation's (0:
    /// none): each sample's tool, where the one step lands, against the row's goal (the
    /// squared position error in units of the arm's reach plus `--pose-rotation` times the
    /// squared rotation error in radians), its gradient through the arm's Jacobian.
    #[arg(long, default_value_t = 0.0, value_parser = parse_weight, requires = "one_step", requires = "goal")]
    pub pose_loss: f32,
    /// The rotation's weight within `--pose-loss` (0.05: on the Panda, at `--pose-loss 0.3`, the
    /// most valid draws of 0.01, 0.05 and 0.25, 0.25 drawing the solutions closest together).
    #[arg(long, default_value_t = crate::train::Recipe::default().pose_rotation, value_parser = parse_weight, requires = "pose_loss")]
    pub pose_rotation: f32,
    /// Print one JSON object at the end.
    #[arg(long)]
    pub json: bool,
}

/// Parses a goal kind: pose or position.
fn parse_goal_kind(s: &str) -> Result<GoalKind, String> {
    match s {
        "pose" => Ok(GoalKind::Pose),
        "position" => Ok(GoalKind::Position),
        _ => Err(format!("`{s}`: expected pose or position")),
    }
}

/// `armflow sample`.
#[derive(Debug, Clone, Args)]
pub struct SampleArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Number of configurations.
    #[arg(long, default_value_t = 1000, value_parser = parse_n)]
    pub n: usize,
    /// Output CSV (default: stdout).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// A collision screen for the model's scene (`armflow screen`): candidates it refuses are
    /// drawn again, up to its cap.
    #[arg(long, value_name = "S.screen")]
    pub screen: Option<PathBuf>,
}

/// `armflow eval`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Number of model samples.
    #[arg(long, default_value_t = 10_000, value_parser = parse_n)]
    pub n: usize,
    /// Evaluate with each of these sampling seeds and report the mean and range over them
    /// (instead of `--seed`; JSON: the summary with every seed's report under `runs`).
    #[arg(long, value_name = "S1,S2,...", value_delimiter = ',', num_args = 1.., conflicts_with = "seed")]
    pub seeds: Option<Vec<u64>>,
    /// A collision screen for the scene (`armflow screen`): the model's samples are screened
    /// and the report gives the candidates drawn per sample.
    #[arg(long, value_name = "S.screen")]
    pub screen: Option<PathBuf>,
    /// With `--screen`: its probability threshold instead of the file's (0 to 1, exclusive).
    #[arg(long, value_name = "P", value_parser = parse_probability, requires = "screen")]
    pub threshold: Option<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `armflow plot`.
#[derive(Debug, Clone, Args)]
pub struct PlotArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Directory for the PNG files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out_dir: PathBuf,
    /// Number of model samples drawn.
    #[arg(long, default_value_t = 2000, value_parser = parse_n)]
    pub n: usize,
    /// Training loss CSV `step,loss` (default: `<weights>.loss.csv` when it exists).
    #[arg(long, value_name = "CSV")]
    pub loss: Option<PathBuf>,
    /// For a goal-conditioned model: the goal, `x,y,z,qx,qy,qz,qw` (a pose: metres and a unit
    /// quaternion, world frame) or `x,y,z` (a position). The figures then show the model's
    /// samples for it, and `7-reach.png` its solutions (as `armflow reach` finds them with its
    /// defaults), the target marked.
    #[arg(long, value_name = "X,Y,Z[,QX,QY,QZ,QW]", value_parser = parse_goal,
          allow_hyphen_values = true, conflicts_with = "cond")]
    pub goal: Option<Goal>,
}

/// `armflow bake`.
#[derive(Debug, Clone, Args)]
pub struct BakeArgs {
    /// A weight file that embeds time (`armflow train --no-bake`).
    #[arg(long, value_name = "W")]
    pub weights: PathBuf,
    /// Solver to bake for: euler, midpoint, heun or linspace-euler (with `--steps`). Without
    /// both, `bake` measures Euler x 1, 2, 4, 8 and midpoint x 2, 4 on fresh samples on
    /// `--scene` and bakes the cheapest whose free rate is inside the best's 95% interval and
    /// whose TV and coverage are within 0.005 of the best.
    #[arg(long, value_parser = parse_solver, requires = "steps")]
    pub solver: Option<Solver>,
    /// Steps to bake for (with `--solver`).
    #[arg(long, value_name = "K", requires = "solver")]
    pub steps: Option<u32>,
    /// Scene the solver choice is measured on (default: the seed scene built into this
    /// binary); only without `--solver`.
    #[arg(long, value_name = "SCENE.toml", conflicts_with = "solver")]
    pub scene: Option<PathBuf>,
    /// Seed of the choice's fresh samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The baked weight file to write.
    #[arg(long, value_name = "W.postcard")]
    pub out: PathBuf,
}

/// `armflow import-torch`.
#[derive(Debug, Clone, Args)]
pub struct ImportTorchArgs {
    /// The safetensors file saved from the seed's `model.state_dict()`.
    #[arg(long, value_name = "F")]
    pub safetensors: PathBuf,
    /// The weight file to write.
    #[arg(long, value_name = "W.postcard")]
    pub out: PathBuf,
}

/// `armflow check`.
#[derive(Debug, Clone, Args)]
pub struct CheckArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// Configurations CSV (default: stdin).
    #[arg(long, value_name = "X.csv")]
    pub input: Option<PathBuf>,
}

/// `armflow info`.
#[derive(Debug, Clone, Args)]
pub struct InfoArgs {
    /// Weight file (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// The weight file as a positional argument, as earlier releases took it (`--weights` is
    /// the way every command names it).
    #[arg(value_name = "W", hide = true, conflicts_with = "weights")]
    pub file: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `armflow velocity`.
#[derive(Debug, Clone, Args)]
pub struct VelocityArgs {
    /// Weight file (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// The time at which to evaluate (a baked model knows only its table's times).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub t: f32,
    /// Configurations CSV (default: stdin).
    #[arg(long, value_name = "X.csv")]
    pub input: Option<PathBuf>,
    /// For a mixture model: the component whose field to evaluate (default: for each row, the
    /// component whose centre is nearest on the torus).
    #[arg(long, value_name = "K")]
    pub component: Option<usize>,
    /// The model's conditioning inputs beyond its component code, comma-separated.
    #[arg(long, value_name = "C1,C2,...", value_parser = parse_cond, allow_hyphen_values = true)]
    pub cond: Option<Cond>,
}

/// `armflow quantize`.
#[derive(Debug, Clone, Args)]
pub struct QuantizeArgs {
    /// The f32 weight file (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// The quantised weight file to write.
    #[arg(long, value_name = "W8.postcard")]
    pub out: PathBuf,
    /// For a goal-conditioned model: the scene whose tool goals (of fresh free configurations)
    /// calibrate it. Needed for such a model, refused for any other.
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// Activation width in bits: 16 or 8.
    #[arg(long, default_value_t = 16, value_parser = parse_act_bits)]
    pub act_bits: u8,
    /// Samples whose network evaluations calibrate the activation scales.
    #[arg(long, default_value_t = 2_000, value_parser = parse_n)]
    pub calibration: usize,
    /// Seed of the calibration draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Each activation scale maps the largest calibrated value times this to its grid's top.
    #[arg(long, default_value_t = 1.25)]
    pub headroom: f64,
    /// Keep the first hidden block instead of folding it into the input layer.
    #[arg(long)]
    pub no_fold: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Parses an activation width: 8 or 16.
fn parse_act_bits(s: &str) -> Result<u8, String> {
    match s {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("`{s}`: expected 8 or 16")),
    }
}

/// `armflow screen`.
#[derive(Debug, Clone, Args)]
pub struct ScreenArgs {
    /// Scene file (default: the seed scene built into this binary).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// The model whose samples make part of the training data and on whose fresh samples the
    /// screen is judged (default: the weights built into this binary).
    #[arg(long, value_name = "W")]
    pub weights: Option<PathBuf>,
    /// The screen file to write.
    #[arg(long, value_name = "S.screen")]
    pub out: PathBuf,
    /// Channels of every hidden layer (1 to 256).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub channels: u32,
    /// Hidden blocks after the input layer (0 to 16).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(0..=16))]
    pub blocks: u32,
    /// What the input layer sees: `periodic` (the sine and cosine of every angle) or `chain`
    /// (those and the sine and cosine of every running sum of the angles: the link directions
    /// of a planar chain). Default: `chain` on a planar scene, `periodic` on a spatial one.
    #[arg(long, value_name = "periodic|chain", value_parser = parse_screen_features)]
    pub features: Option<ScreenFeatures>,
    /// Labelled configurations to train on.
    #[arg(long, default_value_t = 400_000, value_parser = parse_n)]
    pub data: usize,
    /// The share of them drawn from the model (the rest uniform in the joint ranges).
    #[arg(long, default_value_t = 0.5, value_parser = parse_share)]
    pub model_share: f64,
    /// Optimiser steps.
    #[arg(long, default_value_t = 10_000, value_parser = parse_n)]
    pub steps: usize,
    /// Configurations per step.
    #[arg(long, default_value_t = 512, value_parser = parse_n)]
    pub batch: usize,
    /// The probability of being free at or above which a sample passes (0 to 1, exclusive).
    /// Default: chosen by measurement on fresh model samples, the highest of 0.1, 0.2, 0.3, 0.5, ...,
    /// 0.9 whose screened samples keep the TV and the coverage within 0.02 of their floors
    /// (or within 0.005 of the checked model samples', those that pass the exact check, when those are further off already).
    #[arg(long, value_parser = parse_probability)]
    pub threshold: Option<f64>,
    /// The most candidates drawn for one sample (1 to 256).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub candidates: u32,
    /// Seed of all randomness.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Parses a screen's feature kind by its name ([`ScreenFeatures::name`], every kind in code order).
fn parse_screen_features(s: &str) -> Result<ScreenFeatures, String> {
    let kinds = || (0u8..).map_while(ScreenFeatures::from_code);
    kinds().find(|f| f.name() == s).ok_or_else(|| {
        let names: Vec<&str> = kinds().map(ScreenFeatures::name).collect();
        format!("`{s}`: expected {}", names.join(" or "))
    })
}

/// Parses a probability strictly between 0 and 1.
fn parse_probability(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(p) if p > 0.0 && p < 1.0 => Ok(p),
        _ => Err(format!(
            "`{s}`: expected a probability strictly between 0 and 1"
        )),
    }
}

/// Parses a share from 0 to 1.
fn parse_share(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(p) if (0.0..=1.0).contains(&p) => Ok(p),
        _ => Err(format!("`{s}`: expected a share from 0 to 1")),
    }
}
