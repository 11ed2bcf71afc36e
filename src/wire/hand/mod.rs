//! Hand descriptions on the wire: JSON and YAML parsing and validation: every value checked, the first bad one named by
//! its JSON pointer (the same pointer for a JSON and a YAML description).
//!
//! Both are read into a JSON value first (`value.rs`, which refuses duplicate
//! keys and YAML's non-finite numbers on the way), so that a `urdf` block can be
//! resolved (`urdf.rs`) and fill in what it derives before the description
//! itself is read.

mod urdf;
pub(crate) mod value;

use crate::hand::description::{
    ContactKind, Fingertips, HandDescription, HandKind, HandUrdf, PadNormal, Workspace,
};
use crate::wire::check::{finite, positive};
use crate::wire::error::WireError;
use serde_json::Value;
pub use urdf::finger_links;
use urdf::{apply, deserialize_at, store_tcp};
use value::{json_value, require_object, yaml_value};

impl HandDescription {
    /// Parses a JSON description and validates it; errors carry the JSON pointer.
    pub fn from_json(bytes: &[u8]) -> Result<Self, WireError> {
        Self::from_value(json_value(bytes)?)
    }

    /// Parses a YAML description and validates it; errors carry the JSON pointer of the
    /// field (the same pointer the JSON form would have).
    pub fn from_yaml(text: &str) -> Result<Self, WireError> {
        Self::from_value(yaml_value(text)?)
    }

    /// Reads a description given as a JSON value (e.g. inline in a larger request):
    /// resolves its `urdf` block, if any, and validates it. Pointers are relative to
    /// `value`; prefix them with its own pointer ([`WireError::nested_in`]).
    pub fn from_value(mut value: Value) -> Result<Self, WireError> {
        require_object(&value, "a hand description (name, type, min_aperture, ...)")?;
        // JSON Schema's integer: a whole `count` written `4.0` is 4 (`super::whole`).
        if let Some(count) = value.pointer_mut("/fingertips/count") {
            super::whole::normalize(count);
        }
        let tcp = apply(&mut value)?;
        let mut d: HandDescription = deserialize_at(value, "")?;
        store_tcp(&mut d, tcp)?;
        d.validate()?;
        // The finger links are built again by each request; reading them here says what
        // is wrong with them when the description is given, not in every answer.
        finger_links(&d, "")?;
        Ok(d)
    }

    /// The description as YAML.
    pub fn to_yaml(&self) -> String {
        // Serialising plain structs of finite numbers cannot fail.
        serde_norway::to_string(self).unwrap_or_default()
    }

    /// Checks every value; the error names the first offending field by JSON pointer.
    pub fn validate(&self) -> Result<(), WireError> {
        if self.name.trim().is_empty() {
            return Err(WireError::invalid("/name", "must not be empty"));
        }
        if self.frame.approach != "+z" {
            return Err(WireError::invalid(
                "/frame/approach",
                "only \"+z\" is supported (approach along +Z of the TCP frame)",
            ));
        }
        if self.frame.closing != "+x" {
            return Err(WireError::invalid(
                "/frame/closing",
                "only \"+x\" is supported (closing along +X of the TCP frame)",
            ));
        }
        nonneg("/min_aperture", self.min_aperture)?;
        positive("/max_aperture", self.max_aperture)?;
        if self.min_aperture > self.max_aperture {
            return Err(WireError::invalid(
                "/min_aperture",
                format!(
                    "must be <= max_aperture ({} m), got {} m",
                    self.max_aperture, self.min_aperture
                ),
            ));
        }
        positive("/finger_width", self.finger_width)?;
        positive("/finger_depth", self.finger_depth)?;
        positive("/finger_thickness", self.finger_thickness)?;
        positive("/pad_length", self.pad_length)?;
        if self.pad_length > self.finger_depth {
            return Err(WireError::invalid(
                "/pad_length",
                "must be <= finger_depth (the pad is part of the finger)",
            ));
        }
        positive("/palm/x", self.palm.x)?;
        positive("/palm/y", self.palm.y)?;
        positive("/palm/z", self.palm.z)?;
        positive("/max_force", self.max_force)?;
        positive("/mu", self.mu)?;
        if let Some(a) = self.contact.patch_radius {
            positive("/contact/patch_radius", a)?;
        }
        if self.contact.model == ContactKind::Soft && self.contact.patch_radius.is_none() {
            return Err(WireError::invalid(
                "/contact/patch_radius",
                "a soft pad needs its contact patch radius in metres (gamma = (2/3)·mu·patch_radius)",
            ));
        }
        match (self.kind, &self.fingertips) {
            (HandKind::ParallelJaw, None) => Ok(()),
            (HandKind::ParallelJaw, Some(_)) => Err(WireError::invalid(
                "/fingertips",
                "only a multi_finger hand has fingertips",
            )),
            (HandKind::MultiFinger, None) => Err(WireError::invalid(
                "/fingertips",
                "a multi_finger hand needs its fingertips",
            )),
            (HandKind::MultiFinger, Some(f)) => f.validate(),
        }?;
        match &self.urdf {
            None => Ok(()),
            Some(u) => u.validate(self.kind, self.finger_count()),
        }
    }
}

impl HandUrdf {
    /// The checks that need the rest of the description (the URDF itself was
    /// checked when the description was read).
    fn validate(&self, kind: HandKind, fingers: usize) -> Result<(), WireError> {
        let links = self.fingertip_links.len();
        match kind {
            HandKind::MultiFinger if links != fingers => Err(WireError::invalid(
                "/urdf/fingertip_links",
                format!(
                    "the hand has {fingers} fingers but fingertip_links names {links} links; \
                     name one fingertip link per finger, in the order of fingertips.fingers"
                ),
            )),
            HandKind::ParallelJaw if links != 0 && links != 2 => Err(WireError::invalid(
                "/urdf/fingertip_links",
                format!("a parallel jaw has 2 fingertips; {links} links are named"),
            )),
            _ if self.tcp_in_base.is_none() => Err(WireError::invalid(
                "/urdf/tcp_in_base",
                "not derived from the URDF; read descriptions with HandDescription::from_json, \
                 from_yaml or from_value",
            )),
            _ => Ok(()),
        }
    }
}

impl Fingertips {
    fn validate(&self) -> Result<(), WireError> {
        if self.count == 0 {
            return Err(WireError::invalid(
                "/fingertips/count",
                "must be at least 1",
            ));
        }
        if self.count > crate::hand::MAX_HAND_FINGERS {
            return Err(WireError::invalid(
                "/fingertips/count",
                format!(
                    "at most {} fingers are supported",
                    crate::hand::MAX_HAND_FINGERS
                ),
            ));
        }
        if self.fingers.len() != self.count {
            return Err(WireError::invalid(
                "/fingertips/fingers",
                format!(
                    "count is {} but {} fingers are described",
                    self.count,
                    self.fingers.len()
                ),
            ));
        }
        if !self.pad_cone_deg.is_finite() || self.pad_cone_deg <= 0.0 || self.pad_cone_deg > 180.0 {
            return Err(WireError::invalid(
                "/fingertips/pad_cone_deg",
                "must be in (0, 180] degrees",
            ));
        }
        if let Some(r) = self.tip_radius {
            if !r.is_finite() || r <= 0.0 || r > 0.1 {
                return Err(WireError::invalid(
                    "/fingertips/tip_radius",
                    "must be a radius in metres, in (0, 0.1]",
                ));
            }
        }
        for (i, f) in self.fingers.iter().enumerate() {
            let at = format!("/fingertips/fingers/{i}");
            if f.name.trim().is_empty() {
                return Err(WireError::invalid(
                    format!("{at}/name"),
                    "must not be empty",
                ));
            }
            f.workspace.validate(&format!("{at}/workspace"))?;
            if let PadNormal::Fixed(n) = f.pad_normal {
                let p = format!("{at}/pad_normal");
                for (k, v) in n.iter().enumerate() {
                    finite(&format!("{p}/{k}"), *v)?;
                }
                if n.iter().map(|v| v * v).sum::<f64>() < 1e-12 {
                    return Err(WireError::invalid(p, "must not be the zero vector"));
                }
            }
        }
        Ok(())
    }
}

impl Workspace {
    fn validate(&self, at: &str) -> Result<(), WireError> {
        match *self {
            Workspace::Annulus {
                r_min,
                r_max,
                z_min,
                z_max,
                azimuth_deg,
            } => {
                let a = at;
                nonneg(&format!("{a}/r_min"), r_min)?;
                positive(&format!("{a}/r_max"), r_max)?;
                finite(&format!("{a}/z_min"), z_min)?;
                finite(&format!("{a}/z_max"), z_max)?;
                if r_max <= r_min {
                    return Err(WireError::invalid(
                        format!("{a}/r_max"),
                        "must be > r_min (the workspace is empty)",
                    ));
                }
                if z_max <= z_min {
                    return Err(WireError::invalid(
                        format!("{a}/z_max"),
                        "must be > z_min (the workspace is empty)",
                    ));
                }
                if let Some([lo, hi]) = azimuth_deg {
                    finite(&format!("{a}/azimuth_deg/0"), lo)?;
                    finite(&format!("{a}/azimuth_deg/1"), hi)?;
                    if hi <= lo || hi - lo > 360.0 {
                        return Err(WireError::invalid(
                            format!("{a}/azimuth_deg"),
                            "needs lo < hi <= lo + 360 degrees",
                        ));
                    }
                }
                Ok(())
            }
            Workspace::Box { min, max } => {
                let b = at;
                for k in 0..3 {
                    finite(&format!("{b}/min/{k}"), min[k])?;
                    finite(&format!("{b}/max/{k}"), max[k])?;
                    if max[k] <= min[k] {
                        return Err(WireError::invalid(
                            format!("{b}/max/{k}"),
                            "must be > min (the workspace is empty)",
                        ));
                    }
                }
                Ok(())
            }
        }
    }
}

fn nonneg(at: &str, v: f64) -> Result<(), WireError> {
    finite(at, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(WireError::invalid(at, format!("must be >= 0, got {v}")))
    }
}
