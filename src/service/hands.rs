//! The hands behind `/v1/hands` and behind every `hand` reference of a request: the
//! built-ins (`builtin:NAME`) and the descriptions stored with `POST /v1/hands`
//! ([`crate::object::docs`]).

use super::error::Error;
use crate::hand::{HandDescription, builtin};
use crate::object::blobs::Backend;
use crate::object::docs::{DocStore, Put};
use crate::object::record::RecordKind;
use crate::service::Lookup;
use crate::wire::WireError;
use crate::wire::listing::HandSummary;
use std::sync::Arc;

/// Prefix of built-in hand ids.
pub const BUILTIN_HAND_PREFIX: &str = "builtin:";

/// The built-in and stored hands. Share it behind an `Arc`; every method takes `&self`.
pub struct Hands {
    /// `None`: the built-ins only (the CLI without `--data-dir`).
    store: Option<DocStore<HandDescription>>,
}

/// How a posted description is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DocFormat {
    /// JSON.
    Json,
    /// YAML.
    Yaml,
}

/// Parses and validates a posted description (URDF-derived fields are filled here).
pub fn parse(bytes: &[u8], format: DocFormat) -> Result<HandDescription, WireError> {
    match format {
        DocFormat::Json => HandDescription::from_json(bytes),
        DocFormat::Yaml => {
            let text = std::str::from_utf8(bytes).map_err(|e| {
                WireError::malformed(
                    "",
                    format!("the YAML body is not UTF-8 (at byte {})", e.valid_up_to()),
                )
            })?;
            HandDescription::from_yaml(text)
        }
    }
}

/// A stored file read back: the wire layer's parser and validation.
fn validate(bytes: &[u8]) -> Result<HandDescription, String> {
    HandDescription::from_json(bytes).map_err(|e| e.to_string())
}

impl Hands {
    /// Opens the store in `backend` (`hands/`; `None`: the built-ins only).
    pub fn open(backend: Option<&Arc<Backend>>) -> Result<Hands, Error> {
        let store = match backend {
            None => None,
            Some(b) => Some(DocStore::open_in(b, "hands", RecordKind::Hand, validate)?),
        };
        Ok(Hands { store })
    }

    /// The description of hand `id` (`builtin:NAME` or a stored id).
    pub fn get(&self, id: &str) -> Result<Arc<HandDescription>, Error> {
        let not_found = || Error::HandNotFound { id: id.to_owned() };
        if let Some(name) = id.strip_prefix(BUILTIN_HAND_PREFIX) {
            return builtin::get(name).map(Arc::new).ok_or_else(not_found);
        }
        let store = self.store.as_ref().ok_or_else(not_found)?;
        Ok(store.get(id)?)
    }

    /// The hand a request's reference names, for [`crate::service::Catalog`].
    pub fn lookup(&self, reference: &str) -> Result<HandDescription, Lookup<Error>> {
        match self.get(reference) {
            Ok(d) => Ok((*d).clone()),
            Err(Error::HandNotFound { .. }) => Err(Lookup::NotFound),
            Err(e) => Err(Lookup::Failed(e)),
        }
    }

    /// Every hand, sorted by id: the built-ins (`builtin:NAME`) and the stored ones.
    pub fn list(&self) -> Result<Vec<HandSummary>, Error> {
        let mut out: Vec<HandSummary> = builtin::NAMES
            .iter()
            .filter_map(|n| {
                builtin::get(n).map(|d| HandSummary::of(&format!("{BUILTIN_HAND_PREFIX}{n}"), &d))
            })
            .collect();
        if let Some(store) = &self.store {
            out.extend(store.list()?.iter().map(|(id, d)| HandSummary::of(id, d)));
        }
        out.sort_by(|a, b| a.id.cmp(&b.id));
        Ok(out)
    }

    /// Stores a validated description under its content id; storing the same
    /// description again answers the same id with `created == false`.
    pub fn put(&self, description: HandDescription) -> Result<Put<HandDescription>, Error> {
        let store = self.store.as_ref().ok_or_else(|| {
            Error::Internal("storing hands needs a data directory (--data-dir)".to_owned())
        })?;
        Ok(store.put(description)?)
    }

    /// Deletes stored hand `id` (healthy or corrupted). Built-ins are refused with
    /// [`Error::ReadOnly`]; an unknown id is [`Error::HandNotFound`].
    pub fn delete(&self, id: &str) -> Result<(), Error> {
        let not_found = || Error::HandNotFound { id: id.to_owned() };
        if let Some(name) = id.strip_prefix(BUILTIN_HAND_PREFIX) {
            if builtin::NAMES.contains(&name) {
                return Err(Error::ReadOnly { id: id.to_owned() });
            }
            return Err(not_found());
        }
        match &self.store {
            Some(store) if store.delete(id).map_err(Error::from)? => Ok(()),
            _ => Err(not_found()),
        }
    }

    /// Number of stored hands (built-ins not counted).
    pub fn stored(&self) -> usize {
        self.store.as_ref().map_or(0, DocStore::len)
    }
}
