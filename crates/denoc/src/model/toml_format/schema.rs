//! The TOML tables of a model file as serde reads them. Every number goes through [`Num`],
//! a value or a symbol name, and keeps its span for messages.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;
use toml::Spanned;

/// A number as written in a model file: a value or a symbol name.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Num {
    /// A literal number (TOML integer or float, `nan` and `inf` included).
    Value(f64),
    /// A symbol name such as `"a2"`.
    Symbol(String),
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct NumVisitor;
        impl<'v> Visitor<'v> for NumVisitor {
            type Value = Num;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Num, E> {
                Ok(Num::Value(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Num, E> {
                Ok(Num::Value(v as f64))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Num, E> {
                Ok(Num::Value(v))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<Num, E> {
                Ok(Num::Symbol(v.to_string()))
            }
            // TOML dates and times reach serde as a map with one private key
            fn visit_map<A: de::MapAccess<'v>>(self, _: A) -> std::result::Result<Num, A::Error> {
                Err(de::Error::custom(DATE_IS_NOT_A_NUMBER))
            }
        }
        deserializer.deserialize_any(NumVisitor)
    }
}

/// The message of a TOML date where a number belongs (the reader adds the field).
pub(super) const DATE_IS_NOT_A_NUMBER: &str = "a date is not a number";

pub(super) type SNum = Spanned<Num>;
pub(super) type SVec = Spanned<Vec<SNum>>;

/// The whole file, as TOML.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileToml {
    /// Required; optional here so that its absence gets a message of ours (the deserializer
    /// would point at the first line of the file).
    pub(super) name: Option<Spanned<String>>,
    pub(super) units: Option<Spanned<String>>,
    pub(super) angles: Option<Spanned<String>>,
    pub(super) gravity: Option<SVec>,
    pub(super) base: Option<Spanned<String>>,
    /// Provenance: free text, kept in the file only.
    #[allow(dead_code)]
    pub(super) source: Option<BTreeMap<String, String>>,
    pub(super) symbols: Option<Spanned<BTreeMap<String, Spanned<toml::Value>>>>,
    pub(super) dh: Option<Spanned<DhToml>>,
    #[serde(default)]
    pub(super) link: Vec<Spanned<LinkToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DhToml {
    pub(super) convention: Spanned<String>,
    pub(super) com_from: Option<Spanned<String>>,
}

/// One `[[link]]` table: the joint that moves the link, then the link's mass properties.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LinkToml {
    pub(super) name: Option<Spanned<String>>,
    pub(super) joint: Option<Spanned<String>>,
    #[serde(rename = "type")]
    pub(super) kind: Spanned<String>,
    // DH form
    pub(super) a: Option<SNum>,
    pub(super) alpha: Option<SNum>,
    pub(super) d: Option<SNum>,
    pub(super) theta: Option<SNum>,
    // frames form
    pub(super) origin: Option<Spanned<OriginToml>>,
    pub(super) axis: Option<SVec>,
    // mass properties
    pub(super) mass: SNum,
    pub(super) com: SVec,
    pub(super) inertia: Spanned<InertiaToml>,
    pub(super) limits: Option<Spanned<LimitsToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OriginToml {
    pub(super) xyz: Option<SVec>,
    pub(super) rpy: Option<SVec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InertiaToml {
    pub(super) xx: SNum,
    pub(super) yy: SNum,
    pub(super) zz: SNum,
    pub(super) xy: Option<SNum>,
    pub(super) xz: Option<SNum>,
    pub(super) yz: Option<SNum>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LimitsToml {
    pub(super) lower: SNum,
    pub(super) upper: SNum,
    pub(super) velocity: Option<SNum>,
    pub(super) effort: Option<SNum>,
}
