//! Dynamics kernels on a reusable [`Workspace`]: forward kinematics, the GIM, inverse and
//! forward dynamics, gravity and the Coriolis matrix.
//!
//! Every kernel writes into the workspace and returns a reference to its result; after
//! [`Workspace::new`] no kernel allocates. The division-free kernels (kinematics, GIM,
//! inverse dynamics, gravity) are generic over [`crate::Scalar`] through their `_at`
//! variants; forward dynamics and the Coriolis matrix are `f64`.
//!
//! Frames: all quantities of link i are expressed in its own frame, origin O_i on joint
//! axis i, z along the axis (the compiled frame of [`crate::Robot`]). Joint i in code is
//! joint i + 1 of the paper.

pub mod coriolis;
pub mod forward;
mod gim;
mod gravity;
mod inverse;
mod kinematics;
mod matrix;
pub mod reference;
mod regularity;
mod workspace;

pub use coriolis::coriolis;
pub use forward::{forward_dynamics, forward_dynamics_cholesky, nonlinear_effects};
pub use gim::{gim, gim_at};
pub use gravity::{gravity, gravity_at};
pub use inverse::{inverse_dynamics, inverse_dynamics_at};
pub use kinematics::{forward_kinematics, forward_kinematics_at_positions, mass_centres};
pub use matrix::{Gim, JointMatrix};
pub use regularity::singular_everywhere;
pub use workspace::{check_vector, JointPosition, Workspace};
