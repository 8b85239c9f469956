//! The dynamics of `denoc.Robot`: every kernel on one state `(n,)` or a batch `(N, n)`.
//!
//! One state runs on the Robot's own workspace, with the GIL held (a call costs about as
//! much as releasing it would). A batch releases the GIL and runs
//! [`denoc::dynamics::batch::batch`] over all cores straight into the output array: no
//! allocation per state.

use crate::arrays::{self, States};
use crate::errors::{self, IntoPy};
use crate::robot::Robot;
use denoc::dynamics::batch::{self, Kernel};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::sync::Mutex;

/// Below this many states a batch runs on the calling thread: waking the pool's threads costs
/// some 40 µs (measured: 128 UR5 GIMs took 558 ns a state on the pool, 236 on one thread).
const PARALLEL_STATES: usize = 512;

/// The thread pool of this process's batches.
///
/// Not rayon's global pool: a process forked from one that used it (Python's
/// `multiprocessing` and `concurrent.futures` fork on Linux) inherits the pool's state but
/// none of its threads, and its first batch would wait for them forever. A pool belongs to
/// the process that made it; a forked child makes its own (the parent's, unusable there, is
/// left alone). `None` (run on the calling thread) if the pool cannot be made or another
/// thread holds the lock at this instant.
fn pool() -> Option<&'static rayon::ThreadPool> {
    static POOL: Mutex<Option<(u32, &'static rayon::ThreadPool)>> = Mutex::new(None);
    let pid = std::process::id();
    let mut slot = POOL.try_lock().ok()?;
    match *slot {
        Some((owner, pool)) if owner == pid => Some(pool),
        _ => {
            let pool: &'static rayon::ThreadPool = Box::leak(Box::new(rayon::ThreadPoolBuilder::new().build().ok()?));
            *slot = Some((pid, pool));
            Some(pool)
        }
    }
}

impl Robot {
    /// Read the kernel's arguments, run it on one state or the batch, return NumPy arrays.
    fn call<'py>(
        &self,
        py: Python<'py>,
        kernel: Kernel,
        args: &[Option<&Bound<'py, PyAny>>],
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.robot.dof();
        let names = kernel.inputs();
        let first = arrays::states(args[0].expect("q is required"), names[0], n)?;
        // at most 3 inputs (Kernel::inputs): no vectors to allocate on a one-state call
        let mut rest: [Option<States<'py>>; 2] = [None, None];
        for (k, name) in names.iter().enumerate().skip(1) {
            rest[k - 1] = Some(arrays::optional_states(args[k], name, n, &first)?);
        }
        // every argument read first, then their layouts compared (as the messages expect)
        for (name, s) in names[1..].iter().zip(&rest) {
            if let Some(s) = s {
                arrays::same_layout((names[0], &first), &[(name, s)], n)?;
            }
        }
        let empty: &[f64] = &[];
        let mut slots = [first.slice(), empty, empty];
        for (slot, s) in slots[1..].iter_mut().zip(&rest) {
            if let Some(s) = s {
                *slot = s.slice();
            }
        }
        let inputs = &slots[..names.len()];
        let matrix = kernel.width(n) != n || n == 1 && matches!(kernel, Kernel::Gim | Kernel::Coriolis);
        match first.rows {
            None => {
                // the one-state kernel on the Robot's workspace, its result copied once, straight
                // from the workspace into the new array
                self.with_workspace(|ws| {
                    let result = kernel.compute(&self.robot, ws, inputs).map_err(errors::to_py)?;
                    Ok(if matrix {
                        arrays::matrix(py, n, n, result)?.into_any()
                    } else {
                        arrays::vector(py, result).into_any()
                    })
                })
            }
            Some(rows) => {
                let array = if matrix {
                    arrays::batch_matrices(py, rows, n).into_any()
                } else {
                    arrays::batch_rows(py, rows, n).into_any()
                };
                {
                    let typed = array.cast::<numpy::PyArrayDyn<f64>>()?;
                    debug_assert!(typed.is_c_contiguous());
                    let mut rw = typed.readwrite();
                    let out = rw.as_slice_mut()?;
                    let robot = &self.robot;
                    let result = match pool() {
                        Some(pool) if rows >= PARALLEL_STATES => {
                            py.detach(|| pool.install(|| batch::batch(robot, kernel, inputs, out)))
                        }
                        _ => self.with_workspace(|ws| batch::batch_with(robot, ws, kernel, inputs, out)),
                    };
                    result.map_err(state_error)?;
                }
                Ok(array)
            }
        }
    }
}

/// A failing state of a batch: the exception of the kernel's error, with its `state`.
fn state_error(e: denoc::Error) -> PyErr {
    match e {
        denoc::Error::InState { state, source } => Python::attach(|py| {
            let err = errors::to_py(*source);
            let value = err.value(py);
            let message = format!("state {state} of the batch: {value}");
            let marked = (|| -> PyResult<()> {
                value.setattr("state", state)?;
                value.setattr("message", &message)?;
                value.setattr("args", (message.as_str(),))?;
                Ok(())
            })();
            marked.map(|()| err).unwrap_or_else(|e| e)
        }),
        other => errors::to_py(other),
    }
}

#[pymethods]
impl Robot {
    /// The generalized inertia matrix I(q) (the GIM; Pinocchio's ``crba``), by the DeNOC
    /// composite-body recursion: shape ``(n, n)``, both triangles; for ``q`` of shape
    /// ``(N, n)``, ``(N, n, n)``. Units kg·m² (revolute), kg (prismatic).
    #[pyo3(text_signature = "(self, q)")]
    pub(crate) fn gim<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Gim, &[Some(q)])
    }

    /// Alias of :meth:`gim` (Pinocchio's name).
    #[pyo3(text_signature = "(self, q)")]
    fn crba<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.gim(py, q)
    }

    /// Inverse dynamics τ = I(q) q̈ + C(q, q̇) q̇ + g(q), by the recursive Newton–Euler
    /// recursion of DeNOC (Pinocchio's ``rnea``). ``qd`` and ``qdd`` default to zeros.
    /// Shapes ``(n,)`` → ``(n,)``, ``(N, n)`` → ``(N, n)``; N·m or N.
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Inverse, &[Some(q), qd, qdd])
    }

    /// Alias of :meth:`inverse_dynamics` (Pinocchio's name).
    #[pyo3(signature = (q, qd = None, qdd = None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        qdd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Inverse, &[Some(q), qd, qdd])
    }

    /// Forward dynamics q̈ = I(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) by the articulated-body
    /// recursion (Pinocchio's ``aba``). ``qd`` and ``tau`` default to zeros. Raises
    /// :class:`denoc.SingularInertiaError` where the GIM is not positive definite.
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Forward, &[Some(q), qd, tau])
    }

    /// Alias of :meth:`forward_dynamics` (Pinocchio's name).
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Forward, &[Some(q), qd, tau])
    }

    /// Forward dynamics through the GIM and its LDLᵀ factorization (the same q̈ as
    /// :meth:`forward_dynamics`, by another route).
    #[pyo3(signature = (q, qd = None, tau = None))]
    fn forward_dynamics_cholesky<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::ForwardCholesky, &[Some(q), qd, tau])
    }

    /// The gravity vector g(q): the joint forces that hold the arm still at q (Pinocchio's
    /// ``computeGeneralizedGravity``).
    #[pyo3(text_signature = "(self, q)")]
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Gravity, &[Some(q)])
    }

    /// Alias of :meth:`gravity` (Pinocchio's ``computeGeneralizedGravity``).
    #[pyo3(text_signature = "(self, q)")]
    fn generalized_gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.gravity(py, q)
    }

    /// The Coriolis matrix C(q, q̇) in Christoffel form (Ṁ − 2C skew-symmetric; Pinocchio's
    /// ``computeCoriolisMatrix``): shape ``(n, n)``, or ``(N, n, n)``.
    #[pyo3(signature = (q, qd = None))]
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::Coriolis, &[Some(q), qd])
    }

    /// Alias of :meth:`coriolis` (Pinocchio's ``computeCoriolisMatrix``).
    #[pyo3(signature = (q, qd = None))]
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.coriolis(py, q, qd)
    }

    /// The non-linear effects C(q, q̇) q̇ + g(q) (Pinocchio's ``nle``).
    #[pyo3(signature = (q, qd = None))]
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::NonlinearEffects, &[Some(q), qd])
    }

    /// Alias of :meth:`nonlinear_effects` (Pinocchio's name).
    #[pyo3(signature = (q, qd = None))]
    fn nle<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Kernel::NonlinearEffects, &[Some(q), qd])
    }

    /// Time every kernel on this arm (median nanoseconds per call over ``batches`` batches of
    /// about ``batch_ms`` ms each, as ``denoc bench``): a dict kernel → ns. ``quick=True``: 3
    /// tiny batches, a smoke run with noisy numbers.
    #[pyo3(signature = (*, quick = false, batches = 20, batch_ms = 10.0))]
    fn bench<'py>(
        &self,
        py: Python<'py>,
        quick: bool,
        batches: usize,
        batch_ms: f64,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        if batches == 0 {
            return Err(errors::option("batches", "0", "must be at least 1"));
        }
        if !(batch_ms.is_finite() && batch_ms > 0.0 && batch_ms <= 60_000.0) {
            return Err(errors::option(
                "batch_ms",
                &batch_ms.to_string(),
                "must be a positive number of milliseconds, at most 60000",
            ));
        }
        let options = if quick {
            denoc::bench::BenchOptions::quick()
        } else {
            denoc::bench::BenchOptions {
                batches,
                batch_time: std::time::Duration::from_secs_f64(batch_ms / 1e3),
                ..Default::default()
            }
        };
        let robot = &self.robot;
        let report = py.detach(|| denoc::bench::time_kernels(robot, &options)).py()?;
        let d = pyo3::types::PyDict::new(py);
        for k in &report.kernels {
            d.set_item(k.kernel, k.ns_per_call)?;
        }
        Ok(d)
    }
}
