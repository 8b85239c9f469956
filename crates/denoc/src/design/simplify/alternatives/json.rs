//! The JSON of an [`Alternative`] (its own file: the shape every kind shares).

use super::super::outcome::Udu;
use super::super::reasons::Reason;
use super::super::request::AlternativeRequest;
use super::{Alternative, LumpedResult};
use crate::design::serialize::optional_rows;
use nalgebra::DMatrix;
use serde::{Serialize, Serializer};

/// The JSON of an alternative: `kind`, `summary` (its text), `request` (or null) and the
/// accessors' values, each key present for every kind (null or empty when it has none).
impl Serialize for Alternative {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Varying {
            row: usize,
            col: usize,
            variation: f64,
        }
        #[derive(Serialize)]
        struct Shown<'a> {
            kind: &'static str,
            summary: String,
            request: Option<&'a AlternativeRequest>,
            coordinates: &'a [String],
            meaning: &'a [String],
            #[serde(serialize_with = "optional_rows")]
            gim: Option<DMatrix<f64>>,
            factors: Option<&'a Udu>,
            max_off_diagonal: Option<f64>,
            max_variation: Option<f64>,
            varying_elements: Vec<Varying>,
            verified: bool,
            #[serde(skip_serializing_if = "Option::is_none")]
            reasons: Option<&'a [Reason]>,
        }
        Shown {
            kind: self.kind(),
            summary: self.to_string(),
            request: self.request(),
            coordinates: self.coordinates(),
            meaning: self.meaning(),
            gim: self.gim().cloned(),
            factors: self.factors(),
            max_off_diagonal: self.max_off_diagonal(),
            max_variation: self.max_variation(),
            varying_elements: self
                .varying_elements()
                .iter()
                .map(|&((r, c), variation)| Varying { row: r + 1, col: c + 1, variation })
                .collect(),
            verified: self.verified(),
            reasons: match self {
                Alternative::Lumped { result: LumpedResult::Infeasible { reasons }, .. } => Some(reasons),
                _ => None,
            },
        }
        .serialize(s)
    }
}
