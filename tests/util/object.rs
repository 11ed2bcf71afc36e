//! Fixtures shared by the object tests: a test mesh and writers for every format.

/// An L-shaped block in mm (integer coordinates, exact in f32): the L
/// (0,0) (60,0) (60,20) (20,20) (20,50) (0,50) extruded 30 mm along z.
/// Sides are quads, caps are triangles; all counter-clockwise from outside.
pub fn l_block() -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
    let outline = [
        [0.0, 0.0],
        [60.0, 0.0],
        [60.0, 20.0],
        [20.0, 20.0],
        [20.0, 50.0],
        [0.0, 50.0],
    ];
    let mut v = Vec::new();
    for z in [0.0, 30.0] {
        v.extend(outline.iter().map(|p| [p[0], p[1], z]));
    }
    let mut f: Vec<Vec<u32>> = Vec::new();
    // Caps: a fan from the reflex corner 3, bottom reversed.
    for [a, b] in [[4, 5], [5, 0], [0, 1], [1, 2]] {
        f.push(vec![9, a + 6, b + 6]);
        f.push(vec![3, b, a]);
    }
    for i in 0..6u32 {
        let j = (i + 1) % 6;
        f.push(vec![i, j, j + 6, i + 6]);
    }
    (v, f)
}

/// Polygons as fan triangles.
/// Closed boxes `(min, max)` in one mesh: 8 corners each (corner c has x from bit 0, y
/// from bit 1, z from bit 2) and 6 outward quads, counter-clockwise from outside.
pub fn boxes(list: &[([f64; 3], [f64; 3])]) -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
    let mut v = Vec::new();
    let mut f = Vec::new();
    for (lo, hi) in list {
        let base = v.len() as u32;
        for c in 0..8 {
            v.push(std::array::from_fn(|i| {
                if c & (1 << i) == 0 { lo[i] } else { hi[i] }
            }));
        }
        for q in [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ] {
            f.push(q.iter().map(|k| base + k).collect());
        }
    }
    (v, f)
}

pub fn triangles(f: &[Vec<u32>]) -> Vec<[u32; 3]> {
    f.iter()
        .flat_map(|p| (1..p.len() - 1).map(move |k| [p[0], p[k], p[k + 1]]))
        .collect()
}

pub fn stl_binary(v: &[[f64; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let tris: Vec<stl_io::Triangle> = triangles(f)
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0; 3]),
            vertices: t.map(|i| stl_io::Vertex::new(v[i as usize].map(|x| x as f32))),
        })
        .collect();
    let mut out = Vec::new();
    stl_io::write_stl(&mut out, tris.iter()).unwrap();
    out
}

pub fn stl_ascii(v: &[[f64; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let mut s = String::from("solid test\n");
    for t in triangles(f) {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for i in t {
            let p = v[i as usize];
            s += &format!("      vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "    endloop\n  endfacet\n";
    }
    s += "endsolid test\n";
    s.into_bytes()
}

pub fn obj(v: &[[f64; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let mut s = String::from("# test\no block\n");
    for p in v {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for p in f {
        s += "f";
        for i in p {
            s += &format!(" {}", i + 1);
        }
        s += "\n";
    }
    s.into_bytes()
}

fn ply_header(format: &str, nv: usize, nf: usize, float: &str) -> String {
    format!(
        "ply\nformat {format} 1.0\ncomment test\nelement vertex {nv}\nproperty {float} x\nproperty {float} y\nproperty {float} z\n\
         element face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
    )
}

pub fn ply_ascii(v: &[[f64; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let mut s = ply_header("ascii", v.len(), f.len(), "double");
    for p in v {
        s += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    for p in f {
        s += &p.len().to_string();
        for i in p {
            s += &format!(" {i}");
        }
        s += "\n";
    }
    s.into_bytes()
}

pub fn ply_binary(v: &[[f64; 3]], f: &[Vec<u32>]) -> Vec<u8> {
    let mut out = ply_header("binary_little_endian", v.len(), f.len(), "float").into_bytes();
    for p in v {
        for x in p {
            out.extend_from_slice(&(*x as f32).to_le_bytes());
        }
    }
    for p in f {
        out.push(p.len() as u8);
        for i in p {
            out.extend_from_slice(&(*i as i32).to_le_bytes());
        }
    }
    out
}

/// A minimal ASCII STL of triangles given as corner triples.
pub fn stl_ascii_tris(tris: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let v: Vec<[f64; 3]> = tris.iter().flatten().copied().collect();
    let f: Vec<Vec<u32>> = (0..tris.len() as u32)
        .map(|i| vec![3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    stl_ascii(&v, &f)
}

/// The OBJ file of a YCB scan of `tests/fixtures/scans` (`banana_011`, ...).
pub fn scan_bytes(name: &str) -> Vec<u8> {
    let path = format!(
        "{}/../fixtures/scans/{name}.obj",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A YCB scan loaded as the service loads an upload (metres, default limits).
pub fn scan(name: &str) -> std::sync::Arc<graspd::object::PreparedObject> {
    use graspd::object::{Limits, MeshFormat, Units, load_mesh};
    let bytes = scan_bytes(name);
    std::sync::Arc::new(
        load_mesh(&bytes, MeshFormat::Obj, Units::M, &Limits::default(), name).unwrap(),
    )
}

/// A YCB scan uploaded to `objects` as `POST /v1/objects?format=obj&name=NAME` stores it.
pub fn put_scan(objects: &graspd::service::Objects, name: &str) -> graspd::service::Stored {
    use graspd::object::{MeshFormat, ObjectFormat, Units};
    objects
        .put_mesh(
            &scan_bytes(name),
            ObjectFormat::Mesh(MeshFormat::Obj),
            Units::M,
            Some(name),
            None,
        )
        .unwrap()
}
