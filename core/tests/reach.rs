//! Reaching a pose on the Franka Panda chain: the refinement from nearby and faraway starts,
//! its limits and its cap, and a whole request on the Panda-like scene.

mod chains;

use armflow_core::Limits;
use armflow_core::reach::{Goal, GoalKind, ReachError, Refine, Request, Tolerance, distance};
use armflow_core::rng::{Prng, SeedableRng};
use chains::{PANDA_LIMITS, PANDA_READY, panda, panda_scene};

fn limits() -> Limits {
    Limits::new(&PANDA_LIMITS.map(Some)).unwrap()
}

#[test]
fn a_nearby_start_reaches_the_pose_in_a_few_steps() {
    let chain = panda();
    let truth = [0.3, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7];
    let goal = Goal::of_frame(&chain.tool_frame(&truth), GoalKind::Pose);
    let start = [0.35, -0.45, 0.25, -1.95, 0.05, 1.65, 0.75];
    let r = Refine::default()
        .run(&chain, &limits(), &goal, start)
        .unwrap();
    assert!(r.reached, "{r:?}");
    assert!(r.iterations <= 5, "{r:?}");
    let tol = Tolerance::default();
    assert!(r.error.position_norm() <= tol.position && r.error.rotation_norm() <= tol.rotation);
    assert!(r.start_error.position_norm() > r.error.position_norm());
    // Already there: no step.
    let r = Refine::default()
        .run(&chain, &limits(), &goal, truth)
        .unwrap();
    assert_eq!(r.iterations, 0);
    // Franka's ready pose, from 0.05 rad off on every joint.
    let goal = Goal::of_frame(&chain.tool_frame(&PANDA_READY), GoalKind::Pose);
    let start = PANDA_READY.map(|q| q + 0.05);
    assert!(
        Refine::default()
            .run(&chain, &limits(), &goal, start)
            .unwrap()
            .reached
    );
}

#[test]
fn steps_stay_inside_the_limits_and_the_cap_holds() {
    let chain = panda();
    // A goal out of reach: the refinement runs to its cap.
    let goal = Goal::position([3.0, 0.0, 0.5]).unwrap();
    let r = Refine {
        iterations: 7,
        ..Refine::default()
    };
    let start = [0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0];
    let out = r.run(&chain, &limits(), &goal, start).unwrap();
    assert!(!out.reached);
    assert_eq!(out.iterations, 7);
    assert!(limits().contains(&out.q), "{:?}", out.q);
    let bad = r.run(&chain, &limits(), &goal, [f32::NAN; 7]);
    assert_eq!(bad, Err(ReachError::NonFinite));
}

/// Goals whose solutions have the Panda's fourth joint on its upper bound, from starts with
/// that joint already there and the others off by up to 0.5 rad: a step that would push the
/// joint further out leaves it where it is and moves the others, so every start arrives
/// (leaving the clamp to undo that joint's share of each step, 62 of these 100 did).
#[test]
fn a_joint_on_its_bound_gives_way_to_the_others() {
    let chain = panda();
    let mut rng = Prng::seed_from_u64(11);
    let mut uniform = |lo: f32, hi: f32| lo + (hi - lo) * armflow_core::rng::uniform01(&mut rng);
    let hi = PANDA_LIMITS[3][1];
    let mut reached = 0;
    for _ in 0..100 {
        let truth: [f32; 7] = core::array::from_fn(|i| {
            let [lo, up] = PANDA_LIMITS[i];
            if i == 3 {
                hi
            } else {
                uniform(lo + 0.4, up - 0.4)
            }
        });
        let goal = Goal::of_frame(&chain.tool_frame(&truth), GoalKind::Pose);
        let start: [f32; 7] = core::array::from_fn(|i| {
            if i == 3 {
                hi
            } else {
                truth[i] + uniform(-0.5, 0.5)
            }
        });
        let r = Refine::default()
            .run(&chain, &limits(), &goal, start)
            .unwrap();
        assert!(limits().contains(&r.q));
        reached += usize::from(r.reached);
    }
    assert!(reached >= 90, "{reached} of 100 reached");
}

/// Random restarts (uniform starts) on the Panda-like scene: every kept solution meets the
/// goal within the tolerance, is free and inside the limits, and the kept ones are distinct.
#[test]
fn a_request_keeps_valid_distinct_solutions() {
    let scene = panda_scene();
    let chain = panda();
    let mut rng = Prng::seed_from_u64(3);
    let mut solved = 0;
    for g in 0..10 {
        let q = scene.uniform(&mut rng);
        if !scene.is_free(&q) {
            continue;
        }
        let goal = Goal::of_frame(&chain.tool_frame(&q), GoalKind::Pose);
        let request = Request {
            draws: 32,
            refine: Refine {
                iterations: 30,
                ..Refine::default()
            },
            ..Request::default()
        };
        let mut draws = Prng::seed_from_u64(100 + g);
        let found = request
            .solve::<7, 8, 8>(&scene, &goal, || Ok(scene.uniform(&mut draws)))
            .unwrap();
        assert!(found.draws <= 32 && found.kept.len() <= 8);
        assert!(found.valid_draws as usize >= found.kept.len());
        solved += usize::from(!found.kept.is_empty());
        for (i, k) in found.kept.iter().enumerate() {
            assert!(scene.is_free(k) && limits().contains(k));
            assert!(
                goal.error(&chain.tool_frame(k))
                    .within(&Tolerance::default())
            );
            for other in &found.kept[..i] {
                assert!(distance(&limits(), other, k) >= 0.05);
            }
        }
    }
    assert!(solved >= 3, "{solved}");
}
