//! Every malformed input the issue lists is refused with one line naming the file and the
//! element: a missing link, a chain that does not connect, a prismatic or floating joint
//! inside it, a mesh that cannot be read, is in a format not read or is empty, a non-finite
//! number.

mod common;

use armflow_urdf::{ImportError, Options, import};
use std::path::{Path, PathBuf};

/// A folder of its own for each test, removed when dropped.
fn dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("armflow-urdf-{name}-"))
        .tempdir()
        .unwrap()
}

/// A two-joint arm; `{J2}` is the second joint's type, `{XYZ}` its origin, `{MESH}` the upper
/// link's collision geometry, `{UPPER}` its limit's upper bound.
const ARM: &str = r#"<robot name="two">
  <link name="base"/>
  <link name="upper"><collision><geometry>{MESH}</geometry></collision></link>
  <link name="fore"/>
  <link name="side"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="{UPPER}" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="{J2}"><parent link="upper"/><child link="fore"/>
    <origin xyz="{XYZ}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="aside" type="revolute"><parent link="base"/><child link="side"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

/// `ARM` with the placeholders filled, written to `dir/arm.urdf`.
fn arm(dir: &Path, j2: &str, xyz: &str, mesh: &str, upper: &str) -> PathBuf {
    let text = ARM
        .replace("{J2}", j2)
        .replace("{XYZ}", xyz)
        .replace("{MESH}", mesh)
        .replace("{UPPER}", upper);
    let path = dir.join("arm.urdf");
    std::fs::write(&path, text).unwrap();
    path
}

/// The refusal of importing `urdf` from `base` to `tip`, as its one line.
fn refusal(urdf: &Path, base: &str, tip: &str) -> String {
    let e: ImportError = import(&Options::new(urdf, base, tip)).unwrap_err();
    let line = e.to_string();
    assert!(!line.contains('\n'), "{line}");
    assert!(line.starts_with(&e.file), "{line}");
    line
}

const SPHERE: &str = r#"<sphere radius="0.05"/>"#;

/// The refusal of importing, from `base` to `fore`, [`ARM`] with a revolute elbow and the
/// other placeholders as given (see [`arm`]).
fn revolute_refusal(dir: &Path, xyz: &str, mesh: &str, upper: &str) -> String {
    refusal(&arm(dir, "revolute", xyz, mesh, upper), "base", "fore")
}

#[test]
fn a_good_arm_imports() {
    let d = dir("good");
    let urdf = arm(d.path(), "revolute", "0 0 0.4", SPHERE, "2");
    assert_eq!(
        import(&Options::new(&urdf, "base", "fore"))
            .unwrap()
            .spec
            .joints(),
        2
    );
}

#[test]
fn links_and_chains() {
    let d = dir("chains");
    let urdf = arm(d.path(), "revolute", "0 0 0.4", SPHERE, "2");
    let u = urdf.display().to_string();
    assert_eq!(
        refusal(&urdf, "nope", "fore"),
        format!("{u}: --base-link: no link named `nope` in the file")
    );
    assert_eq!(
        refusal(&urdf, "base", "nope"),
        format!("{u}: --tip-link: no link named `nope` in the file")
    );
    // `side` hangs off the base, not below `upper`.
    assert_eq!(
        refusal(&urdf, "upper", "side"),
        format!("{u}: --tip-link: no chain of joints leads from link `upper` to link `side`")
    );
    assert!(refusal(&urdf, "base", "upper").contains("the chain has 1 revolute joints"));
}

#[test]
fn joints_armflow_does_not_take() {
    let d = dir("joints");
    for kind in ["prismatic", "floating", "planar"] {
        let urdf = arm(d.path(), kind, "0 0 0.4", SPHERE, "2");
        let line = refusal(&urdf, "base", "fore");
        assert!(
            line.ends_with(&format!(
                "joint `elbow`: a {kind} joint inside the chain; armflow takes revolute, \
                 continuous and fixed joints only"
            )),
            "{line}"
        );
    }
}

#[test]
fn non_finite_numbers() {
    let d = dir("numbers");
    let line = revolute_refusal(d.path(), "nan 0 0.4", SPHERE, "2");
    assert!(
        line.ends_with("joint `elbow`: origin holds a non-finite number"),
        "{line}"
    );
    // (the upper link's collision geometry, the shoulder's upper bound, what the line says)
    for (mesh, upper, says) in [
        (
            SPHERE,
            "inf",
            "joint `shoulder`: limit lower or upper is not finite",
        ),
        (
            SPHERE,
            "-3",
            "joint `shoulder`: limit lower -2 is not below upper -3",
        ),
        (
            r#"<sphere radius="NaN"/>"#,
            "2",
            "link `upper` collision 0: sphere radius must be finite",
        ),
        (
            r#"<mesh filename="m.stl" scale="1 inf 1"/>"#,
            "2",
            "link `upper` collision 0: mesh scale holds a non-finite number",
        ),
    ] {
        let line = revolute_refusal(d.path(), "0 0 0.4", mesh, upper);
        assert!(line.contains(says), "{line}");
    }
}

#[test]
fn meshes_that_cannot_be_read() {
    let d = dir("meshes");
    // The refusal of an arm whose upper link's collision is the mesh file `name`, and how a
    // line about that file starts: its path, then `: mesh: `.
    let mesh_refusal = |name: &str| {
        let mesh = format!(r#"<mesh filename="{name}"/>"#);
        let line = revolute_refusal(d.path(), "0 0 0.4", &mesh, "2");
        (line, format!("{}: mesh: ", d.path().join(name).display()))
    };
    // Missing.
    let (line, mesh) = mesh_refusal("gone.stl");
    assert!(line.starts_with(&format!("{mesh}cannot read: ")), "{line}");
    // A format mesh-loader does not read.
    std::fs::write(
        d.path().join("cloud.ply"),
        "ply\nformat ascii 1.0\nend_header\n",
    )
    .unwrap();
    let (line, mesh) = mesh_refusal("cloud.ply");
    assert!(line.starts_with(&format!("{mesh}cannot load: ")), "{line}");
    // Empty.
    std::fs::write(d.path().join("empty.stl"), "solid empty\nendsolid empty\n").unwrap();
    let (line, mesh) = mesh_refusal("empty.stl");
    assert_eq!(line, format!("{mesh}has no vertices"));
    // Garbage in a binary STL's clothing.
    std::fs::write(d.path().join("short.stl"), [0u8; 90]).unwrap();
    let (line, _) = mesh_refusal("short.stl");
    assert!(line.contains("short.stl: mesh: "), "{line}");
    // An unknown package.
    let (line, _) = mesh_refusal("package://robots/x.stl");
    assert!(
        line.ends_with("package `robots` is unknown: give --package robots=DIR"),
        "{line}"
    );
}

#[test]
fn files_that_are_not_urdf() {
    let d = dir("files");
    let path = d.path().join("not.urdf");
    std::fs::write(&path, "<robot name='x'><link name='a'></robot>").unwrap();
    assert!(refusal(&path, "a", "a").starts_with(&format!("{}: urdf: ", path.display())));
    let missing = d.path().join("missing.urdf");
    assert!(
        refusal(&missing, "a", "b")
            .starts_with(&format!("{}: urdf: cannot read: ", missing.display()))
    );
    // An SRDF that is not XML.
    let urdf = arm(d.path(), "revolute", "0 0 0.4", SPHERE, "2");
    let srdf = d.path().join("bad.srdf");
    std::fs::write(&srdf, "<robot><disable_collisions link1='a'/>").unwrap();
    let mut o = Options::new(&urdf, "base", "fore");
    o.srdf = Some(srdf.clone());
    let e = import(&o).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}: srdf: not XML", srdf.display())),
        "{e}"
    );
}
