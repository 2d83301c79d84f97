//! Tests of `armflow_trainer::error`.

use armflow_trainer::error::{exit_code, input, one_line};

#[test]
fn input_errors_exit_with_two() {
    let e = input("bad scene").context("while loading");
    assert_eq!(exit_code(&e), 2);
    assert_eq!(one_line(&e), "while loading: bad scene");
    assert_eq!(exit_code(&anyhow::anyhow!("inference failed")), 1);
}
