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

impl JointPosition<f64> {
    /// The position of a joint of `kind` at q (radians or metres); a revolute joint's cosine
    /// and sine share one argument reduction (libm's `sincos`).
    ///
    /// ```
    /// use denoc::spatial::{JointKind, JointPosition};
    /// assert_eq!(JointPosition::of(JointKind::Prismatic, 0.25), JointPosition::Displacement(0.25));
    /// let JointPosition::Angle { cos, sin } = JointPosition::of(JointKind::Revolute, 0.5) else { panic!() };
    /// assert_eq!((cos, sin), (0.5f64.cos(), 0.5f64.sin()));
    /// ```
    pub fn of(kind: super::JointKind, q: f64) -> JointPosition<f64> {
        match kind {
            super::JointKind::Revolute => {
                let (sin, cos) = libm::sincos(q);
                JointPosition::Angle { cos, sin }
            }
            super::JointKind::Prismatic => JointPosition::Displacement(q),
        }
    }
}

impl<S: crate::Scalar> JointPosition<S> {
    /// The joint's frame in its parent's, `X = placement · motion(q)`, written into `out`
    /// (no allocation): revolute `(R_p Rz(θ), p_p)`, prismatic `(R_p, p_p + q R_p ẑ)`.
    ///
    /// ```
    /// use denoc::spatial::{JointKind, JointPosition, TwistPropagation};
    /// let planar = denoc::model::bundled("planar-2r").unwrap();
    /// let elbow = &planar.joints()[1];
    /// let mut x = TwistPropagation::identity();
    /// JointPosition::of(JointKind::Revolute, std::f64::consts::FRAC_PI_2).placed_into(&elbow.placement, &mut x);
    /// // turned a quarter about z: the link's x axis now points along the parent's y
    /// assert!((x.rotation.col(0).y - 1.0).abs() < 1e-15 && x.translation == elbow.placement.translation);
    /// ```
    pub fn placed_into(&self, placement: &super::TwistPropagation<S>, out: &mut super::TwistPropagation<S>) {
        match self {
            JointPosition::Angle { cos, sin } => {
                out.rotation = placement.rotation.mul_rot_z(cos, sin);
                out.translation = placement.translation.clone();
            }
            JointPosition::Displacement(q) => {
                out.rotation = placement.rotation.clone();
                out.translation = &placement.translation + &placement.rotation.col(2).scale(q);
            }
        }
    }
}
