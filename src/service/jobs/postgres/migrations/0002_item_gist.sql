-- graspd's shared job queue, version 2: each done item keeps the gist of its result
-- (JSON: failure, best score, epsilon), so a job's summary is read from the database
-- instead of from every result in the store.

ALTER TABLE graspd_items ADD COLUMN gist text;
