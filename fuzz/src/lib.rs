//! The property every fuzz target checks: any byte string gets an answer, an object
//! (or a parsed document) or a refusal that HTTP sends as a 4xx problem saying what is
//! wrong; never an uncaught panic, a 500, or a non-finite size, area, mass or centre of
//! mass. libFuzzer's `-timeout` and `-rss_limit_mb` (fuzz/run.sh) hold the time and
//! memory half of it.

use graspd::object::{Limits, LoadError, MeshFormat, PreparedObject, Units};
use graspd::service::{Error, problem};
use std::sync::Once;

/// The mesh loaders guard the third-party parsers they call (mesh-loader's COLLADA,
/// the gltf crate) with `catch_unwind` and answer a panic inside them as a 422
/// `syntax` error, which is what the server sends. libFuzzer's harness makes every
/// panic abort, caught or not; this sets a hook that only prints, so a caught panic is
/// an answer here as in the server, and an uncaught one still aborts (the harness
/// catches it at the target's edge) and fails the run.
fn panics_as_served() {
    static ONCE: Once = Once::new();
    // The message only: a backtrace for each caught panic would slow the run down.
    ONCE.call_once(|| std::panic::set_hook(Box::new(|info| eprintln!("{info}"))));
}

/// The refusal `e` is a client's error: a 4xx with a detail.
pub fn refused_with_a_4xx(e: impl Into<Error>) {
    let e = e.into();
    let p = problem::of(&e);
    assert!(
        (400..500).contains(&p.status),
        "a {} for bytes a client sent: {e}",
        p.status
    );
    assert!(!p.detail.is_empty(), "a refusal without a detail");
}

/// A loaded object is finite where the service reports it.
pub fn loaded(result: Result<PreparedObject, LoadError>) {
    match result {
        Ok(object) => {
            let (lo, hi) = object.aabb();
            assert!(
                lo.iter().chain(hi.iter()).all(|v| v.is_finite()),
                "a non-finite bounding box"
            );
            assert!(object.surface_area().is_finite() && object.triangle_count() > 0);
            assert!(object.mass.is_none_or(f64::is_finite), "a non-finite mass");
            assert!(
                object.com.is_none_or(|c| c.iter().all(|v| v.is_finite())),
                "a non-finite centre of mass"
            );
        }
        Err(e) => refused_with_a_4xx(e),
    }
}

/// One mesh file as `POST /v1/objects?format=…` loads it, under the server's limits.
pub fn mesh(bytes: &[u8], format: MeshFormat) {
    panics_as_served();
    loaded(graspd::object::load_mesh(
        bytes,
        format,
        Units::M,
        &Limits::default(),
        "fuzz",
    ));
}

/// A point cloud as `POST /v1/objects?format=pcd|ply|xyz` loads it: the first byte
/// picks the format (so one corpus covers the three readers and the reconstruction
/// after them), the rest is the file; the viewpoint is the file's own, or the origin.
pub fn cloud(bytes: &[u8]) {
    use graspd::object::cloud::{CloudFormat, Sensed, prepare};
    panics_as_served();
    let Some((&pick, file)) = bytes.split_first() else {
        return;
    };
    let format = [CloudFormat::Pcd, CloudFormat::Ply, CloudFormat::Xyz][pick as usize % 3];
    let sensed = Sensed::File {
        format,
        bytes: file,
        units: Units::M,
        viewpoint: None,
    };
    loaded(prepare(&sensed, "fuzz"));
}

/// The mesh files a fuzzed URDF may refer to, beside it in the bundle: a unit cube as
/// OBJ under the names the seed URDFs use.
fn urdf_neighbours() -> Vec<(String, Vec<u8>)> {
    let cube = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n\
f 4 1 5\nf 4 5 8\n"
        .to_vec();
    ["m.obj", "meshes/m.obj", "cube.obj"]
        .iter()
        .map(|n| (n.to_string(), cube.clone()))
        .collect()
}

/// A URDF uploaded as a bundle (`robot.urdf` and a mesh beside it), its collision
/// geometry, else its visual one, under the server's limits.
pub fn urdf(bytes: &[u8]) {
    panics_as_served();
    let mut files: std::collections::BTreeMap<String, Vec<u8>> =
        urdf_neighbours().into_iter().collect();
    files.insert("robot.urdf".into(), bytes.to_vec());
    loaded(graspd::object::load_urdf_bundle_with(
        &files,
        Some("robot.urdf"),
        &graspd::object::UrdfOptions {
            units: Units::M,
            limits: &Limits::default(),
            name: "fuzz",
            surface: graspd::object::Surface::Auto,
        },
    ));
}
