//! Tests of the pose loss: `DynCheck::pose_loss`'s gradient, and training with it.

use armflow_core::reach::{Goal, GoalKind};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::commands::train::goal_data;
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::model::from_params;
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::train::{Given, Poses, Recipe, train};
use std::path::Path;

fn scene(name: &str) -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}.toml"));
    LoadedScene::load(Some(&path)).unwrap()
}

/// A tool pose as `DynCheck::tool_pose` gives it, as a frame.
fn frame((p, r): ([f32; 3], [f32; 4])) -> nalgebra::Isometry3<f32> {
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(nalgebra::Vector3::from(p)),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            r[3], r[0], r[1], r[2],
        )),
    )
}

/// `DynCheck::pose_loss` is the weighted squared pose error, and its gradient the error's
/// through the Jacobian: exact for the position (against central differences, on the Panda's
/// modified-DH chain with a tool and the UR5's standard DH one), for the rotation to first order
/// in the error (close to the goal); a position goal has no rotation term; a planar arm has no
/// pose loss.
#[test]
fn the_pose_loss_gradient_matches_differences() {
    for name in ["panda-shelf", "ur5-cell"] {
        let check = scene(name).check;
        let n = check.joints();
        let q: Vec<f32> = (0..n).map(|i| 0.3 + 0.17 * i as f32).collect();
        let near: Vec<f32> = q.iter().map(|v| v + 0.05).collect();
        let (p, r) = check.tool_pose(&near);
        let goal = Goal::pose(p, r).unwrap();
        for (weights, tol) in [([1.0, 0.0], 0.01), ([0.0, 1.0], 0.05)] {
            let mut grad = vec![0.0f32; n];
            let value = check.pose_loss(&goal, &q, weights, &mut grad).unwrap();
            let e = goal.error(&frame(check.tool_pose(&q)));
            let direct =
                weights[0] * e.position.norm_squared() + weights[1] * e.rotation.norm_squared();
            assert!((value - direct).abs() <= 1e-6, "{name}: {value} {direct}");
            let scale = grad.iter().fold(0.0f32, |m, g| m.max(g.abs()));
            assert!(scale > 0.0, "{name}");
            let (h, mut worst) = (1e-3f32, 0.0f32);
            let mut scratch = vec![0.0f32; n];
            for j in 0..n {
                let mut at = |s: f32| {
                    let mut x = q.clone();
                    x[j] += s;
                    check.pose_loss(&goal, &x, weights, &mut scratch).unwrap()
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                worst = worst.max((fd - grad[j]).abs() / scale);
            }
            assert!(worst < tol, "{name} {weights:?}: {worst}");
        }
        let position = Goal::of_frame(&frame((p, r)), GoalKind::Position);
        let mut grad = vec![0.0f32; n];
        let both = check
            .pose_loss(&position, &q, [1.0, 1.0], &mut grad)
            .unwrap();
        let alone = check
            .pose_loss(&position, &q, [1.0, 0.0], &mut grad)
            .unwrap();
        assert_eq!(both, alone, "{name}");
    }
    let planar = LoadedScene::load(None).unwrap().check;
    let goal = Goal::position([1.0, 0.0, 0.0]).unwrap();
    assert_eq!(
        planar.pose_loss(&goal, &[0.0, 0.0], [1.0, 1.0], &mut [0.0; 2]),
        None
    );
}

/// A one-step model trained with the pose loss lands its samples nearer their goals than the
/// same run without it (the UR5, a fixed coupling of fresh noise to free configurations, so
/// the distillation alone can only learn their mean); the loss needs the goals and the arm.
#[test]
fn the_pose_loss_pulls_one_step_samples_onto_their_goals() {
    let scene = scene("ur5-cell");
    let d = scene.joints();
    let mut rng = Prng::seed_from_u64(4);
    let data =
        rejection_sample(&*scene.check, 256, &mut rng, Rejection::default(), |_| {}).unwrap();
    let goal = goal_data(&scene, &data, GoalKind::Pose).unwrap();
    let mut starts = vec![0.0f32; data.len()];
    armflow_core::rng::fill_normal(&mut rng, &mut starts);
    let recipe = |pose_loss: f32| Recipe {
        channels: 32,
        steps: 600,
        batch: 64,
        ot_chunk: 1,
        log_every: 100,
        one_step: true,
        pose_loss,
        limits: scene.check.limits(),
        ..Recipe::default()
    };
    let poses = Poses {
        check: &*scene.check,
        goals: &goal.goals,
    };
    let given = Given {
        goal: Some(&goal),
        starts: Some(&starts),
        poses: Some(poses),
        ..Given::default()
    };
    // The mean pose loss (the recipe's weights) of the one-step samples from the coupling's
    // starts against their configurations' goals.
    let landing = |pose_loss: f32| {
        let t = train(&data, d, &recipe(pose_loss), given, |_| {}, |_, _| {}).unwrap();
        let m = from_params(t.arch, t.params).unwrap();
        let w = goal.encoding.kind.encoded_width();
        let weights = [
            1.0 / goal.encoding.reach.powi(2),
            Recipe::default().pose_rotation,
        ];
        let mut sum = 0.0f32;
        for (i, x0) in starts.chunks_exact(d).enumerate() {
            let v = m.velocity(x0, &goal.cond[i * w..(i + 1) * w], 0.0).unwrap();
            let q: Vec<f32> = x0.iter().zip(&v).map(|(x, v)| x + v).collect();
            let mut grad = vec![0.0f32; d];
            sum += scene
                .check
                .pose_loss(&goal.goals[i], &q, weights, &mut grad)
                .unwrap();
        }
        sum / (data.len() / d) as f32
    };
    let (without, with) = (landing(0.0), landing(1.0));
    assert!(with < 0.8 * without, "{with} against {without}");

    let no_arm = Given {
        poses: None,
        ..given
    };
    let e = train(&data, d, &recipe(1.0), no_arm, |_| {}, |_, _| {}).unwrap_err();
    assert_eq!(
        e.to_string(),
        "a pose loss needs each configuration's goal and the arm"
    );
}
