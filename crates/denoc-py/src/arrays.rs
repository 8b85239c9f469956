//! NumPy in and out: joint-space arguments as one state `(n,)` or a batch `(N, n)`, checked
//! with a `denoc.InputError` (a `ValueError`) that names the argument, the expected and the
//! found shape.
//!
//! A C-contiguous float64 array is read in place; anything else array-like (a list, an
//! integer array, a Fortran-ordered or strided view) is converted once by `numpy.asarray`.
//!
//! One state (the per-call path, where the binding's own cost is most of the time) is copied
//! out of the array at once rather than borrowed through `numpy`'s borrow tracking: a copy of
//! a few numbers costs less than taking and releasing a tracked borrow.

use crate::errors;
use numpy::ndarray::ArrayView2;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods, ToPyArray,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

/// A joint-space argument: its numbers, row after row, and how many states it holds.
pub struct States<'py> {
    data: Data<'py>,
    /// `None`: one state of shape `(n,)`; `Some(N)`: a batch of shape `(N, n)`.
    pub rows: Option<usize>,
}

enum Data<'py> {
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
    Owned(Vec<f64>),
}

impl States<'_> {
    /// The numbers, state after state (row-major).
    pub fn slice(&self) -> &[f64] {
        match &self.data {
            Data::Borrowed(a) => a.as_slice().expect("checked C-contiguous"),
            Data::Owned(v) => v,
        }
    }

    /// How many states (1 for a single state).
    pub fn count(&self) -> usize {
        self.rows.unwrap_or(1)
    }
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

fn asarray<'py>(py: Python<'py>, obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let f = ASARRAY.get_or_try_init(py, || -> PyResult<_> { Ok(py.import("numpy")?.getattr("asarray")?.unbind()) })?;
    let array = f.bind(py).call1((obj,)).map_err(|e| {
        errors::input(
            what,
            "an array of numbers".into(),
            "something else".into(),
            format!("{what}: cannot be read as an array of numbers: {e}"),
        )
    })?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(errors::input(
            what,
            "float64".into(),
            dtype.clone(),
            format!("{what}: expected real numbers (float64), found dtype {dtype}"),
        ));
    }
    let f64s = array.call_method1("astype", ("float64",))?;
    let c = py.import("numpy")?.getattr("ascontiguousarray")?.call1((f64s,))?;
    Ok(c.cast_into::<PyArrayDyn<f64>>()?)
}

/// Read `obj` as one state `(n,)` or a batch `(N, n)` of joint values.
pub fn states<'py>(obj: &Bound<'py, PyAny>, what: &str, n: usize) -> PyResult<States<'py>> {
    let py = obj.py();
    let array = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if a.is_c_contiguous() => a.clone(),
        _ => asarray(py, obj, what)?,
    };
    let shape = array.shape();
    let rows = match shape {
        [m] if *m == n => None,
        [rows, m] if *m == n => Some(*rows),
        _ => {
            let expected = format!("({n},) or (N, {n})");
            let found = shape_text(shape);
            return Err(errors::input(
                what,
                expected.clone(),
                found.clone(),
                format!("{what}: expected shape {expected} (one value per joint), found {found}"),
            ));
        }
    };
    if rows.is_none() {
        if let Ok(v) = array.to_vec() {
            return Ok(States { data: Data::Owned(v), rows });
        }
    }
    let data = match array.try_readonly() {
        Ok(ro) => Data::Borrowed(ro),
        Err(_) => Data::Owned(array.to_vec()?),
    };
    Ok(States { data, rows })
}

/// One state `(n,)` of an optional joint-space argument (`None` when it is absent or
/// `None`); a batch `(N, n)` is refused with an `InputError` naming the argument.
pub fn one_state(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Option<Vec<f64>>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else { return Ok(None) };
    let s = states(obj, what, n)?;
    if let Some(rows) = s.rows {
        let (expected, found) = (format!("({n},)"), format!("({rows}, {n})"));
        return Err(errors::input(
            what,
            expected.clone(),
            found.clone(),
            format!("{what}: expected one state, shape {expected} (one value per joint); found {found}"),
        ));
    }
    Ok(Some(s.slice().to_vec()))
}

/// Read an optional argument (`None` = zeros, shaped like `like`).
pub fn optional_states<'py>(
    obj: Option<&Bound<'py, PyAny>>,
    what: &str,
    n: usize,
    like: &States<'_>,
) -> PyResult<States<'py>> {
    match obj {
        Some(o) if !o.is_none() => states(o, what, n),
        _ => Ok(States { data: Data::Owned(vec![0.0; n * like.count()]), rows: like.rows }),
    }
}

/// Check that the arguments all hold one state, or all the same number of states.
pub fn same_layout(first: (&str, &States<'_>), others: &[(&str, &States<'_>)], n: usize) -> PyResult<()> {
    for (what, s) in others {
        if s.rows != first.1.rows {
            let shape = |r: Option<usize>| match r {
                None => format!("({n},)"),
                Some(k) => format!("({k}, {n})"),
            };
            let (expected, found) = (shape(first.1.rows), shape(s.rows));
            return Err(errors::input(
                what,
                expected.clone(),
                found.clone(),
                format!("{what}: expected shape {expected} like {}, found {found}", first.0),
            ));
        }
    }
    Ok(())
}

/// A vector as a new NumPy array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A row-major `rows × cols` matrix as a new NumPy array (made in its shape and filled: one
/// array, not a vector and its reshaped view).
pub fn matrix<'py>(py: Python<'py>, rows: usize, cols: usize, v: &[f64]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let view =
        ArrayView2::from_shape((rows, cols), v).map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(view.to_pyarray(py))
}

/// A new zero array of shape `(rows, width)` for batch results.
pub fn batch_rows<'py>(py: Python<'py>, rows: usize, width: usize) -> Bound<'py, PyArray2<f64>> {
    PyArray2::zeros(py, [rows, width], false)
}

/// A new zero array of shape `(rows, n, n)` for batched matrices.
pub fn batch_matrices<'py>(py: Python<'py>, rows: usize, n: usize) -> Bound<'py, PyArray3<f64>> {
    PyArray3::zeros(py, [rows, n, n], false)
}
