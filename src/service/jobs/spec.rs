//! A job as submitted (`POST /v1/jobs`, a `graspd batch` manifest): an explicit list of
//! requests, or a cross-product of objects × hands × loads, expanded into items in
//! object-major order. Each item is the exact request a single call takes, keyed by
//! the hash of its kind and bytes.

use crate::object::record::sha256;
use crate::wire::WireError;
use crate::wire::error::pointer_of;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Which call an item is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ItemKind {
    /// `POST /v1/search`.
    Search,
    /// `POST /v1/evaluate`.
    Evaluate,
}

/// One request of a job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Item {
    pub kind: ItemKind,
    /// The request body, as the single call takes it.
    pub request: Value,
}

impl Item {
    /// The request's bytes, as sent to the call.
    pub fn body(&self) -> Vec<u8> {
        serde_json::to_vec(&self.request).unwrap_or_default()
    }

    /// The item's key: 32 hex digits of the SHA-256 of its kind and request bytes.
    pub fn hash(&self) -> String {
        let kind = match self.kind {
            ItemKind::Search => "search",
            ItemKind::Evaluate => "evaluate",
        };
        let mut bytes = format!("{kind}\n").into_bytes();
        bytes.extend(self.body());
        let mut h = sha256(&bytes);
        h.truncate(32);
        h
    }
}

/// One entry of an explicit `items` list: `{"search": {...}}` or `{"evaluate": {...}}`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ItemSpec {
    search: Option<serde_json::Map<String, Value>>,
    evaluate: Option<serde_json::Map<String, Value>>,
}

/// The body of `POST /v1/jobs`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    items: Option<Vec<ItemSpec>>,
    objects: Option<Vec<String>>,
    /// Each a hand reference (`"builtin:robotiq-2f-85"`, a stored id: the search's
    /// `hand.gripper`) or a search `hand` object.
    hands: Option<Vec<Value>>,
    /// Each a search `load` object.
    loads: Option<Vec<serde_json::Map<String, Value>>>,
    /// The `search` block every item shares.
    search: Option<serde_json::Map<String, Value>>,
    /// The `filters` block every item shares.
    filters: Option<serde_json::Map<String, Value>>,
    /// The `quality` block every item shares.
    quality: Option<Value>,
    /// The `scene` every item shares (inline, or `"scene:<id>"`).
    scene: Option<Value>,
}

/// The items of a manifest given as JSON, or YAML when `yaml` (the `graspd batch`
/// file); at most `max_items` of them.
pub fn expand(bytes: &[u8], yaml: bool, max_items: usize) -> Result<Vec<Item>, WireError> {
    let manifest: Manifest = if yaml {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| WireError::malformed("", "the manifest is not UTF-8"))?;
        let de = serde_norway::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de)
            .map_err(|e| WireError::malformed(pointer_of(e.path()), e.inner().to_string()))?
    } else {
        crate::wire::error::parse_object(bytes, "a job manifest")?
    };
    let items = match (manifest.items, manifest.objects) {
        (Some(_), Some(_)) => {
            return Err(WireError::invalid(
                "/objects",
                "give either items (an explicit list) or objects (a cross-product), not both",
            ));
        }
        (None, None) => {
            return Err(WireError::invalid(
                "",
                "give items (a list of {\"search\": ...} or {\"evaluate\": ...}) or objects \
                 (with hands and loads, a cross-product of searches)",
            ));
        }
        (Some(list), None) => {
            for key in ["hands", "loads", "search", "filters", "quality", "scene"] {
                let given = match key {
                    "hands" => manifest.hands.is_some(),
                    "loads" => manifest.loads.is_some(),
                    "search" => manifest.search.is_some(),
                    "filters" => manifest.filters.is_some(),
                    "quality" => manifest.quality.is_some(),
                    _ => manifest.scene.is_some(),
                };
                if given {
                    return Err(WireError::invalid(
                        format!("/{key}"),
                        "belongs to a cross-product (objects); an explicit item carries its own",
                    ));
                }
            }
            explicit(list)?
        }
        (None, Some(objects)) => {
            if let Some(hands) = &manifest.hands
                && let Some(i) = hands.iter().position(|h| !(h.is_string() || h.is_object()))
            {
                return Err(WireError::malformed(
                    format!("/hands/{i}"),
                    "a hand is a reference (\"builtin:robotiq-2f-85\", a stored id) or a search hand object",
                ));
            }
            let loads: Option<Vec<Value>> = manifest
                .loads
                .map(|l| l.into_iter().map(Value::Object).collect());
            cross(
                &objects,
                manifest.hands.as_deref(),
                loads.as_deref(),
                [
                    ("search", manifest.search.map(Value::Object)),
                    ("filters", manifest.filters.map(Value::Object)),
                    ("quality", manifest.quality),
                    ("scene", manifest.scene),
                ],
            )
        }
    };
    if items.is_empty() {
        return Err(WireError::invalid("", "the job has no items"));
    }
    if items.len() > max_items {
        return Err(WireError::too_large(
            "",
            format!(
                "{} items is over this server's limit of {max_items} a job",
                items.len()
            ),
        ));
    }
    Ok(items)
}

fn explicit(list: Vec<ItemSpec>) -> Result<Vec<Item>, WireError> {
    list.into_iter()
        .enumerate()
        .map(|(i, spec)| match (spec.search, spec.evaluate) {
            (Some(request), None) => Ok(Item {
                kind: ItemKind::Search,
                request: Value::Object(request),
            }),
            (None, Some(request)) => Ok(Item {
                kind: ItemKind::Evaluate,
                request: Value::Object(request),
            }),
            _ => Err(WireError::invalid(
                format!("/items/{i}"),
                "each item is {\"search\": request} or {\"evaluate\": request}",
            )),
        })
        .collect()
}

/// The searches of every object × hand × load, objects outermost.
fn cross(
    objects: &[String],
    hands: Option<&[Value]>,
    loads: Option<&[Value]>,
    shared: [(&str, Option<Value>); 4],
) -> Vec<Item> {
    let none = [Value::Null];
    let hands = hands.filter(|h| !h.is_empty()).unwrap_or(&none);
    let loads = loads.filter(|l| !l.is_empty()).unwrap_or(&none);
    let mut items = Vec::with_capacity(objects.len() * hands.len() * loads.len());
    for object in objects {
        for hand in hands {
            for load in loads {
                let mut request = serde_json::Map::new();
                request.insert("object".into(), Value::String(object.clone()));
                match hand {
                    Value::Null => {}
                    Value::String(reference) => {
                        request.insert("hand".into(), serde_json::json!({"gripper": reference}));
                    }
                    other => {
                        request.insert("hand".into(), other.clone());
                    }
                }
                if !load.is_null() {
                    request.insert("load".into(), load.clone());
                }
                for (key, value) in &shared {
                    if let Some(v) = value {
                        request.insert((*key).into(), v.clone());
                    }
                }
                items.push(Item {
                    kind: ItemKind::Search,
                    request: Value::Object(request),
                });
            }
        }
    }
    items
}

/// A job's id: 32 hex digits of the SHA-256 of its items' keys, in order, so the same
/// job submitted again is the same job.
pub fn job_id(items: &[Item]) -> String {
    let keys: Vec<String> = items.iter().map(Item::hash).collect();
    let mut id = sha256(keys.join("\n").as_bytes());
    id.truncate(32);
    id
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cross_product_runs_objects_then_hands_then_loads() {
        let body = br#"{"objects": ["builtin:can", "builtin:mug"],
            "hands": ["builtin:robotiq-2f-85", {"fingers": 3}],
            "loads": [{"mass": 0.1}, {"mass": 0.2}, {"mass": 0.3}],
            "search": {"candidates": 100}}"#;
        let items = expand(body, false, 100).unwrap();
        assert_eq!(items.len(), 12);
        assert_eq!(items[0].request["object"], "builtin:can");
        assert_eq!(items[0].request["hand"]["gripper"], "builtin:robotiq-2f-85");
        assert_eq!(items[2].request["load"]["mass"], 0.3);
        assert_eq!(items[3].request["hand"]["fingers"], 3);
        assert_eq!(items[6].request["object"], "builtin:mug");
        assert!(
            items
                .iter()
                .all(|i| i.request["search"]["candidates"] == 100)
        );
        let yaml = "objects: [builtin:can, builtin:mug]\nhands: [builtin:robotiq-2f-85, {fingers: 3}]\n\
                    loads: [{mass: 0.1}, {mass: 0.2}, {mass: 0.3}]\nsearch: {candidates: 100}\n";
        assert_eq!(expand(yaml.as_bytes(), true, 100).unwrap(), items);
        assert_eq!(job_id(&items), job_id(&expand(body, false, 100).unwrap()));
    }

    #[test]
    fn bad_manifests_name_the_field() {
        let cases: [(&[u8], &str); 5] = [
            (
                br#"{"items": [{"search": {}}], "objects": ["x"]}"#,
                "/objects",
            ),
            (br#"{}"#, ""),
            (
                br#"{"items": [{"search": {}, "evaluate": {}}]}"#,
                "/items/0",
            ),
            (br#"{"items": [], "loads": [{}]}"#, "/loads"),
            (
                br#"{"objects": ["a"], "hands": [1], "sarch": {}}"#,
                "/sarch",
            ),
        ];
        for (body, pointer) in cases {
            let e = expand(body, false, 10).unwrap_err();
            assert_eq!(e.pointer, pointer, "{}: {e}", String::from_utf8_lossy(body));
        }
        let e = expand(br#"{"objects": ["a", "b", "c"]}"#, false, 2).unwrap_err();
        assert_eq!(e.kind, crate::wire::WireErrorKind::TooLarge);
    }
}
