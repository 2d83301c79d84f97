//! The scene half of the build script: the scene file, read and checked by
//! `armflow-scene-file` and turned into the core's plain data by it
//! ([`armflow_scene_file::SpatialSpec::core_parts`]), written into `built.rs` as constants. No
//! conversion is generated: `check()` is one call of the core's builder
//! (`SpatialScene::from_parts`, `Scene::from_links`), the one the host runner and the trainer
//! reach through the scene-file crate, so the image builds the same value at boot.
//!
//! A planar scene becomes `Check = Scene<JOINTS, M>` (`LINKS`, `OBSTACLES`); a spatial one
//! `Check = SpatialScene<JOINTS, M>` (`PARTS`: the chain in its convention, base, tool,
//! capsules, limits, spheres and boxes, skipped pairs), `M` the scene's obstacle count (at
//! least 1). The image holds the one type its scene needs, so it carries one check's code.

use armflow_core::spatial::{Capsule, Convention, DhJoint, Obstacle, Origin, UrdfJoint};
use armflow_scene_file::{CoreParts, PlanarSpec, SceneSpec};
use std::path::Path;

/// An item of `built.rs` and its doc comment.
pub type Item = (String, String);

/// Joints of the scene's arm.
pub fn joints(scene: &SceneSpec) -> usize {
    scene.joints()
}

/// The items of a scene: its path, its data, its check's type and `check()`.
pub fn items(scene: &SceneSpec, path: &Path) -> Vec<Item> {
    let mut items = vec![(
        "The scene file the firmware is built for.".into(),
        format!(
            "pub const SCENE_PATH: &str = {:?};",
            path.display().to_string()
        ),
    )];
    match scene {
        SceneSpec::Planar(p) => items.extend(planar(p)),
        SceneSpec::Spatial(s) => items.extend(spatial(&s.core_parts())),
        _ => panic!(
            "{}: a scene of a kind this firmware does not drive",
            path.display()
        ),
    }
    items
}

/// The items both kinds of scene declare: the kind, the obstacle capacity, the check's type
/// and `check()`, which calls the core's builder `build` on the constants.
fn check_items(kind: &str, obstacles: usize, ty: &str, build: &str) -> Vec<Item> {
    vec![
        (
            "Whether the scene is a spatial arm (else a planar one).".into(),
            format!("pub const SPATIAL: bool = {};", kind == "spatial"),
        ),
        (
            "The scene's kind, as the image reports it.".into(),
            format!("pub const SCENE_KIND: &str = {kind:?};"),
        ),
        (
            "Obstacle capacity of the scene type (the scene's count, at least 1).".into(),
            format!("pub const OBSTACLE_CAPACITY: usize = {};", obstacles.max(1)),
        ),
        (
            "The collision check the firmware validates with.".into(),
            format!("pub type Check = {ty}<JOINTS, OBSTACLE_CAPACITY>;"),
        ),
        (
            "Builds the scene's collision check from the constants above with the core's\n\
             builder, with room for `M` obstacles (at boot: only the numbers are fixed at\n\
             build time)."
                .into(),
            format!(
                "pub fn check<const M: usize>() -> Result<{ty}<JOINTS, M>, armflow_core::SceneError> \
                 {{\n    {build}\n}}"
            ),
        ),
    ]
}

/// The constants of a planar scene.
fn planar(scene: &PlanarSpec) -> Vec<Item> {
    let circles = scene.core_circles();
    let mut items = vec![
        (
            "Link lengths of the scene's arm, base first.".into(),
            format!("pub const LINKS: [f32; JOINTS] = {};", scene.links.lit()),
        ),
        (
            "Obstacles of the scene.".into(),
            format!(
                "pub const OBSTACLES: [armflow_core::Circle; {}] = {};",
                circles.len(),
                circles
                    .iter()
                    .map(|c| format!(
                        "armflow_core::Circle::new({}, {}, {})",
                        c.center.x.lit(),
                        c.center.y.lit(),
                        c.radius.lit()
                    ))
                    .collect::<Vec<_>>()
                    .lit_list()
            ),
        ),
    ];
    items.extend(check_items(
        "planar",
        circles.len(),
        "armflow_core::Scene",
        "armflow_core::Scene::from_links(&LINKS, &OBSTACLES)",
    ));
    items
}

/// The constants of a spatial scene: the core's parts, as one `SpatialParts` constant.
fn spatial(p: &CoreParts) -> Vec<Item> {
    const SP: &str = "armflow_core::spatial";
    let joints = if p.convention == Convention::Urdf {
        format!(
            "{SP}::JointParts::Urdf {{\n        joints: &{},\n        tip: {},\n        capsules: &{},\n    }}",
            p.urdf.lit(),
            p.tip.lit(),
            p.capsules.lit()
        )
    } else {
        let convention = if p.convention == Convention::Mdh {
            "Mdh"
        } else {
            "Dh"
        };
        format!(
            "{SP}::JointParts::Dh {{\n        convention: {SP}::Convention::{convention},\n        rows: &{},\n        radii: &{},\n        tool_radius: {},\n    }}",
            p.rows.lit(),
            p.radii.lit(),
            p.tool_radius.lit()
        )
    };
    let parts = format!(
        "pub const PARTS: {SP}::SpatialParts<'static> = {SP}::SpatialParts {{\n    \
         joints: {joints},\n    base: {},\n    tool: {},\n    limits: &{},\n    \
         obstacles: &{},\n    skip: &{},\n}};",
        p.base.lit(),
        p.tool.lit(),
        p.limits.lit(),
        p.obstacles.lit(),
        p.skip.lit()
    );
    let mut items = vec![(
        "The scene as the core's plain data: the chain in its convention, the links'\n\
         capsules, base, tool, limits, obstacles and skipped pairs, as the scene-file crate\n\
         converts it."
            .into(),
        parts,
    )];
    items.extend(check_items(
        "spatial",
        p.obstacles.len(),
        "armflow_core::spatial::SpatialScene",
        "armflow_core::spatial::SpatialScene::from_parts(&PARTS)",
    ));
    items
}

/// A value as a Rust expression that gives back its exact bits.
trait Lit {
    fn lit(&self) -> String;
}

impl Lit for f32 {
    fn lit(&self) -> String {
        format!("f32::from_bits({:#010x})", self.to_bits())
    }
}

impl Lit for usize {
    fn lit(&self) -> String {
        self.to_string()
    }
}

impl Lit for u8 {
    fn lit(&self) -> String {
        self.to_string()
    }
}

impl Lit for String {
    fn lit(&self) -> String {
        self.clone()
    }
}

impl<T: Lit, const K: usize> Lit for [T; K] {
    fn lit(&self) -> String {
        self.iter().map(Lit::lit).collect::<Vec<_>>().lit_list()
    }
}

impl<T: Lit> Lit for Vec<T> {
    fn lit(&self) -> String {
        self.iter().map(Lit::lit).collect::<Vec<_>>().lit_list()
    }
}

impl<T: Lit> Lit for Option<T> {
    fn lit(&self) -> String {
        match self {
            Some(v) => format!("Some({})", v.lit()),
            None => "None".into(),
        }
    }
}

/// `impl Lit` for a struct of the core's `spatial` module with these fields: its literal,
/// `armflow_core::spatial::Name { field: value, ... }`.
macro_rules! lit_struct {
    ($name:ident { $($field:ident),* }) => {
        impl Lit for $name {
            fn lit(&self) -> String {
                let fields = [$(format!("{}: {}", stringify!($field), self.$field.lit())),*];
                format!("armflow_core::spatial::{} {{ {} }}", stringify!($name), fields.join(", "))
            }
        }
    };
}

lit_struct!(DhJoint {
    a,
    alpha,
    d,
    offset
});
lit_struct!(Origin { xyz, rpy });
lit_struct!(UrdfJoint { origin, axis });
lit_struct!(Capsule { link, a, b, radius });

impl Lit for Obstacle {
    fn lit(&self) -> String {
        const SP: &str = "armflow_core::spatial";
        match self {
            Obstacle::Sphere(s) => format!(
                "{SP}::Obstacle::Sphere({SP}::Sphere {{ center: {}, radius: {} }})",
                s.center.lit(),
                s.radius.lit()
            ),
            Obstacle::Box(b) => format!(
                "{SP}::Obstacle::Box({SP}::Aabb {{ center: {}, half_extents: {} }})",
                b.center.lit(),
                b.half_extents.lit()
            ),
        }
    }
}

/// `[a, b, ...]`, one item per line when they are long.
trait LitList {
    fn lit_list(&self) -> String;
}

impl LitList for Vec<String> {
    fn lit_list(&self) -> String {
        if self.iter().map(String::len).sum::<usize>() < 80 {
            format!("[{}]", self.join(", "))
        } else {
            format!("[\n        {},\n    ]", self.join(",\n        "))
        }
    }
}
