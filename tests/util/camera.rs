//! Virtual depth cameras for the point-cloud tests: a pinhole camera (OpenCV axes, x
//! right, y down, z forward) whose pixels are rays cast at a true mesh, with Gaussian
//! depth noise and a share of outliers, and writers for the files a real camera's
//! pipeline produces: PCD (ascii, binary, binary_compressed), PLY, .xyz and 16-bit
//! depth PNGs. Everything is generated in the test, never committed.

use graspd::force::Vec3;
use graspd::object::PreparedObject;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A pinhole camera.
#[derive(Clone, Debug)]
pub struct Camera {
    /// Camera to planning frame.
    pub pose: Isometry3<f64>,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub width: usize,
    pub height: usize,
}

impl Camera {
    /// A 640×480 camera (a RealSense D435's colour intrinsics) at `eye`, looking at
    /// `target`, its image's up toward +z.
    pub fn looking_at(eye: Vec3, target: Vec3) -> Camera {
        let forward = (target - eye).normalize();
        let right = forward
            .cross(&Vec3::z())
            .try_normalize(1e-9)
            .unwrap_or(Vec3::x());
        let down = forward.cross(&right);
        let rot = Rotation3::from_basis_unchecked(&[right, down, forward]);
        Camera {
            pose: Isometry3::from_parts(
                Translation3::from(eye),
                UnitQuaternion::from_rotation_matrix(&rot),
            ),
            fx: 615.0,
            fy: 615.0,
            cx: 319.5,
            cy: 239.5,
            width: 640,
            height: 480,
        }
    }

    /// `n` cameras around `target` at `distance`, `elevation_deg` above its horizon,
    /// evenly in azimuth from `azimuth_deg`.
    pub fn ring(
        target: Vec3,
        distance: f64,
        elevation_deg: f64,
        azimuth_deg: f64,
        n: usize,
    ) -> Vec<Camera> {
        (0..n)
            .map(|i| {
                let az = (azimuth_deg + 360.0 * i as f64 / n as f64).to_radians();
                let el = elevation_deg.to_radians();
                let dir = Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
                Camera::looking_at(target + dir * distance, target)
            })
            .collect()
    }

    /// The camera's origin.
    pub fn origin(&self) -> Vec3 {
        self.pose.translation.vector
    }

    /// Depth (along z, m) per pixel, row by row, `0.0` where the ray missed; noisy by
    /// `sigma` (m, Gaussian, along the ray).
    pub fn render(&self, object: &PreparedObject, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let o = self.origin();
        let mut depth = vec![0.0; self.width * self.height];
        for v in 0..self.height {
            for u in 0..self.width {
                let dc = Vec3::new(
                    (u as f64 - self.cx) / self.fx,
                    (v as f64 - self.cy) / self.fy,
                    1.0,
                );
                let dir = (self.pose.rotation * dc).normalize();
                if let Some(hit) = object.cast_ray(&o, &dir, 10.0) {
                    let t = (hit.position - o).norm() + sigma * gaussian(&mut rng);
                    depth[v * self.width + u] = t * dir.dot(&(self.pose.rotation * Vec3::z()));
                }
            }
        }
        depth
    }

    /// The planning-frame point of pixel `i` at depth `z`.
    pub fn point(&self, i: usize, z: f64) -> Vec3 {
        let (u, v) = ((i % self.width) as f64, (i / self.width) as f64);
        (self.pose * Point3::new((u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z))
            .coords
    }

    /// The points of a rendered depth image.
    pub fn points(&self, depth: &[f64]) -> Vec<Vec3> {
        depth
            .iter()
            .enumerate()
            .filter(|(_, z)| **z > 0.0)
            .map(|(i, z)| self.point(i, *z))
            .collect()
    }

    /// The depth image as a 16-bit PNG at `scale` metres a unit.
    pub fn depth_png(&self, depth: &[f64], scale: f64) -> Vec<u8> {
        let values: Vec<u16> = depth
            .iter()
            .map(|z| (z / scale).round().clamp(0.0, 65535.0) as u16)
            .collect();
        png16(self.width, self.height, &values)
    }

    /// The intrinsics as the upload's JSON.
    pub fn intrinsics_json(&self) -> String {
        format!(
            r#"{{"fx":{},"fy":{},"cx":{},"cy":{}}}"#,
            self.fx, self.fy, self.cx, self.cy
        )
    }

    /// The pose as the upload's JSON (`position`, `quaternion` x y z w).
    pub fn pose_json(&self) -> String {
        let t = self.pose.translation.vector;
        let q = self.pose.rotation.coords;
        format!(
            r#"{{"position":[{},{},{}],"quaternion":[{},{},{},{}]}}"#,
            t.x, t.y, t.z, q.x, q.y, q.z, q.w
        )
    }
}

/// What `views` cameras see of `truth` (a ring 0.5 m off and 35° up, from 20° azimuth),
/// with 1 mm depth noise and 1% outliers, merged and rounded to f32 as a file stores
/// them; and the cameras. Camera `i` renders with seed `seed + i`, the outliers with
/// `seed`.
pub fn seen(truth: &PreparedObject, views: usize, seed: u64) -> (Vec<Vec3>, Vec<Camera>) {
    let (lo, hi) = truth.aabb();
    let cams = Camera::ring((lo + hi) / 2.0, 0.5, 35.0, 20.0, views);
    let mut points = Vec::new();
    for (i, c) in cams.iter().enumerate() {
        points.extend(c.points(&c.render(truth, 1e-3, seed + i as u64)));
    }
    (as_f32(&with_outliers(points, 0.01, 0.03, seed)), cams)
}

/// A standard normal sample (Box–Muller).
pub fn gaussian(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Adds `share` × len outliers, uniform in the points' box grown by `grow` (m).
pub fn with_outliers(mut points: Vec<Vec3>, share: f64, grow: f64, seed: u64) -> Vec<Vec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = points.iter().fold(
        (Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN)),
        |(l, h), p| (l.inf(p), h.sup(p)),
    );
    let n = (points.len() as f64 * share).round() as usize;
    for _ in 0..n {
        let p =
            Vec3::from_fn(|k, _| lo[k] - grow + rng.random::<f64>() * (hi[k] - lo[k] + 2.0 * grow));
        let at = rng.random_range(0..=points.len());
        points.insert(at, p);
    }
    points
}

/// Rounds every coordinate to f32, as PCD and PLY files store them, so that every
/// format carries the very same points.
pub fn as_f32(points: &[Vec3]) -> Vec<Vec3> {
    points.iter().map(|p| p.map(|c| c as f32 as f64)).collect()
}

/// An ASCII PCD (v0.7), with `VIEWPOINT` at `eye`.
pub fn pcd_ascii(points: &[Vec3], eye: Vec3) -> Vec<u8> {
    let mut s = pcd_header(points.len(), eye, "ascii");
    for p in points {
        s.push_str(&format!("{} {} {}\n", p.x as f32, p.y as f32, p.z as f32));
    }
    s.into_bytes()
}

/// A binary PCD (v0.7, little-endian f32).
pub fn pcd_binary(points: &[Vec3], eye: Vec3) -> Vec<u8> {
    let mut b = pcd_header(points.len(), eye, "binary").into_bytes();
    for p in points {
        for c in [p.x, p.y, p.z] {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    b
}

/// A `binary_compressed` PCD, written by `pcd-rs` (whose LZF this test does not redo).
pub fn pcd_compressed(points: &[Vec3], eye: Vec3) -> Vec<u8> {
    use pcd_rs::{DataKind, DynRecord, DynWriter, Field, ValueKind, ViewPoint, WriterInit};
    let path = std::env::temp_dir().join(format!(
        "graspd-cloud-{}-{}.pcd",
        std::process::id(),
        points.len()
    ));
    let schema = vec![
        ("x", ValueKind::F32, 1),
        ("y", ValueKind::F32, 1),
        ("z", ValueKind::F32, 1),
    ];
    let mut writer: DynWriter<_> = WriterInit {
        width: points.len() as u64,
        height: 1,
        viewpoint: ViewPoint {
            tx: eye.x,
            ty: eye.y,
            tz: eye.z,
            ..ViewPoint::default()
        },
        data_kind: DataKind::BinaryCompressed,
        schema: Some(schema.into_iter().collect()),
        version: None,
    }
    .create(&path)
    .expect("pcd writer");
    for p in points {
        writer
            .push(&DynRecord(vec![
                Field::F32(vec![p.x as f32]),
                Field::F32(vec![p.y as f32]),
                Field::F32(vec![p.z as f32]),
            ]))
            .expect("pcd push");
    }
    writer.finish().expect("pcd finish");
    let bytes = std::fs::read(&path).expect("read pcd");
    let _ = std::fs::remove_file(&path);
    bytes
}

fn pcd_header(n: usize, eye: Vec3, data: &str) -> String {
    format!(
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n\
         TYPE F F F\nCOUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT {} {} {} 1 0 0 0\nPOINTS {n}\n\
         DATA {data}\n",
        eye.x, eye.y, eye.z
    )
}

/// A binary little-endian PLY of vertices only.
pub fn ply_points(points: &[Vec3]) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nend_header\n",
        points.len()
    )
    .into_bytes();
    for p in points {
        for c in [p.x, p.y, p.z] {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    b
}

/// `.xyz` text, every coordinate written so that it reads back to the same f64.
pub fn xyz_text(points: &[Vec3]) -> Vec<u8> {
    points
        .iter()
        .map(|p| format!("{:?} {:?} {:?}\n", p.x, p.y, p.z))
        .collect::<String>()
        .into_bytes()
}

/// A 16-bit greyscale PNG.
pub fn png16(width: usize, height: usize, values: &[u16]) -> Vec<u8> {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    grey_png(width, height, png::BitDepth::Sixteen, &bytes)
}

/// An 8-bit greyscale PNG (a mask, or the wrong kind of depth image).
pub fn png8(width: usize, height: usize, values: &[u8]) -> Vec<u8> {
    grey_png(width, height, png::BitDepth::Eight, values)
}

fn grey_png(width: usize, height: usize, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(depth);
        let mut w = enc.write_header().expect("png header");
        w.write_image_data(data).expect("png data");
    }
    out
}
