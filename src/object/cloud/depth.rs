//! A depth image as a cloud: a 16-bit PNG (with its scale), the camera's intrinsics,
//! its pose in the planning frame and an optional mask, back-projected through the
//! pinhole model into points, and kept as the camera that saw them (for carving).

use super::super::error::{LoadError, LoadErrorKind};
use super::views::{Eye, Intrinsics, Ray};
use crate::force::Vec3;
use nalgebra::{Isometry3, Point3};
use std::io::Cursor;

/// A depth image and what goes with it.
#[derive(Clone, Debug)]
pub struct DepthImage<'a> {
    /// The 16-bit single-channel PNG.
    pub png: &'a [u8],
    /// Metres per unit of depth (0.001: millimetres).
    pub scale: f64,
    /// The camera's intrinsics (pixels).
    pub intrinsics: Intrinsics,
    /// Camera to planning frame (OpenCV axes: x right, y down, z forward).
    pub camera_pose: Isometry3<f64>,
    /// A PNG of the same size: non-zero where the object is.
    pub mask: Option<&'a [u8]>,
}

/// The points a depth image saw of the object, and its camera.
pub struct Seen {
    /// Points in the planning frame (m).
    pub points: Vec<Vec3>,
    /// The camera, with what each pixel saw.
    pub eye: Eye,
}

/// The largest image side read (pixels).
const MAX_SIDE: u32 = 8192;

struct Image {
    width: usize,
    height: usize,
    /// One value a pixel, the first channel.
    values: Vec<u16>,
    bit_depth: u8,
}

fn decode(bytes: &[u8], what: &str) -> Result<Image, LoadError> {
    let bad = |d: String| LoadError::new(LoadErrorKind::BadDepth, d).in_file(what.to_owned());
    if bytes.is_empty() {
        return Err(bad("the PNG has 0 bytes".into()));
    }
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder
        .read_info()
        .map_err(|e| bad(format!("not a readable PNG: {e}")))?;
    let info = reader.info();
    let (width, height) = (info.width, info.height);
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(bad(format!(
            "{width}×{height} pixels, above the limit of {MAX_SIDE} a side"
        )));
    }
    let bit_depth = info.bit_depth as u8;
    let channels = info.color_type.samples();
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| bad("the PNG's size overflows".into()))?;
    let mut buf = vec![0; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| bad(format!("the PNG's data cannot be decoded: {e}")))?;
    let stride = frame.line_size;
    let (width, height) = (width as usize, height as usize);
    let mut values = Vec::with_capacity(width * height);
    for row in buf.chunks(stride).take(height) {
        for u in 0..width {
            let v = match bit_depth {
                16 => {
                    let at = 2 * channels * u;
                    u16::from_be_bytes([row[at], row[at + 1]])
                }
                8 => row[channels * u] as u16,
                // 1, 2 or 4 bits: packed; only whether it is zero matters (masks).
                b => {
                    let bits = b as usize * channels * u;
                    ((row[bits / 8] >> (8 - b as usize - bits % 8)) & ((1 << b) - 1)) as u16
                }
            };
            values.push(v);
        }
    }
    Ok(Image {
        width,
        height,
        values,
        bit_depth,
    })
}

/// Back-projects `image` into the planning frame.
pub fn back_project(image: &DepthImage) -> Result<Seen, LoadError> {
    let k = image.intrinsics;
    let camera = |d: String| LoadError::new(LoadErrorKind::BadCamera, d).at("intrinsics");
    if !(k.fx > 0.0 && k.fy > 0.0 && k.fx.is_finite() && k.fy.is_finite()) {
        return Err(camera(format!(
            "fx = {} and fy = {}: focal lengths must be positive (pixels)",
            k.fx, k.fy
        )));
    }
    if !(k.cx.is_finite() && k.cy.is_finite()) {
        return Err(camera("cx and cy must be finite (pixels)".into()));
    }
    if !(image.scale > 0.0 && image.scale.is_finite()) {
        return Err(LoadError::new(
            LoadErrorKind::BadDepth,
            format!(
                "depth_scale = {}: it must be positive (metres per unit)",
                image.scale
            ),
        ));
    }
    let depth = decode(image.png, "depth")?;
    if depth.bit_depth != 16 {
        return Err(LoadError::new(
            LoadErrorKind::BadDepth,
            format!(
                "the depth PNG has {} bits a sample; a depth image needs 16 (an 8-bit image \
                 is a picture, not depth)",
                depth.bit_depth
            ),
        )
        .in_file("depth"));
    }
    let mask = match image.mask {
        Some(bytes) => {
            let m = decode(bytes, "mask")?;
            if (m.width, m.height) != (depth.width, depth.height) {
                return Err(LoadError::new(
                    LoadErrorKind::BadDepth,
                    format!(
                        "the mask is {}×{} pixels and the depth {}×{}; they must be the same size",
                        m.width, m.height, depth.width, depth.height
                    ),
                )
                .in_file("mask"));
            }
            Some(m.values)
        }
        None => None,
    };
    let object = |i: usize| mask.as_ref().is_none_or(|m| m[i] != 0);
    let mut points = Vec::new();
    let mut rays = Vec::with_capacity(depth.values.len());
    for (i, &d) in depth.values.iter().enumerate() {
        if d == 0 {
            rays.push(Ray::Unknown);
            continue;
        }
        let z = d as f64 * image.scale;
        rays.push(Ray::Until(z as f32));
        if object(i) {
            let (u, v) = ((i % depth.width) as f64, (i / depth.width) as f64);
            let c = Point3::new((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
            points.push((image.camera_pose * c).coords);
        }
    }
    if points.is_empty() {
        let why = if depth.values.iter().all(|&d| d == 0) {
            "every pixel of the depth image is 0 (no reading)"
        } else {
            "the mask covers no pixel with a depth reading"
        };
        return Err(LoadError::new(LoadErrorKind::BadDepth, why).in_file("depth"));
    }
    Ok(Seen {
        points,
        eye: Eye::new(image.camera_pose, k, depth.width, depth.height, rays),
    })
}
