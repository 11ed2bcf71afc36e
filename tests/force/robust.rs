//! Arbitrary bytes and arbitrary f64s (NaN, infinities, 1e300, all-equal points)
//! never panic, and nothing non-finite comes out.

use graspd::force::{
    Contact, Evaluation, Interaction, Load, Method, Options, Vec3, evaluate, optimal,
};
use graspd::service::evaluate::run;
use graspd::wire::evaluate::{EvaluateResponse, parse_request, respond};
use proptest::prelude::*;

/// Any f64, with the nasty ones over-represented.
fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        -10.0f64..10.0,
    ]
}

/// Mostly ordinary numbers, now and then a nasty one: most inputs have at most one
/// bad number.
fn mostly_finite() -> impl Strategy<Value = f64> {
    prop_oneof![24 => 0.05f64..2.0, 4 => -2.0f64..2.0, 1 => nasty()]
}

fn v3_mostly_finite() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(mostly_finite()).prop_map(Vec3::from)
}

fn v3() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(nasty()).prop_map(Vec3::from)
}

fn finite_evaluation(ev: &Evaluation) -> bool {
    let v = |v: &Vec3| v.iter().all(|x| x.is_finite());
    let o = |x: Option<f64>| x.is_none_or(f64::is_finite);
    ev.axis.is_none_or(|a| {
        v(&a.direction)
            && v(&a.point)
            && a.force.is_finite()
            && a.moment.is_finite()
            && a.pitch.is_finite()
    }) && ev.fingers().iter().all(|f| {
        v(&f.force)
            && v(&f.equilibrating_force)
            && v(&f.interaction_force)
            && f.interaction_magnitude.is_finite()
            && f.lower_bound.is_finite()
            && o(f.tan_phi_predicted)
            && o(f.tan_phi_actual)
            && f.normal_force.is_finite()
    }) && ev.max_finger_force.is_finite()
        && ev.max_interaction.is_finite()
        && ev.residual_force.is_finite()
        && ev.residual_moment.is_finite()
}

/// Serialising and parsing back gives the same response: a NaN would come back as
/// `null` (and fail to parse where a number is required, or differ where optional).
fn json_round_trips(resp: &EvaluateResponse) -> bool {
    let text = serde_json::to_string(resp).unwrap();
    serde_json::from_str::<EvaluateResponse>(&text).is_ok_and(|back| &back == resp)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let _ = parse_request(&bytes);
        let _ = run(&bytes);
    }

    /// JSON-shaped text with random tokens in the number slots.
    #[test]
    fn json_shaped_garbage_never_panics(tokens in prop::collection::vec(
        prop_oneof![Just("1e999".to_string()), Just("-0".to_string()), Just("null".to_string()),
            Just("\"x\"".to_string()), Just("[]".to_string()), Just("{}".to_string()),
            Just("1e300".to_string()), any::<f64>().prop_map(|f| format!("{f:e}")),
            any::<i64>().prop_map(|i| i.to_string())], 12)) {
        let text = format!(
            r#"{{"contacts": [{{"position": [{}, {}, {}], "mu": {}}}, {{"position": [{}, 1, 0], "normal": [{}, 0, 1], "mu": 0.3}},
               {{"position": [0, {}, 1], "mu": 0.5}}], "load": {{"force": [{}, 0, {}], "point": [0, 0, {}], "couple": [{}, 0, 0]}},
               "safety": {}, "optimal": true}}"#,
            tokens[0], tokens[1], tokens[2], tokens[3], tokens[4], tokens[5], tokens[6], tokens[7], tokens[8],
            tokens[9], tokens[10], tokens[11]);
        if let Ok(resp) = run(text.as_bytes()) {
            prop_assert!(json_round_trips(&resp), "{}", text);
        }
    }

    /// Arbitrary numbers straight into the force core (the library does not get the
    /// wire layer's validation).
    #[test]
    fn arbitrary_f64_never_panic(
        positions in prop::collection::vec((v3(), prop::option::of(v3()), nasty()), 0..10),
        force in v3(), point in v3(), couple in v3(), safety in nasty(),
        method in prop_oneof![Just(Method::I), Just(Method::II)],
        interaction in prop_oneof![Just(Interaction::Combinatorial), Just(Interaction::Paper), Just(Interaction::Radial)],
    ) {
        let contacts: Vec<Contact> = positions.iter()
            .map(|(p, n, mu)| Contact::point(*p, *n, *mu))
            .collect();
        let load = Load { force, point, couple };
        let options = Options { method, interaction, safety };
        let ev = evaluate(&contacts, &load, &options);
        prop_assert!(finite_evaluation(&ev), "{:?}", ev);
        prop_assert!(ev.reason.is_some() || ev.status == graspd::force::Status::Ok);
        prop_assert!(json_round_trips(&respond(&contacts, &options, &ev, None)));
        // The baselines too, for the problems that got past validation.
        if ev.status != graspd::force::Status::IllPosed {
            let opt = optimal::solve(&contacts, &load, &options, &ev);
            prop_assert!(json_round_trips(&respond(&contacts, &options, &ev, Some(&opt))));
        }
    }

    /// The reason of an ill-posed input is the one `validation::check` gives, whichever
    /// number is wrong (the hot path infers most of the check from its own numbers),
    /// and an input the check passes is not refused for a reason of the check.
    #[test]
    fn input_reasons_are_the_checks(
        positions in prop::collection::vec((v3_mostly_finite(), prop::option::of(v3_mostly_finite()), mostly_finite()), 0..10),
        force in v3_mostly_finite(), point in v3_mostly_finite(), couple in v3_mostly_finite(),
        safety in mostly_finite(),
    ) {
        use graspd::force::validation::{check, reason};
        let contacts: Vec<Contact> = positions.iter()
            .map(|(p, n, mu)| Contact::point(*p, *n, *mu))
            .collect();
        let load = Load { force, point, couple };
        let options = Options { safety, ..Options::default() };
        let ev = evaluate(&contacts, &load, &options);
        match check(&contacts, &load, &options) {
            Err(r) => {
                prop_assert_eq!(ev.status, graspd::force::Status::IllPosed);
                prop_assert_eq!(ev.reason, Some(r));
                prop_assert!(ev.fingers().is_empty());
            }
            Ok(()) => {
                let input = [reason::TOO_FEW, reason::TOO_MANY, reason::NON_FINITE, reason::MU,
                    reason::SAFETY, reason::NORMAL];
                prop_assert!(ev.reason.is_none_or(|r| !input.contains(&r)), "{:?}", ev);
            }
        }
        prop_assert!(finite_evaluation(&ev), "{:?}", ev);
    }

    /// All contacts at one point, whatever the load.
    #[test]
    fn all_equal_points_are_ill_posed(p in v3(), n in 2usize..10, force in v3()) {
        let contacts = vec![Contact::point(p, None, 0.5); n];
        let load = Load { force, point: Vec3::zeros(), couple: Vec3::zeros() };
        let ev = evaluate(&contacts, &load, &Options::default());
        prop_assert_eq!(ev.status, graspd::force::Status::IllPosed);
        prop_assert!(finite_evaluation(&ev));
    }
}
