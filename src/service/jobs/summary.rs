//! What a finished job found, per object and hand: the table `graspd batch` prints and
//! the `summary` of `GET /v1/jobs/{id}`.

use super::outcome::Outcome;
use super::spec::Item;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write;

/// One object × hand of a job.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub object: String,
    /// The hand reference, `inline` for a description given in the request, or `none`.
    pub hand: String,
    pub items: u64,
    /// Items whose answer holds at least one grasp (an evaluation: status `ok`).
    pub found: u64,
    /// The best grasp's score over the items, when any was found.
    pub best_score: Option<f64>,
    /// The median of the best grasps' Ferrari-Canny ε.
    pub median_epsilon: Option<f64>,
    /// Items without a grasp, by reason: the problem's type (`not-found`, `invalid` ...)
    /// for a failed call, `no_grasp` for a search that found none, or an evaluation's
    /// status.
    pub failures: BTreeMap<String, u64>,
}

/// The summary of a job: one row per object × hand, in the order they first appear.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub rows: Vec<Row>,
}

/// What a summary needs of one finished item, small enough to keep beside it (the shared
/// queue keeps it in the item's row, so a summary reads no results back).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Gist {
    /// Whether the call succeeded.
    pub ok: bool,
    /// Why no grasp: the problem's type for a failed call, `no_grasp` for a search that
    /// found none, an evaluation's status; `None` when it found one.
    pub failure: Option<String>,
    /// The best grasp's score.
    pub best_score: Option<f64>,
    /// The best grasp's Ferrari-Canny ε.
    pub epsilon: Option<f64>,
}

impl Gist {
    /// The gist of `outcome`.
    pub fn of(outcome: &Outcome) -> Gist {
        let body: Value = serde_json::from_slice(&outcome.body).unwrap_or(Value::Null);
        let mut gist = Gist {
            ok: outcome.ok,
            ..Gist::default()
        };
        if !outcome.ok {
            let kind = body["type"].as_str().unwrap_or("failed");
            gist.failure = Some(
                kind.strip_prefix("urn:graspd:problem:")
                    .unwrap_or(kind)
                    .to_owned(),
            );
        } else if let Some(grasps) = body.get("grasps").and_then(Value::as_array) {
            match grasps.first() {
                None => gist.failure = Some("no_grasp".to_owned()),
                Some(best) => {
                    gist.best_score = best["score"].as_f64();
                    gist.epsilon = best["quality"]["epsilon"].as_f64();
                }
            }
        } else if let Some(other) = body["status"].as_str().filter(|s| *s != "ok") {
            gist.failure = Some(other.to_owned());
        }
        gist
    }
}

/// Accumulates a summary item by item.
#[derive(Default)]
pub struct Tally {
    rows: Vec<Row>,
    epsilons: Vec<Vec<f64>>,
}

fn hand_of(request: &Value) -> String {
    match request.get("hand") {
        Some(Value::String(r)) => r.clone(),
        Some(Value::Object(h)) => match h.get("gripper") {
            Some(Value::String(r)) => r.clone(),
            Some(_) => "inline".to_owned(),
            None => "none".to_owned(),
        },
        Some(_) => "inline".to_owned(),
        None => "none".to_owned(),
    }
}

impl Tally {
    /// Counts one finished item.
    pub fn add(&mut self, item: &Item, outcome: &Outcome) {
        self.add_gist(item, &Gist::of(outcome));
    }

    /// Counts one finished item from its gist.
    pub fn add_gist(&mut self, item: &Item, gist: &Gist) {
        let object = item
            .request
            .get("object")
            .and_then(Value::as_str)
            .unwrap_or("-")
            .to_owned();
        let hand = hand_of(&item.request);
        let at = match self
            .rows
            .iter()
            .position(|r| r.object == object && r.hand == hand)
        {
            Some(i) => i,
            None => {
                self.rows.push(Row {
                    object,
                    hand,
                    ..Default::default()
                });
                self.epsilons.push(Vec::new());
                self.rows.len() - 1
            }
        };
        let row = &mut self.rows[at];
        row.items += 1;
        if let Some(score) = gist.best_score {
            row.best_score = Some(row.best_score.map_or(score, |b| b.max(score)));
        }
        if let Some(eps) = gist.epsilon {
            self.epsilons[at].push(eps);
        }
        match &gist.failure {
            Some(reason) => *row.failures.entry(reason.clone()).or_insert(0) += 1,
            None => row.found += 1,
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> Summary {
        let mut rows = self.rows.clone();
        for (row, eps) in rows.iter_mut().zip(&self.epsilons) {
            let mut e = eps.clone();
            e.sort_by(f64::total_cmp);
            row.median_epsilon = match e.len() {
                0 => None,
                n if n % 2 == 1 => Some(e[n / 2]),
                n => Some((e[n / 2 - 1] + e[n / 2]) / 2.0),
            };
        }
        Summary { rows }
    }
}

impl Summary {
    /// The table a person reads: one line per object × hand.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<28} {:<24} {:>6} {:>6} {:>8} {:>10}  failures\n",
            "object", "hand", "items", "found", "best", "median ε"
        );
        let num = |x: Option<f64>, p: usize| x.map_or("-".to_owned(), |v| format!("{v:.p$}"));
        for r in &self.rows {
            let failures: Vec<String> =
                r.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
            let _ = writeln!(
                out,
                "{:<28} {:<24} {:>6} {:>6} {:>8} {:>10}  {}",
                r.object,
                r.hand,
                r.items,
                r.found,
                num(r.best_score, 3),
                num(r.median_epsilon, 4),
                if failures.is_empty() {
                    "-".to_owned()
                } else {
                    failures.join(", ")
                }
            );
        }
        out
    }
}
