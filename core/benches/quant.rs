//! Host speed of the quantised model: placeholder until the shipped file exists.
fn main() {}
