//! A small symbolic engine for the division-free kernels: canonical sparse polynomials in
//! the joint atoms `C_i = cos θ_i`, `S_i = sin θ_i` (revolute), `q_i` (prismatic) and named
//! parameters `P_k`, with exact rational coefficients.
//!
//! Not a general computer-algebra system: [`Poly`] is a commutative ring ([`crate::Scalar`])
//! kept canonical by the rule `S_i² → 1 − C_i²`, so that on the joint torus two equal
//! functions have the same representation and [`Poly::is_zero`] is an exact test. Running
//! [`crate::dynamics::gim_from_positions`] on a `Robot<Poly>` gives every GIM element analytically.
//!
//! * Coefficients ([`Coefficient`]) are exact rationals in `i128` when every input was a
//!   "short decimal" (at most 15 significant digits, e.g. `0.4318`, `9.81`, exact
//!   multiples of 90° give 0 and ±1); an inexact input (say `cos 30°` in floating point)
//!   taints the terms it enters, whose zero test then uses the relative tolerance
//!   [`INEXACT_RELATIVE_TOLERANCE`].
//! * Queries: [`Poly::constant`], [`Poly::is_constant`], [`Poly::eval`],
//!   [`Poly::atoms`], [`Poly::depends_on_joints`], [`Poly::degree`],
//!   [`Poly::coefficient_of`], [`Poly::substitute`], [`Poly::linear_in`].
//! * Forms: the multiple-angle [`Fourier`] form (its constant harmonic is the mean over the
//!   torus), text and LaTeX in the plain sum-of-products form and grouped by parameters,
//!   with names from an [`AtomNames`] table.
//!
//! Joint indices are 0-based in code and print 1-based (`Atom::Cos(0)` is `C1`).
//!
//! ```
//! use denoc::{dynamics::{self, Workspace}, spatial::JointPosition, model, symbolic::{Atom, AtomNames, Poly}, Scalar};
//! let robot = model::bundled("planar-2r").unwrap().map(|x| Poly::from_f64(*x));
//! let mut ws = Workspace::new(&robot);
//! let q: Vec<_> = (0..2).map(|i| JointPosition::Angle { cos: Poly::atom(Atom::Cos(i)), sin: Poly::atom(Atom::Sin(i)) }).collect();
//! let gim = dynamics::gim_from_positions(&robot, &mut ws, &q).unwrap();
//! assert!(gim.at(1, 1).is_constant());
//! assert_eq!(gim.at(0, 1).depends_on_joints().into_iter().collect::<Vec<_>>(), [1]);
//! println!("{}", gim.at(0, 0).to_text(&AtomNames::new()));
//! ```

mod atom;
mod coefficient;
mod fourier;
mod poly;
mod print;

pub use atom::{Atom, AtomNames, MAX_ATOM_INDEX};
pub use coefficient::{Coefficient, Rational, INEXACT_RELATIVE_TOLERANCE, SHORT_DECIMAL_DIGITS};
pub use fourier::{Fourier, Harmonic, Wave};
pub use poly::{LinearForm, Monomial, Poly, Term};
