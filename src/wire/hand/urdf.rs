//! The `urdf` block of a hand description on the wire: the block is read and its URDF
//! resolved ([`crate::hand::urdf::derive`]) before the description itself is, so the
//! fingertip workspaces it derives can fill the fingers that give none; the derived
//! TCP offset is stored in the block. Errors become JSON pointers into the block
//! (`/urdf/xml`, `/urdf/tcp_link`, `/urdf/fingertip_links/1`, ...).

use crate::hand::Pose;
use crate::hand::description::{HandDescription, HandUrdf, TcpInBase, Workspace};
use crate::hand::links::FingerLinks;
use crate::hand::urdf::{UrdfError, UrdfField, derive};
use crate::wire::error::{WireError, pointer_of};
use serde_json::Value;

/// Largest difference between a given `tcp_in_base` and the derived one that still
/// counts as the same (far below any machining tolerance, far above JSON round-off).
const SAME_POSE: f64 = 1e-9;

/// Deserialises `value` into `T`; a failure names the field by JSON pointer, prefixed
/// with `prefix` (the pointer of `value` in the whole document).
pub(super) fn deserialize_at<T: serde::de::DeserializeOwned>(
    value: Value,
    prefix: &str,
) -> Result<T, WireError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let pointer = format!("{prefix}{}", pointer_of(e.path()));
        WireError::malformed(pointer, e.into_inner().to_string())
    })
}

/// Resolves the `urdf` block of `doc` (a hand description as a JSON value), if it has
/// one, and fills each finger that gives no `workspace` with the one derived for it.
/// Returns the derived TCP pose, for [`store_tcp`] once the description is read.
pub(super) fn apply(doc: &mut Value) -> Result<Option<Pose>, WireError> {
    let block = match doc.get("urdf") {
        Some(b) if !b.is_null() => Some(deserialize_at::<HandUrdf>(b.clone(), "/urdf")?),
        _ => None,
    };
    let derived = block.as_ref().map(derive).transpose().map_err(urdf_error)?;
    let workspaces: &[Workspace] = derived.as_ref().map_or(&[], |d| &d.workspaces);
    let Some(fingers) = doc
        .pointer_mut("/fingertips/fingers")
        .and_then(Value::as_array_mut)
    else {
        return Ok(derived.map(|d| d.tcp_in_base));
    };
    let count = fingers.len();
    for (i, finger) in fingers.iter_mut().enumerate() {
        let Some(finger) = finger.as_object_mut() else {
            continue;
        };
        if finger.contains_key("workspace") {
            continue;
        }
        match (workspaces.get(i), &block) {
            (Some(w), _) => {
                let w = serde_json::to_value(w).map_err(|e| {
                    WireError::invalid("/urdf", format!("cannot write a workspace: {e}"))
                })?;
                finger.insert("workspace".to_owned(), w);
            }
            (None, Some(b)) => {
                return Err(WireError::invalid(
                    "/urdf/fingertip_links",
                    format!(
                        "fingertips.fingers has {count} fingers but fingertip_links names {} \
                         links; name one fingertip link per finger, in the same order",
                        b.fingertip_links.len()
                    ),
                ));
            }
            (None, None) => {
                return Err(WireError::malformed(
                    format!("/fingertips/fingers/{i}/workspace"),
                    "missing; give the fingertip's reachable region, or a urdf block with \
                     fingertip_links to derive it from",
                ));
            }
        }
    }
    Ok(derived.map(|d| d.tcp_in_base))
}

/// Stores the derived TCP pose in the description's `urdf` block; a `tcp_in_base` the
/// description gave must be that pose.
pub(super) fn store_tcp(d: &mut HandDescription, derived: Option<Pose>) -> Result<(), WireError> {
    let (Some(block), Some(pose)) = (d.urdf.as_mut(), derived) else {
        return Ok(());
    };
    let want = TcpInBase::from_pose(&pose);
    if let Some(given) = &block.tcp_in_base {
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= SAME_POSE);
        let q = given.quaternion_xyzw;
        let flipped = q.map(|v| -v);
        let same_q = close(&q, &want.quaternion_xyzw) || close(&flipped, &want.quaternion_xyzw);
        if !(close(&given.position, &want.position) && same_q) {
            return Err(WireError::invalid(
                "/urdf/tcp_in_base",
                format!(
                    "is derived from the URDF, which gives position {:?} and quaternion_xyzw \
                     {:?}; leave it out or give those values",
                    want.position, want.quaternion_xyzw
                ),
            ));
        }
    }
    block.tcp_in_base = Some(want);
    Ok(())
}

/// The finger links of `d`'s URDF ([`FingerLinks::of`]), a problem at its pointer
/// under `prefix` (the description's own pointer in the request, `""` for a whole
/// document).
pub fn finger_links(d: &HandDescription, prefix: &str) -> Result<Option<FingerLinks>, WireError> {
    FingerLinks::of(d).map_err(|e| urdf_error(e).nested_in(prefix))
}

/// A URDF problem as an invalid value at the pointer of the field it is about.
fn urdf_error(e: UrdfError) -> WireError {
    let pointer = match e.field {
        UrdfField::Xml => "/urdf/xml".to_owned(),
        UrdfField::BaseLink => "/urdf/base_link".to_owned(),
        UrdfField::TcpLink => "/urdf/tcp_link".to_owned(),
        UrdfField::FingertipLink(i) => format!("/urdf/fingertip_links/{i}"),
    };
    WireError::invalid(pointer, e.message)
}
