//! The one table of every route the service serves, and the template a concrete path
//! belongs to.

/// One route the router serves: method and path template.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Route {
    pub method: &'static str,
    pub path: &'static str,
}

/// Every route of the service, as the router registers them.
pub const ROUTES: &[Route] = &[
    Route {
        method: "POST",
        path: "/v1/evaluate",
    },
    Route {
        method: "POST",
        path: "/v1/search",
    },
    Route {
        method: "POST",
        path: "/v1/objects",
    },
    Route {
        method: "GET",
        path: "/v1/objects",
    },
    Route {
        method: "GET",
        path: "/v1/objects/{id}",
    },
    Route {
        method: "DELETE",
        path: "/v1/objects/{id}",
    },
    Route {
        method: "GET",
        path: "/v1/objects/{id}/mesh",
    },
    Route {
        method: "POST",
        path: "/v1/hands",
    },
    Route {
        method: "GET",
        path: "/v1/hands",
    },
    Route {
        method: "GET",
        path: "/v1/hands/{id}",
    },
    Route {
        method: "DELETE",
        path: "/v1/hands/{id}",
    },
    Route {
        method: "POST",
        path: "/v1/scenes",
    },
    Route {
        method: "GET",
        path: "/v1/scenes",
    },
    Route {
        method: "GET",
        path: "/v1/scenes/{id}",
    },
    Route {
        method: "DELETE",
        path: "/v1/scenes/{id}",
    },
    Route {
        method: "POST",
        path: "/v1/jobs",
    },
    Route {
        method: "GET",
        path: "/v1/jobs",
    },
    Route {
        method: "GET",
        path: "/v1/jobs/{id}",
    },
    Route {
        method: "DELETE",
        path: "/v1/jobs/{id}",
    },
    Route {
        method: "GET",
        path: "/v1/jobs/{id}/results",
    },
    Route {
        method: "GET",
        path: "/v1/jobs/{id}/events",
    },
    Route {
        method: "GET",
        path: "/healthz",
    },
    Route {
        method: "GET",
        path: "/readyz",
    },
    Route {
        method: "GET",
        path: "/metrics",
    },
    Route {
        method: "GET",
        path: "/openapi.yaml",
    },
    Route {
        method: "GET",
        path: "/viewer",
    },
    Route {
        method: "GET",
        path: "/viewer/viewer.js",
    },
    Route {
        method: "GET",
        path: "/viewer/style.css",
    },
];

/// The route template a concrete path belongs to (the metrics label), or
/// `"unmatched"`, so random paths cannot blow up the label set.
pub fn route_template(path: &str) -> &'static str {
    if let Some(r) = ROUTES.iter().find(|r| r.path == path) {
        return r.path;
    }
    // `/v1/<collection>/{id}` and `/v1/<collection>/{id}/<tail>`, an id of one segment.
    let under = |prefix: &str, tail: &str| {
        path.strip_prefix(prefix)
            .and_then(|rest| match tail {
                "" => Some(rest),
                t => rest.strip_suffix(t),
            })
            .is_some_and(|id| !id.is_empty() && !id.contains('/'))
    };
    const TEMPLATES: [(&str, &str, &str); 7] = [
        ("/v1/objects/", "", "/v1/objects/{id}"),
        ("/v1/objects/", "/mesh", "/v1/objects/{id}/mesh"),
        ("/v1/hands/", "", "/v1/hands/{id}"),
        ("/v1/scenes/", "", "/v1/scenes/{id}"),
        ("/v1/jobs/", "", "/v1/jobs/{id}"),
        ("/v1/jobs/", "/results", "/v1/jobs/{id}/results"),
        ("/v1/jobs/", "/events", "/v1/jobs/{id}/events"),
    ];
    TEMPLATES
        .iter()
        .find(|(prefix, tail, _)| under(prefix, tail))
        .map_or("unmatched", |t| t.2)
}
