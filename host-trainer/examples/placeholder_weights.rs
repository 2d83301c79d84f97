//! Writes a weight file of the 2-joint preset shape with random, untrained weights (seed
//! `0x5eed`, time table baked for 32 Euler steps): for tests, and for trying the toolchain
//! (`armflow info`, `armflow sample`) without training first; its samples mean nothing. The
//! output path is a required argument, so the shipped weights in `weights/` are never written over
//! by default:
//!
//! ```text
//! cargo run -p armflow-trainer --example placeholder_weights -- target/random.postcard
//! ```

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("error: missing output path; usage: placeholder_weights <OUT.postcard>");
        std::process::exit(2);
    };
    let result = armflow_trainer::weights::placeholder(0x5eed, 32)
        .and_then(|bytes| armflow_trainer::io::write_atomic(path.as_ref(), &bytes));
    if let Err(e) = result {
        eprintln!("error: {}", armflow_trainer::error::one_line(&e));
        std::process::exit(armflow_trainer::error::exit_code(&e));
    }
}
