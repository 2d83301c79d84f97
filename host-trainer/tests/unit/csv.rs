//! Tests of `armflow_trainer::csv`.

use armflow_trainer::csv::{header, read_configs, write_rows};
use armflow_trainer::error::exit_code;

#[test]
fn round_trips_bit_exactly() {
    let flat = [0.1f32, -3.125_001, 1e-30, 2.5, f32::MIN_POSITIVE, -0.0];
    let mut buf = Vec::new();
    write_rows(&mut buf, &header("theta", 2), &flat, 2).unwrap();
    let text = String::from_utf8(buf.clone()).unwrap();
    assert!(
        text.starts_with("theta1,theta2\n1e-1,-3.125001e0\n"),
        "{text}"
    );
    let back = read_configs(&buf[..], 2, "x").unwrap();
    assert_eq!(
        back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        flat.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    // No header, blank lines and spaces are fine.
    let back = read_configs(&b"0.5, 1\n\n2,3\n"[..], 2, "x").unwrap();
    assert_eq!(back, vec![0.5, 1.0, 2.0, 3.0]);
}

#[test]
fn errors_name_the_line() {
    let e = read_configs(&b"theta1,theta2\n0.1,0.2\n0.3\n"[..], 2, "in.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "in.csv: line 3: expected 2 columns (one per joint), found 1"
    );
    assert_eq!(exit_code(&e), 2);
    let e = read_configs(&b"theta1,theta2,theta3\n"[..], 2, "in.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "in.csv: line 1: expected 2 columns (one per joint), found 3"
    );
    let e = read_configs(&b"0.1,0.2\n0.3,abc\n"[..], 2, "in.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "in.csv: line 2: column 2 is not a number: `abc`"
    );
    let e = read_configs(&b"0.1,inf\n"[..], 2, "in.csv").unwrap_err();
    assert_eq!(e.to_string(), "in.csv: line 1: column 2 is not finite");
}
