//! Tests of `armflow_trainer::solver_choice`.

use armflow_core::Solver;
use armflow_trainer::solver_choice::{Measured, pick};

fn m(solver: Solver, steps: u32, nfe: u32, free: f64, tv: f64, coverage: f64) -> Measured {
    Measured {
        solver,
        steps,
        nfe,
        free_rate: free,
        free_rate_ci95: [free - 0.001, free + 0.001],
        tv,
        coverage,
    }
}

#[test]
fn the_cheapest_that_matches_the_best_wins_and_fidelity_is_not_traded() {
    let (e, mid) = (Solver::Euler, Solver::Midpoint);
    // (what, candidates as (solver, steps, nfe, free rate, TV, coverage), chosen)
    #[rustfmt::skip]
    let cases: [(&str, &[_], usize); 5] = [
        ("the cheapest that matches the best",
         &[(e, 1, 1, 0.990, 0.050, 0.99), (e, 2, 2, 0.9985, 0.052, 0.99), (e, 4, 4, 0.999, 0.050, 0.99)], 1),
        // Euler x 2 is inside the free-rate interval but its TV is 0.01 above the best.
        ("TV not traded for free rate", &[(e, 2, 2, 0.999, 0.060, 0.99), (e, 4, 4, 0.999, 0.050, 0.99)], 1),
        ("coverage not traded for free rate", &[(e, 2, 2, 0.999, 0.050, 0.98), (e, 4, 4, 0.999, 0.050, 0.99)], 1),
        ("equal costs keep the listed order", &[(e, 4, 4, 0.999, 0.050, 0.99), (mid, 2, 4, 0.999, 0.050, 0.99)], 0),
        ("nothing to choose from", &[], 0),
    ];
    for (what, candidates, chosen) in cases {
        let all: Vec<Measured> = candidates
            .iter()
            .map(|&(s, k, n, f, tv, c)| m(s, k, n, f, tv, c))
            .collect();
        assert_eq!(pick(&all), chosen, "{what}");
    }
}

#[test]
fn when_none_qualifies_the_faithful_ones_are_chosen_from() {
    // Measured on the UR5 cell at 96 x 3 (2026-12-18): Euler x 1 has the best free rate and a
    // pair TV 0.036 above the best; midpoint x 2 is the cheapest faithful one whose free rate
    // matches the best faithful free rate (midpoint x 4's is inside its interval but dearer).
    let ci = |c: Measured, lo: f64, hi: f64| Measured {
        free_rate_ci95: [lo, hi],
        ..c
    };
    let (e, mid) = (Solver::Euler, Solver::Midpoint);
    let all = [
        ci(m(e, 1, 1, 0.9327, 0.0838, 0.9876), 0.9292, 0.9361),
        ci(m(e, 2, 2, 0.9218, 0.0543, 0.9680), 0.9180, 0.9254),
        ci(m(e, 4, 4, 0.9104, 0.0488, 0.9790), 0.9064, 0.9143),
        ci(m(mid, 2, 4, 0.8878, 0.0486, 0.9983), 0.8834, 0.8921),
        ci(m(e, 8, 8, 0.9020, 0.0480, 0.9914), 0.8978, 0.9060),
        ci(m(mid, 4, 8, 0.8854, 0.0484, 0.9988), 0.8809, 0.8897),
    ];
    assert_eq!(pick(&all), 3);
}

#[test]
fn when_none_is_faithful_the_smallest_miss_wins() {
    // Measured on the previous release's one-Gaussian seed model: the best coverage
    // (Euler x 2) and the best TV (Euler x 8) rule out every candidate, faithful ones too;
    // Euler x 8 and midpoint x 4 miss by the same 0.0052 of coverage, and midpoint x 4 is the
    // freer.
    let all = [
        m(Solver::Euler, 1, 1, 0.8804, 0.1631, 0.9974),
        m(Solver::Euler, 2, 2, 0.9300, 0.1209, 1.0),
        m(Solver::Euler, 8, 8, 0.9643, 0.1023, 0.9948),
        m(Solver::Midpoint, 4, 8, 0.9717, 0.1037, 0.9948),
    ];
    assert_eq!(pick(&all), 3);
}
