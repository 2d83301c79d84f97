//! Any bytes as an STL file (binary or ASCII): read by mesh-loader through the importer's own
//! reader, and when they give vertices, hulled and fitted with capsules that must enclose them.
#![no_main]

use armflow_urdf::{fit, geometry, hull::Hull};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(vertices) = geometry::mesh_vertices(data, Path::new("fuzz.stl")) else {
        return;
    };
    // Keep each run short: the fit is linear in the vertices.
    let vertices = &vertices[..vertices.len().min(512)];
    let hull = Hull::of(vertices);
    let _ = hull.volume();
    let f = fit::fit(vertices, &hull, 2);
    // The importer's promise: every vertex within its capsule's radius plus the 1 um it adds.
    assert!(
        f.encloses(vertices) || !f.capsules.iter().all(|(c, _)| c.radius.is_finite()),
        "a vertex outside"
    );
});
