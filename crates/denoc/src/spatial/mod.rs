//! Spatial algebra: twists, wrenches, spatial inertias and their propagation between frames.
//!
//! Spatial vectors are angular first: a twist is `[ω; v]`, a wrench `[n; f]`, both at the
//! origin of the frame they are expressed in (`docs/notation.md`).

mod force;
mod inertia;
mod joint_position;
mod joint_rate;
mod motion;
mod transform;
mod vec3;

pub use force::Wrench;
pub use inertia::SpatialInertia;
pub use joint_position::JointPosition;
pub use joint_rate::{JointKind, JointRate};
pub use motion::Twist;
pub use transform::TwistPropagation;
pub use vec3::{Mat3, Sym3, Vec3};
