//! Inputs the fuzz targets in `urdf/fuzz/` once failed on, kept as tests.

use armflow_urdf::{fit, geometry, hull::Hull};
use std::path::Path;

/// The `stl` target's check: every vertex of the mesh inside one of its fitted capsules, to
/// within the 1 um the importer adds to every radius ([`fit::Fit::encloses`]).
fn assert_enclosed(file: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz")
        .join(file);
    let data = std::fs::read(&path).unwrap();
    let Ok(vertices) = geometry::mesh_vertices(&data, Path::new("fuzz.stl")) else {
        return;
    };
    let vertices = &vertices[..vertices.len().min(512)];
    let hull = Hull::of(vertices);
    let f = fit::fit(vertices, &hull, 2);
    assert!(f.encloses(vertices), "{:?} (of {vertices:?})", f.capsules);
}

#[test]
fn a_degenerate_stl_is_still_enclosed() {
    assert_enclosed("stl-enclosure-1.stl");
}

#[test]
fn a_mesh_of_subnormal_coordinates_is_still_enclosed() {
    assert_enclosed("stl-enclosure-2.stl");
}
