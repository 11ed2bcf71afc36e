//! Length units of uploaded files, the conversion to metres, the extent limits
//! and the "declared units look wrong" check.

use super::error::{LoadError, LoadErrorKind};
use super::mesh::RawMesh;
use std::fmt;
use std::str::FromStr;

/// The unit an uploaded file's coordinates are in. All internal work is in metres.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Metres (the default).
    #[default]
    M,
    /// Centimetres.
    Cm,
    /// Millimetres.
    Mm,
    /// Inches.
    In,
}

/// All units, in the order the unit guess tries them.
pub const ALL_UNITS: [Units; 4] = [Units::M, Units::Cm, Units::Mm, Units::In];

/// Meshes smaller than this (metres, largest bounding-box side) are refused.
pub const MIN_EXTENT: f64 = 1e-6;
/// Meshes larger than this (metres) are refused.
pub const MAX_EXTENT: f64 = 1e3;
/// Graspable objects are between these sizes (metres); outside, the units are suspect.
const PLAUSIBLE: (f64, f64) = (0.005, 2.0);

impl Units {
    /// The name as written in requests.
    pub fn as_str(self) -> &'static str {
        match self {
            Units::M => "m",
            Units::Cm => "cm",
            Units::Mm => "mm",
            Units::In => "in",
        }
    }

    /// Converts a coordinate in these units to metres. Divides for cm and mm
    /// so that decimal inputs (12.5 mm) give the correctly rounded metre value.
    #[inline]
    pub fn to_metres(self, x: f64) -> f64 {
        match self {
            Units::M => x,
            Units::Cm => x / 100.0,
            Units::Mm => x / 1000.0,
            Units::In => x * 0.0254,
        }
    }

    /// Metres per unit.
    pub fn metres_per_unit(self) -> f64 {
        self.to_metres(1.0)
    }
}

/// Converts `raw` from `units` to metres.
pub fn scale(mut raw: RawMesh, units: Units) -> RawMesh {
    if units != Units::M {
        for v in &mut raw.vertices {
            *v = v.map(|x| units.to_metres(x));
        }
    }
    raw
}

/// The unit a file's coordinates are taken in, and the mesh in metres: the unit the
/// file declares (`declared`, metres a unit, already applied to `mesh`), else `given`
/// (the upload's `units`, applied here). A declared unit and a given one that is not
/// the default (`m`) must agree: two answers to one question are refused rather than
/// one of them silently ignored. A declared unit that is none of m, cm, mm, in is
/// reported as `m`, as the mesh is then in metres.
pub fn applied(
    mesh: RawMesh,
    declared: Option<f64>,
    given: Units,
) -> Result<(RawMesh, Units), LoadError> {
    let Some(metres) = declared else {
        return Ok((scale(mesh, given), given));
    };
    let close = |u: Units| (u.metres_per_unit() - metres).abs() <= 1e-9 * metres;
    if given != Units::M && !close(given) {
        return Err(LoadError::new(
            LoadErrorKind::UnitsConflict,
            format!(
                "the file declares its unit as {metres} m (<unit meter=\"{metres}\">) and units={given} \
                 disagrees: leave units out, or give the file's own"
            ),
        ));
    }
    let unit = ALL_UNITS
        .into_iter()
        .find(|u| close(*u))
        .unwrap_or(Units::M);
    Ok((mesh, unit))
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Units {
    type Err = LoadError;
    fn from_str(s: &str) -> Result<Self, LoadError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" | "metre" | "meter" | "metres" | "meters" => Ok(Units::M),
            "cm" => Ok(Units::Cm),
            "mm" => Ok(Units::Mm),
            "in" | "inch" | "inches" => Ok(Units::In),
            _ => Err(LoadError::new(
                LoadErrorKind::BadUnits,
                format!("units {s:?} is not one of m, cm, mm, in"),
            )
            .at("units")),
        }
    }
}

/// Refuses a mesh whose largest side `extent_m` (metres) is below 1 µm or above 1 km.
pub fn check_extent(extent_m: f64, declared: Units) -> Result<(), LoadError> {
    check_extent_of("the mesh is", extent_m, declared)
}

/// [`check_extent`] for something other than a mesh: `what` begins the message ("the
/// points span").
pub fn check_extent_of(what: &str, extent_m: f64, declared: Units) -> Result<(), LoadError> {
    let guess = guess_units(extent_m, declared)
        .map(|u| {
            format!(
                " (declared {declared}; {u} would make it {})",
                human(rescale(extent_m, declared, u))
            )
        })
        .unwrap_or_default();
    if extent_m.is_nan() || extent_m < MIN_EXTENT {
        return Err(LoadError::new(
            LoadErrorKind::TooSmall,
            format!(
                "{what} {} across, below the 1 µm minimum{guess}",
                human(extent_m)
            ),
        ));
    }
    if extent_m > MAX_EXTENT {
        return Err(LoadError::new(
            LoadErrorKind::TooBig,
            format!(
                "{what} {} across, above the 1 km maximum{guess}",
                human(extent_m)
            ),
        ));
    }
    Ok(())
}

/// The warning for an object whose size suggests the declared units are wrong, if any.
pub fn units_warning(extent_m: f64, declared: Units) -> Option<String> {
    let u = guess_units(extent_m, declared)?;
    Some(format!(
        "declared units look wrong: in {declared} the object is {} across; \
         in {u} it would be {}, a more plausible size for a grasped object",
        human(extent_m),
        human(rescale(extent_m, declared, u))
    ))
}

/// A unit other than `declared` that makes an implausibly sized object plausible.
fn guess_units(extent_m: f64, declared: Units) -> Option<Units> {
    let plausible = |e: f64| (PLAUSIBLE.0..=PLAUSIBLE.1).contains(&e);
    if !extent_m.is_finite() || extent_m <= 0.0 || plausible(extent_m) {
        return None;
    }
    // The first unit, in the order mesh files are written in (CAD exports are in
    // millimetres, scans and simulators in metres, inches and centimetres are rarer),
    // that makes the object plausible: a 10 mm cube written in mm and declared m is
    // 10 m, and millimetres, not centimetres (10 cm, nearer a hand-held size), is what
    // its author meant.
    [Units::Mm, Units::M, Units::In, Units::Cm]
        .into_iter()
        .find(|&u| u != declared && plausible(rescale(extent_m, declared, u)))
}

fn rescale(extent_m: f64, from: Units, to: Units) -> f64 {
    extent_m / from.metres_per_unit() * to.metres_per_unit()
}

/// A length in metres, printed at a readable scale.
pub fn human(m: f64) -> String {
    if m >= 1.0 {
        format!("{m:.3} m")
    } else if m >= 1e-3 {
        format!("{:.3} mm", m * 1e3)
    } else {
        format!("{:.3} µm", m * 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mug_in_metres_declared_mm_is_flagged() {
        // A 0.1 m mug declared as mm is 0.1 mm across.
        let w = units_warning(Units::Mm.to_metres(0.1), Units::Mm).expect("warning");
        assert!(w.contains("in m it would be 100.000 mm"), "{w}");
        assert_eq!(units_warning(0.1, Units::M), None);
    }

    #[test]
    fn a_millimetre_cube_declared_in_metres_is_told_millimetres() {
        // A 10 mm cube written in mm and declared m is 10 m across.
        let w = units_warning(10.0, Units::M).expect("warning");
        assert!(w.contains("in mm it would be 10.000 mm"), "{w}");
        // Declared cm, the same cube is 100 mm across: plausible, no warning.
        assert_eq!(units_warning(0.1, Units::Cm), None);
    }

    #[test]
    fn extent_limits() {
        assert_eq!(
            check_extent(5e-7, Units::M).unwrap_err().kind,
            LoadErrorKind::TooSmall
        );
        assert_eq!(
            check_extent(2e3, Units::M).unwrap_err().kind,
            LoadErrorKind::TooBig
        );
        assert_eq!(
            check_extent(f64::NAN, Units::M).unwrap_err().kind,
            LoadErrorKind::TooSmall
        );
        assert!(check_extent(0.1, Units::M).is_ok());
    }

    #[test]
    fn parse_units() {
        assert_eq!("MM".parse::<Units>().unwrap(), Units::Mm);
        let e = "furlong".parse::<Units>().unwrap_err();
        assert!(e.to_string().contains("m, cm, mm, in"));
    }
}
