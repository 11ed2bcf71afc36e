//! What a camera saw empty: a pinhole camera's depth per pixel, so that the space
//! between the camera and the first surface along each ray can be carved away from the
//! reconstruction (the space carving of Kutulakos and Seitz, on depth).
//!
//! Camera frames follow OpenCV: x right, y down, z forward; depth is along z.

use crate::force::Vec3;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion};

/// A pinhole camera's intrinsics, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point, x.
    pub cx: f64,
    /// Principal point, y.
    pub cy: f64,
}

/// What one pixel's ray showed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ray {
    /// No reading: nothing is known along it.
    Unknown,
    /// Empty up to this depth (m), where a surface was seen.
    Until(f32),
    /// Empty all the way: nothing of the object lies along it.
    Empty,
}

/// A camera and what each of its pixels saw.
#[derive(Clone, Debug)]
pub struct Eye {
    /// Planning frame to camera frame.
    world_to_camera: Isometry3<f64>,
    k: Intrinsics,
    width: usize,
    height: usize,
    rays: Vec<Ray>,
}

impl Eye {
    /// A camera at `camera_to_world` with `rays` row by row (`width × height`).
    pub fn new(
        camera_to_world: Isometry3<f64>,
        k: Intrinsics,
        width: usize,
        height: usize,
        rays: Vec<Ray>,
    ) -> Eye {
        Eye {
            world_to_camera: camera_to_world.inverse(),
            k,
            width,
            height,
            rays,
        }
    }

    /// The camera's origin in the planning frame.
    pub fn origin(&self) -> Vec3 {
        self.world_to_camera.inverse().translation.vector
    }

    /// Whether this camera saw `p` empty with `margin` (m) to spare: it lies in front
    /// of the surface its pixel saw by more than `margin`, or its pixel saw nothing of
    /// the object. Outside the image or behind the camera nothing is known.
    pub fn carves(&self, p: &Vec3, margin: f64) -> bool {
        let c = self.world_to_camera * Point3::from(*p);
        if c.z <= 0.0 {
            return false;
        }
        let Some(i) = self.pixel(&c) else {
            return false;
        };
        match self.rays[i] {
            Ray::Unknown => false,
            Ray::Empty => true,
            Ray::Until(d) => c.z < d as f64 - margin,
        }
    }

    /// The pixel (row-major index) a point in the camera frame falls in; pixel `u`
    /// spans `u ± 0.5` about its centre, as in OpenCV.
    fn pixel(&self, c: &Point3<f64>) -> Option<usize> {
        let u = self.k.fx * c.x / c.z + self.k.cx + 0.5;
        let v = self.k.fy * c.y / c.z + self.k.cy + 0.5;
        if !(u >= 0.0 && v >= 0.0) {
            return None;
        }
        let (u, v) = (u as usize, v as usize);
        (u < self.width && v < self.height).then_some(v * self.width + u)
    }

    /// A virtual camera at `eye` looking at the points' centre, fine enough that a
    /// pixel holds about `per_pixel` spacings at the median depth: each pixel keeps its
    /// nearest point's depth; a pixel with no point inside the points' dilated
    /// silhouette is unknown (a gap between samples), outside it empty.
    pub fn virtual_at(eye: &Vec3, points: &[Vec3], spacing: f64, per_pixel: f64) -> Eye {
        let centre = points.iter().fold(Vec3::zeros(), |s, p| s + p) / points.len().max(1) as f64;
        let forward = (centre - eye).try_normalize(0.0).unwrap_or(Vec3::z());
        let helper = if forward.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let right = helper.cross(&forward).normalize();
        let down = forward.cross(&right);
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
            right, down, forward,
        ]));
        let pose = Isometry3::from_parts(Translation3::from(*eye), rotation);
        let to_cam = pose.inverse();
        let cam: Vec<Point3<f64>> = points.iter().map(|p| to_cam * Point3::from(*p)).collect();
        let mut depths: Vec<f64> = cam.iter().map(|c| c.z).filter(|z| *z > 0.0).collect();
        depths.sort_by(f64::total_cmp);
        let median = depths.get(depths.len() / 2).copied().unwrap_or(1.0);
        let f = median / (per_pixel * spacing.max(1e-6));
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for c in cam.iter().filter(|c| c.z > 0.0) {
            let uv = [f * c.x / c.z, f * c.y / c.z];
            for k in 0..2 {
                lo[k] = lo[k].min(uv[k]);
                hi[k] = hi[k].max(uv[k]);
            }
        }
        if lo[0] > hi[0] {
            return Eye::new(
                pose,
                Intrinsics {
                    fx: 1.0,
                    fy: 1.0,
                    cx: 0.0,
                    cy: 0.0,
                },
                0,
                0,
                Vec::new(),
            );
        }
        // Two pixels of border, so that the silhouette's edge is inside the image.
        let k = Intrinsics {
            fx: f,
            fy: f,
            cx: 2.0 - lo[0],
            cy: 2.0 - lo[1],
        };
        let width = ((hi[0] + k.cx).max(0.0) as usize + 3).min(4096);
        let height = ((hi[1] + k.cy).max(0.0) as usize + 3).min(4096);
        let mut nearest = vec![f32::INFINITY; width * height];
        for c in cam.iter().filter(|c| c.z > 0.0) {
            let (u, v) = (f * c.x / c.z + k.cx + 0.5, f * c.y / c.z + k.cy + 0.5);
            if u >= 0.0 && v >= 0.0 && (u as usize) < width && (v as usize) < height {
                let cell = &mut nearest[v as usize * width + u as usize];
                *cell = cell.min(c.z as f32);
            }
        }
        let seen = |u: usize, v: usize| nearest[v * width + u].is_finite();
        let rays = (0..height)
            .flat_map(|v| (0..width).map(move |u| (u, v)))
            .map(|(u, v)| {
                let d = nearest[v * width + u];
                if d.is_finite() {
                    return Ray::Until(d);
                }
                let near = (v.saturating_sub(2)..(v + 3).min(height))
                    .flat_map(|y| (u.saturating_sub(2)..(u + 3).min(width)).map(move |x| (x, y)))
                    .any(|(x, y)| seen(x, y));
                if near { Ray::Unknown } else { Ray::Empty }
            })
            .collect();
        Eye::new(pose, k, width, height, rays)
    }
}
