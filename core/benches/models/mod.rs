//! The two models the batch benches time, shared by `core/benches/batch.rs` and
//! `host-trainer/benches/batch.rs` (each takes this file by its path): the shipped seed-scene
//! model and a synthetic 7-joint mixture model of the trainer's preset shape.

use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{Arch, Model, Solver, TimeConditioning, format};

static SHIPPED: &[u8] = include_bytes!("../../../weights/two-link.postcard");
static EIGHT_LINK: &[u8] = include_bytes!("../../../weights/eight-link.postcard");

/// The shipped seed-scene model's type.
pub type Shipped = Model<Vec<f32>, 2, 8, 40, 0, 3>;
/// 7 joints, 16 components: periodic features (14) and the code (16), 40 channels, 3 blocks,
/// a table baked for midpoint x 4 (the trainer's mixture preset for 7 joints).
pub type Seven = Model<Vec<f32>, 7, 30, 40, 0, 3>;

/// The shipped seed-scene model, `weights/two-link.postcard`.
pub fn shipped() -> Shipped {
    let header = format::read_header(SHIPPED).expect("shipped header");
    format::decode(SHIPPED, vec![0.0f32; header.arch.param_count()]).expect("shipped weights")
}

/// The eight-link model's architecture on 7 joints, random weights (the speed does not depend
/// on them) with a valid 16-component table, embedded and then baked for midpoint x 4.
pub fn seven() -> Seven {
    let eight = format::read_header(EIGHT_LINK).expect("header").arch;
    let arch = Arch {
        joints: 7,
        time: TimeConditioning::Embedding {
            dim: 32,
            scale: 10_000.0,
        },
        ..eight
    };
    let mut rng = Prng::seed_from_u64(1);
    let scale = 1.0 / (arch.channels as f32).sqrt();
    let mut p: Vec<f32> = (0..arch.param_count())
        .map(|_| uniform(&mut rng, -scale, scale))
        .collect();
    let (k, d) = (arch.components as usize, 7);
    let table = p.len() - k * (1 + 2 * d);
    p[table..table + k].fill(1.0 / k as f32);
    for m in &mut p[table + k..table + k + k * d] {
        *m = uniform(&mut rng, -3.0, 3.0);
    }
    p[table + k + k * d..].fill(1.0);
    let embedded: Model<_, 7, 30, 40, 32, 3> = Model::new(arch, p).expect("synthetic model");
    let (baked_arch, baked) = embedded.bake_time_table(Solver::Midpoint, 4).expect("bake");
    Model::new(baked_arch, baked).expect("baked model")
}
