//! The derivatives of the dynamics on `denoc.Robot` (one state): ∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂q,
//! ∂q̈/∂q̇, ∂g/∂q, M⁻¹ and the linearized state-space model, as the library's
//! `dynamics::{inverse_derivatives, forward_derivatives, gravity_derivatives, minverse}` and
//! `simulate::linearize` compute them (forward-mode dual numbers through the DeNOC kernels).

use crate::arrays;
use crate::errors::IntoPy;
use crate::robot::Robot;
use denoc::dynamics::{self, DerivativeWorkspace, JointMatrix};
use numpy::PyArray2;
use pyo3::prelude::*;

type Matrix<'py> = Bound<'py, PyArray2<f64>>;

/// One state `(n,)` of a joint-space argument (`None`: zeros).
fn one_state(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    Ok(arrays::one_state(obj, what, n)?.unwrap_or_else(|| vec![0.0; n]))
}

fn matrix<'py>(py: Python<'py>, m: &JointMatrix) -> PyResult<Matrix<'py>> {
    let n = m.dof();
    arrays::matrix(py, n, n, m.as_slice())
}

/// A (column-major) nalgebra matrix as a NumPy array of the same shape.
fn dmatrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> PyResult<Matrix<'py>> {
    let (rows, cols) = m.shape();
    let row_major: Vec<f64> = (0..rows).flat_map(|i| (0..cols).map(move |j| m[(i, j)])).collect();
    arrays::matrix(py, rows, cols, &row_major)
}

impl Robot {
    fn with_derivatives<T>(&self, f: impl FnOnce(&mut DerivativeWorkspace) -> PyResult<T>) -> PyResult<T> {
        let mut slot = self.derivative_ws.lock().unwrap_or_else(|e| e.into_inner());
        let ws = slot.get_or_insert_with(|| DerivativeWorkspace::new(&self.robot));
        f(ws)
    }
}

#[pymethods]
impl Robot {
    /// The derivatives of inverse dynamics at one state: ``(dtau_dq, dtau_dqd)``, each
    /// ``(n, n)`` with row i = ∂τ_i/∂(q_j or q̇_j) (∂τ/∂q̈ is the GIM). ``qd``, ``qdd`` default
    /// to zeros.
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn inverse_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let n = self.robot.dof();
        let (q, qd, qdd) = (one_state(Some(q), "q", n)?, one_state(qd, "qd", n)?, one_state(qdd, "qdd", n)?);
        self.with_derivatives(|ws| {
            let (dq, dqd) = dynamics::inverse_derivatives(&self.robot, ws, &q, &qd, &qdd).py()?;
            Ok((matrix(py, dq)?, matrix(py, dqd)?))
        })
    }

    /// Pinocchio's ``computeRNEADerivatives``: ``(dtau_dq, dtau_dqd, M)``.
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn rnea_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>, Bound<'py, PyAny>)> {
        let (dq, dqd) = self.inverse_derivatives(py, q, qd, qdd)?;
        Ok((dq, dqd, self.gim(py, q)?))
    }

    /// The derivatives of forward dynamics at one state: ``(qdd, dqdd_dq, dqdd_dqd, minv)``,
    /// with ∂q̈/∂x = −M⁻¹ ∂τ/∂x at q̈ = FD(q, q̇, τ) and ∂q̈/∂τ = M⁻¹. ``qd``, ``tau``
    /// default to zeros. Raises :class:`denoc.SingularInertiaError` where the GIM is singular.
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn forward_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, Matrix<'py>, Matrix<'py>, Matrix<'py>)> {
        let n = self.robot.dof();
        let (q, qd, tau) = (one_state(Some(q), "q", n)?, one_state(qd, "qd", n)?, one_state(tau, "tau", n)?);
        self.with_derivatives(|ws| {
            let (qdd, dq, dqd, minv) = dynamics::forward_derivatives(&self.robot, ws, &q, &qd, &tau).py()?;
            Ok((arrays::vector(py, qdd), matrix(py, dq)?, matrix(py, dqd)?, matrix(py, minv)?))
        })
    }

    /// Pinocchio's ``computeABADerivatives``: ``(dqdd_dq, dqdd_dqd, minv)``.
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn aba_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>, Matrix<'py>)> {
        let (_, dq, dqd, minv) = self.forward_derivatives(py, q, qd, tau)?;
        Ok((dq, dqd, minv))
    }

    /// ∂g/∂q, ``(n, n)``: how the gravity torques change with the configuration.
    #[pyo3(text_signature = "(self, q)")]
    fn gravity_derivatives<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Matrix<'py>> {
        let q = one_state(Some(q), "q", self.robot.dof())?;
        self.with_derivatives(|ws| matrix(py, dynamics::gravity_derivatives(&self.robot, ws, &q).py()?))
    }

    /// The inverse of the GIM, M(q)⁻¹, ``(n, n)`` (Pinocchio's ``computeMinverse``).
    #[pyo3(text_signature = "(self, q)")]
    fn minverse<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Matrix<'py>> {
        let q = one_state(Some(q), "q", self.robot.dof())?;
        self.with_derivatives(|ws| matrix(py, dynamics::minverse(&self.robot, ws, &q).py()?))
    }

    /// The state-space model ẋ = A x + B u linearized at (q, q̇, τ), x = (q, q̇), u = τ:
    /// ``(A, B)`` with A ``(2n, 2n)`` = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]] and B ``(2n, n)`` = [[0], [M⁻¹]].
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let n = self.robot.dof();
        let (q, qd, tau) = (one_state(Some(q), "q", n)?, one_state(qd, "qd", n)?, one_state(tau, "tau", n)?);
        let (a, b) = denoc::simulate::linearize(&self.robot, &q, &qd, &tau).py()?;
        Ok((dmatrix(py, &a)?, dmatrix(py, &b)?))
    }
}
