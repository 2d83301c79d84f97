//! Tests of `armflow_trainer::reflow` and of training on a given coupling.

use armflow_core::format;
use armflow_core::reach::{Goal, GoalKind, Tolerance};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Sampler, Solver};
use armflow_trainer::commands::train::goal_data;
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::model::from_params;
use armflow_trainer::reflow::couple;
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::train::{Given, Recipe, train};
use armflow_trainer::weights::LoadedWeights;
use std::path::Path;

fn ur5() -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/ur5-cell.toml");
    LoadedScene::load(Some(&path)).unwrap()
}

/// A short run's recipe: narrow, one Gaussian, fresh pairs.
fn short(limits: armflow_core::Limits, steps: usize) -> Recipe {
    Recipe {
        channels: 24,
        steps,
        batch: 64,
        ot_chunk: 1,
        log_every: 50,
        limits,
        ..Recipe::default()
    }
}

/// Every pair whose end is the teacher's holds a valid solution of its configuration's goal
/// (within the tolerance, inside the limits, collision-free); every other pair keeps the
/// configuration itself; the report counts the first kind; the coupling is reproducible.
#[test]
fn a_goal_teachers_kept_ends_are_valid_solutions_and_the_rest_are_the_data() {
    let scene = ur5();
    let d = scene.joints();
    let limits = scene.check.limits();
    let mut rng = Prng::seed_from_u64(5);
    let data =
        rejection_sample(&*scene.check, 240, &mut rng, Rejection::default(), |_| {}).unwrap();
    let goal = goal_data(&scene, &data, GoalKind::Pose).unwrap();
    let mut latent = data.clone();
    for q in latent.chunks_exact_mut(d) {
        limits.to_latent(q);
    }
    let given = Given {
        goal: Some(&goal),
        ..Given::default()
    };
    let t = train(&latent, d, &short(limits, 300), given, |_| {}, |_, _| {}).unwrap();
    let bytes = format::encode(&t.arch, &t.params).unwrap();
    let teacher = LoadedWeights::from_bytes(&bytes, "teacher").unwrap();
    let sampler = Sampler::new(Solver::Euler, 4).unwrap();
    let keep = Rejection::default();
    let c = couple(&scene, &teacher, &sampler, &data, Some(&goal), keep, 9).unwrap();
    assert_eq!(c.report.pairs, 240);
    assert_eq!((c.report.solver, c.report.steps), ("euler", 4));
    let mut from_teacher = 0;
    for ((end, own), own_latent) in c
        .ends
        .chunks_exact(d)
        .zip(data.chunks_exact(d))
        .zip(latent.chunks_exact(d))
    {
        if end == own_latent {
            continue;
        }
        from_teacher += 1;
        let mut q = end.to_vec();
        limits.finish(&mut q);
        let (p, r) = scene.check.tool_pose(own);
        let (pq, rq) = scene.check.tool_pose(&q);
        let frame = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(nalgebra::Vector3::from(pq)),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                rq[3], rq[0], rq[1], rq[2],
            )),
        );
        let e = Goal::pose(p, r).unwrap().error(&frame);
        // The latent round trip moves a joint by about an ulp of its angle.
        let tol = Tolerance::default();
        assert!(e.position_norm() <= tol.position * 1.01, "{e:?}");
        assert!(e.rotation_norm() <= tol.rotation * 1.01, "{e:?}");
        assert!(scene.check.is_free(&q));
        assert!(limits.contains(&q));
    }
    assert_eq!(from_teacher, c.report.teacher_ends);
    assert!(
        from_teacher > 0,
        "the teacher's draws refine onto some goals"
    );
    let again = couple(&scene, &teacher, &sampler, &data, Some(&goal), keep, 9).unwrap();
    assert_eq!((&again.starts, &again.ends), (&c.starts, &c.ends));

    // With the data's margin, only the solutions as clear as the data are kept, from the same
    // starts.
    let margin = 0.05;
    let clear = Rejection {
        margin: Some(margin),
    };
    let m = couple(&scene, &teacher, &sampler, &data, Some(&goal), clear, 9).unwrap();
    assert_eq!(m.starts, c.starts);
    assert!(m.report.teacher_ends < c.report.teacher_ends);
    for (end, own_latent) in m.ends.chunks_exact(d).zip(latent.chunks_exact(d)) {
        if end != own_latent {
            let mut q = end.to_vec();
            limits.finish(&mut q);
            assert!(scene.check.margin_clearance(&q) > margin * 0.99);
        }
    }

    // A teacher trained without goals is refused for a goal student, naming both.
    let plain = train(
        &latent,
        d,
        &short(limits, 5),
        Given::default(),
        |_| {},
        |_, _| {},
    )
    .unwrap();
    let plain = LoadedWeights {
        name: "plain".into(),
        header: teacher.header,
        field: from_params(plain.arch, plain.params).unwrap(),
    };
    let e = couple(&scene, &plain, &sampler, &data, Some(&goal), keep, 9).unwrap_err();
    assert_eq!(
        e.to_string(),
        "plain: the teacher is conditioned on no goal but the student on pose"
    );
}

/// Training on given starts regresses the straight path from each to its configuration: with
/// every start one fixed step from its configuration, the trained field is that step
/// everywhere, where fresh noise trains a field that depends on the point.
#[test]
fn given_starts_replace_fresh_noise() {
    let scene = LoadedScene::load(None).unwrap();
    let d = scene.joints();
    let mut rng = Prng::seed_from_u64(2);
    let data =
        rejection_sample(&*scene.check, 500, &mut rng, Rejection::default(), |_| {}).unwrap();
    let shift = [0.4f32, -0.3];
    let starts: Vec<f32> = data
        .chunks_exact(d)
        .flat_map(|q| [q[0] - shift[0], q[1] - shift[1]])
        .collect();
    let recipe = short(armflow_core::Limits::NONE, 600);
    let run = |starts: Option<&[f32]>, one_step: bool| {
        let given = Given {
            starts,
            ..Given::default()
        };
        let recipe = Recipe {
            one_step,
            ..recipe.clone()
        };
        let t = train(&data, d, &recipe, given, |_| {}, |_, _| {}).unwrap();
        from_params(t.arch, t.params).unwrap()
    };
    // The largest error of the field against the shift at three points, at each of `times`.
    let worst = |m: &dyn armflow_trainer::model::HostModel, times: &[f32]| {
        let mut worst = 0.0f32;
        for x in [[0.5, 1.0], [-2.0, 0.3], [1.5, -2.5]] {
            for &t in times {
                let v = m.velocity(&x, &[], t).unwrap();
                worst = worst.max((v[0] - shift[0]).abs().max((v[1] - shift[1]).abs()));
            }
        }
        worst
    };
    let given = run(Some(&starts), false);
    let fresh = run(None, false);
    assert!(worst(&*given, &[0.1, 0.5, 0.9]) < 0.1);
    assert!(worst(&*fresh, &[0.1, 0.5, 0.9]) > 0.3);
    // Trained at t = 0 alone, the field learns the step there.
    let one = run(Some(&starts), true);
    assert!(worst(&*one, &[0.0]) < 0.1, "{}", worst(&*one, &[0.0]));
}
