//! Reach, host against firmware: `armflow reach` (the trainer's CLI, a run-time-shaped model)
//! and the firmware loop's [`Reacher`] (the same file decoded by the core) keep the same
//! solutions for the same goals and seed, bit for bit, with model starts and with the baseline.

use armflow_core::model::Dyn;
use armflow_core::reach::{Request, request_seed};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{DynModel, Sampler, format};
use armflow_firmware_sim::reach::{ReachFailure, Reacher, Starts};
use armflow_trainer::commands::reach::read_goals;
use common::reach::{PANDA, PANDA_POSE, host_solutions, panda_goals};
use std::path::PathBuf;

mod common {
    pub mod reach;
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn host_and_firmware_keep_the_same_solutions() {
    let dir = std::env::temp_dir().join(format!("armflow-reach-x-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let goals = dir.join("g.csv");
    panda_goals(&goals, 12);
    let weights = PANDA_POSE;
    let scene_path = PANDA;
    let bytes = std::fs::read(root().join(weights)).unwrap();
    let header = format::read_header(&bytes).unwrap();
    let model: DynModel<Vec<f32>, 7> =
        format::decode::<_, 7, Dyn>(&bytes, vec![0.0; header.arch.param_count()]).unwrap();
    let spec = armflow_scene_file::read_spatial(&root().join(scene_path)).unwrap();
    let scene = spec
        .build::<7, { armflow_scene_file::MAX_OBSTACLES }>()
        .unwrap();
    let sampler = Sampler::for_model(model.arch()).unwrap();
    let reacher = Reacher::new(
        &model,
        &scene,
        sampler,
        model.arch().goal,
        Request::default(),
    );
    let list = read_goals(&goals).unwrap();
    for (starts, baseline) in [(Starts::Model, false), (Starts::Uniform, true)] {
        let host = host_solutions(&goals, baseline, 4);
        let mut firmware = Vec::new();
        for (row, goal) in list.iter().enumerate() {
            let mut rng = Prng::seed_from_u64(request_seed(4, row as u64));
            match reacher.serve::<_, 8>(goal, &mut rng, starts) {
                Ok(found) => firmware.extend(
                    found
                        .kept
                        .iter()
                        .map(|q| (row, q.iter().map(|v| v.to_bits()).collect::<Vec<_>>())),
                ),
                Err(ReachFailure::Unsolved { .. }) => {}
                Err(e) => panic!("goal {row}: {e}"),
            }
        }
        assert!(!host.is_empty(), "{starts:?}: no solutions at all");
        assert_eq!(host, firmware, "{starts:?}");
    }
}
