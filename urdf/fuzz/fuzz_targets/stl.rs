//! Any bytes as an STL file (binary or ASCII): read by mesh-loader through the importer's own
//! reader, and when they give vertices, hulled and fitted with capsules that must enclose them.
#![no_main]

use armflow_urdf::{fit, geometry, hull::Hull, pose::segment_distance};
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
    for &v in vertices {
        assert!(
            f.capsules
                .iter()
                .any(|(c, _)| segment_distance(c.a, c.b, v) <= c.radius * (1.0 + 1e-9) + 1e-9)
                || !f.capsules.iter().all(|(c, _)| c.radius.is_finite()),
            "vertex {v:?} outside"
        );
    }
});
