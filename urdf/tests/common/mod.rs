//! The robots the tests import: the vendored Panda and UR5 (as the shipped scenes are), the
//! Panda's primitive-geometry URDF, and a made-up arm that is not shipped.

#![allow(dead_code)]

use armflow_urdf::{Import, Options, import};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The crate's test data.
pub fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests")
}

/// A robot to import: its options and its name.
pub struct Robot {
    /// What the tests call it.
    pub name: &'static str,
    /// The import.
    pub options: Options,
}

fn vendored(urdf: &str, base: &str, tip: &str, srdf: Option<&str>) -> Options {
    let root = data().join("example-robot-data");
    let mut o = Options::new(&root.join(urdf), base, tip);
    o.packages.insert("example-robot-data".into(), root.clone());
    o.srdf = srdf.map(|s| root.join(s));
    o
}

/// The Panda to its flange, with its SRDF, as `scenes/panda-urdf.toml` is imported.
pub fn panda() -> Robot {
    Robot {
        name: "panda",
        options: vendored(
            "robots/panda_description/urdf/panda.urdf",
            "panda_link0",
            "panda_link8",
            Some("robots/panda_description/srdf/panda.srdf"),
        ),
    }
}

/// The UR5 to `tool0`, with its SRDF, as `scenes/ur5-urdf.toml` is imported.
pub fn ur5() -> Robot {
    Robot {
        name: "ur5",
        options: vendored(
            "robots/ur_description/urdf/ur5_robot.urdf",
            "base_link",
            "tool0",
            Some("robots/ur_description/srdf/ur5.srdf"),
        ),
    }
}

/// The Panda described by spheres and cylinders, without its SRDF (the 10^4-draw rule).
pub fn panda_primitives() -> Robot {
    Robot {
        name: "panda (primitives)",
        options: vendored(
            "robots/panda_description/urdf/panda_collision.urdf",
            "panda_link0",
            "panda_link8",
            None,
        ),
    }
}

/// The made-up arm of `tests/arms/`, from its world link (a fixed joint folded into the first
/// origin) to its tool centre point (two fixed joints folded into the tip), with a tool point.
pub fn twist6() -> Robot {
    let mut options = Options::new(&data().join("arms/twist6.urdf"), "world", "tcp");
    options.tool = Some([0.0, 0.01, 0.02]);
    Robot {
        name: "twist6",
        options,
    }
}

/// Every robot.
pub fn all() -> Vec<Robot> {
    vec![panda(), ur5(), panda_primitives(), twist6()]
}

/// `robot` imported (once per test binary: the tests share the imports).
pub fn imported(robot: &Robot) -> Import {
    static CACHE: Mutex<Vec<(&'static str, Import)>> = Mutex::new(Vec::new());
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, i)) = cache.iter().find(|(n, _)| *n == robot.name) {
        return i.clone();
    }
    let i = import(&robot.options).unwrap_or_else(|e| panic!("{}: {e}", robot.name));
    cache.push((robot.name, i.clone()));
    i
}
