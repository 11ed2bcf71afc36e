//! Built-in hands, addressable as `builtin:NAME`, with figures from the makers' public
//! data sheets. Every number says where it came from; where a data sheet gives none, the
//! comment says so and states the assumption (mostly finger and palm sizes, which data
//! sheets draw but do not tabulate, and pad friction, which none of them give).
//!
//! Friction: no data sheet gives a pad friction coefficient. We assume mu = 0.5 for
//! rubber/silicone-like pads on dry plastic, metal or cardboard: a conservative middle of
//! published rubber-on-dry-surface values (0.5..1.0), so the force core does not count on
//! more friction than a typical pad gives.

use super::description::{
    ContactKind, Finger, Fingertips, FrameConvention, HandDescription, HandKind, PadContact,
    PadNormal, PalmSize, Workspace,
};

/// Names of the built-in hands, without the `builtin:` prefix.
pub const NAMES: &[&str] = &["robotiq-2f-85", "franka-hand", "barrett-bh8", "allegro"];

/// The assumed pad friction coefficient (see the module documentation).
pub const ASSUMED_PAD_MU: f64 = 0.5;

/// The contact patch radius assumed for the parallel jaws' soft pads, metres (see
/// [`robotiq_2f_85`]); the multi-finger hands' fingertips stay point contacts.
pub const ASSUMED_PAD_PATCH_RADIUS: f64 = 0.005;

/// The built-in hand `name` (with or without the `builtin:` prefix).
pub fn get(name: &str) -> Option<HandDescription> {
    match name.strip_prefix("builtin:").unwrap_or(name) {
        "robotiq-2f-85" => Some(robotiq_2f_85()),
        "franka-hand" => Some(franka_hand()),
        "barrett-bh8" => Some(barrett_bh8()),
        "allegro" => Some(allegro()),
        _ => None,
    }
}

/// Robotiq 2F-85 adaptive parallel gripper, in parallel (fingertip) grasping mode.
fn robotiq_2f_85() -> HandDescription {
    HandDescription {
        name: "robotiq-2f-85".into(),
        kind: HandKind::ParallelJaw,
        frame: FrameConvention::default(),
        // 2F-85 data sheet / instruction manual: stroke 85 mm (0..85 mm opening).
        min_aperture: 0.0,
        max_aperture: 0.085,
        // Not in the data sheet. From the manual's dimension drawing of the standard
        // fingertip pad: about 22 mm wide; we assume 22 mm.
        finger_width: 0.022,
        // Not tabulated. Assumed from the drawing: the finger reaches about 50 mm beyond
        // the body, is about 10 mm thick behind the pad, and the flat pad is about 30 mm long.
        finger_depth: 0.05,
        finger_thickness: 0.01,
        pad_length: 0.03,
        // Body: the manual's drawing gives a 75 mm coupling diameter and a body about
        // 150 mm wide across the fingers when open; assumed 100 mm deep behind the fingers.
        palm: PalmSize {
            x: 0.15,
            y: 0.075,
            z: 0.10,
        },
        // Data sheet: grip force 20..235 N; each pad pushes the whole grip force.
        max_force: 235.0,
        mu: ASSUMED_PAD_MU,
        // Soft silicone pads (the standard fingertip). The data sheet gives no contact
        // patch; we assume a 5 mm radius disc: the 22 x 30 mm pad touches a curved object
        // over a much smaller region than its face, and a smaller patch is the
        // conservative choice (less torsion counted on). gamma = (2/3)·0.5·5 mm = 1.67 mm.
        contact: PadContact {
            model: ContactKind::Soft,
            patch_radius: Some(ASSUMED_PAD_PATCH_RADIUS),
        },
        fingertips: None,
        urdf: None,
    }
}

/// Franka Emika Hand (the Panda / FR3 parallel gripper).
fn franka_hand() -> HandDescription {
    HandDescription {
        name: "franka-hand".into(),
        kind: HandKind::ParallelJaw,
        frame: FrameConvention::default(),
        // Franka data sheet: stroke 80 mm (40 mm per finger).
        min_aperture: 0.0,
        max_aperture: 0.08,
        // Not tabulated. From the finger collision geometry in franka_description (URDF):
        // about 20 mm wide, 10 mm thick; assumed pad 20 mm long at the tip.
        finger_width: 0.02,
        finger_thickness: 0.01,
        pad_length: 0.02,
        // franka_description: fingers' root 58.4 mm and the TCP 103.4 mm from the flange,
        // so the TCP sits ~45 mm beyond the hand body; with the TCP at mid-pad (10 mm
        // behind the tip) the finger reaches 55 mm from the body.
        finger_depth: 0.055,
        // Hand body: about 204 mm wide, 63 mm deep, 58.4 mm tall (franka_description
        // hand mesh extents; the data sheet gives no body size).
        palm: PalmSize {
            x: 0.204,
            y: 0.063,
            z: 0.0584,
        },
        // Data sheet: continuous grasping force 70 N (140 N maximum); we use the
        // continuous figure as the planning limit.
        max_force: 70.0,
        mu: ASSUMED_PAD_MU,
        // Rubber fingertip pads; the same assumed 5 mm patch as the Robotiq's.
        contact: PadContact {
            model: ContactKind::Soft,
            patch_radius: Some(ASSUMED_PAD_PATCH_RADIUS),
        },
        fingertips: None,
        urdf: None,
    }
}

/// Barrett BH8-282 three-finger hand: finger 3 fixed, fingers 1 and 2 spread about the palm.
fn barrett_bh8() -> HandDescription {
    // BarrettHand kinematics (BH8-series manual, D-H table): finger bases 25 mm from the
    // palm centre, links 70 mm and 50 mm (+ fingertip pad), so a fingertip reaches at most
    // about 145 mm from the palm axis; fingers close towards the axis. The workspace below
    // is an assumed annulus of that reach, in front of the palm (z 25..150 mm).
    let annulus = |azimuth_deg| Workspace::Annulus {
        r_min: 0.0,
        r_max: 0.145,
        z_min: 0.025,
        z_max: 0.15,
        azimuth_deg: Some(azimuth_deg),
    };
    HandDescription {
        name: "barrett-bh8".into(),
        kind: HandKind::MultiFinger,
        frame: FrameConvention::default(),
        // Span between fingertips: not tabulated; assumed 0..250 mm from the reach above.
        min_aperture: 0.0,
        max_aperture: 0.25,
        // BH8 finger links are about 25 mm wide (drawing); thickness and depth assumed.
        finger_width: 0.025,
        finger_depth: 0.145,
        finger_thickness: 0.02,
        pad_length: 0.05,
        // Palm: assumed a 100 x 100 mm face, 80 mm deep (the drawing shows a rounded
        // palm about that size).
        palm: PalmSize {
            x: 0.1,
            y: 0.1,
            z: 0.08,
        },
        // BH8-series data sheet: 2 kg (about 20 N) active fingertip force.
        max_force: 20.0,
        mu: ASSUMED_PAD_MU,
        fingertips: Some(Fingertips {
            count: 3,
            pad_cone_deg: 90.0,
            // Assumed: half the 25 mm finger width; the distal pads are rounded.
            tip_radius: Some(0.0125),
            // Data sheet: spread 180 degrees for fingers 1 and 2 together; finger 3 fixed.
            // Assumed sectors: finger 3 closes from -X (azimuth 180 +- 35), fingers 1 and
            // 2 each sweep 0..+-110 degrees (each finger bends about 20 degrees beyond its
            // spread in its own plane, hence the margins).
            fingers: vec![
                Finger {
                    name: "finger_1".into(),
                    workspace: annulus([-10.0, 110.0]),
                    pad_normal: PadNormal::RADIAL,
                },
                Finger {
                    name: "finger_2".into(),
                    workspace: annulus([-110.0, 10.0]),
                    pad_normal: PadNormal::RADIAL,
                },
                Finger {
                    name: "finger_3".into(),
                    workspace: annulus([145.0, 215.0]),
                    pad_normal: PadNormal::RADIAL,
                },
            ],
        }),
        contact: PadContact::default(),
        urdf: None,
    }
}

/// Wonik Robotics Allegro Hand (v4, right hand): index, middle, ring and an opposed thumb.
///
/// Palm frame: +Z the palm normal, +X from the wrist towards the finger roots, +Y across
/// the palm towards the index finger.
fn allegro() -> HandDescription {
    // Finger geometry from allegro_hand_description (URDF): finger roots 45.2 mm apart
    // across the palm (y = +45.2, 0, -45.2 mm) near the top of the palm (x ~ 95 mm);
    // links 54 + 38.4 + 26.7 mm + a 12 mm radius fingertip. The boxes are assumed reach
    // regions of those chains curled towards the palm, in front of it (z > 10 mm).
    let finger = |name: &str, y0: f64, y1: f64| Finger {
        name: name.into(),
        workspace: Workspace::Box {
            min: [0.0, y0, 0.01],
            max: [0.17, y1, 0.13],
        },
        // Curled fingertips push back towards the wrist and down to the palm.
        pad_normal: PadNormal::Fixed([-1.0, 0.0, -1.0]),
    };
    HandDescription {
        name: "allegro".into(),
        kind: HandKind::MultiFinger,
        frame: FrameConvention::default(),
        // Span between fingertips: not tabulated; assumed 0..200 mm.
        min_aperture: 0.0,
        max_aperture: 0.2,
        // Data sheet: fingertips 28 mm wide (24 mm diameter tips on ~28 mm links);
        // thickness assumed the same, depth the chain length above.
        finger_width: 0.028,
        finger_depth: 0.13,
        finger_thickness: 0.028,
        pad_length: 0.03,
        // Palm: about 95 x 100 mm, 40 mm thick (URDF base link extents, rounded).
        palm: PalmSize {
            x: 0.095,
            y: 0.1,
            z: 0.04,
        },
        // The data sheet gives no fingertip force. Assumed 10 N: roughly what the
        // 0.7 N.m class joint torques give at the ~70 mm lever of a curled finger.
        max_force: 10.0,
        mu: ASSUMED_PAD_MU,
        fingertips: Some(Fingertips {
            count: 4,
            pad_cone_deg: 90.0,
            // allegro_hand_description: 12 mm radius fingertips (24 mm diameter).
            tip_radius: Some(0.012),
            fingers: vec![
                finger("index", 0.02, 0.075),
                finger("middle", -0.025, 0.025),
                finger("ring", -0.075, -0.02),
                Finger {
                    name: "thumb".into(),
                    // The thumb root sits low on the palm and opposes the fingers.
                    workspace: Workspace::Box {
                        min: [-0.03, -0.06, 0.01],
                        max: [0.1, 0.06, 0.12],
                    },
                    pad_normal: PadNormal::Fixed([1.0, 0.0, -1.0]),
                },
            ],
        }),
        contact: PadContact::default(),
        urdf: None,
    }
}
