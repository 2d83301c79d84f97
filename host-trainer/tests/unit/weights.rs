//! Tests of `armflow_trainer::weights`.

use armflow_core::Solver;
use armflow_trainer::error::exit_code;
use armflow_trainer::weights::{LoadedWeights, parse_solver, placeholder};

#[test]
fn shipped_default_decodes() {
    let w = LoadedWeights::load(None).unwrap();
    assert_eq!(w.arch().channels, 40);
    assert!(w.sampler(None, None).is_ok());
}

#[test]
fn placeholder_is_deterministic_and_baked() {
    let a = placeholder(1, 32).unwrap();
    assert_eq!(a, placeholder(1, 32).unwrap());
    let w = LoadedWeights::from_bytes(&a, "p").unwrap();
    assert_eq!(w.table_times().map(<[f32]>::len), Some(32));
    assert!(w.sampler(Some(Solver::Euler), Some(16)).is_ok());
    let e = w.sampler(Some(Solver::Midpoint), Some(32)).unwrap_err();
    assert_eq!(exit_code(&e), 2);
    assert!(e.to_string().contains("lacks"), "{e}");
}

#[test]
fn bad_files_are_input_errors() {
    let Err(e) = LoadedWeights::from_bytes(b"nope", "w.postcard") else {
        panic!("decoded garbage")
    };
    assert!(e.to_string().starts_with("w.postcard: "), "{e}");
    assert_eq!(exit_code(&e), 2);
    assert_eq!(parse_solver("heun"), Ok(Solver::Heun));
    assert!(parse_solver("rk4").unwrap_err().contains("linspace-euler"));
}
