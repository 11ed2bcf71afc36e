//! The pose check, run: `POST /v1/evaluate` with a `hand` and `poses`, and `graspd
//! evaluate` with the same JSON. The request is validated in the order its errors are
//! reported (the poses, the frame, the hand, the object, the load, then the settings),
//! then each pose is validated and checked in turn ([`crate::search::verify`]).

use super::answer::Form;
use super::cost::{self, Budget};
use super::lookup::{self, Catalog, Failure};
use super::quality::measure;
use super::scenes;
use crate::force::{Interaction, Method, Options, Vec3};
use crate::hand::Motions;
use crate::search::verify::PoseCheck;
use crate::wire::WireError;
use crate::wire::obstacles::SceneField;
use crate::wire::plausible;
use crate::wire::poses::{self, PoseEvaluateResponse, PoseResult};
use crate::wire::search::gripper::{frame, resolve};
use crate::wire::search::task_load;

/// Parses, validates and checks every pose of one request.
pub fn run<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
) -> Result<PoseEvaluateResponse, Failure<C::Error>> {
    run_as(bytes, catalog, Form::Json, Budget::UNLIMITED).map(|(response, _)| response)
}

/// [`run`], with the scene of the answer when `form` asks for it.
pub fn run_as<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    form: Form,
    budget: Budget<'_>,
) -> Result<(PoseEvaluateResponse, Option<Vec<u8>>), Failure<C::Error>> {
    let req = poses::parse(bytes)?;
    let frame = frame(req.object_pose.as_ref())?;
    let named = match &req.hand {
        serde_json::Value::String(reference) => Some(lookup::hand(catalog, reference, "/hand")?),
        _ => None,
    };
    let hand = resolve(Some(&req.hand), named, "/hand")?
        .ok_or_else(|| WireError::invalid("/hand", "a hand is required"))?;
    let object = lookup::object(catalog, &req.object, "/object")?;
    let task = task_load(&req.load, &object)?;
    let load = task.supplied();
    let settings = poses::settings(&req, &hand, &object, &task)?;
    cost::poses(
        req.poses.len(),
        hand.finger_count(),
        &settings.quality.params,
        settings.quality.robust.as_ref(),
    )
    .admit("this pose check", budget.max_cost)
    .map_err(Failure::Budget)?;
    let scene = scenes::resolve(catalog, req.scene.as_ref())?;
    let stored = matches!(req.scene, Some(SceneField::Stored(_)));
    let placed = scenes::place(scene.as_deref(), &object, &frame.object_pose, stored)?;
    let links = crate::wire::hand::finger_links(&hand, "/hand")?;
    let check = PoseCheck {
        object: &object,
        hand: &hand,
        links: links.as_ref(),
        load,
        mu: settings.mu,
        contact: settings.contact,
        patch_torsion: settings.patch_torsion,
        min_pad_overlap: settings.min_pad_overlap,
        stability: task.stability(),
        options: Options {
            method: Method::I,
            interaction: Interaction::Combinatorial,
            safety: settings.safety,
        },
        keep_out: &settings.keep_out,
        clearance: settings.clearance,
        scene: placed.as_ref(),
        motions: Motions::default(),
        frame: frame.object_pose,
    };
    let mut results = Vec::with_capacity(req.poses.len());
    let mut warnings = plausible::hand_lengths(&hand, "/hand");
    warnings.extend(plausible::load_mass(
        &req.load,
        hand.finger_count(),
        settings.mu,
        hand.max_force,
    ));
    let reach = hand.finger_depth + hand.max_aperture;
    for (i, p) in req.poses.iter().enumerate() {
        budget.check().map_err(Failure::Budget)?;
        let input = poses::pose(i, p, &hand, &frame)?;
        let at = input.pose.position();
        let distance = (object.project(&at).position - at).norm();
        warnings.extend(plausible::pose_distance(
            distance,
            object.size(),
            reach,
            i,
            format!("/poses/{i}/position"),
        ));
        let verdict = match &input.contacts {
            None => check.jaw(&input.pose),
            Some(points) => check.fingertips(&input.pose, points),
        };
        let quality = verdict.input.as_ref().map(|input| {
            measure(
                &settings.quality,
                input,
                &|p: &Vec3| object.surface_at(p),
                budget.cancel,
            )
        });
        results.push(PoseResult {
            index: i,
            verdict,
            quality,
        });
    }
    let mut response = poses::respond(
        &object.id,
        &hand.name,
        &frame,
        &load,
        settings.quality.conventions(),
        results,
    );
    response.warnings = warnings;
    let scene = form
        .scene(|| {
            crate::wire::scene::poses_scene(
                &req,
                &response,
                &object,
                &hand,
                &frame.object_pose,
                scene.as_deref(),
            )
        })
        .map_err(Failure::Internal)?;
    Ok((response, scene))
}
