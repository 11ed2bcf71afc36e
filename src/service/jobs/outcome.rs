//! Running one item and writing its result line.

use super::spec::{Item, ItemKind};
use crate::service::{Form, Service, evaluate_plan, problem, search_run};
use serde::Serialize;
use serde_json::value::RawValue;
use std::sync::Arc;

/// How an item ended: its answer (the single call's JSON, byte for byte) or the
/// problem document the single call would answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Whether the call succeeded.
    pub ok: bool,
    /// The response or the problem, JSON.
    pub body: Vec<u8>,
}

impl Outcome {
    /// The stored form: `ok\n` or `failed\n`, then the body.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = if self.ok {
            b"ok\n".to_vec()
        } else {
            b"failed\n".to_vec()
        };
        out.extend_from_slice(&self.body);
        out
    }

    /// Reads the stored form back; `None` for bytes it did not write.
    pub fn from_bytes(bytes: &[u8]) -> Option<Outcome> {
        let (ok, body) = if let Some(b) = bytes.strip_prefix(b"ok\n") {
            (true, b)
        } else {
            (false, bytes.strip_prefix(b"failed\n")?)
        };
        serde_json::from_slice::<serde::de::IgnoredAny>(body).ok()?;
        Some(Outcome {
            ok,
            body: body.to_vec(),
        })
    }
}

/// Runs `item` as the single call would (CPU-heavy: call it off the async runtime).
pub fn run(service: &Arc<Service>, item: &Item) -> Outcome {
    let body = item.body();
    let result = match item.kind {
        ItemKind::Search => search_run(service, &body, Form::Json).map(|o| o.answer.json),
        ItemKind::Evaluate => {
            evaluate_plan(service, &body).and_then(|job| job.run(Form::Json).map(|a| a.json))
        }
    };
    match result {
        Ok(json) => Outcome {
            ok: true,
            body: json,
        },
        Err(e) => Outcome {
            ok: false,
            body: serde_json::to_vec(&problem::of(&e)).unwrap_or_default(),
        },
    }
}

/// One line of a job's results.
#[derive(Serialize)]
struct Line<'a> {
    index: usize,
    request: &'a serde_json::Value,
    request_hash: &'a str,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    response: Option<&'a RawValue>,
    #[serde(skip_serializing_if = "Option::is_none")]
    problem: Option<&'a RawValue>,
}

/// The NDJSON line of item `index` (with its newline): `{index, request, request_hash,
/// status, response | problem}`, the body copied in verbatim.
pub fn line(index: usize, item: &Item, hash: &str, outcome: &Outcome) -> Vec<u8> {
    let raw = std::str::from_utf8(&outcome.body)
        .ok()
        .and_then(|s| serde_json::from_str::<&RawValue>(s).ok());
    let null = RawValue::NULL;
    let body = raw.unwrap_or(null);
    let line = Line {
        index,
        request: &item.request,
        request_hash: hash,
        status: if outcome.ok { "ok" } else { "failed" },
        response: outcome.ok.then_some(body),
        problem: (!outcome.ok).then_some(body),
    };
    let mut out = serde_json::to_vec(&line).unwrap_or_default();
    out.push(b'\n');
    out
}
