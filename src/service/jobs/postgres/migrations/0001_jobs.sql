-- graspd's shared job queue, version 1: jobs and their items.
-- An item is queued, claimed (by `replica` until `lease_until`) or done.

CREATE TABLE graspd_jobs (
    id        text PRIMARY KEY,
    -- Submission order: replicas serve the oldest job first.
    seq       bigserial UNIQUE,
    created   double precision NOT NULL,
    cancelled boolean NOT NULL DEFAULT false,
    total     integer NOT NULL,
    started   double precision,
    finished  double precision,
    -- The summary (JSON), written once when the last item is done.
    summary   text,
    -- Why the job failed, when it did.
    error     text
);

CREATE TABLE graspd_items (
    job_id      text NOT NULL REFERENCES graspd_jobs (id),
    idx         integer NOT NULL,
    -- The hash of the request: the result's key in the store.
    key         text NOT NULL,
    -- The item (kind and request), JSON.
    item        text NOT NULL,
    state       text NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'claimed', 'done')),
    ok          boolean,
    replica     text,
    lease_until timestamptz,
    attempts    integer NOT NULL DEFAULT 0,
    PRIMARY KEY (job_id, idx)
);

-- The claim scans only unfinished items.
CREATE INDEX graspd_items_open ON graspd_items (job_id, idx) WHERE state <> 'done';
