//! One module per subcommand; each `run` takes the parsed arguments, writes its output and
//! returns errors for `main` to print.

pub mod bake;
pub mod check;
pub mod demo;
pub mod eval;
pub mod fk;
pub mod import_torch;
#[cfg(feature = "urdf")]
pub mod import_urdf;
pub mod info;
pub mod plot;
pub mod quantize;
pub mod reach;
pub mod sample;
pub mod screen;
pub mod train;
pub mod velocity;
