//! The HTTP service (axum).
