//! The model shapes this CLI can run: **the one list to edit** is the `supported_shapes!`
//! invocation below. Each entry becomes one monomorphized `Model<Vec<f32>, D, F, C, E, L>`
//! behind the object-safe [`DynModel`] trait, chosen at run time from a weight file's header.

use anyhow::Result;
use armflow_core::format::Header;
use armflow_core::mixture::Components;
use armflow_core::rng::Prng;
use armflow_core::{
    Arch, DecodeError, InferenceError, Model, Sampler, Solver, Start, VelocityField, format,
};
use nalgebra::SVector;

/// Hidden width of the trainer's presets.
pub const PRESET_CHANNELS: usize = 48;
/// Hidden blocks of the trainer's presets.
pub const PRESET_BLOCKS: usize = 3;
/// Time-embedding width of the trainer's presets before baking (for debugging unbaked models).
pub const PRESET_EMBEDDING: usize = 32;
/// Hidden width of the trainer's mixture presets: narrower than [`PRESET_CHANNELS`] so that the
/// component inputs (`K x C` weights) still leave the file within 32 KiB up to 8 joints and 32
/// components (measured: quality at 40 channels matches 48 on the seed scene).
pub const MIXTURE_CHANNELS: usize = 40;
/// The component counts this build runs for every joint count 2 to 8 (each is a compiled model
/// shape, `F = 2D + K`, with [`MIXTURE_CHANNELS`]); 1 means no table.
pub const COMPONENT_COUNTS: [usize; 5] = [1, 4, 8, 16, 32];

/// A model shape `(D, F, C, E, L)`: joints, input width, channels, time-embedding width (0 for a
/// baked time table) and blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    /// Joints `D`.
    pub joints: usize,
    /// Input-projection width `F`.
    pub input: usize,
    /// Channels `C`.
    pub channels: usize,
    /// Time-embedding width `E` (0 with a time table).
    pub time_dim: usize,
    /// Blocks `L`.
    pub blocks: usize,
}

impl Shape {
    /// The shape an architecture needs.
    pub const fn of(arch: &Arch) -> Self {
        Self {
            joints: arch.joints as usize,
            input: arch.input_width() as usize,
            channels: arch.channels as usize,
            time_dim: arch.time_dim() as usize,
            blocks: arch.blocks as usize,
        }
    }
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "(D={}, F={}, C={}, E={}, L={})",
            self.joints, self.input, self.channels, self.time_dim, self.blocks
        )
    }
}

/// A loaded model of any supported shape, with slice-based entry points that run the core's
/// monomorphized code (the run-time-shaped face of the core's `Model`; the core's
/// `VelocityField` is the compile-time one).
pub trait DynModel: Send + Sync {
    /// The architecture from the weight file.
    fn arch(&self) -> &Arch;
    /// The parameters, in the core's tensor order.
    fn params(&self) -> &[f32];
    /// The component table, for a mixture model.
    fn components(&self) -> Option<Components<'_>>;
    /// The core's [`Model::table_times`]: the time points of a baked table.
    fn table_times(&self) -> Option<&[f32]>;
    /// The core's [`Model::check_grid`]: whether the model can run `solver` over `steps`.
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError>;
    /// The core's `v(x, c, t)`; `x` has exactly `D` values and `cond` the model's whole
    /// conditioning input (a component's one-hot code included).
    fn velocity(&self, x: &[f32], cond: &[f32], t: f32) -> Result<Vec<f32>, InferenceError>;
    /// Draws one configuration with the core's sampler into `out` (`D` values).
    fn sample(
        &self,
        sampler: &Sampler,
        rng: &mut Prng,
        out: &mut [f32],
    ) -> Result<(), InferenceError>;
    /// Draws where one sample starts, as `Sampler::start` does: the point (into `x0`, `D`
    /// values) and the component drawn, if the model has a table.
    fn start(&self, rng: &mut Prng, x0: &mut [f32]) -> Option<usize>;
    /// Integrates from a start with the core's sampler, calling `observe(t, x)` with the
    /// unwrapped state as `Sampler::integrate_start` does; writes the wrapped end point.
    fn integrate_start(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        component: Option<usize>,
        observe: &mut dyn FnMut(f32, &[f32]),
        out: &mut [f32],
    ) -> Result<(), InferenceError>;
    /// The core's [`Model::bake_time_table`]: the architecture and parameters of this model with
    /// its time term baked into a table for `solver` and `steps`.
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>), InferenceError>;
    /// Integrates many starts at once (`x0`: one start of `D` values per entry of `components`;
    /// `out`: `D` values per start): bit for bit what [`integrate_start`](Self::integrate_start)
    /// gives for each start. The core's models run the block integrator on this CPU's widest
    /// vectors ([`crate::batch`]); the default integrates the starts one by one.
    fn integrate_batch(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        components: &[Option<usize>],
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let d = self.arch().joints as usize;
        let rows = x0
            .chunks_exact(d)
            .zip(components)
            .zip(out.chunks_exact_mut(d));
        for ((x, &k), q) in rows {
            self.integrate_start(sampler, x, k, &mut |_, _| {}, q)?;
        }
        Ok(())
    }
}

impl<const D: usize, const F: usize, const C: usize, const E: usize, const L: usize> DynModel
    for Model<Vec<f32>, D, F, C, E, L>
{
    fn arch(&self) -> &Arch {
        Self::arch(self)
    }
    fn params(&self) -> &[f32] {
        Self::params(self)
    }
    fn components(&self) -> Option<Components<'_>> {
        self.component_table()
    }
    fn table_times(&self) -> Option<&[f32]> {
        Self::table_times(self)
    }
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        Self::check_grid(self, solver, steps)
    }
    fn velocity(&self, x: &[f32], cond: &[f32], t: f32) -> Result<Vec<f32>, InferenceError> {
        let x = SVector::<f32, D>::from_fn(|i, _| x[i]);
        Ok(VelocityField::velocity(self, &x, cond, t)?
            .as_slice()
            .to_vec())
    }
    fn sample(
        &self,
        sampler: &Sampler,
        rng: &mut Prng,
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let q: [f32; D] = sampler.sample(self, rng, &[])?;
        out[..D].copy_from_slice(&q);
        Ok(())
    }
    fn start(&self, rng: &mut Prng, x0: &mut [f32]) -> Option<usize> {
        let s: Start<D> = Sampler::start(self, rng);
        x0[..D].copy_from_slice(&s.x0);
        s.component
    }
    fn integrate_start(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        component: Option<usize>,
        observe: &mut dyn FnMut(f32, &[f32]),
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let start = Start {
            x0: core::array::from_fn(|i| x0[i]),
            component,
        };
        let q = sampler.integrate_start(self, &start, &[], |t, x| observe(t, x))?;
        out[..D].copy_from_slice(&q);
        Ok(())
    }
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>), InferenceError> {
        self.bake_time_table(solver, steps)
    }
}

/// A model whose [`DynModel::integrate_batch`] runs the core's block integrator on this CPU's
/// widest vectors ([`crate::batch`]); every other method is the model's own.
///
/// Only the shapes the CLI samples in bulk (baked time tables) are wrapped: each wrapped shape
/// compiles the block integrator once per instruction set, which is most of this crate's build
/// time. The others integrate their starts one by one, with the same bits.
struct Batched<const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>(
    Model<Vec<f32>, D, F, C, E, L>,
);

impl<const D: usize, const F: usize, const C: usize, const E: usize, const L: usize> DynModel
    for Batched<D, F, C, E, L>
{
    fn arch(&self) -> &Arch {
        DynModel::arch(&self.0)
    }
    fn params(&self) -> &[f32] {
        DynModel::params(&self.0)
    }
    fn components(&self) -> Option<Components<'_>> {
        DynModel::components(&self.0)
    }
    fn table_times(&self) -> Option<&[f32]> {
        DynModel::table_times(&self.0)
    }
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        DynModel::check_grid(&self.0, solver, steps)
    }
    fn velocity(&self, x: &[f32], cond: &[f32], t: f32) -> Result<Vec<f32>, InferenceError> {
        DynModel::velocity(&self.0, x, cond, t)
    }
    fn sample(
        &self,
        sampler: &Sampler,
        rng: &mut Prng,
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        DynModel::sample(&self.0, sampler, rng, out)
    }
    fn start(&self, rng: &mut Prng, x0: &mut [f32]) -> Option<usize> {
        DynModel::start(&self.0, rng, x0)
    }
    fn integrate_start(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        component: Option<usize>,
        observe: &mut dyn FnMut(f32, &[f32]),
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        DynModel::integrate_start(&self.0, sampler, x0, component, observe, out)
    }
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>), InferenceError> {
        DynModel::bake(&self.0, solver, steps)
    }
    fn integrate_batch(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        components: &[Option<usize>],
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let starts: Vec<Start<D>> = x0
            .chunks_exact(D)
            .zip(components)
            .map(|(x, &component)| Start {
                x0: core::array::from_fn(|i| x[i]),
                component,
            })
            .collect();
        let mut q = vec![[0.0f32; D]; starts.len()];
        crate::batch::integrate(&self.0, sampler, &starts, &mut q)?;
        for (dst, src) in out.chunks_exact_mut(D).zip(&q) {
            dst.copy_from_slice(src);
        }
        Ok(())
    }
}

/// `m` behind [`DynModel`]: `batched` with the block integrator, `single` without.
macro_rules! boxed {
    (batched, $m:expr) => {
        Box::new(Batched($m))
    };
    (single, $m:expr) => {
        Box::new($m)
    };
}

/// Declares the supported shapes: generates [`SUPPORTED`] and the decoder that dispatches on them.
macro_rules! supported_shapes {
    ($( $what:literal => $kind:ident ($d:expr, $f:expr, $c:expr, $e:expr, $l:expr) ),* $(,)?) => {
        /// Every supported shape, with what it is for.
        pub const SUPPORTED: &[(Shape, &str)] = &[
            $((Shape { joints: $d, input: $f, channels: $c, time_dim: $e, blocks: $l }, $what)),*
        ];

        /// The monomorphized model of `arch`'s shape over `params`; `None` when unsupported.
        fn build_shape(arch: Arch, params: Vec<f32>)
            -> Result<Option<Box<dyn DynModel>>, DecodeError>
        {
            let shape = Shape::of(&arch);
            $(
                if shape == (Shape { joints: $d, input: $f, channels: $c, time_dim: $e, blocks: $l }) {
                    let m = Model::<Vec<f32>, { $d }, { $f }, { $c }, { $e }, { $l }>::new(
                        arch, params)?;
                    return Ok(Some(boxed!($kind, m)));
                }
            )*
            Ok(None)
        }
    };
}

// The one list to edit (`batched`: sampled in bulk through the block integrator, see
// [`Batched`]). Presets use periodic features (F = 2D, plus K for a component table's
// one-hot code: see `COMPONENT_COUNTS`) and, once baked, a time table.
supported_shapes! {
    "the seed's network (import-torch)" => single (2, 2, 512, 512, 5),
    "preset, baked" => batched (2, 4, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (2, 4, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (3, 6, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (3, 6, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (4, 8, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (4, 8, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (5, 10, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (5, 10, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (6, 12, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (6, 12, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (7, 14, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (7, 14, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "preset, baked" => batched (8, 16, PRESET_CHANNELS, 0, PRESET_BLOCKS),
    "preset, embedding" => single (8, 16, PRESET_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (2, 8, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (2, 8, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (3, 10, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (3, 10, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (4, 12, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (4, 12, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (5, 14, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (5, 14, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (6, 16, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (6, 16, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (7, 18, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (7, 18, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 4 components, baked" => batched (8, 20, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 4 components, embedding" => single (8, 20, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (2, 12, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (2, 12, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (3, 14, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (3, 14, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (4, 16, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (4, 16, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (5, 18, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (5, 18, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (6, 20, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (6, 20, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (7, 22, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (7, 22, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 8 components, baked" => batched (8, 24, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 8 components, embedding" => single (8, 24, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (2, 20, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (2, 20, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (3, 22, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (3, 22, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (4, 24, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (4, 24, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (5, 26, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (5, 26, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (6, 28, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (6, 28, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (7, 30, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (7, 30, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 16 components, baked" => batched (8, 32, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 16 components, embedding" => single (8, 32, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (2, 36, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (2, 36, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (3, 38, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (3, 38, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (4, 40, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (4, 40, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (5, 42, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (5, 42, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (6, 44, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (6, 44, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (7, 46, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (7, 46, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
    "mixture preset, 32 components, baked" => batched (8, 48, MIXTURE_CHANNELS, 0, PRESET_BLOCKS),
    "mixture preset, 32 components, embedding" => single (8, 48, MIXTURE_CHANNELS, PRESET_EMBEDDING, PRESET_BLOCKS),
}

/// Whether this build can run a model of `shape`.
pub fn is_supported(shape: Shape) -> bool {
    SUPPORTED.iter().any(|(s, _)| *s == shape)
}

/// The supported shapes as one line, for error messages.
pub fn supported_list() -> String {
    let v: Vec<String> = SUPPORTED.iter().map(|(s, _)| s.to_string()).collect();
    v.join(", ")
}

/// Refuses an architecture this CLI cannot run: conditioning inputs beyond a component code (it
/// passes none), or a shape that is not compiled in (naming the supported ones).
pub fn check_supported(arch: &Arch) -> Result<()> {
    if arch.cond != arch.components {
        anyhow::bail!(
            "the model takes {} conditioning inputs beyond its component code; this CLI passes none",
            arch.cond - arch.components
        );
    }
    let shape = Shape::of(arch);
    if !is_supported(shape) {
        anyhow::bail!(
            "model shape {shape} is not supported by this build; supported: {}",
            supported_list()
        );
    }
    Ok(())
}

/// The model of `arch` over `params` (checked as the core's `Model::new` checks them), behind
/// [`DynModel`]: for a model the trainer holds in memory, with no weight file in between.
pub fn model(arch: Arch, params: Vec<f32>) -> Result<Box<dyn DynModel>> {
    check_supported(&arch)?;
    match build_shape(arch, params)? {
        Some(m) => Ok(m),
        None => anyhow::bail!("internal: shape {} listed but not built", Shape::of(&arch)),
    }
}

/// Decodes a weight file into the model type its header asks for, reading the header (and
/// checking the CRC) once: the header and the model.
///
/// Errors: the core's decode error, or an unsupported shape (naming the supported ones), or
/// conditioning inputs beyond a component code (this CLI passes none).
pub fn decode(bytes: &[u8]) -> Result<(Header, Box<dyn DynModel>)> {
    let header = format::read_header(bytes)?;
    check_supported(&header.arch)?;
    let mut params = vec![0.0; header.arch.param_count()];
    format::read_params(bytes, &header, &mut params)?;
    Ok((header, model(header.arch, params)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_holds_the_seed_and_every_preset() {
        assert!(is_supported(Shape::of(&Arch::published())));
        for d in 2..=8 {
            for e in [0, PRESET_EMBEDDING] {
                let s = Shape {
                    joints: d,
                    input: 2 * d,
                    channels: PRESET_CHANNELS,
                    time_dim: e,
                    blocks: PRESET_BLOCKS,
                };
                assert!(is_supported(s), "{s}");
            }
        }
        assert_eq!(SUPPORTED.len(), 15 + 2 * 7 * (COMPONENT_COUNTS.len() - 1));
        // A valid file of another shape is refused with the list, on one line.
        let arch = Arch {
            channels: 16,
            ..Arch::published()
        };
        let bytes = format::encode(&arch, &vec![0.0; arch.param_count()]).unwrap();
        let e = decode(&bytes).err().unwrap().to_string();
        assert!(
            e.starts_with("model shape (D=2, F=2, C=16, E=512, L=5) is not supported by this build; supported: (D=2, F=2, C=512"),
            "{e}"
        );
        assert!(!e.contains('\n'));
        assert!(supported_list().starts_with("(D=2, F=2, C=512, E=512, L=5), "));
    }
}
