//! Reach, host against firmware: `armflow reach` (the trainer's CLI, a run-time-shaped model)
//! and the firmware loop's [`Reacher`] (the same file decoded by the core) keep the same
//! solutions for the same goals and seed, bit for bit, with model starts and with the baseline,
//! for the Panda's f32 goal models (pose and position goals) and their quantised copies.

use armflow_core::model::Dyn;
use armflow_core::quant::{self, DynQuantModel};
use armflow_core::reach::GoalKind;
use armflow_core::reach::{Request, request_seed};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arch, Condition, DynModel, Sampler, format};
use armflow_firmware_sim::reach::{ReachFailure, Reacher, Starts};
use armflow_trainer::commands::reach::read_goals;
use common::reach::{
    PANDA, PANDA_POSE, PANDA_POSE_INT8, PANDA_POSITION, PANDA_POSITION_INT8, host_solutions,
    panda_goals,
};
use std::path::{Path, PathBuf};

mod common {
    pub mod reach;
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn host_and_firmware_keep_the_same_solutions() {
    let dir = tempfile::Builder::new()
        .prefix("armflow-reach-x-")
        .tempdir()
        .unwrap();
    for (kind, f32_file, int8_file) in [
        (GoalKind::Pose, PANDA_POSE, PANDA_POSE_INT8),
        (GoalKind::Position, PANDA_POSITION, PANDA_POSITION_INT8),
    ] {
        let goals = dir.path().join(format!("{kind:?}.csv"));
        panda_goals(&goals, 12, kind);
        let bytes = std::fs::read(root().join(f32_file)).unwrap();
        let header = format::read_header(&bytes).unwrap();
        assert_eq!(header.arch.goal.map(|g| g.kind), Some(kind), "{f32_file}");
        let model: DynModel<Vec<f32>, 7> =
            format::decode::<_, 7, Dyn>(&bytes, vec![0.0; header.arch.param_count()]).unwrap();
        same_solutions(&model, model.arch(), f32_file, &goals);
        // The quantised copy, as the firmware links it by default.
        let bytes = std::fs::read(root().join(int8_file)).unwrap();
        let model: DynQuantModel<Vec<u8>, 7> = quant::decode(bytes).unwrap();
        same_solutions(&model, model.arch(), int8_file, &goals);
    }
}

/// The firmware loop's solutions with `model` (of architecture `arch`, decoded from the file
/// `weights`) for `goals`, against `armflow reach`'s with the same file: equal, bit for bit,
/// from model starts and from uniform ones.
fn same_solutions(model: &impl Condition<7>, arch: &Arch, weights: &str, goals: &Path) {
    let spec = armflow_scene_file::read_spatial(&root().join(PANDA)).unwrap();
    let scene = spec
        .build::<7, { armflow_scene_file::MAX_OBSTACLES }>()
        .unwrap();
    let sampler = Sampler::for_model(arch).unwrap();
    let reacher = Reacher::new(model, &scene, sampler, arch.goal, Request::default());
    let list = read_goals(goals).unwrap();
    for (starts, baseline) in [(Starts::Model, false), (Starts::Uniform, true)] {
        let host = host_solutions(goals, weights, baseline, 4);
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
                Err(e) => panic!("{weights}, goal {row}: {e}"),
            }
        }
        assert!(
            !host.is_empty(),
            "{weights}, {starts:?}: no solutions at all"
        );
        assert_eq!(host, firmware, "{weights}, {starts:?}");
    }
}
