//! Integer fields read as JSON Schema reads them (openapi.yaml's `type: integer`): a
//! JSON number is an integer when its value is whole, so `5.0` and `5` are both the
//! integer 5. serde alone refuses `5.0` where it expects an integer, though a schema
//! valid request may carry it (a Python client's `float` that happens to be whole).
//! Use with `#[serde(deserialize_with = "whole::int")]` (or `whole::opt` on an
//! `Option`, with `#[serde(default)]`); [`normalize`] for a value read into a type of
//! a lower layer, which must not depend on `wire`.

use serde::de::{Deserializer, Error, Unexpected, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// An integer type a whole JSON number may be read into.
pub trait Whole: Sized {
    fn from_i128(v: i128) -> Option<Self>;
}

macro_rules! whole {
    ($($t:ty),*) => {$(
        impl Whole for $t {
            fn from_i128(v: i128) -> Option<Self> {
                <$t>::try_from(v).ok()
            }
        }
    )*};
}
whole!(i64, u64, usize);

struct IntVisitor<T>(PhantomData<T>);

impl<'de, T: Whole> Visitor<'de> for IntVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an integer in range")
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<T, E> {
        T::from_i128(v.into()).ok_or_else(|| E::invalid_value(Unexpected::Signed(v), &self))
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<T, E> {
        T::from_i128(v.into()).ok_or_else(|| E::invalid_value(Unexpected::Unsigned(v), &self))
    }
    fn visit_f64<E: Error>(self, v: f64) -> Result<T, E> {
        // Whole and within i128 (2^127), so the cast is exact.
        if v.is_finite() && v.fract() == 0.0 && v.abs() < 1.7e38 {
            T::from_i128(v as i128).ok_or_else(|| E::invalid_value(Unexpected::Float(v), &self))
        } else {
            Err(E::invalid_type(Unexpected::Float(v), &self))
        }
    }
}

/// An integer field: a JSON integer, or a whole number written with a fraction or an
/// exponent (`5.0`, `5e0`).
pub fn int<'de, D: Deserializer<'de>, T: Whole>(d: D) -> Result<T, D::Error> {
    d.deserialize_any(IntVisitor(PhantomData))
}

struct OptVisitor<T>(PhantomData<T>);

impl<'de, T: Whole> Visitor<'de> for OptVisitor<T> {
    type Value = Option<T>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an integer in range or null")
    }
    fn visit_none<E: Error>(self) -> Result<Option<T>, E> {
        Ok(None)
    }
    fn visit_unit<E: Error>(self) -> Result<Option<T>, E> {
        Ok(None)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Option<T>, D::Error> {
        int(d).map(Some)
    }
}

/// An optional integer field (`null` is absent), read as [`int`] reads one.
pub fn opt<'de, D: Deserializer<'de>, T: Whole>(d: D) -> Result<Option<T>, D::Error> {
    d.deserialize_option(OptVisitor(PhantomData))
}

/// The same reading for a number inside a JSON value read into a type of a lower layer
/// (a hand description's `fingertips.count`): a whole float becomes that integer.
pub fn normalize(v: &mut serde_json::Value) {
    if let Some(f) = v.as_f64().filter(|_| v.is_f64())
        && f.is_finite()
        && f.fract() == 0.0
    {
        if let Ok(n) = u64::try_from(f as i128) {
            *v = n.into();
        } else if let Ok(n) = i64::try_from(f as i128) {
            *v = n.into();
        }
    }
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize, Debug, PartialEq)]
    struct S {
        #[serde(deserialize_with = "super::int")]
        n: u64,
        #[serde(default, deserialize_with = "super::opt")]
        m: Option<i64>,
    }

    fn read(s: &str) -> Result<S, serde_json::Error> {
        serde_json::from_str(s)
    }

    #[test]
    fn whole_numbers_are_integers() {
        assert_eq!(read(r#"{"n": 5}"#).unwrap(), S { n: 5, m: None });
        assert_eq!(
            read(r#"{"n": 5.0, "m": -2e0}"#).unwrap(),
            S { n: 5, m: Some(-2) }
        );
        assert_eq!(read(r#"{"n": 1, "m": null}"#).unwrap().m, None);
    }

    #[test]
    fn whole_floats_in_values_become_integers() {
        let mut v = serde_json::json!(4.0);
        super::normalize(&mut v);
        assert_eq!(v, serde_json::json!(4));
        let mut v = serde_json::json!(-3.0);
        super::normalize(&mut v);
        assert_eq!(v, serde_json::json!(-3));
        let mut v = serde_json::json!(4.5);
        super::normalize(&mut v);
        assert_eq!(v, serde_json::json!(4.5));
    }

    #[test]
    fn a_hand_count_may_be_a_whole_float() {
        let d = crate::hand::builtin::get("allegro").expect("built-in hand");
        let mut v = serde_json::to_value(&d).unwrap();
        v["fingertips"]["count"] = serde_json::json!(4.0);
        let back = crate::hand::HandDescription::from_value(v).expect("4.0 is 4");
        assert_eq!(back.finger_count(), 4);
    }

    #[test]
    fn fractions_and_out_of_range_are_refused() {
        assert!(read(r#"{"n": 5.5}"#).is_err());
        assert!(read(r#"{"n": -1}"#).is_err());
        assert!(read(r#"{"n": -1.0}"#).is_err());
        assert!(read(r#"{"n": 1e30}"#).is_err());
        assert!(read(r#"{"n": "5"}"#).is_err());
    }
}
