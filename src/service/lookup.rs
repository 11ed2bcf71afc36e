//! How a request's references (`object`, a hand by name) are looked up: a call asks
//! a [`Catalog`] (the [`Service`](super::Service)'s stores, the built-ins, or a test's own objects); the catalog answers the thing, [`Lookup::NotFound`] (the
//! client's mistake, answered at the reference's JSON pointer) or
//! [`Lookup::Failed`] with its own error (the store's, answered as what it is).

use super::error::Error;
use crate::hand::{HandDescription, builtin as builtin_hands};
use crate::object::{PreparedObject, builtin as builtin_objects};
use crate::scene::Scene;
use crate::wire::WireError;
use crate::wire::obstacles::validate::DEFAULT_MAX_SCENE_POINTS;
use std::convert::Infallible;
use std::sync::Arc;

/// What a catalog answers for a reference it does not serve.
#[derive(Debug)]
pub enum Lookup<E> {
    /// There is no such thing.
    NotFound,
    /// There may be, but it could not be read.
    Failed(E),
}

/// Why a request with references could not be answered.
#[derive(Debug)]
pub enum Failure<E> {
    /// The request itself (values, or a reference to nothing).
    Request(WireError),
    /// A catalog's own failure.
    Lookup(E),
    /// Ours: writing the answer failed (a bug, never the request's fault).
    Internal(String),
    /// Over its cost limit ([`Error::TooCostly`]) or cancelled ([`Error::Cancelled`]).
    Budget(Error),
}

impl<E> From<WireError> for Failure<E> {
    fn from(e: WireError) -> Self {
        Failure::Request(e)
    }
}

impl Failure<Infallible> {
    /// The request's error (a catalog that cannot fail leaves no other but ours, told
    /// here as a request error at the root: for callers that only report).
    pub fn into_request(self) -> WireError {
        match self {
            Failure::Request(e) => e,
            Failure::Lookup(never) => match never {},
            Failure::Internal(why) => WireError::invalid("", why),
            Failure::Budget(e) => WireError::invalid("", e.to_string()),
        }
    }
}

/// Where a request's objects and hands are looked up.
pub trait Catalog {
    /// What a failed lookup answers.
    type Error;
    /// The prepared object `id` (`builtin:NAME` or a stored id).
    fn object(&self, id: &str) -> Result<Arc<PreparedObject>, Lookup<Self::Error>>;
    /// The hand `reference` (`builtin:NAME` or a stored id).
    fn hand(&self, reference: &str) -> Result<HandDescription, Lookup<Self::Error>>;
    /// The stored scene `id`, resolved; none by default (only the service stores them).
    fn scene(&self, id: &str) -> Result<Arc<Scene>, Lookup<Self::Error>> {
        let _ = id;
        Err(Lookup::NotFound)
    }
    /// The most cloud points one request's scene may hold.
    fn max_scene_points(&self) -> usize {
        DEFAULT_MAX_SCENE_POINTS
    }
}

/// The built-in objects and hands only.
pub struct Builtins;

impl Catalog for Builtins {
    type Error = Infallible;

    fn object(&self, id: &str) -> Result<Arc<PreparedObject>, Lookup<Infallible>> {
        id.strip_prefix("builtin:")
            .and_then(builtin_objects::get)
            .ok_or(Lookup::NotFound)
    }

    fn hand(&self, reference: &str) -> Result<HandDescription, Lookup<Infallible>> {
        reference
            .strip_prefix("builtin:")
            .and_then(builtin_hands::get)
            .ok_or(Lookup::NotFound)
    }
}

/// A closure that finds objects (tests, callers with objects of their own), with the
/// built-in hands.
impl<F> Catalog for F
where
    F: Fn(&str) -> Option<Arc<PreparedObject>>,
{
    type Error = Infallible;

    fn object(&self, id: &str) -> Result<Arc<PreparedObject>, Lookup<Infallible>> {
        self(id).ok_or(Lookup::NotFound)
    }

    fn hand(&self, reference: &str) -> Result<HandDescription, Lookup<Infallible>> {
        Builtins.hand(reference)
    }
}

/// Looks object `id` (the field at `pointer`) up; not found is the client's error.
pub fn object<C: Catalog + ?Sized>(
    catalog: &C,
    id: &str,
    pointer: &str,
) -> Result<Arc<PreparedObject>, Failure<C::Error>> {
    catalog.object(id).map_err(|e| match e {
        Lookup::NotFound => Failure::Request(WireError::not_found(
            pointer,
            format!("no object {id:?}; GET /v1/objects lists them (built-ins are builtin:NAME)"),
        )),
        Lookup::Failed(e) => Failure::Lookup(e),
    })
}

/// Looks hand `reference` (the field at `pointer`) up; not found is the client's error.
pub fn hand<C: Catalog + ?Sized>(
    catalog: &C,
    reference: &str,
    pointer: &str,
) -> Result<HandDescription, Failure<C::Error>> {
    catalog.hand(reference).map_err(|e| match e {
        Lookup::NotFound => Failure::Request(WireError::not_found(
            pointer,
            format!(
                "no hand {reference:?}; GET /v1/hands lists them: the built-ins (builtin:{}) \
                 and the hands stored with POST /v1/hands",
                builtin_hands::NAMES.join(", builtin:")
            ),
        )),
        Lookup::Failed(e) => Failure::Lookup(e),
    })
}

impl From<Failure<Error>> for Error {
    fn from(f: Failure<Error>) -> Self {
        match f {
            Failure::Request(e) => Error::Request(e),
            Failure::Lookup(e) => e,
            Failure::Internal(why) => Error::Internal(why),
            Failure::Budget(e) => e,
        }
    }
}
