//! Serde helpers of the design types' JSON: 3-vectors as `[x, y, z]`, symmetric 3x3
//! matrices as `{xx, yy, zz, xy, xz, yz}`, matrices as rows, and 0-based indices as the
//! 1-based numbers every output shows.

use crate::spatial::{Mat3, Sym3, Vec3};
use nalgebra::DMatrix;
use serde::{Serialize, Serializer};

/// `[x, y, z]`.
pub(crate) fn vec3<S: Serializer>(v: &Vec3, s: S) -> Result<S::Ok, S::Error> {
    v.to_array().serialize(s)
}

/// An optional 3x3 matrix as its rows `[[m11, m12, m13], ...]` (`null` for none).
pub(crate) fn optional_mat3<S: Serializer>(m: &Option<Mat3>, s: S) -> Result<S::Ok, S::Error> {
    m.as_ref().map(|m| m.m).serialize(s)
}

/// `{xx, yy, zz, xy, xz, yz}`.
pub(crate) fn sym3<S: Serializer>(m: &Sym3, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Entries {
        xx: f64,
        yy: f64,
        zz: f64,
        xy: f64,
        xz: f64,
        yz: f64,
    }
    Entries { xx: m.xx, yy: m.yy, zz: m.zz, xy: m.xy, xz: m.xz, yz: m.yz }.serialize(s)
}

/// The rows of an optional matrix, `[[m11, m12, ...], ...]` (`null` for none).
pub(crate) fn optional_rows<S: Serializer>(m: &Option<DMatrix<f64>>, s: S) -> Result<S::Ok, S::Error> {
    m.as_ref().map(matrix_rows).serialize(s)
}

fn matrix_rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// A 0-based index (or a collection of them) shown 1-based.
pub(crate) trait OneBased {
    /// The 1-based form.
    type Shown: Serialize;
    /// Every index plus one.
    fn shown(&self) -> Self::Shown;
}

impl OneBased for usize {
    type Shown = usize;
    fn shown(&self) -> usize {
        self + 1
    }
}

impl OneBased for (usize, usize) {
    type Shown = [usize; 2];
    fn shown(&self) -> [usize; 2] {
        [self.0 + 1, self.1 + 1]
    }
}

impl<T: OneBased> OneBased for Vec<T> {
    type Shown = Vec<T::Shown>;
    fn shown(&self) -> Vec<T::Shown> {
        self.iter().map(OneBased::shown).collect()
    }
}

impl<T: OneBased> OneBased for Option<T> {
    type Shown = Option<T::Shown>;
    fn shown(&self) -> Option<T::Shown> {
        self.as_ref().map(OneBased::shown)
    }
}

/// Serialize 0-based indices 1-based (`#[serde(serialize_with = "one_based")]`).
pub(crate) fn one_based<T: OneBased, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    v.shown().serialize(s)
}
