//! A document's text (a hand description or a scene, JSON or YAML) as a JSON value, checked on the way for
//! what the value would hide: duplicate keys (a typed read refuses them, a plain value
//! keeps the last; an ignored duplicate would also change the content id silently)
//! and YAML's non-finite numbers, which JSON cannot hold.

use crate::wire::check::finite;
use crate::wire::error::{WireError, parse_json};
use serde::de::{Deserialize, Deserializer, Error, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::fmt;

/// Parses JSON text into a value; a syntax error or a duplicate key names its pointer.
pub(crate) fn json_value(bytes: &[u8]) -> Result<Value, WireError> {
    parse_json::<Unique>(bytes).map(|u| u.0)
}

/// Parses YAML text into a JSON value; `.nan`/`.inf` are invalid at their pointer, and
/// keys must be strings.
pub(crate) fn yaml_value(text: &str) -> Result<Value, WireError> {
    let yaml: serde_norway::Value = serde_norway::from_str(text)
        .map_err(|e| WireError::malformed("", format!("not valid YAML: {e}")))?;
    yaml_to_json(yaml, &mut String::new())
}

/// Refuses a document that is not a mapping: serde reads a struct from an array of its
/// fields too, which neither format's contract allows. `what` names the document
/// ("a scene", ...).
pub(crate) fn require_object(value: &Value, what: &str) -> Result<(), WireError> {
    let kind = match value {
        Value::Object(_) => return Ok(()),
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
    };
    Err(WireError::malformed(
        "",
        format!("{what} is an object, got {kind}"),
    ))
}

/// A JSON value read with every object's keys checked to be unique.
struct Unique(Value);

impl<'de> Deserialize<'de> for Unique {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(UniqueVisitor).map(Unique)
    }
}

struct UniqueVisitor;

impl<'de> Visitor<'de> for UniqueVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_unit<E: Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_bool<E: Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E: Error>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_str<E: Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }
    fn visit_string<E: Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(Unique(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(A::Error::custom(format!(
                    "duplicate field `{key}`; give each field once"
                )));
            }
            let Unique(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// A YAML value as JSON; `at` is its JSON pointer. Non-finite numbers (`.nan`, `.inf`)
/// are invalid there, and keys must be strings.
fn yaml_to_json(v: serde_norway::Value, at: &mut String) -> Result<Value, WireError> {
    use serde_norway::Value as Y;
    Ok(match v {
        Y::Null => Value::Null,
        Y::Bool(b) => Value::Bool(b),
        Y::Number(n) => {
            if let Some(u) = n.as_u64() {
                Value::from(u)
            } else if let Some(i) = n.as_i64() {
                Value::from(i)
            } else {
                let x = n.as_f64().unwrap_or(f64::NAN);
                Value::from(finite(at, x)?)
            }
        }
        Y::String(s) => Value::String(s),
        Y::Sequence(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, item) in items.into_iter().enumerate() {
                let len = at.len();
                at.push_str(&format!("/{i}"));
                out.push(yaml_to_json(item, at)?);
                at.truncate(len);
            }
            Value::Array(out)
        }
        Y::Mapping(map) => {
            let mut out = Map::with_capacity(map.len());
            for (k, item) in map {
                let Y::String(key) = k else {
                    return Err(WireError::malformed(
                        at.clone(),
                        format!("mapping keys must be strings, got {k:?}"),
                    ));
                };
                let len = at.len();
                at.push('/');
                at.push_str(&key.replace('~', "~0").replace('/', "~1"));
                let item = yaml_to_json(item, at)?;
                at.truncate(len);
                out.insert(key, item);
            }
            Value::Object(out)
        }
        Y::Tagged(t) => {
            return Err(WireError::malformed(
                at.clone(),
                format!("YAML tags ({}) are not part of a hand description", t.tag),
            ));
        }
    })
}
