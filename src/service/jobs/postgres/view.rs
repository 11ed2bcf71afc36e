//! A shared job's view, read from its row: status, counts, timings, and the summary,
//! computed from the stored results once the job is done and kept in its row.

use super::inner::{Inner, db_error};
use crate::service::Error;
use crate::service::jobs::{Gist, Item, JobStatus, JobView, Summary, Tally, now};
use tokio_postgres::Row;

/// The columns [`Inner::view`] reads, for one job or all.
pub(super) const VIEW: &str = "SELECT j.id, j.created, j.cancelled, j.total, j.started, j.finished, \
     j.summary, j.error, \
     count(i.idx) FILTER (WHERE i.state = 'done'), \
     count(i.idx) FILTER (WHERE i.state = 'done' AND NOT i.ok) \
     FROM graspd_jobs j LEFT JOIN graspd_items i ON i.job_id = j.id";

impl Inner {
    /// A job's view from its row (`id, created, cancelled, total, started, finished,
    /// summary, error, done, failed`), its summary computed and kept once it is done.
    pub(super) fn view(&self, row: &Row) -> Result<JobView, Error> {
        let id: String = row.get(0);
        let created: f64 = row.get(1);
        let cancelled: bool = row.get(2);
        let total = row.get::<_, i32>(3) as u64;
        let started: Option<f64> = row.get(4);
        let finished: Option<f64> = row.get(5);
        let summary: Option<String> = row.get(6);
        let error: Option<String> = row.get(7);
        let done = row.get::<_, i64>(8) as u64;
        let failed = row.get::<_, i64>(9) as u64;
        let status = if error.is_some() {
            JobStatus::Failed
        } else if cancelled {
            JobStatus::Cancelled
        } else if done == total {
            JobStatus::Done
        } else if started.is_none() {
            JobStatus::Queued
        } else {
            JobStatus::Running
        };
        let finished = match status {
            JobStatus::Done | JobStatus::Failed | JobStatus::Cancelled => finished.or(Some(now())),
            _ => None,
        };
        let summary = match (status, summary) {
            (JobStatus::Done, Some(s)) => serde_json::from_str::<Summary>(&s).ok(),
            (JobStatus::Done, None) => Some(self.summarise(&id)?),
            _ => None,
        };
        let elapsed = started.map(|s| (finished.unwrap_or_else(now) - s).max(0.0));
        let rate = elapsed
            .filter(|e| *e > 0.0 && done > 0)
            .map(|e| done as f64 / e);
        let eta = match status {
            JobStatus::Queued | JobStatus::Running => rate.map(|r| (total - done) as f64 / r),
            _ => None,
        };
        Ok(JobView {
            id,
            status,
            total,
            done,
            failed,
            created,
            started,
            finished,
            elapsed_s: elapsed,
            items_per_s: rate,
            eta_s: eta,
            summary,
            error,
        })
    }

    /// The summary of done job `id`, from its stored results in item order; kept in
    /// its row so that it is computed once.
    fn summarise(&self, id: &str) -> Result<Summary, Error> {
        let job = id.to_owned();
        let rows = self.call(move |c| async move {
            c.query(
                "SELECT item, key, gist FROM graspd_items WHERE job_id = $1 ORDER BY idx",
                &[&job],
            )
            .await
            .map_err(|e| db_error(&e))
        })?;
        let mut tally = Tally::default();
        for row in &rows {
            let Ok(item) = serde_json::from_str::<Item>(&row.get::<_, String>(0)) else {
                continue;
            };
            let gist: Option<Gist> = row
                .get::<_, Option<String>>(2)
                .and_then(|g| serde_json::from_str(&g).ok());
            match gist {
                Some(gist) => tally.add_gist(&item, &gist),
                // Done before the gist was kept (migration 2): read its result.
                None => {
                    if let Some(outcome) = self.stored(&row.get::<_, String>(1))? {
                        tally.add(&item, &outcome);
                    }
                }
            }
        }
        let summary = tally.summary();
        let text = serde_json::to_string(&summary).unwrap_or_default();
        let job = id.to_owned();
        self.call(move |c| async move {
            c.execute(
                "UPDATE graspd_jobs SET summary = $2 WHERE id = $1 AND summary IS NULL",
                &[&job, &text],
            )
            .await
            .map_err(|e| db_error(&e))
        })?;
        Ok(summary)
    }
}
