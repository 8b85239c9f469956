//! Why a simulation stopped before the end of its run ([`crate::Error::SimulationStopped`]).

use crate::Error;

/// The cause of a stopped simulation.
///
/// ```
/// use denoc::simulate::{simulate, Method, SimulationOptions, Setpoint, StopCause, Tolerances, ZeroTorque};
/// use denoc::Error;
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// // a budget of 3 adaptive steps cannot cover a 2 s swing at tight tolerances
/// let tolerances = Tolerances { max_steps: 3, ..Tolerances::new(1e-10, 1e-10) };
/// let options = SimulationOptions { duration: 2.0, method: Method::DormandPrince(tolerances), ..Default::default() };
/// let err = simulate(&robot, &mut ZeroTorque, &Setpoint::new(vec![0.5, 0.0]), &[0.5, 0.0], &[0.0; 2], &options).unwrap_err();
/// assert!(matches!(err, Error::SimulationStopped { cause: StopCause::StepBudget { steps: 3, .. }, time } if time < 2.0));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StopCause {
    /// The adaptive integrator used its whole step budget ([`super::Tolerances::max_steps`],
    /// accepted and rejected steps) before the end of the run.
    #[error("{steps} integration steps were not enough to reach t = {end} s")]
    StepBudget {
        /// The budget.
        steps: usize,
        /// The end time it did not reach (s).
        end: f64,
    },
    /// The adaptive step size fell to the resolution of the time: the dynamics are too stiff
    /// or not smooth there for the tolerances asked.
    #[error(
        "the step size fell to {step:e} s: the dynamics are too stiff or not smooth here for the tolerances asked"
    )]
    StepUnderflow {
        /// The step it fell to (s).
        step: f64,
    },
    /// The controller or the arm's dynamics failed at a state of the run (e.g.
    /// [`Error::NonFinite`] once the state blew up, [`Error::SingularInertia`]).
    #[error("{0}")]
    Dynamics(Box<Error>),
}
