//! The per-tick loop: sample, validate, retry, fall back, hand on, count.
//!
//! The loop validates with any [`CollisionCheck`]: the planar [`Scene`](armflow_core::Scene)
//! or the spatial [`SpatialScene`](armflow_core::SpatialScene). The fallback draws with the
//! check's own [`uniform`](CollisionCheck::uniform), so a limited joint's fallback stays inside
//! its limits and a planar arm's draws are [`uniform_config`](armflow_core::rng::uniform_config)'s.

use armflow_core::screen::Screen;
use armflow_core::{CollisionCheck, InferenceError, Sampler, VelocityField};
use core::fmt;
use rand_core::Rng;
use serde::{Deserialize, Serialize};

/// Timestamps and observations around the work of a tick, for measuring it from outside.
///
/// The controller calls [`now`](Self::now) right before and right after every model draw and
/// hands both readings to [`sampled`](Self::sampled) with the draw's result, so a probe can sum
/// the time spent in the sampler and keep the first draws; likewise around every collision
/// check, handed to [`checked`](Self::checked). [`NoProbe`] does nothing (and its readings
/// compile away).
pub trait Probe<const N: usize> {
    /// A timestamp in the probe's own unit (nanoseconds, `SysTick` ticks, ...).
    fn now(&mut self) -> u64;
    /// One model draw ran from `start` to `end` and gave `q`.
    fn sampled(&mut self, q: &Result<[f32; N], InferenceError>, start: u64, end: u64);
    /// One collision check of `q` ran from `start` to `end` and found it `free` (or not).
    fn checked(&mut self, q: &[f32; N], free: bool, start: u64, end: u64) {
        let _ = (q, free, start, end);
    }
    /// Tick number `tick` (from 0) ran from `start` to `end` and gave `result`; called by
    /// [`run`](crate::run::run), not by [`Controller::tick_probed`].
    fn ticked(&mut self, tick: u32, result: &Result<Handoff<N>, TickError>, start: u64, end: u64) {
        let _ = (tick, result, start, end);
    }
}

/// A probe that measures nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoProbe;

impl<const N: usize> Probe<N> for NoProbe {
    fn now(&mut self) -> u64 {
        0
    }
    fn sampled(&mut self, _: &Result<[f32; N], InferenceError>, _: u64, _: u64) {}
}

/// What the controller asks before it checks a model draw: whether to check it or draw again.
///
/// [`NoGate`] checks every draw (and compiles away); a collision screen
/// ([`armflow_core::screen::Screen`]) passes the draws it predicts free and refuses the others,
/// up to its candidate cap, as [`Screen::sample`] does, so the exact check runs on fewer
/// colliding draws and the tick's model draws are more often free.
pub trait Gate<const N: usize> {
    /// Whether draw `q` goes on to the exact check.
    fn passes(&self, q: &[f32; N]) -> Result<bool, InferenceError>;
    /// The most draws one try may make (the last is checked whether it passes or not).
    fn candidates(&self) -> u32;
}

/// The gate that passes every draw: the loop without a screen.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGate;

impl<const N: usize> Gate<N> for NoGate {
    #[inline(always)]
    fn passes(&self, _: &[f32; N]) -> Result<bool, InferenceError> {
        Ok(true)
    }
    #[inline(always)]
    fn candidates(&self) -> u32 {
        1
    }
}

/// A gate that may be absent: `None` passes every draw, as [`NoGate`] does (for a loop whose
/// screen is chosen at run time).
impl<G: Gate<N>, const N: usize> Gate<N> for Option<G> {
    fn passes(&self, q: &[f32; N]) -> Result<bool, InferenceError> {
        self.as_ref().map_or(Ok(true), |g| g.passes(q))
    }
    fn candidates(&self) -> u32 {
        self.as_ref().map_or(1, Gate::candidates)
    }
}

impl<S: AsRef<[f32]>, const N: usize> Gate<N> for Screen<S, N> {
    fn passes(&self, q: &[f32; N]) -> Result<bool, InferenceError> {
        Screen::passes(self, q)
    }
    fn candidates(&self) -> u32 {
        self.arch().candidates
    }
}

/// The most model draws a tick may make (the length of the retries histogram).
pub const MAX_TRIES: usize = 8;

/// Bounds on the work of one tick: the retry budget (not joint limits, which are the core's
/// [`Limits`](armflow_core::Limits)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Model draws per tick before falling back, 1 to [`MAX_TRIES`] (clamped into that range).
    pub tries: u8,
    /// Uniform draws the fallback may make before the tick gives up.
    pub fallback_draws: u32,
}

impl Default for Budget {
    /// Four model draws, then up to 4,096 uniform draws.
    fn default() -> Self {
        Self {
            tries: 4,
            fallback_draws: 4096,
        }
    }
}

/// Counters kept across ticks, as reported in telemetry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Ticks run.
    pub ticks: u32,
    /// Configurations drawn from the model.
    pub samples_drawn: u32,
    /// Ticks whose first model draw was collision-free.
    pub first_try_valid: u32,
    /// Ticks that handed on a collision-free configuration (by the model or the fallback).
    pub valid: u32,
    /// Bucket `i`: ticks whose model draw number `i + 1` was the first collision-free one.
    pub retries_histogram: [u32; MAX_TRIES],
    /// Ticks that needed the uniform fallback.
    pub fallbacks: u32,
    /// Ticks whose fallback found nothing either.
    pub exhausted: u32,
    /// Collision checks made.
    pub collision_checks: u64,
    /// Most network evaluations any one tick made.
    pub max_nfe_per_tick: u32,
    /// Most collision checks any one tick made.
    pub max_checks_per_tick: u32,
}

impl Stats {
    /// Share of ticks whose first model draw was valid.
    pub fn first_try_valid_rate(&self) -> f64 {
        ratio(self.first_try_valid, self.ticks)
    }

    /// Share of ticks that handed on a valid configuration.
    pub fn valid_rate(&self) -> f64 {
        ratio(self.valid, self.ticks)
    }
}

fn ratio(a: u32, b: u32) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

/// What one tick hands on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handoff<const N: usize> {
    /// The collision-free configuration.
    pub q: [f32; N],
    /// Model draws this tick made.
    pub tries: u8,
    /// Whether the uniform fallback found `q`.
    pub fallback: bool,
    /// Network evaluations this tick made.
    pub nfe: u32,
    /// Collision checks this tick made.
    pub checks: u32,
}

/// Why a tick handed nothing on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum TickError {
    /// The model failed (a non-finite result, a bad time table).
    Inference(InferenceError),
    /// Neither the model draws nor the fallback found a collision-free configuration.
    Exhausted,
}

/// [`TickError::code`] of the first inference error; the others follow in the core's order.
pub const INFERENCE_ERROR_BASE: u8 = 64;

/// [`TickError::code`] of an inference error this build has no code for.
///
/// The core's `InferenceError` is `#[non_exhaustive]`, so [`inference_code`] needs a final arm:
/// a variant added to the core reports this until it is given a code of its own in that match.
pub const UNKNOWN_INFERENCE_ERROR: u8 = 79;

/// [`TickError::code`] of [`TickError::Exhausted`].
pub const EXHAUSTED: u8 = 80;

/// The telemetry code of an inference error: [`INFERENCE_ERROR_BASE`] plus its position in the
/// core's enum, or [`UNKNOWN_INFERENCE_ERROR`].
///
/// ```
/// use armflow_core::InferenceError;
/// use armflow_firmware_sim::controller::inference_code;
/// assert_eq!(inference_code(&InferenceError::NonFinite), 67);
/// ```
pub const fn inference_code(e: &InferenceError) -> u8 {
    match e {
        InferenceError::CondLength { .. } => INFERENCE_ERROR_BASE,
        InferenceError::TimeNotInTable { .. } => INFERENCE_ERROR_BASE + 1,
        InferenceError::ZeroSteps => INFERENCE_ERROR_BASE + 2,
        InferenceError::NonFinite => INFERENCE_ERROR_BASE + 3,
        // Required by `#[non_exhaustive]`: only a variant newer than this build gets here.
        _ => UNKNOWN_INFERENCE_ERROR,
    }
}

impl TickError {
    /// A one-byte code for telemetry: [`inference_code`] of the inference error, or
    /// [`EXHAUSTED`].
    ///
    /// ```
    /// use armflow_firmware_sim::controller::TickError;
    /// assert_eq!(TickError::Exhausted.code(), 80);
    /// ```
    pub const fn code(&self) -> u8 {
        match self {
            Self::Inference(e) => inference_code(e),
            Self::Exhausted => EXHAUSTED,
        }
    }
}

impl fmt::Display for TickError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Inference(e) => write!(f, "sampling failed: {e}"),
            Self::Exhausted => write!(
                f,
                "no collision-free configuration found within the tick's bounds"
            ),
        }
    }
}

impl core::error::Error for TickError {}

/// The controller's sampling loop for an `N`-joint arm, validating with check `C`, each draw
/// first put to gate `G` (none by default).
///
/// Each [`tick`](Self::tick) costs at most `tries * candidates * nfe` network evaluations (one
/// candidate a try without a gate) and `tries + fallback_draws` collision checks, uses no heap
/// and a stack frame independent of the tick's history, and is deterministic given the
/// generator's state.
pub struct Controller<'a, V: ?Sized, C: ?Sized, R, const N: usize, G: Gate<N> = NoGate> {
    field: &'a V,
    check: &'a C,
    gate: G,
    sampler: Sampler,
    rng: R,
    budget: Budget,
    stats: Stats,
}

impl<'a, V, C, R, const N: usize> Controller<'a, V, C, R, N>
where
    V: VelocityField<N> + ?Sized,
    C: CollisionCheck<N> + ?Sized,
    R: Rng,
{
    /// A controller sampling `field` with `sampler`, validating with `check`.
    pub fn new(field: &'a V, check: &'a C, sampler: Sampler, rng: R, budget: Budget) -> Self {
        let tries = budget.tries.clamp(1, MAX_TRIES as u8);
        Self {
            field,
            check,
            gate: NoGate,
            sampler,
            rng,
            budget: Budget { tries, ..budget },
            stats: Stats::default(),
        }
    }

    /// The same controller with every model draw put to `gate` first (a collision screen):
    /// each try draws until the gate passes a draw or its candidates run out, then checks it.
    ///
    /// # Example
    /// ```
    /// use armflow_core::screen::{Screen, ScreenArch, ScreenFeatures};
    /// use armflow_core::{rng::{Prng, SeedableRng}, Activation, Arm, Circle, Scene};
    /// use armflow_firmware_sim::controller::{Budget, Controller};
    /// # use armflow_core::{InferenceError, VelocityField};
    /// # use nalgebra::SVector;
    /// # struct Still;
    /// # impl VelocityField<2> for Still {
    /// #     fn velocity(&self, _: &SVector<f32, 2>, _: &[f32], _: f32)
    /// #         -> Result<SVector<f32, 2>, InferenceError> { Ok(SVector::zeros()) }
    /// # }
    /// let scene: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(1.5, 1.0, 0.5)])?;
    /// // A screen whose score is the constant 1: it passes everything.
    /// let arch = ScreenArch { joints: 2, channels: 1, blocks: 0,
    ///     features: ScreenFeatures::Periodic, activation: Activation::Relu,
    ///     threshold: 0.0, candidates: 4 };
    /// let mut p = [0.0f32; 7];
    /// p[6] = 1.0;
    /// let screen: Screen<_, 2> = Screen::new(arch, &p[..])?;
    /// let sampler = armflow_core::Sampler::new(armflow_core::Solver::Euler, 2)?;
    /// let mut c = Controller::new(&Still, &scene, sampler, Prng::seed_from_u64(7), Budget::default())
    ///     .with_gate(screen);
    /// assert!(scene.is_free(&c.tick()?.q));
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    pub fn with_gate<G: Gate<N>>(self, gate: G) -> Controller<'a, V, C, R, N, G> {
        Controller {
            field: self.field,
            check: self.check,
            gate,
            sampler: self.sampler,
            rng: self.rng,
            budget: self.budget,
            stats: self.stats,
        }
    }
}

impl<V, C, R, const N: usize, G: Gate<N>> Controller<'_, V, C, R, N, G>
where
    V: VelocityField<N> + ?Sized,
    C: CollisionCheck<N> + ?Sized,
    R: Rng,
{
    /// The statistics so far.
    pub const fn stats(&self) -> &Stats {
        &self.stats
    }

    /// The bounds in force (tries clamped into range).
    pub const fn budget(&self) -> &Budget {
        &self.budget
    }

    /// Runs one tick: up to `tries` model draws, then the fallback.
    pub fn tick(&mut self) -> Result<Handoff<N>, TickError> {
        self.tick_probed(&mut NoProbe)
    }

    /// As [`tick`](Self::tick), reporting every model draw and every collision check to
    /// `probe`.
    pub fn tick_probed<P: Probe<N> + ?Sized>(
        &mut self,
        probe: &mut P,
    ) -> Result<Handoff<N>, TickError> {
        let nfe_per_draw = self.sampler.nfe();
        let (mut nfe, mut checks) = (0u32, 0u32);
        self.stats.ticks += 1;
        let mut found = None;
        let mut tries = 0u8;
        while tries < self.budget.tries {
            tries += 1;
            let mut candidates = 0;
            let q = loop {
                let start = probe.now();
                let q = self.sampler.sample(self.field, &mut self.rng, &[]);
                let end = probe.now();
                probe.sampled(&q, start, end);
                nfe += nfe_per_draw;
                self.stats.samples_drawn += 1;
                candidates += 1;
                let q = match q {
                    Ok(q) => q,
                    Err(e) => {
                        self.finish(nfe, checks);
                        return Err(TickError::Inference(e));
                    }
                };
                if candidates >= self.gate.candidates() {
                    break q;
                }
                match self.gate.passes(&q) {
                    Ok(true) => break q,
                    Ok(false) => {}
                    Err(e) => {
                        self.finish(nfe, checks);
                        return Err(TickError::Inference(e));
                    }
                }
            };
            checks += 1;
            if Self::validate(self.check, &q, probe) {
                found = Some(q);
                break;
            }
        }
        if let Some(q) = found {
            if tries == 1 {
                self.stats.first_try_valid += 1;
            }
            self.stats.retries_histogram[tries as usize - 1] += 1;
            return Ok(self.hand_on(q, tries, false, (nfe, checks)));
        }
        self.stats.fallbacks += 1;
        for _ in 0..self.budget.fallback_draws {
            let q: [f32; N] = self.check.uniform(&mut self.rng);
            checks += 1;
            if Self::validate(self.check, &q, probe) {
                return Ok(self.hand_on(q, tries, true, (nfe, checks)));
            }
        }
        self.stats.exhausted += 1;
        self.finish(nfe, checks);
        Err(TickError::Exhausted)
    }

    /// One collision check, timed by `probe`.
    #[inline(always)]
    fn validate<P: Probe<N> + ?Sized>(check: &C, q: &[f32; N], probe: &mut P) -> bool {
        let start = probe.now();
        let free = check.is_free(q);
        let end = probe.now();
        probe.checked(q, free, start, end);
        free
    }

    /// Counts `q` as handed on and closes the tick that spent `nfe` evaluations and `checks`
    /// collision checks on it.
    fn hand_on(&mut self, q: [f32; N], tries: u8, fallback: bool, cost: (u32, u32)) -> Handoff<N> {
        let (nfe, checks) = cost;
        self.stats.valid += 1;
        self.finish(nfe, checks);
        Handoff {
            q,
            tries,
            fallback,
            nfe,
            checks,
        }
    }

    fn finish(&mut self, nfe: u32, checks: u32) {
        self.stats.collision_checks += checks as u64;
        self.stats.max_nfe_per_tick = self.stats.max_nfe_per_tick.max(nfe);
        self.stats.max_checks_per_tick = self.stats.max_checks_per_tick.max(checks);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armflow_core::Velocity;

    /// The codes are telemetry: a receiver decodes them, so they never move.
    #[test]
    fn tick_error_codes_are_fixed_and_distinct() {
        let codes = [
            TickError::Inference(InferenceError::CondLength {
                expected: 1,
                found: 0,
            }),
            TickError::Inference(InferenceError::TimeNotInTable { t_bits: 0 }),
            TickError::Inference(InferenceError::ZeroSteps),
            TickError::Inference(InferenceError::NonFinite),
            TickError::Exhausted,
        ]
        .map(|e| e.code());
        assert_eq!(codes, [64, 65, 66, 67, 80]);
        assert!(!codes.contains(&UNKNOWN_INFERENCE_ERROR));
    }

    /// A field that leaves the noise where it is, for an arm whose second joint is limited to
    /// `[0.5, 1.0]`: its draws land in the limits through the tanh map.
    struct Still(armflow_core::Limits);

    impl VelocityField<2> for Still {
        fn velocity(&self, _: &nalgebra::SVector<f32, 2>, _: &[f32], _: f32) -> Velocity<2> {
            Ok(nalgebra::SVector::zeros())
        }
        fn limits(&self) -> armflow_core::Limits {
            self.0
        }
    }

    /// A two-joint spatial arm along +x with a sphere that blocks every configuration whose
    /// first joint is near 0, so some model draws miss and the fallback runs.
    fn spatial() -> armflow_core::SpatialScene<2, 1> {
        use armflow_core::spatial::{Chain, Convention, DhJoint, Obstacle, Sphere};
        let link = DhJoint {
            a: 0.5,
            ..DhJoint::default()
        };
        let chain = Chain::new(Convention::Dh, [link; 2], [0.0; 3], None).unwrap();
        let ball = Obstacle::Sphere(Sphere::new([0.6, 0.0, 0.0], 0.5));
        armflow_core::SpatialScene::new(
            chain,
            [0.02; 2],
            None,
            [None, Some([0.5, 1.0])],
            &[ball],
            &[],
        )
        .unwrap()
    }

    /// Counts the probe's view of the checks.
    #[derive(Default)]
    struct Count {
        checks: u64,
        free: u64,
        clock: u64,
    }

    impl Probe<2> for Count {
        fn now(&mut self) -> u64 {
            self.clock += 1;
            self.clock
        }
        fn sampled(&mut self, _: &Result<[f32; 2], InferenceError>, _: u64, _: u64) {}
        fn checked(&mut self, _: &[f32; 2], free: bool, start: u64, end: u64) {
            assert_eq!(
                end,
                start + 1,
                "nothing else runs between a check's readings"
            );
            self.checks += 1;
            self.free += u64::from(free);
        }
    }

    #[test]
    fn spatial_loop_hands_on_free_configurations_inside_the_limits_and_probes_every_check() {
        use armflow_core::rng::{Prng, SeedableRng};
        let scene = spatial();
        let field = Still(CollisionCheck::joint_limits(&scene));
        let sampler = Sampler::new(armflow_core::Solver::Euler, 2).unwrap();
        let bounds = Budget {
            tries: 1,
            fallback_draws: 64,
        };
        let mut c = Controller::new(&field, &scene, sampler, Prng::seed_from_u64(5), bounds);
        let mut probe = Count::default();
        for _ in 0..500 {
            let h = c.tick_probed(&mut probe).unwrap();
            assert!(scene.is_free(&h.q), "{h:?}");
            assert!((0.5..=1.0).contains(&h.q[1]), "{h:?}");
        }
        let stats = *c.stats();
        assert!(
            stats.fallbacks > 0 && stats.first_try_valid > 0,
            "{stats:?}"
        );
        assert_eq!(probe.checks, stats.collision_checks);
        assert_eq!(probe.free, u64::from(stats.valid));
    }

    /// With a screen, each try is the core's screened draw: the loop hands on the first free
    /// one of the sequence `Screen::sample` gives on the same generator, checks only what the
    /// screen passes (or the last of a try's candidates), and counts every candidate drawn.
    #[test]
    fn a_gated_loop_checks_what_the_screen_passes_and_draws_what_the_core_draws() {
        use armflow_core::Activation;
        use armflow_core::rng::{Prng, SeedableRng};
        use armflow_core::screen::{Screen, ScreenArch};
        let scene = spatial();
        let field = Still(CollisionCheck::joint_limits(&scene));
        let sampler = Sampler::new(armflow_core::Solver::Euler, 2).unwrap();
        // Score 4 sin(q1) (one channel, relu(sin q1)): passes draws whose first joint is
        // positive, of which the sphere near q1 = 0 still blocks some.
        let arch = ScreenArch {
            joints: 2,
            channels: 1,
            blocks: 0,
            features: armflow_core::screen::ScreenFeatures::Periodic,
            activation: Activation::Relu,
            threshold: 0.5,
            candidates: 3,
        };
        let mut p = [0.0f32; 7];
        p[0] = 1.0;
        p[5] = 4.0;
        let screen: Screen<_, 2> = Screen::new(arch, &p[..]).unwrap();
        let bounds = Budget {
            tries: 2,
            fallback_draws: 64,
        };
        let mut c = Controller::new(&field, &scene, sampler, Prng::seed_from_u64(5), bounds)
            .with_gate(screen.clone());
        let mut core = Prng::seed_from_u64(5);
        let mut probe = Count::default();
        let mut candidates = 0u32;
        for _ in 0..300 {
            let h = c.tick_probed(&mut probe).unwrap();
            assert!(scene.is_free(&h.q), "{h:?}");
            // The same tick by the core's screened draw and the exact check.
            let mut expected = None;
            for _ in 0..bounds.tries {
                let s = screen.sample(&sampler, &field, &mut core, &[]).unwrap();
                candidates += s.candidates;
                if scene.is_free(&s.q) {
                    expected = Some(s.q);
                    break;
                }
            }
            match expected {
                Some(q) => assert_eq!(q.map(f32::to_bits), h.q.map(f32::to_bits)),
                None => {
                    assert!(h.fallback);
                    // The fallback drew from the controller's generator: follow it.
                    for _ in 0..h.checks - u32::from(h.tries) {
                        let _: [f32; 2] = scene.uniform(&mut core);
                    }
                }
            }
        }
        let stats = *c.stats();
        assert_eq!(stats.samples_drawn, candidates);
        assert!(stats.samples_drawn > 300 + stats.fallbacks, "{stats:?}");
        assert_eq!(probe.checks, stats.collision_checks);
    }
}
