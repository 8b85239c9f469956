//! Design: physically realizable parameters that meet linear targets on the GIM.
//!
//! For fixed kinematics every GIM element is linear in the standard parameters
//! π = (π₁, …, πₙ), `πₖ = (m, h_x, h_y, h_z, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz)` of link k
//! (h = m c, I about the link-frame origin, compiled link frame of [`Robot`]), so targets such
//! as "configuration-invariant" or "decoupled" are linear equations `A π = b`. Physical
//! realizability is not linear: each link's 4x4 pseudo-inertia must be positive
//! semidefinite ([`PseudoInertia`]). A design is therefore a small convex problem, solved
//! here by Dykstra's alternating projections with exact projections ([`solve`], method and
//! metric in [`solver`]); added material is realized as buildable counter-masses
//! ([`realize`]).
//!
//! Links are 0-based in code (link k is the paper's link k + 1); messages and reports say
//! `link k+1`.
//!
//! ```
//! use denoc::design::{robot_parameters, robot_with_parameters, solve, DesignProblem, SolverOptions, Status};
//! use nalgebra::{DMatrix, DVector};
//! // Planar 2R: make link 2 balanced about its joint (h_x = h_y = 0), only adding material.
//! let robot = denoc::model::bundled("planar-2r").unwrap();
//! let mut a = DMatrix::zeros(2, 20);
//! a[(0, 11)] = 1.0;
//! a[(1, 12)] = 1.0;
//! let mut problem = DesignProblem::new(a, DVector::zeros(2), robot_parameters(&robot)).unwrap();
//! problem.links[1].gain_only = true;
//! let sol = solve(&problem, &SolverOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Converged);
//! let balanced = robot_with_parameters(&robot, &sol.pi).unwrap();
//! assert!(balanced.links()[1].inertial.com.x.abs() < 1e-12);
//! assert!(balanced.links()[1].inertial.mass > robot.links()[1].inertial.mass);
//! ```

pub mod bom;
pub mod counter_mass;
pub mod envelope;
pub mod geometry;
pub mod parts;
pub mod price;
pub mod pseudo_inertia;
mod serialize;
pub mod simplify;
pub mod solver;

use crate::model::{spatial_inertia_of, standard_parameters_of};
pub use bom::{bom_csv, bom_rows, BOM_COLUMNS};
pub use counter_mass::{realize, CounterMasses, PointMass, ThinBar};
pub use envelope::{arm_length_scale, Ellipsoid, Envelope, DEFAULT_ENVELOPE_RADIUS};
pub use geometry::{geometry_envelopes, EnvelopeSource, GeometryEnvelopes};
pub use parts::{build_parts, spread_floor, Material, Part, PartShape, Solid, Unbuildable};
pub use price::{price, BeforeAfter, JointFigures, Price, PriceOptions, Range};
pub use pseudo_inertia::{project_psd, symmetric_eigen, PseudoInertia};
pub use simplify::{
    simplify, verify, Alternative, AlternativeRequest, DesignMode, GimTarget, LinkChange, LinkRule, Lump, LumpedResult,
    NamedLink, Objective, Outcome, Reason, Redesign, SimplifyReport, SimplifyRequest, SimplifyTarget, Udu,
    Verification,
};
pub use solver::{
    solve, ComEllipsoid, Constraint, DesignProblem, LinkOptions, LinkReport, LinkScale, Margin, Residual, Solution,
    SolverOptions, Status, DEFAULT_MARGIN,
};

use crate::model::Inertial;
use crate::{Error, Result, Robot};
use nalgebra::DVector;

/// The stacked standard parameters of a robot's links (10 per link, base to tip), from
/// [`Robot::spatial_inertias`].
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let pi = denoc::design::robot_parameters(&robot);
/// assert_eq!(pi.len(), 20);
/// assert_eq!(pi[10], 1.5); // mass of link 2
/// ```
pub fn robot_parameters(robot: &Robot) -> DVector<f64> {
    let mut pi = DVector::zeros(10 * robot.dof());
    for (k, si) in robot.spatial_inertias().iter().enumerate() {
        pi.as_mut_slice()[10 * k..10 * k + 10].copy_from_slice(&standard_parameters_of(si));
    }
    pi
}

/// The same robot with new link parameters (10 per link, base to tip): kinematics, names and
/// limits unchanged, each link's mass, mass centre and inertia about the mass centre
/// recomputed from π (links whose parameters equal the robot's own are kept bit for bit), then validated as any model is ([`Robot::new`]).
///
/// # Errors
/// [`Error::DimensionMismatch`] for a wrong length, [`Error::NonFinite`] for NaN or
/// infinities, [`Error::InvalidModel`] when a link is not physical (mass not positive,
/// inertia about the mass centre not positive semidefinite), naming the link.
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let pi = denoc::design::robot_parameters(&robot);
/// let again = denoc::design::robot_with_parameters(&robot, &pi).unwrap();
/// assert_eq!(again.links()[1].inertial.mass, robot.links()[1].inertial.mass);
/// ```
pub fn robot_with_parameters(robot: &Robot, pi: &DVector<f64>) -> Result<Robot> {
    if pi.len() != 10 * robot.dof() {
        return Err(Error::DimensionMismatch {
            what: "link parameters (10 per link)".into(),
            expected: 10 * robot.dof(),
            found: pi.len(),
        });
    }
    if let Some(index) = pi.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite { what: "link parameters".into(), index, value: pi[index] });
    }
    let mut spec = robot.to_spec();
    let original = robot_parameters(robot);
    for (k, link) in spec.links.iter_mut().enumerate() {
        let mut p = [0.0; 10];
        p.copy_from_slice(&pi.as_slice()[10 * k..10 * k + 10]);
        if p[..] == original.as_slice()[10 * k..10 * k + 10] {
            continue; // unchanged: keep the link exactly as it was, not a rounded round trip
        }
        let si = spatial_inertia_of(&p);
        link.inertial = if si.mass > 0.0 {
            Inertial { mass: si.mass, com: si.com(), inertia: si.inertia_about_com() }
        } else {
            // Not physical; keep the numbers as they are so validation names the link.
            Inertial { mass: si.mass, com: crate::spatial::Vec3::zero(), inertia: si.inertia }
        };
    }
    Robot::new(spec)
}
