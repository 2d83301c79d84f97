//! Fixed-step ODE solvers: their time grids and their cost in network evaluations.

/// A fixed-step scheme for integrating dx/dt = v(x, t) from t = 0 to t = 1.
///
/// With `K` steps of `dt = 1/K`:
///
/// | solver | evaluates v at | network evaluations |
/// |---|---|---|
/// | `Euler` | `t_k = k/K` | K |
/// | `LinspaceEuler` | linspace(0, 1, K), as the write-up's notebook does (last step starts at t = 1) | K |
/// | `Midpoint` | `t_k`, then `t_k + dt/2` | 2K |
/// | `Heun` | `t_k`, then `t_{k+1}` | 2K |
///
/// # Example
/// ```
/// use armflow_core::Solver;
/// assert_eq!(Solver::Heun.nfe(4), 8);
/// assert_eq!(Solver::Euler.time(1, 4), 0.25);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Forward Euler on `t_k = k/K`.
    Euler,
    /// Forward Euler evaluated on linspace(0, 1, K) with dt = 1/K, reproducing the write-up's notebook.
    LinspaceEuler,
    /// The explicit midpoint rule (second order).
    Midpoint,
    /// Heun's method, the explicit trapezoidal rule (second order).
    Heun,
}

impl Solver {
    /// Every solver, in code order.
    pub const ALL: [Self; 4] = [Self::Euler, Self::LinspaceEuler, Self::Midpoint, Self::Heun];

    /// The code stored in a weight file's header.
    pub const fn code(self) -> u8 {
        match self {
            Self::Euler => 0,
            Self::LinspaceEuler => 1,
            Self::Midpoint => 2,
            Self::Heun => 3,
        }
    }

    /// The solver for a header code.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Euler),
            1 => Some(Self::LinspaceEuler),
            2 => Some(Self::Midpoint),
            3 => Some(Self::Heun),
            _ => None,
        }
    }

    /// The name used on command lines: `euler`, `linspace-euler`, `midpoint`, `heun`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Euler => "euler",
            Self::LinspaceEuler => "linspace-euler",
            Self::Midpoint => "midpoint",
            Self::Heun => "heun",
        }
    }

    /// The solver for a command-line name (see [`name`](Self::name)).
    ///
    /// # Example
    /// ```
    /// use armflow_core::Solver;
    /// assert_eq!(Solver::from_name("heun"), Some(Solver::Heun));
    /// assert_eq!(Solver::from_name("rk4"), None);
    /// assert_eq!(Solver::from_name("seed-euler"), Some(Solver::LinspaceEuler));
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            // The name it had before "seed" was kept for the generator's seed alone.
            "seed-euler" => Some(Self::LinspaceEuler),
            _ => Self::ALL.into_iter().find(|s| s.name() == name),
        }
    }

    /// Network evaluations per step.
    pub const fn evals_per_step(self) -> u32 {
        match self {
            Self::Euler | Self::LinspaceEuler => 1,
            Self::Midpoint | Self::Heun => 2,
        }
    }

    /// Network evaluations for a whole sample of `steps` steps.
    pub const fn nfe(self, steps: u32) -> u32 {
        self.evals_per_step().saturating_mul(steps)
    }

    /// The time at which step `k` of `steps` starts (its first evaluation).
    pub fn time(self, k: u32, steps: u32) -> f32 {
        match self {
            Self::Euler | Self::Midpoint | Self::Heun => grid(k, steps),
            Self::LinspaceEuler => linspace(k, steps),
        }
    }

    /// Every time at which the solver evaluates the field over `steps` steps, in order.
    ///
    /// A time-conditioning table baked for a model must hold each of these.
    ///
    /// # Example
    /// ```
    /// use armflow_core::Solver;
    /// let mut ts = [0.0f32; 4];
    /// let mut i = 0;
    /// Solver::Midpoint.for_each_time(2, |t| { ts[i] = t; i += 1; });
    /// assert_eq!(ts, [0.0, 0.25, 0.5, 0.75]);
    /// ```
    pub fn for_each_time(self, steps: u32, mut f: impl FnMut(f32)) {
        for k in 0..steps {
            f(self.time(k, steps));
            match self {
                Self::Euler | Self::LinspaceEuler => {}
                Self::Midpoint => f(half_grid(k, steps)),
                Self::Heun => f(grid(k + 1, steps)),
            }
        }
    }

    /// Checks that `has(t)` holds for every time the solver evaluates at over `steps` steps
    /// (a baked time table holds them all), so a sampler that does not fit a model is refused
    /// before its first sample: [`InferenceError::ZeroSteps`](crate::InferenceError::ZeroSteps) for no steps, else
    /// [`InferenceError::TimeNotInTable`](crate::InferenceError::TimeNotInTable) naming the first missing time.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{InferenceError, Solver};
    /// let table = [0.0f32, 0.5];
    /// let has = |t: f32| table.iter().any(|s| s.to_bits() == t.to_bits());
    /// assert!(Solver::Euler.check_times(2, has).is_ok());
    /// assert_eq!(Solver::Midpoint.check_times(1, has), Ok(()));
    /// assert_eq!(Solver::Euler.check_times(4, has),
    ///     Err(InferenceError::TimeNotInTable { t_bits: 0.25f32.to_bits() }));
    /// ```
    pub fn check_times(
        self,
        steps: u32,
        has: impl Fn(f32) -> bool,
    ) -> Result<(), crate::InferenceError> {
        if steps == 0 {
            return Err(crate::InferenceError::ZeroSteps);
        }
        let mut missing = None;
        self.for_each_time(steps, |t| {
            if missing.is_none() && !has(t) {
                missing = Some(t);
            }
        });
        match missing {
            Some(t) => Err(crate::InferenceError::TimeNotInTable {
                t_bits: t.to_bits(),
            }),
            None => Ok(()),
        }
    }
}

/// k / K in `f32`, the grid every solver but `LinspaceEuler` uses.
pub(crate) fn grid(k: u32, steps: u32) -> f32 {
    k as f32 / steps as f32
}

/// (2k + 1) / 2K, the midpoint of step k.
pub(crate) fn half_grid(k: u32, steps: u32) -> f32 {
    (2 * k + 1) as f32 / (2 * steps) as f32
}

/// The k-th of `steps` evenly spaced points from 0 to 1 inclusive, computed as `PyTorch`'s
/// `linspace` does on the CPU (from the nearer end, so both ends are exact).
fn linspace(k: u32, steps: u32) -> f32 {
    if steps < 2 {
        return 0.0;
    }
    let step = 1.0 / (steps - 1) as f32;
    if k < steps / 2 {
        k as f32 * step
    } else {
        1.0 - (steps - 1 - k) as f32 * step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        assert_eq!(Solver::LinspaceEuler.time(0, 5), 0.0);
        assert_eq!(Solver::LinspaceEuler.time(4, 5), 1.0);
        assert_eq!(Solver::LinspaceEuler.time(2, 5), 0.5);
        assert_eq!(Solver::LinspaceEuler.time(0, 1), 0.0);
        let mut n = 0;
        Solver::Heun.for_each_time(3, |_| n += 1);
        assert_eq!(n, 6);
        for s in Solver::ALL {
            assert_eq!(Solver::from_code(s.code()), Some(s));
        }
        assert_eq!(Solver::from_code(9), None);
    }
}
