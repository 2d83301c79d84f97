//! Tests of `armflow_trainer::plot::loss`.

use armflow_trainer::plot::read_loss;

#[test]
fn loss_csv_errors_name_the_line() {
    let d = crate::common::scratch("loss", "csv");
    let p = d.join("l.csv");
    std::fs::write(&p, "step,loss\n0,1.5\n10,0.5\n").unwrap();
    assert_eq!(read_loss(&p).unwrap(), vec![(0.0, 1.5), (10.0, 0.5)]);
    std::fs::write(&p, "step,loss\n0,1.5\n10\n").unwrap();
    let e = read_loss(&p).unwrap_err().to_string();
    assert!(
        e.ends_with("line 3: expected `step,loss` with two finite numbers"),
        "{e}"
    );
}
