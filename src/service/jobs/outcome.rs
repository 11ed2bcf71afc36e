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
    /// The replica that computed it (`--replica`), when a queue computed it.
    pub replica: Option<String>,
}

impl Outcome {
    /// The stored form: a first line `ok` or `failed`, then ` <replica>` when known,
    /// then the body.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = if self.ok {
            b"ok".to_vec()
        } else {
            b"failed".to_vec()
        };
        if let Some(r) = &self.replica {
            out.push(b' ');
            out.extend_from_slice(r.as_bytes());
        }
        out.push(b'\n');
        out.extend_from_slice(&self.body);
        out
    }

    /// Reads the stored form back; `None` for bytes it did not write.
    pub fn from_bytes(bytes: &[u8]) -> Option<Outcome> {
        let cut = bytes.iter().position(|&b| b == b'\n')?;
        let head = std::str::from_utf8(&bytes[..cut]).ok()?;
        let body = &bytes[cut + 1..];
        let (status, replica) = match head.split_once(' ') {
            Some((s, r)) => (s, Some(r.to_owned())),
            None => (head, None),
        };
        let ok = match status {
            "ok" => true,
            "failed" => false,
            _ => return None,
        };
        serde_json::from_slice::<serde::de::IgnoredAny>(body).ok()?;
        Some(Outcome {
            ok,
            body: body.to_vec(),
            replica,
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
            replica: None,
        },
        Err(e) => Outcome {
            ok: false,
            body: serde_json::to_vec(&problem::of(&e)).unwrap_or_default(),
            replica: None,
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
    /// The replica that computed it.
    #[serde(skip_serializing_if = "Option::is_none")]
    replica: Option<&'a str>,
}

/// The NDJSON line of item `index` (with its newline): `{index, request, request_hash,
/// status, response | problem, replica}`, the body copied in verbatim.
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
        replica: outcome.replica.as_deref(),
    };
    let mut out = serde_json::to_vec(&line).unwrap_or_default();
    out.push(b'\n');
    out
}
