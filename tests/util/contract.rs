//! The openapi.yaml contract: parsed with serde_norway, responses validated with the
//! `jsonschema` crate against the schema the document gives for their route,
//! status and media type.

use super::Resp;
use serde_json::{Value, json};
use std::collections::BTreeSet;

/// The parsed openapi.yaml.
pub struct Contract {
    pub doc: Value,
}

impl Contract {
    /// Parses the repository's openapi.yaml.
    pub fn load() -> Contract {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../openapi.yaml");
        let text = std::fs::read_to_string(path).expect("read openapi.yaml");
        let doc: Value = serde_norway::from_str(&text).expect("openapi.yaml is not valid YAML");
        Contract { doc }
    }

    /// Every `(METHOD, path)` the document describes.
    pub fn routes(&self) -> BTreeSet<(String, String)> {
        let mut out = BTreeSet::new();
        for (path, item) in self.doc["paths"].as_object().expect("paths") {
            for (method, _) in item.as_object().expect("path item") {
                if matches!(
                    method.as_str(),
                    "get" | "post" | "put" | "patch" | "delete" | "head" | "options"
                ) {
                    out.insert((method.to_ascii_uppercase(), path.clone()));
                }
            }
        }
        out
    }

    /// Follows a local `$ref` (`#/components/...`) once, if there is one.
    fn resolve<'a>(&'a self, v: &'a Value) -> &'a Value {
        match v.get("$ref").and_then(Value::as_str) {
            Some(r) => self
                .doc
                .pointer(r.strip_prefix('#').expect("local $ref"))
                .unwrap_or_else(|| panic!("dangling $ref {r}")),
            None => v,
        }
    }

    /// Panics unless `resp` is documented for `method path` (its status, media type
    /// and headers) and its body validates against the documented schema.
    pub fn check(&self, method: &str, path: &str, resp: &Resp) {
        let op = self.doc["paths"][path]
            .get(method.to_ascii_lowercase())
            .unwrap_or_else(|| panic!("{method} {path} is not in openapi.yaml"));
        let status = resp.status.to_string();
        let response = op["responses"]
            .get(&status)
            .or_else(|| op["responses"].get("default"))
            .unwrap_or_else(|| {
                panic!(
                    "{method} {path} answered {status}, not documented in openapi.yaml: {}",
                    resp.text()
                )
            });
        let response = self.resolve(response);
        if let Some(headers) = response.get("headers").and_then(Value::as_object) {
            for name in headers.keys() {
                assert!(
                    resp.header(name).is_some(),
                    "{method} {path} {status}: documented header {name} missing"
                );
            }
        }
        let Some(content) = response.get("content") else {
            // Documented without a body (204).
            assert!(
                resp.body.is_empty(),
                "{method} {path} {status}: documented without a body, got {}",
                resp.text()
            );
            return;
        };
        let media = resp
            .header("content-type")
            .map(|c| {
                c.split(';')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_ascii_lowercase()
            })
            .unwrap_or_default();
        let content = content.get(&media).unwrap_or_else(|| {
            panic!("{method} {path} {status}: media type {media:?} not documented")
        });
        let schema = &content["schema"];
        if media == "application/json" || media.ends_with("+json") {
            let instance: Value = serde_json::from_slice(&resp.body)
                .unwrap_or_else(|e| panic!("{method} {path} {status}: body is not JSON ({e})"));
            self.validate(schema, &instance, &format!("{method} {path} {status}"));
        } else {
            assert!(
                !resp.body.is_empty(),
                "{method} {path} {status}: empty {media} body"
            );
            if media == "application/yaml" {
                let instance: Value =
                    serde_norway::from_slice(&resp.body).expect("served YAML parses");
                // A YAML document with a schema of its own (not just "a string"), such as
                // a hand description, must match it like JSON does.
                if schema.get("$ref").is_some() {
                    self.validate(
                        schema,
                        &instance,
                        &format!("{method} {path} {status} (YAML)"),
                    );
                }
            }
        }
    }

    /// Validates `instance` against `schema` (which may `$ref` the components).
    pub fn validate(&self, schema: &Value, instance: &Value, what: &str) {
        let mut root = match schema {
            Value::Object(m) => m.clone(),
            _ => panic!("{what}: schema is not an object"),
        };
        root.insert(
            "$schema".into(),
            json!("https://json-schema.org/draft/2020-12/schema"),
        );
        root.insert("components".into(), self.doc["components"].clone());
        let root = Value::Object(root);
        let validator =
            jsonschema::validator_for(&root).unwrap_or_else(|e| panic!("{what}: bad schema: {e}"));
        let errors: Vec<String> = validator
            .iter_errors(instance)
            .map(|e| format!("{} at {}", e, e.instance_path()))
            .collect();
        assert!(
            errors.is_empty(),
            "{what}: response does not match openapi.yaml:\n{}\nbody: {instance}",
            errors.join("\n")
        );
    }

    /// Whether `instance` matches `#/components/schemas/<name>`.
    pub fn accepts(&self, name: &str, instance: &Value) -> bool {
        let mut root = serde_json::Map::new();
        root.insert(
            "$schema".into(),
            json!("https://json-schema.org/draft/2020-12/schema"),
        );
        root.insert("$ref".into(), json!(format!("#/components/schemas/{name}")));
        root.insert("components".into(), self.doc["components"].clone());
        jsonschema::validator_for(&Value::Object(root))
            .unwrap_or_else(|e| panic!("{name}: bad schema: {e}"))
            .is_valid(instance)
    }

    /// Validates `instance` against `#/components/schemas/<name>`.
    pub fn validate_named(&self, name: &str, instance: &Value) {
        let schema = json!({ "$ref": format!("#/components/schemas/{name}") });
        self.validate(&schema, instance, name);
    }
}
