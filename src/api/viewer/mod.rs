//! `GET /viewer` and its assets: a page that runs a search and draws its glTF scene
//! with WebGL (no third-party code, no network but this service). The files live in
//! `src/api/viewer/` and are compiled in, so the served page is the tested one. They
//! never need the token (see `middleware::is_public`); the page sends the one its
//! user gives it with every API call.

use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};

pub const INDEX_HTML: &str = include_str!("index.html");
pub const VIEWER_JS: &str = include_str!("viewer.js");
pub const STYLE_CSS: &str = include_str!("style.css");

/// Scripts, styles and connections from this origin only (and the page's own blob:
/// of the scene it offers for download): the page works offline.
const CSP: &str = "default-src 'self'; img-src 'self' data: blob:; connect-src 'self' blob:; \
                   object-src 'none'; base-uri 'none'; frame-ancestors 'none'";

fn asset(body: &'static str, content_type: &'static str) -> Response {
    let mut resp = body.into_response();
    let h = resp.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    resp
}

/// `GET /viewer`.
pub async fn viewer_index() -> Response {
    asset(INDEX_HTML, "text/html; charset=utf-8")
}

/// `GET /viewer/viewer.js`.
pub async fn viewer_js() -> Response {
    asset(VIEWER_JS, "text/javascript; charset=utf-8")
}

/// `GET /viewer/style.css`.
pub async fn viewer_css() -> Response {
    asset(STYLE_CSS, "text/css; charset=utf-8")
}
