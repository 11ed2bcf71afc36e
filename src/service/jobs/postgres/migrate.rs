//! Versioned migrations of the queue's tables, run at start-up by every replica: each
//! `migrations/NNNN_name.sql` is applied once, in its own transaction, and recorded in
//! `graspd_migrations`; a session advisory lock makes replicas starting together take
//! turns. A database migrated by a newer graspd is refused rather than guessed at.

use tokio_postgres::Client;

/// Every migration: version, name, SQL. Append only; never edit one that shipped.
const MIGRATIONS: &[(i32, &str, &str)] = &[
    (1, "jobs", include_str!("migrations/0001_jobs.sql")),
    (
        2,
        "item_gist",
        include_str!("migrations/0002_item_gist.sql"),
    ),
];

/// The advisory lock key of the migrations ("graspd" in ASCII).
const LOCK: i64 = 0x6772_6173_7064;

/// Why the schema could not be brought up to date.
#[derive(Debug, thiserror::Error)]
pub enum MigrateError {
    /// The database did not answer or refused a statement.
    #[error("{0}")]
    Db(#[from] tokio_postgres::Error),
    /// A newer graspd migrated this database.
    #[error(
        "the queue's tables are at version {found}, newer than this graspd knows ({known}); \
         run the newer graspd, or point --queue at another database"
    )]
    Newer {
        /// The newest version applied.
        found: i32,
        /// The newest version this build has.
        known: i32,
    },
}

/// Applies the migrations `client`'s database lacks; answers the versions applied now.
pub async fn migrate(client: &mut Client) -> Result<Vec<i32>, MigrateError> {
    client
        .execute("SELECT pg_advisory_lock($1)", &[&LOCK])
        .await?;
    let applied = apply(client).await;
    // A lost connection releases the lock by itself; an error here changes nothing.
    let _ = client
        .execute("SELECT pg_advisory_unlock($1)", &[&LOCK])
        .await;
    applied
}

async fn apply(client: &mut Client) -> Result<Vec<i32>, MigrateError> {
    client
        .batch_execute(
            "CREATE TABLE IF NOT EXISTS graspd_migrations (
                 version integer PRIMARY KEY,
                 name    text NOT NULL,
                 applied timestamptz NOT NULL DEFAULT now()
             )",
        )
        .await?;
    let done: Vec<i32> = client
        .query("SELECT version FROM graspd_migrations", &[])
        .await?
        .iter()
        .map(|r| r.get(0))
        .collect();
    let known = MIGRATIONS.iter().map(|m| m.0).max().unwrap_or(0);
    if let Some(&found) = done.iter().max()
        && found > known
    {
        return Err(MigrateError::Newer { found, known });
    }
    let mut now = Vec::new();
    for &(version, name, sql) in MIGRATIONS {
        if done.contains(&version) {
            continue;
        }
        let tx = client.transaction().await?;
        tx.batch_execute(sql).await?;
        tx.execute(
            "INSERT INTO graspd_migrations (version, name) VALUES ($1, $2)",
            &[&version, &name],
        )
        .await?;
        tx.commit().await?;
        tracing::info!(version, name, "queue migration applied");
        now.push(version);
    }
    Ok(now)
}

#[cfg(test)]
mod tests {
    use super::MIGRATIONS;

    #[test]
    fn versions_are_consecutive_from_one() {
        for (k, m) in MIGRATIONS.iter().enumerate() {
            assert_eq!(m.0, k as i32 + 1, "migration {} out of order", m.1);
            assert!(!m.2.trim().is_empty());
        }
    }
}
