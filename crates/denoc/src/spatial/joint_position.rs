//! The position of one joint in the form the kernels consume.

/// The position of one joint as the kernels consume it: a revolute joint by the pair
/// (cos θ, sin θ), a prismatic one by its displacement q. For `f64` these are numbers; for
/// the symbolic scalar they are the atoms C_i, S_i and q_i.
///
/// ```
/// use denoc::{dynamics::{self, Workspace}, model, spatial::JointPosition};
/// let robot = model::bundled("stanford").unwrap(); // joint 3 is prismatic
/// let mut ws = Workspace::new(&robot);
/// dynamics::gim(&robot, &mut ws, &[0.0, 0.0, 0.25, 0.0, 0.0, 0.0]).unwrap();
/// assert_eq!(ws.positions()[1], JointPosition::Angle { cos: 1.0, sin: 0.0 });
/// assert_eq!(ws.positions()[2], JointPosition::Displacement(0.25));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum JointPosition<S> {
    /// Revolute joint at angle θ.
    Angle {
        /// cos θ
        cos: S,
        /// sin θ
        sin: S,
    },
    /// Prismatic joint at displacement q.
    Displacement(S),
}
