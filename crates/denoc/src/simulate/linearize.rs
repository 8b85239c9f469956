//! The linearization of an arm's state equation about a state and a command.

use crate::dynamics::{forward_derivatives, DerivativeWorkspace};
use crate::{Result, Robot};
use nalgebra::DMatrix;

/// The Jacobians (A, B) of the arm's state equation ẋ = f(x, u), with the state x = (q, q̇)
/// and the command u = τ, at (q, q̇, τ):
///
/// ```text
/// f(x, u) = [ q̇ ; FD(q, q̇, τ) ]
///
///     ⎡   0        I    ⎤          ⎡  0  ⎤
/// A = ⎢                 ⎥ ,    B = ⎢     ⎥
///     ⎣ ∂q̈/∂q   ∂q̈/∂q̇ ⎦          ⎣ M⁻¹ ⎦
/// ```
/// so that δẋ ≈ A δx + B δu. Layout: A is 2n × 2n and B is 2n × n; rows and columns
/// 0..n belong to q, n..2n to q̇ (columns of B: τ_1..τ_n). The blocks are those of
/// [`crate::dynamics::forward_derivatives`] (∂q̈/∂x = −M⁻¹ ∂τ/∂x). The model's own gravity is
/// in f; to linearize a gravity-compensated arm (τ = g(q) + u), add M⁻¹ ∂g/∂q
/// ([`crate::dynamics::gravity_derivatives`]) to the lower-left block, or linearize a copy of
/// the arm with zero gravity. Units: SI, entry (i, j) the unit of ẋ_i over that of x_j or u_j.
///
/// Allocates a [`DerivativeWorkspace`] and the two matrices; for many states call
/// [`forward_derivatives`] on one workspace.
///
/// # Errors
/// As [`forward_derivatives`]: a bad vector, or a GIM that is not positive definite.
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let (a, b) = denoc::simulate::linearize(&robot, &[0.3, -0.8], &[0.0; 2], &[1.0, 0.5]).unwrap();
/// assert_eq!((a.shape(), b.shape()), ((4, 4), (4, 2)));
/// assert_eq!((a[(0, 2)], a[(1, 3)], a[(0, 0)], b[(0, 0)]), (1.0, 1.0, 0.0, 0.0)); // q̇ = q̇
/// assert!(b[(2, 0)] > 0.0); // a shoulder torque speeds the shoulder up
/// ```
pub fn linearize(robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = robot.dof();
    let mut ws = DerivativeWorkspace::new(robot);
    let (_, dq, dqd, minv) = forward_derivatives(robot, &mut ws, q, qd, tau)?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut b = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = dq.get(i, j);
            a[(n + i, n + j)] = dqd.get(i, j);
            b[(n + i, j)] = minv.get(i, j);
        }
    }
    Ok((a, b))
}
