//! Writes the placeholder default weights (random, the 2-joint preset shape, time table baked)
//! until trained weights replace them:
//!
//! ```text
//! cargo run -p armflow-trainer --example placeholder_weights -- weights/seed.postcard
//! ```

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "weights/seed.postcard".into());
    let result = armflow_trainer::weights::placeholder(0x5eed, 32)
        .and_then(|bytes| armflow_trainer::io::write_atomic(path.as_ref(), &bytes));
    if let Err(e) = result {
        eprintln!("error: {}", armflow_trainer::error::one_line(&e));
        std::process::exit(armflow_trainer::error::exit_code(&e));
    }
}
