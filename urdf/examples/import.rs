//! Imports a URDF as `armflow import-urdf` does and prints the scene's arm (to stdout) and how
//! long the import took (to stderr), for timing the importer alone:
//!
//! ```sh
//! cargo run --release -p armflow-urdf --example import -- ROBOT.urdf BASE TIP [NAME=DIR] [SRDF]
//! ```

use armflow_urdf::{Options, import, numbers};
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [urdf, base, tip, rest @ ..] = args.as_slice() else {
        eprintln!("usage: import ROBOT.urdf BASE TIP [NAME=DIR] [SRDF]");
        std::process::exit(2);
    };
    let mut o = Options::new(Path::new(urdf), base, tip);
    for a in rest {
        match numbers::package(a) {
            Ok((name, dir)) => {
                o.packages.insert(name, dir);
            }
            Err(_) => o.srdf = Some(a.into()),
        }
    }
    let start = std::time::Instant::now();
    match import(&o) {
        Ok(i) => {
            eprintln!("imported in {:.3} s", start.elapsed().as_secs_f64());
            print!("{}", i.scene);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
