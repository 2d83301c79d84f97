//! A trained network sampled on the host as it is, for networks the core's weight format does
//! not hold (a block [`Variant`](super::net::Variant)): the core's sampler draws the starts
//! (its component table and noise, from the same stream as a weight file's model), the
//! network integrates them by Euler steps in batches, and the core's limits map the ends.

use super::net::{Net, Tape};
use super::{Mixture, inputs, one_hot};
use anyhow::{Result, ensure};
use armflow_core::mixture::Components;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arch, InferenceError, Limits, Sampler, Solver, Velocity, VelocityField};
use nalgebra::SVector;

/// A trained network with its component table and limits: a [`VelocityField`] of the host.
///
/// # Example
/// ```
/// use armflow_trainer::train::{Recipe, Given, net::Variant, train_field};
/// use armflow_core::{Sampler, Solver};
/// let recipe = Recipe {
///     channels: 8, blocks: 1, steps: 20, ot_chunk: 1, residual: true,
///     variant: Variant { film: true, norm: true },
///     ..Recipe::default()
/// };
/// let data = [0.1f32, -0.2, 0.3, 0.4, -0.5, 0.6];
/// let field = train_field(&data, 2, &recipe, Given::default(), |_| {}, |_, _| {})?;
/// let q = field.sample(&Sampler::new(Solver::Euler, 4)?, 5, 0)?;
/// assert_eq!(q.len(), 10);
/// # Ok::<(), anyhow::Error>(())
/// ```
pub struct Field {
    arch: Arch,
    net: Net,
    mixture: Option<Mixture>,
    limits: Limits,
}

impl Field {
    /// The field of a trained `net` of `arch` (time embedded), with its `mixture` (the table
    /// it was trained with) and `limits`.
    ///
    /// # Errors
    /// A table the core would refuse, or an architecture without a time embedding.
    pub fn new(arch: Arch, net: Net, mixture: Option<Mixture>, limits: Limits) -> Result<Self> {
        ensure!(arch.time_dim() > 0, "a host field needs a time embedding");
        if let Some(m) = &mixture {
            Components::new(arch.joints as usize, &m.weights, &m.means, &m.scales)
                .map_err(|e| anyhow::anyhow!("the component table: {e}"))?;
        }
        Ok(Self {
            arch,
            net,
            mixture,
            limits,
        })
    }

    /// The architecture the network extends.
    pub const fn arch(&self) -> &Arch {
        &self.arch
    }

    /// Parameters of the network (its block variant's included).
    pub fn param_count(&self) -> usize {
        self.net.tensors.iter().map(Vec::len).sum()
    }

    /// `n` configurations (flat), started as `n` calls of the core's `Sampler::sample` on one
    /// `Prng::seed_from_u64(seed)` stream start them and integrated by `sampler`, which must
    /// be Euler, in batches on every core.
    ///
    /// # Errors
    /// Another solver, a joint count outside 2-8, a non-finite end.
    pub fn sample(&self, sampler: &Sampler, n: usize, seed: u64) -> Result<Vec<f32>> {
        ensure!(
            sampler.solver() == Solver::Euler,
            "a host field integrates by Euler steps"
        );
        let d = self.arch.joints as usize;
        let mut rng = Prng::seed_from_u64(seed);
        let (mut x, mut labels) = (vec![0.0f32; n * d], Vec::with_capacity(n));
        crate::with_joints!(d, D => {
            for row in x.chunks_exact_mut(d) {
                let s = Sampler::start::<_, _, D>(self, &mut rng);
                row.copy_from_slice(&s.x0);
                labels.push(s.component.map_or(0, |k| k as u32));
            }
        });
        let k = self.mixture.as_ref().map_or(0, |m| m.k);
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
        let per = n.div_ceil(threads.max(1)).max(1);
        std::thread::scope(|scope| -> Result<()> {
            let handles: Vec<_> = x
                .chunks_mut(per * d)
                .zip(labels.chunks(per))
                .map(|(x, labels)| scope.spawn(move || self.integrate(sampler, x, labels, k)))
                .collect();
            crate::sampling::join_all(handles, "sampling").map(drop)
        })?;
        for q in x.chunks_exact_mut(d) {
            ensure!(q.iter().all(|v| v.is_finite()), "a non-finite sample");
            self.limits.finish(q);
        }
        Ok(x)
    }

    /// Euler steps of the rows `x` (components `labels` of `k`) in batches of [`BATCH`].
    fn integrate(&self, sampler: &Sampler, x: &mut [f32], labels: &[u32], k: usize) -> Result<()> {
        let d = self.arch.joints as usize;
        let mut tape = Tape::default();
        let steps = sampler.steps();
        let dt = 1.0 / steps as f32;
        for (x, labels) in x.chunks_mut(BATCH * d).zip(labels.chunks(BATCH)) {
            let cond = one_hot(labels, k);
            for step in 0..steps {
                let t = vec![sampler.solver().time(step, steps); labels.len()];
                let (feat, emb) = inputs(&self.arch, x, &cond, &t)?;
                self.net.forward(&feat, &emb, &mut tape);
                for (x, v) in x.iter_mut().zip(&tape.out) {
                    *x += v * dt;
                }
            }
        }
        Ok(())
    }
}

/// Rows integrated by one pass of the network.
const BATCH: usize = 1024;

impl<const D: usize> VelocityField<D> for Field {
    fn velocity(&self, x: &SVector<f32, D>, cond: &[f32], t: f32) -> Velocity<D> {
        let expected = self.arch.cond as usize;
        if cond.len() != expected || D != self.arch.joints as usize {
            return Err(InferenceError::CondLength {
                expected,
                found: cond.len(),
            });
        }
        let (feat, emb) =
            inputs(&self.arch, x.as_slice(), cond, &[t]).map_err(|_| InferenceError::NonFinite)?;
        let mut tape = Tape::default();
        self.net.forward(&feat, &emb, &mut tape);
        let v = SVector::<f32, D>::from_column_slice(&tape.out);
        if v.iter().all(|a| a.is_finite()) {
            Ok(v)
        } else {
            Err(InferenceError::NonFinite)
        }
    }

    fn components(&self) -> Option<Components<'_>> {
        let m = self.mixture.as_ref()?;
        Components::new(self.arch.joints as usize, &m.weights, &m.means, &m.scales).ok()
    }

    fn limits(&self) -> Limits {
        self.limits
    }
}
