//! Object benchmarks: load a 100k-triangle binary STL (parse, validate, clean,
//! prepare with BVH) and the same sphere as a binary glTF (.glb), sample 10k surface points, one closest-point projection
//! (near the surface, as contact points are, and far from it) and one ray cast
//! on that mesh. Run with `cargo bench --bench object`.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use graspd::force::Vec3;
use graspd::object::{Limits, MeshFormat, PreparedObject, Units, builtin, load_mesh};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// A 50 mm sphere of 100,352 triangles (octasphere, n = 112) as a binary STL.
fn stl_100k() -> Vec<u8> {
    let (v, f) = octasphere_arrays(0.05, 112);
    let tris: Vec<stl_io::Triangle> = f
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0; 3]),
            vertices: t.map(|i| stl_io::Vertex::new(v[i as usize].map(|x| x as f32))),
        })
        .collect();
    let mut out = Vec::new();
    stl_io::write_stl(&mut out, tris.iter()).expect("in-memory write");
    out
}

/// The same sphere as a .glb: one indexed primitive (f32 positions, u32 indices),
/// written by hand (GLB is a 12-byte header, a JSON chunk and a binary chunk).
fn glb_100k() -> Vec<u8> {
    let (v, f) = octasphere_arrays(0.05, 112);
    let mut bin = Vec::with_capacity(12 * v.len() + 12 * f.len());
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &v {
        for k in 0..3 {
            let x = p[k] as f32;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let pos_len = bin.len();
    for t in &f {
        for i in t {
            bin.extend_from_slice(&i.to_le_bytes());
        }
    }
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"name":"sphere","primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":{nv},"type":"VEC3","min":{lo:?},"max":{hi:?}}},
                     {{"bufferView":1,"componentType":5125,"count":{ni},"type":"SCALAR"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{pos_len}}},
                       {{"buffer":0,"byteOffset":{pos_len},"byteLength":{idx_len}}}],
        "buffers":[{{"byteLength":{total}}}]}}"#,
        nv = v.len(),
        ni = 3 * f.len(),
        idx_len = bin.len() - pos_len,
        total = bin.len(),
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + 8 + j.len() + 8 + bin.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

fn octasphere_arrays(r: f64, n: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let m = builtin::octasphere(r, n);
    (m.vertices, m.triangles)
}

fn prepared(bytes: &[u8]) -> PreparedObject {
    prepared_as(bytes, MeshFormat::Stl)
}

fn prepared_as(bytes: &[u8], format: MeshFormat) -> PreparedObject {
    load_mesh(bytes, format, Units::M, &Limits::default(), "bench").expect("bench mesh loads")
}

fn bench(c: &mut Criterion) {
    let bytes = stl_100k();
    let obj = prepared(&bytes);
    assert_eq!(obj.triangle_count(), 100_352);

    c.bench_function("object/load_stl_100k", |b| {
        b.iter(|| prepared(black_box(&bytes)))
    });

    // The same sphere as glTF: must stay within 1.5x of the STL load (BENCHMARKS.md).
    let glb = glb_100k();
    let from_glb = prepared_as(&glb, MeshFormat::Glb);
    assert_eq!(from_glb.triangle_count(), 100_352);
    assert_eq!(from_glb.mesh(), obj.mesh());
    c.bench_function("object/load_glb_100k", |b| {
        b.iter(|| prepared_as(black_box(&glb), MeshFormat::Glb))
    });

    c.bench_function("object/sample_10k", |b| {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        b.iter(|| obj.sample_surface(black_box(10_000), &mut rng))
    });

    // Query points: contact points as users give them (within 1% of the radius,
    // 0.5 mm, of the surface) and far ones (up to 20%, 10 mm, inside and out), cycled.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut around = |spread: f64| -> Vec<Vec3> {
        (0..1024)
            .map(|_| {
                obj.sample_point(&mut rng).position * rng.random_range(1.0 - spread..1.0 + spread)
            })
            .collect()
    };
    let near = around(0.01);
    let points = around(0.2);
    for (name, pts) in [
        ("object/project_100k", &near),
        ("object/project_100k_far", &points),
    ] {
        c.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % pts.len();
                obj.project(black_box(&pts[i]))
            })
        });
    }

    c.bench_function("object/cast_ray_100k", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % points.len();
            let o = points[i] * 3.0;
            obj.cast_ray(black_box(&o), &(-o), 1.0)
        })
    });

    c.bench_function("object/builtin_mug_prepare", |b| {
        let bytes = builtin::embedded("mug").expect("mug");
        b.iter_batched(
            || bytes,
            |m| load_mesh(m, MeshFormat::Obj, Units::M, &Limits::default(), "mug"),
            BatchSize::SmallInput,
        )
    });
}

/// A cloud of 50,000 points (every other point the four virtual cameras of the cloud
/// tests see of the YCB mustard bottle, 1 mm noise, 1% outliers) as a binary PCD, and
/// the same to a ready object: outliers, normals (oriented outward), reconstruction,
/// preparation and the report.
fn bench_cloud(c: &mut Criterion) {
    use graspd::object::cloud::{CloudFormat, Sensed, Viewpoint, prepare};
    use graspd_test_util::camera::{pcd_binary, seen};
    let truth = graspd_test_util::object::scan("mustard_bottle_006");
    let (points, _) = seen(&truth, 4, 7);
    let stride = points.len() as f64 / 50_000.0;
    let points: Vec<Vec3> = (0..50_000)
        .map(|i| points[(i as f64 * stride) as usize])
        .collect();
    let bytes = pcd_binary(&points, Vec3::zeros());
    let sensed = Sensed::File {
        format: CloudFormat::Pcd,
        bytes: &bytes,
        units: Units::M,
        viewpoint: Some(Viewpoint::Outward),
    };
    let mut group = c.benchmark_group("cloud");
    group.sample_size(10);
    group.bench_function("50k_points_to_a_ready_object", |b| {
        b.iter(|| prepare(black_box(&sensed), "mustard-cloud").expect("the cloud loads"))
    });
    group.finish();
}

criterion_group!(benches, bench, bench_cloud);
criterion_main!(benches);
