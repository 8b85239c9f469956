//! `denoc simplify`: redesign an arm's mass distribution so that its GIM is constant
//! (configuration-invariant), constant and diagonal (decoupled), and/or its gravity vector
//! identically zero (balanced) — for the whole arm, for chosen joints, or for the proximal
//! joints with the distal links locked as one rigid payload — with the result verified and,
//! when the target is impossible, the reason and what is achievable instead.
//!
//! # Method
//!
//! 1. **Targets as linear equations.** Every GIM element and every gravity torque is linear
//!    in the standard parameters π (10 per link, [`super::LinkParameters`]), and so are their
//!    Fourier coefficients. "Constant" is "every non-constant coefficient of the targeted
//!    elements is zero", "decoupled" adds the constant coefficients off the diagonal, both
//!    from [`crate::analysis::invariance_system`] (coefficients exact from 5 samples per
//!    revolute joint); "balanced" is "every coefficient of the targeted gravity torques is
//!    zero", from [`crate::analysis::balance_system`] (3 samples per revolute joint). The
//!    stacked homogeneous rows are compressed to an orthonormal basis of their row space
//!    (each system scaled by its largest entry, then an SVD with unit-norm columns, rank
//!    tolerance [`RANK_TOLERANCE`]; rows are not normalized one by one, which would make a row
//!    of rounding noise a full equation).
//! 2. **Partial targets.** `joints` restricts the GIM target to the principal block of those
//!    joints and the balance target to their torques. `lump` locks the joints after the first
//!    `keep` at given values ([`Robot::lumped`]): the distal links become one rigid payload on
//!    link `keep`, the design is made on that `keep`-joint arm, and its change (added to links
//!    1..=keep, the payload untouched) is applied to the full arm.
//! 3. **Freedoms.** Per link ([`LinkRule`]): what may change (mass, mass centre, inertia; or
//!    only added counter-masses; or nothing), a mass-centre box or ellipsoid, a largest added
//!    mass and a cost weight. Holding the mass centre while the mass changes is the linear
//!    condition `h = m c₀`; holding the inertia about the mass centre as well is
//!    `I_O − m S(c₀) = I_C₀` with `S(c) = |c|² 1 − c cᵀ`, also linear; holding that inertia
//!    while the mass centre moves is not convex and is refused. First try: every link that may
//!    change only *gains* material (`J − J₀ ⪰ 0`, buildable as counter-masses,
//!    [`super::realize`]), within an RMS reach `R_k = reach_factor · max(ℓ_k, L)` of its joint
//!    origin, ℓ_k the link's natural size ([`super::LinkScale::natural`]) and L the arm's length
//!    scale (sum of the distances between consecutive joint origins plus twice the last link's
//!    mass-centre distance); `reach_factor` defaults to 1.5. If that fails, the free mode lets
//!    the free quantities move (the nearest realizable change, [`super::solve`]; material may be
//!    removed), links marked counter-masses-only still gaining only: accepted as the design
//!    with [`SimplifyRequest::allow_free`], otherwise offered as an alternative (`--free`).
//!    Every link is kept non-degenerate with the solver's default margin.
//!    [`SimplifyReport::mode`] says which succeeded.
//! 4. **Verification** of a design, on the arm the target is posed on (the lumped arm for
//!    `lump`): its GIM at `samples` (default 1000) seeded random configurations, the largest
//!    deviation of a targeted element from its mean relative to the mean's largest entry
//!    ([`MAX_VARIATION`]); the same bound over the *whole* joint space from the new arm's own
//!    exact Fourier coefficients ([`crate::analysis::exact_bounds`]); the Coriolis matrix of the
//!    targeted joints at random rates of those joints, relative to `max|M| · max|θ̇|`
//!    ([`MAX_CORIOLIS`]); for `balanced`, the targeted gravity torques sampled and bounded from
//!    their coefficients, relative to `|g| · total mass · L` ([`MAX_GRAVITY`]); every link
//!    validated as a model file is (errors and warnings of [`Robot::new`]).
//! 5. **Infeasible targets.** Pairs of revolute joints whose axes are parallel at every
//!    configuration make the element (j, i) never identically zero: its mean over the
//!    configurations is the composite inertia of links j..n about axis j, which is positive
//!    for any non-degenerate arm. A prismatic joint whose axis is not always horizontal carries
//!    the weight of the links beyond it, so it cannot be balanced. The solver names links it
//!    would force degenerate. Alternatives computed and verified: for `decoupled`, the
//!    constant design and its GIM factored as `M = U D Uᵀ` (U unit upper triangular) — in the
//!    coordinates `φ = Uᵀ θ` the kinetic energy is `½ φ̇ᵀ D φ̇`, a diagonal inertia; for parallel
//!    axes `φ_j = θ_i + … + θ_j` is the absolute angle of link j, realized by driving joint j
//!    from link i−1 with a belt or parallelogram; when the links forced degenerate are the
//!    distal ones from link k on, the same target with links k..n lumped (`--lump k-n`); and
//!    the nearest realizable design with its residual variation.

use super::{
    realize, robot_parameters, robot_with_parameters, solve, ComEllipsoid, CounterMasses, DesignProblem, PseudoInertia,
    SolverOptions, Status,
};
use crate::analysis::{self, Target};
use crate::dynamics::{self, Workspace};
use crate::model::Severity;
use crate::spatial::{JointKind, Sym3, Vec3};
use crate::{Error, Result, Robot};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt;

/// Largest accepted GIM variation of a design, relative to the mean GIM's largest entry.
pub const MAX_VARIATION: f64 = 1e-9;
/// Largest accepted Coriolis matrix of a constant design, relative to `max|M| · max|θ̇|`.
pub const MAX_CORIOLIS: f64 = 1e-9;
/// Largest accepted gravity torque of a balanced design, relative to `|g| · total mass · L`.
pub const MAX_GRAVITY: f64 = 1e-9;
/// Singular values of the normalized target rows below this fraction of the largest count
/// as zero.
pub const RANK_TOLERANCE: f64 = 1e-10;
/// Two unit joint axes count as parallel when `|e_i × e_j|` is below this at every sampled
/// configuration.
pub const PARALLEL_TOLERANCE: f64 = 1e-9;

/// What the GIM must satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GimTarget {
    /// Nothing (a balance-only target).
    Any,
    /// Every targeted element configuration-invariant (hence no Coriolis or centrifugal terms).
    Constant,
    /// Constant, and zero off the diagonal.
    Decoupled,
}

/// What the redesigned arm must satisfy: a GIM target and/or static balance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SimplifyTarget {
    /// The GIM target.
    pub gim: GimTarget,
    /// The gravity vector identically zero.
    pub balanced: bool,
}

impl SimplifyTarget {
    /// A configuration-invariant GIM.
    pub const CONSTANT: SimplifyTarget = SimplifyTarget { gim: GimTarget::Constant, balanced: false };
    /// A constant diagonal GIM.
    pub const DECOUPLED: SimplifyTarget = SimplifyTarget { gim: GimTarget::Decoupled, balanced: false };
    /// A gravity vector identically zero.
    pub const BALANCED: SimplifyTarget = SimplifyTarget { gim: GimTarget::Any, balanced: true };

    /// Parse `constant`, `decoupled`, `balanced` or a combination joined by `,` or `+`
    /// (`constant,balanced`, `decoupled+balanced`).
    ///
    /// # Errors
    /// [`Error::Unsupported`] for an unknown word, an empty list, or both `constant` and
    /// `decoupled`.
    ///
    /// ```
    /// use denoc::design::{GimTarget, SimplifyTarget};
    /// let t = SimplifyTarget::parse("constant+balanced").unwrap();
    /// assert_eq!((t.gim, t.balanced), (GimTarget::Constant, true));
    /// assert_eq!(t.to_string(), "constant+balanced");
    /// assert!(SimplifyTarget::parse("diagonal").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<SimplifyTarget> {
        let mut target = SimplifyTarget { gim: GimTarget::Any, balanced: false };
        let words: Vec<&str> = text.split([',', '+']).map(str::trim).collect();
        for word in &words {
            let gim = match *word {
                "constant" => GimTarget::Constant,
                "decoupled" => GimTarget::Decoupled,
                "balanced" => {
                    target.balanced = true;
                    continue;
                }
                other => {
                    return Err(Error::Unsupported(format!(
                        "unknown simplify target '{other}' in '{text}': use constant, decoupled, balanced or a \
                         combination such as constant,balanced"
                    )))
                }
            };
            if target.gim != GimTarget::Any && target.gim != gim {
                return Err(Error::Unsupported(format!(
                    "simplify target '{text}': decoupled already includes constant; give one of them"
                )));
            }
            target.gim = gim;
        }
        if target.gim == GimTarget::Any && !target.balanced {
            return Err(Error::Unsupported("empty simplify target".into()));
        }
        Ok(target)
    }
}

impl fmt::Display for SimplifyTarget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        match self.gim {
            GimTarget::Any => {}
            GimTarget::Constant => parts.push("constant"),
            GimTarget::Decoupled => parts.push("decoupled"),
        }
        if self.balanced {
            parts.push("balanced");
        }
        f.write_str(&parts.join("+"))
    }
}

/// Distal joints locked as one rigid payload ([`Robot::lumped`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Lump {
    /// Number of proximal joints that stay (the links after link `keep` are lumped onto it).
    pub keep: usize,
    /// Values of the locked joints keep+1..=n (rad or m).
    pub at: Vec<f64>,
}

/// What may change on one link, its bounds and its cost weight.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkRule {
    /// 0-based link.
    pub link: usize,
    /// The mass may change.
    pub mass: bool,
    /// The mass centre may move.
    pub com: bool,
    /// The inertia about the mass centre may change.
    pub inertia: bool,
    /// Only add material (buildable as counter-masses), in every mode.
    pub counter_masses_only: bool,
    /// Box `[[x_lo, x_hi], [y_lo, y_hi], [z_lo, z_hi]]` (m, compiled link frame) for the mass centre.
    pub com_box: Option<[[f64; 2]; 3]>,
    /// Ellipsoid (compiled link frame) for the mass centre.
    pub com_ellipsoid: Option<ComEllipsoid>,
    /// Largest mass increase (kg).
    pub max_added_mass: Option<f64>,
    /// Cost weight (> 0; larger keeps the link closer to the original).
    pub weight: Option<f64>,
}

impl LinkRule {
    /// Everything may change, no bounds, weight 1.
    ///
    /// ```
    /// use denoc::design::{simplify, LinkRule, SimplifyRequest, SimplifyTarget};
    /// let rule = denoc::design::LinkRule::new(2);
    /// assert!(rule.mass && rule.com && rule.inertia && !rule.counter_masses_only);
    /// // Fig. 3 with link 3's mass centre held in a box that excludes axis 3: infeasible
    /// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
    /// let boxed = LinkRule { com_box: Some([[0.05, 0.5], [-0.5, 0.5], [-0.5, 0.5]]), ..rule };
    /// let request = SimplifyRequest { links: vec![boxed], ..SimplifyRequest::new(SimplifyTarget::CONSTANT) };
    /// assert!(!simplify(&robot, &request).unwrap().feasible);
    /// ```
    pub fn new(link: usize) -> LinkRule {
        LinkRule {
            link,
            mass: true,
            com: true,
            inertia: true,
            counter_masses_only: false,
            com_box: None,
            com_ellipsoid: None,
            max_added_mass: None,
            weight: None,
        }
    }
    /// Nothing may change.
    ///
    /// ```
    /// use denoc::design::{simplify, LinkRule, SimplifyRequest, SimplifyTarget};
    /// let rule = LinkRule::fixed(0);
    /// assert!(!rule.mass && !rule.com && !rule.inertia);
    /// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
    /// let request = SimplifyRequest { links: vec![rule], ..SimplifyRequest::new(SimplifyTarget::CONSTANT) };
    /// let new = simplify(&robot, &request).unwrap().robot.unwrap();
    /// assert_eq!(new.links()[0].inertial, robot.links()[0].inertial); // link 1 bit for bit
    /// ```
    pub fn fixed(link: usize) -> LinkRule {
        LinkRule { mass: false, com: false, inertia: false, ..LinkRule::new(link) }
    }
    fn is_fixed(&self) -> bool {
        !self.mass && !self.com && !self.inertia
    }
}

/// A request to [`simplify`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimplifyRequest {
    /// The target.
    pub target: SimplifyTarget,
    /// Partial target: only these joints (0-based; `None`: every joint of the target arm).
    pub joints: Option<Vec<usize>>,
    /// Partial target: only these GIM elements (row, column; 0-based, either order) —
    /// constant, and zero off the diagonal for `decoupled`. Excludes `joints`; a balance
    /// target then applies to every joint.
    pub elements: Option<Vec<(usize, usize)>>,
    /// Partial target: the distal joints locked as a rigid payload.
    pub lump: Option<Lump>,
    /// Per-link freedoms, bounds and weights (links without a rule: everything may change).
    pub links: Vec<LinkRule>,
    /// Random configurations of the verification (at least 1000 by default).
    pub samples: usize,
    /// Seed of every random sample.
    pub seed: u64,
    /// Reach of the counter-masses in the gain-only mode, as a multiple of
    /// `max(link size, arm length scale)` (module documentation).
    pub reach_factor: f64,
    /// Accept the free mode (mass centres and inertias moved, material possibly removed) when
    /// counter-masses alone fail. Off by default (links only gain material); the free design is
    /// then offered as an alternative.
    pub allow_free: bool,
    /// Solver controls.
    pub solver: SolverOptions,
}

impl SimplifyRequest {
    /// The defaults for a target: whole arm, no rules, 1000 samples, seed 1, reach factor 1.5,
    /// counter-masses only (no free fallback).
    ///
    /// ```
    /// use denoc::design::{SimplifyRequest, SimplifyTarget};
    /// let r = SimplifyRequest::new(SimplifyTarget::CONSTANT);
    /// assert_eq!(r.samples, 1000);
    /// ```
    pub fn new(target: SimplifyTarget) -> Self {
        SimplifyRequest {
            target,
            joints: None,
            elements: None,
            lump: None,
            links: Vec::new(),
            samples: 1000,
            seed: 1,
            reach_factor: 1.5,
            allow_free: false,
            solver: SolverOptions::default(),
        }
    }
}

/// Which freedoms produced the design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignMode {
    /// Material only added, as counter-masses within the reach bound.
    GainOnly,
    /// Mass, mass centres and inertias moved within the link rules (nearest realizable change).
    Free,
}

impl fmt::Display for DesignMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DesignMode::GainOnly => "counter-masses only (material added, none removed)",
            DesignMode::Free => "free (mass centres and inertias moved, nearest change)",
        })
    }
}

/// The unit upper-triangular factorization `M = U D Uᵀ` of a symmetric positive definite
/// matrix (Saha 1997).
#[derive(Clone, Debug, PartialEq)]
pub struct Udu {
    /// Unit upper-triangular U.
    pub u: DMatrix<f64>,
    /// The diagonal of D (all positive).
    pub d: DVector<f64>,
}

impl Udu {
    /// Factor `m` from the last row up: `D_j = M_jj − Σ_{k>j} U_jk² D_k`,
    /// `U_ij = (M_ij − Σ_{k>j} U_ik U_jk D_k) / D_j` for i < j.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a non-square matrix, [`Error::SingularInertia`] when
    /// a pivot is not positive (the matrix is not positive definite).
    ///
    /// ```
    /// use denoc::design::Udu;
    /// use nalgebra::DMatrix;
    /// let m = DMatrix::from_row_slice(2, 2, &[3.0, 1.0, 1.0, 1.0]);
    /// let f = Udu::factor(&m).unwrap();
    /// assert_eq!(f.u[(0, 1)], 1.0);
    /// assert!((f.d[0] - 2.0).abs() < 1e-15 && f.d[1] == 1.0);
    /// assert!((f.product() - m).norm() < 1e-14);
    /// ```
    pub fn factor(m: &DMatrix<f64>) -> Result<Udu> {
        let n = m.nrows();
        if m.ncols() != n {
            return Err(Error::DimensionMismatch {
                what: "matrix to factor (square)".into(),
                expected: n,
                found: m.ncols(),
            });
        }
        let mut u = DMatrix::identity(n, n);
        let mut d = DVector::zeros(n);
        for j in (0..n).rev() {
            let dj = m[(j, j)] - ((j + 1)..n).map(|k| u[(j, k)] * u[(j, k)] * d[k]).sum::<f64>();
            if dj.is_nan() || dj <= 0.0 {
                return Err(Error::SingularInertia { joint: j + 1, pivot: j, value: dj });
            }
            d[j] = dj;
            for i in 0..j {
                u[(i, j)] = (m[(i, j)] - ((j + 1)..n).map(|k| u[(i, k)] * u[(j, k)] * d[k]).sum::<f64>()) / dj;
            }
        }
        Ok(Udu { u, d })
    }
    /// `U D Uᵀ`.
    pub fn product(&self) -> DMatrix<f64> {
        &self.u * DMatrix::from_diagonal(&self.d) * self.u.transpose()
    }
}

/// Outcome of the built-in verification of a design.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Random configurations used.
    pub samples: usize,
    /// Largest `|M(q)_ij − M̄_ij|` of the targeted elements over the samples, relative to
    /// `max|M̄|` (M̄ the mean); 0 without a GIM target.
    pub max_variation: f64,
    /// The same over the whole joint space, bounded from the new arm's exact Fourier
    /// coefficients ([`crate::analysis::exact_bounds`]).
    pub exact_variation: f64,
    /// Largest `|C(q, θ̇)_ij|` over the targeted joints relative to `max|M̄| · max|θ̇|`, at
    /// random rates of those joints; 0 without a GIM target and for an element target (which
    /// does not imply vanishing Coriolis terms).
    pub max_coriolis: f64,
    /// For `decoupled`: the largest targeted off-diagonal entry of M̄ relative to its smallest
    /// diagonal one (the exact constant coefficients).
    pub max_off_diagonal: f64,
    /// For `balanced`: the largest targeted gravity torque over the samples relative to
    /// `|g| · total mass · L`; 0 otherwise.
    pub max_gravity: f64,
    /// The same, bounded from the exact coefficients.
    pub exact_gravity: f64,
    /// Validation problems of the new model (errors and warnings), as `denoc check` words them.
    pub problems: Vec<String>,
    /// All checks within [`MAX_VARIATION`], [`MAX_CORIOLIS`], [`MAX_GRAVITY`] and no problem.
    pub passed: bool,
}

/// What changed on one link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkChange {
    /// 0-based link index.
    pub link: usize,
    /// Link name.
    pub name: String,
    /// Mass before and after (kg).
    pub mass: [f64; 2],
    /// Mass centre before and after (m, compiled link frame: origin on joint axis, z along it).
    pub com: [Vec3; 2],
    /// Inertia about the mass centre before and after (kg·m², compiled link frame).
    pub inertia: [Sym3; 2],
    /// The added material as counter-masses (gain-only designs; `None` when nothing was
    /// added or material was also moved).
    pub counter_masses: Option<CounterMasses>,
}

/// An achievable alternative to an infeasible target.
#[derive(Clone, Debug)]
pub struct Alternative {
    /// One line for people.
    pub summary: String,
    /// The `denoc simplify` options that ask for it, when it is a different request.
    pub options: Option<String>,
    /// The mechanical meaning, when there is one.
    pub meaning: Vec<String>,
    /// The new coordinates, e.g. `φ3 = θ2 + θ3`.
    pub coordinates: Vec<String>,
    /// The constant GIM of that design, when it has one.
    pub gim: Option<DMatrix<f64>>,
    /// Its `U D Uᵀ` factors (coordinate-change alternatives).
    pub factors: Option<Udu>,
    /// Verified: largest off-diagonal entry of `U⁻¹ M(q) U⁻ᵀ` over random configurations
    /// relative to the smallest diagonal entry of D.
    pub max_off_diagonal: Option<f64>,
    /// Verified GIM variation of that design (relative, as [`Verification::max_variation`]).
    pub max_variation: Option<f64>,
    /// For the nearest realizable design: the targeted elements (row ≥ column, 0-based) that
    /// still vary there, with the bound of their variation from the exact coefficients
    /// (relative, as [`Verification::exact_variation`]), largest first — the elements that
    /// cannot be made constant with realizable links.
    pub varying_elements: Vec<((usize, usize), f64)>,
    /// Checked by the f64 kernels: a design meeting a (partial) target passed its verification,
    /// a coordinate change diagonalized the GIM at random configurations, the nearest design's
    /// residual variation was measured.
    pub verified: bool,
}

impl Alternative {
    /// An alternative that is only a statement: no design, coordinates or verification.
    fn note(summary: String, options: Option<String>) -> Alternative {
        Alternative {
            summary,
            options,
            meaning: vec![],
            coordinates: vec![],
            gim: None,
            factors: None,
            max_off_diagonal: None,
            max_variation: None,
            varying_elements: vec![],
            verified: false,
        }
    }
}

/// The result of [`simplify`].
#[derive(Clone, Debug)]
pub struct SimplifyReport {
    /// The target asked.
    pub target: SimplifyTarget,
    /// The targeted joints, 0-based (of the lumped arm for a lump).
    pub joints: Vec<usize>,
    /// The targeted elements (row ≥ column, 0-based) of an element target; empty otherwise.
    pub elements: Vec<(usize, usize)>,
    /// The lump asked, if any.
    pub lump: Option<Lump>,
    /// A design meeting the target was found and verified.
    pub feasible: bool,
    /// The freedoms of the design found.
    pub mode: Option<DesignMode>,
    /// Why not, when infeasible.
    pub reason: Option<String>,
    /// What is achievable instead (infeasible targets).
    pub alternatives: Vec<Alternative>,
    /// The redesigned arm, every joint (feasible targets).
    pub robot: Option<Robot>,
    /// The arm the target holds on: the redesigned lumped arm for a lump, else `robot`.
    pub target_robot: Option<Robot>,
    /// The GIM of `target_robot`: its constant coefficients (the mean over the joint space).
    pub gim: Option<DMatrix<f64>>,
    /// `U D Uᵀ` factors of `gim`.
    pub factors: Option<Udu>,
    /// The verification.
    pub verification: Option<Verification>,
    /// Per-link changes (every link of the full arm, changed or not).
    pub changes: Vec<LinkChange>,
    /// Total added mass (kg; negative if mass was removed in the free mode).
    pub added_mass: f64,
    /// Per joint of the target arm, the inertia its motor sees: the GIM diagonal, before (mean
    /// over the joint space) and after.
    pub motor_inertia: Vec<[f64; 2]>,
    /// Pairs (i, j), i < j, 0-based, of targeted revolute joints with parallel axes at every
    /// configuration.
    pub parallel_axes: Vec<(usize, usize)>,
    /// Links the solver reports forced degenerate, 0-based (last run).
    pub forced_degenerate: Vec<usize>,
    /// The solver's account of each run, for people.
    pub solver_log: Vec<String>,
}

/// Redesign `robot`'s mass distribution to meet `request` (module documentation).
///
/// # Errors
/// [`Error::Unsupported`] for a request without samples, a non-positive reach factor, a
/// joint or link the (lumped) arm does not have, an inconsistent link rule, or an arm too
/// large for the exact coefficient grids; [`Robot::lumped`]'s errors; errors of the kernels
/// and the solver (none expected on a valid model).
///
/// ```
/// use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let report = simplify(&robot, &SimplifyRequest::new(SimplifyTarget::CONSTANT)).unwrap();
/// assert!(report.feasible);
/// let new = report.robot.unwrap();
/// // the mass centre of link 2 is now on joint axis 2
/// assert!(new.links()[1].inertial.com.x.abs() < 1e-9);
/// ```
pub fn simplify(robot: &Robot, request: &SimplifyRequest) -> Result<SimplifyReport> {
    if request.samples == 0 {
        return Err(Error::Unsupported("simplify: the verification needs at least one sample".into()));
    }
    if !(request.reach_factor > 0.0 && request.reach_factor.is_finite()) {
        return Err(Error::Unsupported(format!(
            "simplify: the reach factor must be positive and finite, not {}",
            request.reach_factor
        )));
    }
    let work = match &request.lump {
        Some(l) => robot.lumped(l.keep, &l.at)?,
        None => robot.clone(),
    };
    let n = work.dof();
    let scope = Scope::new(
        &work,
        &targeted_joints(&work, request.joints.as_deref())?,
        request.elements.as_deref(),
        request.joints.is_some(),
    )?;
    for rule in &request.links {
        if rule.link >= n {
            return Err(Error::Unsupported(format!(
                "simplify: a rule names link {}, but the {}arm has {n} links",
                rule.link + 1,
                if request.lump.is_some() { "lumped " } else { "" }
            )));
        }
    }
    let pi0 = robot_parameters(&work);
    let rows = target_rows(&work, request.target, &scope)?;
    let (rule_a, rule_b) = rule_rows(&work, &request.links)?;
    let a = stack(&[&rows, &rule_a]);
    let b = DVector::from_iterator(a.nrows(), std::iter::repeat_n(0.0, rows.nrows()).chain(rule_b.iter().copied()));
    let parallel_axes: Vec<(usize, usize)> =
        parallel_axis_pairs(&work, request.seed)?.into_iter().filter(|&(i, j)| scope.pairs.contains(&(j, i))).collect();
    let length = arm_length_scale(&work);

    let mut solver_log = Vec::new();
    let mut forced_degenerate = Vec::new();
    let mut blocking = Vec::new();
    // the constraints that hold the blocking links (last run that counts)
    let mut holding: Vec<super::Constraint> = Vec::new();
    let mut nearest = None;
    let mut found = None;
    // without allow_free the free mode is still tried, as an alternative to offer
    let mut free_alternative = None;
    for mode in [DesignMode::GainOnly, DesignMode::Free] {
        let mut problem = DesignProblem::new(a.clone(), b.clone(), pi0.clone())?;
        for (k, link) in problem.links.iter_mut().enumerate() {
            link.name = work.links()[k].name.clone();
            let rule = request.links.iter().rev().find(|r| r.link == k).cloned().unwrap_or_else(|| LinkRule::new(k));
            apply_rule(link, &rule);
            if (mode == DesignMode::GainOnly || rule.counter_masses_only) && !rule.is_fixed() {
                link.gain_only = true;
                link.added_reach = Some(request.reach_factor * link.scale.length.max(length));
            }
        }
        let sol = solve(&problem, &request.solver)?;
        solver_log.push(format!("{mode}: {}", sol.explain()));
        if sol.status != Status::Converged || request.allow_free || mode == DesignMode::GainOnly {
            // the diagnostics of the runs that count for the target
            forced_degenerate = sol.forced_degenerate();
            blocking = sol.blocking();
            holding = blocking.iter().flat_map(|&k| sol.links[k].active.iter().cloned()).collect();
        }
        if sol.status != Status::Converged {
            nearest = Some(sol.pi_realizable.clone());
            continue;
        }
        // parameters held fixed are restored exactly (the solver's round trip through its
        // scaled coordinates changes them by rounding)
        let mut pi = sol.pi.clone();
        for (k, link) in problem.links.iter().enumerate() {
            for (p, &fixed) in link.fixed.iter().enumerate() {
                if fixed {
                    pi[10 * k + p] = pi0[10 * k + p];
                }
            }
        }
        let Ok(new_work) = robot_with_parameters(&work, &pi) else {
            solver_log.push(format!("{mode}: the design does not compile as a model"));
            continue;
        };
        let exact = analysis::exact_bounds(&new_work)?;
        let verification = verify_with(&new_work, &exact, request.target, &scope, request.samples, request.seed)?;
        if verification.passed {
            let design = Design { robot: new_work, exact, verification, pi };
            if mode == DesignMode::Free && !request.allow_free {
                free_alternative = Some(design);
            } else {
                found = Some((mode, design));
            }
            break;
        }
        solver_log.push(format!(
            "{mode}: verification failed (variation {:.2e}, exact {:.2e}, Coriolis {:.2e}, off-diagonal {:.2e}, \
             gravity {:.2e}, {} problem(s))",
            verification.max_variation,
            verification.exact_variation,
            verification.max_coriolis,
            verification.max_off_diagonal,
            verification.max_gravity,
            verification.problems.len()
        ));
    }

    let original = analysis::exact_bounds(&work)?;
    let before = &original.gim_mean;
    let mut report = SimplifyReport {
        target: request.target,
        joints: scope.joints.clone(),
        elements: if scope.elements { scope.pairs.iter().copied().filter(|(r, c)| r >= c).collect() } else { vec![] },
        lump: request.lump.clone(),
        feasible: false,
        mode: None,
        reason: None,
        alternatives: vec![],
        robot: None,
        target_robot: None,
        gim: None,
        factors: None,
        verification: None,
        changes: vec![],
        added_mass: 0.0,
        motor_inertia: vec![],
        parallel_axes: parallel_axes.clone(),
        forced_degenerate: forced_degenerate.clone(),
        solver_log,
    };
    match found {
        Some((mode, Design { robot: new_work, exact, verification, pi })) => {
            let full_pi0 = robot_parameters(robot);
            let mut full_pi = full_pi0.clone();
            for j in 0..pi.len() {
                full_pi[j] += pi[j] - pi0[j];
            }
            let full = renamed(robot_with_parameters(robot, &full_pi)?, request.target)?;
            let gim = chop(exact.gim_mean);
            report.changes = link_changes(robot, &full, &full_pi0, &full_pi, mode);
            report.added_mass = full.total_mass() - robot.total_mass();
            report.motor_inertia = (0..n).map(|i| [before[(i, i)], gim[(i, i)]]).collect();
            report.factors = Udu::factor(&gim).ok();
            report.gim = Some(gim);
            report.feasible = true;
            report.mode = Some(mode);
            report.verification = Some(verification);
            report.target_robot = Some(if request.lump.is_some() { new_work } else { full.clone() });
            report.robot = Some(full);
            report.forced_degenerate = vec![];
        }
        None => {
            let unbalanceable = unbalanceable_prismatic(&work, &scope.joints, request)?;
            let blocked = Blocked { degenerate: &forced_degenerate, blocking: &blocking, holding: &holding };
            report.reason = Some(reason_text(&work, request, &parallel_axes, &blocked, &unbalanceable));
            if let Some(design) = free_alternative {
                let mut alt = free_mode_alternative(&work, design, &pi0);
                alt.options = Some(options_of(&SimplifyRequest { allow_free: true, ..request.clone() }, robot.dof()));
                report.alternatives.push(alt);
            }
            if request.target.gim == GimTarget::Decoupled && !scope.elements {
                report.alternatives.extend(decoupled_alternatives(robot, request, &parallel_axes)?);
            }
            // with parallel axes no realizable design lowers the off-diagonal mean, and the
            // degenerate links follow from them: the coordinate change is the alternative
            let hopeless = request.target.gim == GimTarget::Decoupled && !parallel_axes.is_empty();
            if !hopeless {
                report.alternatives.extend(lumped_alternative(robot, request, &forced_degenerate)?);
            }
            if let Some(pi) = nearest.filter(|_| !hopeless) {
                report.alternatives.extend(nearest_alternative(&work, &original, request, &scope, &pi)?);
            }
            let varying: Vec<String> = report
                .alternatives
                .iter()
                .flat_map(|a| a.varying_elements.iter().map(|&((r, c), _)| format!("i{}{}", r + 1, c + 1)))
                .collect();
            if let (Some(reason), false) = (report.reason.as_mut(), varying.is_empty()) {
                *reason += &format!(
                    "; the elements that stay varying at the nearest realizable design: {}",
                    varying.join(", ")
                );
            }
        }
    }
    Ok(report)
}

/// The targeted joints: all, or the given ones (checked, sorted, deduplicated).
fn targeted_joints(work: &Robot, joints: Option<&[usize]>) -> Result<Vec<usize>> {
    let n = work.dof();
    let Some(list) = joints else {
        return Ok((0..n).collect());
    };
    if list.is_empty() {
        return Err(Error::Unsupported("simplify: the joint list of a partial target is empty".into()));
    }
    if let Some(&k) = list.iter().find(|&&k| k >= n) {
        return Err(Error::Unsupported(format!(
            "simplify: the partial target names joint {}, but the arm the target is posed on has {n} joints",
            k + 1
        )));
    }
    let mut out = list.to_vec();
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// A design that passed its verification, with what was computed on the way.
struct Design {
    robot: Robot,
    exact: analysis::ExactBounds,
    verification: Verification,
    pi: DVector<f64>,
}

/// What a (partial) target covers: the joints whose gravity and Coriolis terms are checked
/// and the GIM elements, as ordered pairs (both orders of every element).
#[derive(Clone, Debug)]
struct Scope {
    joints: Vec<usize>,
    pairs: Vec<(usize, usize)>,
    /// An element target (not a block): Coriolis terms are not implied, not checked.
    elements: bool,
}

impl Scope {
    fn new(work: &Robot, joints: &[usize], elements: Option<&[(usize, usize)]>, joints_given: bool) -> Result<Scope> {
        let n = work.dof();
        let Some(list) = elements else {
            let pairs = joints.iter().flat_map(|&i| joints.iter().map(move |&j| (i, j))).collect();
            return Ok(Scope { joints: joints.to_vec(), pairs, elements: false });
        };
        if joints_given {
            return Err(Error::Unsupported(
                "simplify: give either chosen joints or chosen elements as the partial target, not both".into(),
            ));
        }
        if list.is_empty() {
            return Err(Error::Unsupported("simplify: the element list of a partial target is empty".into()));
        }
        if let Some(&(r, c)) = list.iter().find(|&&(r, c)| r >= n || c >= n) {
            return Err(Error::Unsupported(format!(
                "simplify: the partial target names element i{}{}, but the arm the target is posed on has {n} joints",
                r + 1,
                c + 1
            )));
        }
        let mut pairs: Vec<(usize, usize)> = list.iter().flat_map(|&(r, c)| [(r, c), (c, r)]).collect();
        pairs.sort_unstable();
        pairs.dedup();
        Ok(Scope { joints: (0..n).collect(), pairs, elements: true })
    }

    /// The scale variations are relative to: the largest entry of the mean GIM over the
    /// targeted block, or over the whole GIM for an element target (whose elements may all be
    /// zero); 1 for a massless arm.
    fn scale(&self, mean: &DMatrix<f64>) -> f64 {
        let s = if self.elements {
            mean.amax()
        } else {
            self.pairs.iter().map(|&(i, j)| mean[(i, j)].abs()).fold(0.0, f64::max)
        };
        if s > 0.0 {
            s
        } else {
            1.0
        }
    }
}

/// The link options of one rule (mass, first moment and inertia holds, bounds, weight).
fn apply_rule(link: &mut super::LinkOptions, rule: &LinkRule) {
    if !rule.mass {
        link.fixed[0] = true;
    }
    if !rule.mass && !rule.com {
        link.fixed[1..4].iter_mut().for_each(|f| *f = true);
    }
    if !rule.mass && !rule.com && !rule.inertia {
        link.fixed[4..10].iter_mut().for_each(|f| *f = true);
    }
    // the remaining holds are rows of the affine set (rule_rows)
    link.com_box = rule.com_box;
    link.com_ellipsoid = rule.com_ellipsoid;
    link.max_added_mass = rule.max_added_mass;
    if let Some(w) = rule.weight {
        link.weight = w;
    }
}

/// Affine rows `A π = b` of the holds that are not plain fixed parameters: mass centre held
/// while the mass changes (`h − m c₀ = 0`), and then the inertia about it
/// (`I_O − m S(c₀) = I_C₀`).
fn rule_rows(work: &Robot, rules: &[LinkRule]) -> Result<(DMatrix<f64>, DVector<f64>)> {
    let cols = 10 * work.dof();
    let mut rows: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
    let mut seen = vec![false; work.dof()];
    for rule in rules.iter().rev() {
        let k = rule.link;
        if std::mem::replace(&mut seen[k], true) {
            continue;
        }
        let name = &work.links()[k].name;
        if let Some(w) = rule.weight {
            if !(w > 0.0 && w.is_finite()) {
                return Err(Error::Unsupported(format!(
                    "simplify: link {} ('{name}') weight {w}: a weight must be positive and finite",
                    k + 1
                )));
            }
        }
        if !rule.inertia && rule.com {
            return Err(Error::Unsupported(format!(
                "simplify: link {} ('{name}'): keeping the inertia while the mass centre moves is not a linear \
                 condition; hold the mass centre too, or let the inertia change",
                k + 1
            )));
        }
        if !rule.mass {
            continue; // plain fixed parameters (apply_rule)
        }
        let l = &work.links()[k].inertial;
        let c = [l.com.x, l.com.y, l.com.z];
        if !rule.com {
            for (a, &ca) in c.iter().enumerate() {
                rows.push((vec![(10 * k + 1 + a, 1.0), (10 * k, -ca)], 0.0));
            }
        }
        if !rule.inertia {
            let s = [
                c[1] * c[1] + c[2] * c[2],
                c[0] * c[0] + c[2] * c[2],
                c[0] * c[0] + c[1] * c[1],
                -c[0] * c[1],
                -c[0] * c[2],
                -c[1] * c[2],
            ];
            let ic = &l.inertia;
            let ic = [ic.xx, ic.yy, ic.zz, ic.xy, ic.xz, ic.yz];
            for p in 0..6 {
                rows.push((vec![(10 * k + 4 + p, 1.0), (10 * k, -s[p])], ic[p]));
            }
        }
    }
    let mut a = DMatrix::zeros(rows.len(), cols);
    let mut b = DVector::zeros(rows.len());
    for (i, (entries, rhs)) in rows.iter().enumerate() {
        for &(j, v) in entries {
            a[(i, j)] += v;
        }
        b[i] = *rhs;
    }
    Ok((a, b))
}

/// Rows of several matrices with the same number of columns, stacked.
fn stack(parts: &[&DMatrix<f64>]) -> DMatrix<f64> {
    let cols = parts.first().map(|p| p.ncols()).unwrap_or(0);
    let rows: usize = parts.iter().map(|p| p.nrows()).sum();
    let mut out = DMatrix::zeros(rows, cols);
    let mut r = 0;
    for p in parts {
        out.view_mut((r, 0), (p.nrows(), cols)).copy_from(*p);
        r += p.nrows();
    }
    out
}

/// The target as homogeneous rows `A π = 0` (exact Fourier coefficients), compressed to an
/// orthonormal basis of their row space (module documentation, step 1).
fn target_rows(work: &Robot, target: SimplifyTarget, scope: &Scope) -> Result<DMatrix<f64>> {
    let n = work.dof();
    let joints = &scope.joints;
    let all = joints.len() == n;
    let mut parts = Vec::new();
    let decoupled = target.gim == GimTarget::Decoupled;
    let gim_target = match (target.gim, all) {
        (GimTarget::Any, _) => None,
        _ if scope.elements => Some(Target::Elements {
            elements: scope.pairs.iter().copied().filter(|(r, c)| r >= c).collect(),
            zero: decoupled,
        }),
        (GimTarget::Constant, true) => Some(Target::Constant),
        (GimTarget::Decoupled, true) => Some(Target::Decoupled),
        (_, false) => Some(Target::Block { joints: joints.to_vec(), decoupled }),
    };
    if let Some(t) = gim_target {
        parts.push(analysis::invariance_system(work, &t)?.a);
    }
    if target.balanced {
        parts.push(analysis::balance_system(work, joints)?.b);
    }
    // each system scaled by its largest entry (their units differ); rows are not normalized
    // one by one: a row of rounding noise would become a full equation
    for part in &mut parts {
        let m = part.amax();
        if m > 0.0 {
            part.scale_mut(1.0 / m);
        }
    }
    let refs: Vec<&DMatrix<f64>> = parts.iter().collect();
    let mut a = if refs.is_empty() { DMatrix::zeros(0, 10 * n) } else { stack(&refs) };
    Ok(compress_rows(&mut a))
}

/// A basis (orthonormal after the column scaling) of the row space of the
/// homogeneous rows `a`: columns scaled to unit norm, SVD, rank by [`RANK_TOLERANCE`].
fn compress_rows(a: &mut DMatrix<f64>) -> DMatrix<f64> {
    let cols = a.ncols();
    let norms: Vec<f64> = (0..cols).map(|j| a.column(j).norm()).collect();
    for (j, &nj) in norms.iter().enumerate() {
        if nj > 0.0 {
            a.column_mut(j).scale_mut(1.0 / nj);
        }
    }
    if a.nrows() == 0 {
        return DMatrix::zeros(0, cols);
    }
    // crate::linalg, not nalgebra's svd, which fails on some such sparse inputs (see there)
    let svd = crate::linalg::svd(a);
    let v_t = svd.v_t;
    let smax = svd.singular_values.first().copied().unwrap_or(0.0);
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| smax > 0.0 && svd.singular_values[i] > RANK_TOLERANCE * smax)
        .collect();
    let mut out = DMatrix::zeros(keep.len(), cols);
    for (r, &i) in keep.iter().enumerate() {
        for j in 0..cols {
            // Ã = A diag(1/norms) = U Σ Vᵀ, so A x = 0 ⇔ Ã (diag(norms) x) = 0 ⇔ Vᵀ_r diag(norms) x = 0
            out[(r, j)] = v_t[(i, j)] * norms[j];
        }
    }
    out
}

/// The constant GIM with its rounding noise removed: an entry at most
/// [`crate::analysis::DEFAULT_TOLERANCE`] times `sqrt(M_ii M_jj)` (the bound of an
/// off-diagonal entry of a positive definite matrix) is set to 0, the rule by which
/// [`crate::analysis::analyze`] calls a coefficient zero.
fn chop(mut m: DMatrix<f64>) -> DMatrix<f64> {
    let d: Vec<f64> = (0..m.nrows()).map(|i| m[(i, i)].abs()).collect();
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            if m[(i, j)].abs() <= analysis::DEFAULT_TOLERANCE * (d[i] * d[j]).sqrt() {
                m[(i, j)] = 0.0;
            }
        }
    }
    m
}

/// Targeted prismatic joints whose axis is not perpendicular to gravity at some sampled
/// configuration: their gravity force is the weight of the links beyond along the axis.
fn unbalanceable_prismatic(work: &Robot, joints: &[usize], request: &SimplifyRequest) -> Result<Vec<usize>> {
    if !request.target.balanced {
        return Ok(Vec::new());
    }
    let g = work.gravity().clone();
    let gn = g.norm();
    if gn == 0.0 {
        return Ok(Vec::new());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(request.seed ^ 0x9f15);
    let mut ws = Workspace::new(work);
    let mut out = Vec::new();
    for _ in 0..5 {
        let q = random_q(work, &mut rng);
        let frames = dynamics::forward_kinematics(work, &mut ws, &q)?;
        for &i in joints {
            if work.joints()[i].kind == JointKind::Prismatic
                && frames[i].rotation.col(2).dot(&g).abs() > 1e-9 * gn
                && !out.contains(&i)
            {
                out.push(i);
            }
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// `link 3` or `links 3..6` (1-based, inclusive).
fn span(what: &str, first: usize, last: usize) -> String {
    if first == last {
        format!("{what} {first}")
    } else {
        format!("{what}s {first}..{last}")
    }
}

/// What the solver found in the way: links forced degenerate, links that block the target,
/// and the constraints holding the latter.
struct Blocked<'a> {
    degenerate: &'a [usize],
    blocking: &'a [usize],
    holding: &'a [super::Constraint],
}

/// The reason text of an infeasible target.
fn reason_text(
    robot: &Robot,
    request: &SimplifyRequest,
    parallel: &[(usize, usize)],
    blocked: &Blocked,
    unbalanceable: &[usize],
) -> String {
    let target = request.target;
    let (degenerate, blocking) = (blocked.degenerate, blocked.blocking);
    let mut lines = Vec::new();
    if target.gim == GimTarget::Decoupled {
        for &(i, j) in parallel {
            lines.push(format!(
                "joints {} and {} have parallel axes at every configuration, so element ({}, {}) can never be \
                 identically zero: its mean over the configurations is the composite inertia of {} about axis {}, \
                 positive for any non-degenerate arm",
                i + 1,
                j + 1,
                j + 1,
                i + 1,
                span("link", j + 1, robot.dof()),
                j + 1
            ));
        }
    }
    for &i in unbalanceable {
        lines.push(format!(
            "joint {} is prismatic and its axis is not always perpendicular to gravity: its gravity force is the \
             weight of {} along the axis, zero only if they are massless",
            i + 1,
            span("link", i + 1, robot.dof())
        ));
    }
    let names = |ks: &[usize]| {
        ks.iter().map(|&k| format!("link {} ('{}')", k + 1, robot.links()[k].name)).collect::<Vec<_>>().join(", ")
    };
    if !degenerate.is_empty() {
        lines.push(format!(
            "a {target} design would force {} to be degenerate (mass on a line or a plane, or no mass)",
            names(degenerate)
        ));
    } else if !blocking.is_empty() && lines.is_empty() {
        lines.push(format!(
            "the {target} target could not be met with {} physically realizable within the allowed changes and \
             bounds",
            names(blocking)
        ));
    }
    if lines.is_empty() {
        lines.push(format!(
            "no physically realizable mass distribution meeting the {target} target was found within the allowed \
             changes and bounds"
        ));
    }
    let mut reason = lines.join("; ");
    // which bound holds the blocking links, when one of the user's (or the default reach) does
    if degenerate.is_empty() && !blocking.is_empty() {
        let held = |c: super::Constraint| blocked.holding.contains(&c);
        let mut hints = Vec::new();
        if held(super::Constraint::AddedReach) {
            hints.push(format!(
                "the counter-masses' reach (reach factor {}) holds them: a larger --reach-factor may do",
                request.reach_factor
            ));
        }
        if held(super::Constraint::MaxAddedMass) {
            hints.push("the largest added mass holds them".to_string());
        }
        if !hints.is_empty() {
            reason += &format!(" ({})", hints.join("; "));
        }
    }
    reason
}

/// For an infeasible target whose degenerate links are the distal ones from link k+1 on:
/// the same target with those links lumped at the zero configuration.
fn lumped_alternative(robot: &Robot, request: &SimplifyRequest, degenerate: &[usize]) -> Result<Option<Alternative>> {
    let n = robot.dof();
    let Some(&first) = degenerate.iter().min() else {
        return Ok(None);
    };
    if request.lump.is_some() || first == 0 || request.target.gim == GimTarget::Any {
        return Ok(None);
    }
    let joints = match &request.joints {
        Some(j) => {
            let kept: Vec<usize> = j.iter().copied().filter(|&k| k < first).collect();
            if kept.is_empty() {
                return Ok(None);
            }
            Some(kept)
        }
        None => None,
    };
    let lump = Lump { keep: first, at: vec![0.0; n - first] };
    // rules on the lumped links no longer apply (the payload is not redesigned)
    let links = request.links.iter().filter(|r| r.link < first).cloned().collect();
    let sub = SimplifyRequest { lump: Some(lump), joints: joints.clone(), links, ..request.clone() };
    let report = simplify(robot, &sub)?;
    let what = if first + 1 == n {
        format!("link {n} lumped as a rigid payload on link {first} (joint {n} locked at 0)")
    } else {
        let r = format!("{}-{n}", first + 1);
        format!("links {r} lumped as one rigid payload on link {first} (joints {r} locked at 0)")
    };
    let options = options_of(&sub, n);
    Ok(Some(if report.feasible {
        Alternative {
            summary: format!(
                "with {what}, the {} target on {} is feasible ({}), verified",
                request.target,
                span("joint", 1, first),
                report.mode.map(|m| m.to_string()).unwrap_or_default()
            ),
            options: Some(options),
            meaning: vec![],
            coordinates: vec![],
            gim: report.gim.clone(),
            factors: None,
            max_off_diagonal: None,
            max_variation: report.verification.as_ref().map(|v| v.max_variation),
            varying_elements: vec![],
            verified: true,
        }
    } else {
        Alternative::note(
            format!(
                "with {what}, the {} target is not feasible either: {}",
                request.target,
                report.reason.unwrap_or_default()
            ),
            Some(options),
        )
    }))
}

/// The `denoc simplify` options of a request's target, partial target and mode (not its link
/// rules, bounds or sampling), for people: `--target constant --lump 4-6 --free`.
fn options_of(request: &SimplifyRequest, dof: usize) -> String {
    let list = |ks: &mut dyn Iterator<Item = String>| ks.collect::<Vec<_>>().join(",");
    let mut o = format!("--target {}", request.target);
    if let Some(j) = &request.joints {
        o += &format!(" --joints {}", list(&mut j.iter().map(|k| (k + 1).to_string())));
    }
    if let Some(e) = &request.elements {
        o += &format!(" --elements {}", list(&mut e.iter().map(|(r, c)| format!("{}:{}", r + 1, c + 1))));
    }
    if let Some(l) = &request.lump {
        if l.keep + 1 == dof {
            o += &format!(" --lump {dof}");
        } else {
            o += &format!(" --lump {}-{dof}", l.keep + 1);
        }
        if l.at.iter().any(|&x| x != 0.0) {
            o += &format!(" --lump-at {}", list(&mut l.at.iter().map(|x| x.to_string())));
        }
    }
    if request.allow_free {
        o += " --free";
    }
    o
}

/// The design of the free mode when only counter-masses were allowed: what moving material
/// would achieve.
fn free_mode_alternative(work: &Robot, design: Design, pi0: &DVector<f64>) -> Alternative {
    let Design { robot: new_work, exact, verification, pi } = design;
    let moved: Vec<String> = (0..work.dof())
        .filter(|&k| (0..10).any(|p| pi[10 * k + p] != pi0[10 * k + p]))
        .map(|k| format!("{}", k + 1))
        .collect();
    let added = new_work.total_mass() - work.total_mass();
    let gim = chop(exact.gim_mean);
    Alternative {
        summary: format!(
            "letting mass centres and inertias move (links {}; {} kg of material {} in all) meets the target, verified",
            moved.join(", "),
            format_args!("{:.4}", added.abs()),
            if added >= 0.0 { "added" } else { "removed" }
        ),
        gim: Some(gim),
        max_variation: Some(verification.max_variation),
        verified: verification.passed,
        ..Alternative::note(String::new(), None)
    }
}

/// The nearest realizable design of the last solver run (targets not met): how much of the
/// variation it removes.
fn nearest_alternative(
    work: &Robot,
    work_exact: &analysis::ExactBounds,
    request: &SimplifyRequest,
    scope: &Scope,
    pi: &DVector<f64>,
) -> Result<Option<Alternative>> {
    if request.target.gim == GimTarget::Any {
        return Ok(None);
    }
    let Ok(near) = robot_with_parameters(work, pi) else {
        return Ok(None);
    };
    let samples = request.samples.min(200);
    let exact = analysis::exact_bounds(&near)?;
    let before = verify_with(work, work_exact, request.target, scope, samples, request.seed)?;
    let after = verify_with(&near, &exact, request.target, scope, samples, request.seed)?;
    if after.max_variation.is_nan() || after.max_variation >= before.max_variation {
        return Ok(None);
    }
    let decoupled = request.target.gim == GimTarget::Decoupled;
    let off_diagonal = if decoupled {
        format!(
            " and a largest off-diagonal entry of {:.3e} of the smallest diagonal one (original {:.3e})",
            after.max_off_diagonal, before.max_off_diagonal
        )
    } else {
        String::new()
    };
    let after_variation = after.max_variation;
    // which elements still vary there (exact coefficients of the nearest design itself)
    let scale = scope.scale(&exact.gim_mean);
    let mut varying: Vec<((usize, usize), f64)> = scope
        .pairs
        .iter()
        .filter(|(r, c)| r >= c)
        .map(|&(r, c)| ((r, c), exact.gim_variation[(r, c)] / scale))
        .filter(|&(_, v)| v > MAX_VARIATION)
        .collect();
    varying.sort_by(|a, b| b.1.total_cmp(&a.1));
    let listed: Vec<String> =
        varying.iter().take(6).map(|&((r, c), v)| format!("i{}{} ({v:.1e})", r + 1, c + 1)).collect();
    let still = if listed.is_empty() {
        String::new()
    } else {
        format!(
            "; still varying there: {}{}",
            listed.join(", "),
            if varying.len() > listed.len() {
                format!(" and {} more", varying.len() - listed.len())
            } else {
                String::new()
            }
        )
    };
    Ok(Some(Alternative {
        summary: format!(
            "the nearest physically realizable design (targets not met) leaves a GIM variation of \
             {after_variation:.3e} (relative) against {:.3e} for the original{off_diagonal}, over {samples} random \
             configurations{still}",
            before.max_variation
        ),
        options: None,
        meaning: vec![],
        coordinates: vec![],
        gim: None,
        factors: None,
        max_off_diagonal: decoupled.then_some(after.max_off_diagonal),
        max_variation: Some(after_variation),
        varying_elements: varying,
        verified: true,
    }))
}

/// For an infeasible `decoupled` target: the constant design and the coordinates that
/// diagonalize its GIM.
fn decoupled_alternatives(
    robot: &Robot,
    request: &SimplifyRequest,
    parallel: &[(usize, usize)],
) -> Result<Vec<Alternative>> {
    // the constant design may move material: the alternative says so and how to ask for it
    let constant = SimplifyRequest {
        target: SimplifyTarget { gim: GimTarget::Constant, ..request.target },
        allow_free: true,
        ..request.clone()
    };
    let report = simplify(robot, &constant)?;
    let (Some(new), Some(gim)) = (report.target_robot.as_ref(), report.gim.as_ref()) else {
        return Ok(vec![Alternative::note(
            "no constant GIM is achievable either, so no constant change of coordinates diagonalizes it".into(),
            None,
        )]);
    };
    // the coordinate change acts on the targeted block
    let joints = &report.joints;
    let block = DMatrix::from_fn(joints.len(), joints.len(), |i, j| gim[(joints[i], joints[j])]);
    let factors = Udu::factor(&block)?;
    let scale = factors.u.norm().max(1.0);
    let mut coordinates = Vec::new();
    let mut meaning = Vec::new();
    for (bj, &j) in joints.iter().enumerate() {
        let coupled: Vec<usize> = (0..bj).filter(|&bi| factors.u[(bi, bj)].abs() > 1e-9 * scale).collect();
        if coupled.is_empty() {
            continue;
        }
        let mut terms: Vec<String> = coupled.iter().map(|&bi| term(factors.u[(bi, bj)], joints[bi])).collect();
        terms.push(format!("θ{}", j + 1));
        coordinates.push(format!("φ{} = {}", j + 1, terms.join(" + ").replace("+ -", "- ")));
        let first = joints[coupled[0]];
        let unit = coupled.iter().all(|&bi| (factors.u[(bi, bj)] - 1.0).abs() < 1e-6);
        let chain = (first..j).all(|i| coupled.iter().any(|&bi| joints[bi] == i) && parallel.contains(&(i, j)));
        if unit && chain {
            let angles: Vec<String> = (first..=j).map(|i| format!("θ{}", i + 1)).collect();
            meaning.push(format!(
                "drive joint {} by the absolute angle {} of link {} about the parallel axes {}..{}: its motor on {} \
                 with a belt or parallelogram to joint {}",
                j + 1,
                angles.join("+"),
                j + 1,
                first + 1,
                j + 1,
                if first == 0 { "the base".to_string() } else { format!("link {}", first) },
                j + 1
            ));
        } else {
            meaning.push(format!(
                "drive joint {} through a constant transmission so that its motor sets {}",
                j + 1,
                coordinates.last().map(String::as_str).unwrap_or("")
            ));
        }
    }
    let max_off_diagonal = diagonal_in_coordinates(new, joints, &factors, request.samples, request.seed)?;
    Ok(vec![Alternative {
        summary: format!(
            "make the GIM constant ({}), then use the coordinates φ = Uᵀ θ of its U D Uᵀ factors: the inertia is D, \
             diagonal",
            report.mode.map(|m| m.to_string()).unwrap_or_default()
        ),
        options: (report.mode == Some(DesignMode::Free) && !request.allow_free).then(|| "--free".to_string()),
        meaning,
        coordinates,
        gim: Some(block),
        factors: Some(factors),
        max_off_diagonal: Some(max_off_diagonal),
        max_variation: report.verification.as_ref().map(|v| v.max_variation),
        varying_elements: vec![],
        verified: max_off_diagonal <= MAX_VARIATION,
    }])
}

/// Largest off-diagonal entry of `U⁻¹ M_JJ(q) U⁻ᵀ` (J the targeted joints) over random
/// configurations relative to the smallest entry of D.
fn diagonal_in_coordinates(robot: &Robot, joints: &[usize], f: &Udu, samples: usize, seed: u64) -> Result<f64> {
    let b = joints.len();
    // U is unit triangular, hence always invertible
    let uinv =
        f.u.clone().try_inverse().ok_or_else(|| Error::Unsupported("simplify: U factor not invertible".into()))?;
    let dmin = f.d.min();
    let mut ws = Workspace::new(robot);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xd1a6);
    let mut worst = 0.0f64;
    for _ in 0..samples {
        let q = random_q(robot, &mut rng);
        let m = dynamics::gim(robot, &mut ws, &q)?.to_dmatrix();
        let block = DMatrix::from_fn(b, b, |i, j| m[(joints[i], joints[j])]);
        let t = &uinv * block * uinv.transpose();
        for i in 0..b {
            for j in 0..b {
                if i != j {
                    worst = worst.max(t[(i, j)].abs() / dmin);
                }
            }
        }
    }
    Ok(worst)
}

/// The redesigned arm under its own name (`NAME-constant`, `NAME-decoupled+balanced`), so
/// reports and files written from it do not pass for the original.
fn renamed(robot: Robot, target: SimplifyTarget) -> Result<Robot> {
    let mut spec = robot.to_spec();
    spec.name = format!("{}-{}", spec.name, target.to_string().replace('+', "-"));
    Robot::new(spec)
}

/// The built-in verification of a design for the whole arm (module documentation, step 4).
///
/// # Errors
/// Kernel errors (none on a valid model); [`Error::Unsupported`] for an arm too large for
/// the exact coefficient grids.
///
/// ```
/// use denoc::design::{verify, SimplifyTarget};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let v = verify(&robot, SimplifyTarget::CONSTANT, 100, 1).unwrap();
/// assert!(!v.passed && v.max_variation > 0.1); // the original arm's GIM varies
/// assert!(v.exact_variation >= v.max_variation); // the exact bound covers every sample
/// ```
pub fn verify(robot: &Robot, target: SimplifyTarget, samples: usize, seed: u64) -> Result<Verification> {
    let joints: Vec<usize> = (0..robot.dof()).collect();
    let exact = analysis::exact_bounds(robot)?;
    verify_with(robot, &exact, target, &Scope::new(robot, &joints, None, false)?, samples, seed)
}

/// [`verify`] for what a partial target covers, with the arm's exact bounds computed by the
/// caller (who needs them too).
fn verify_with(
    robot: &Robot,
    exact: &analysis::ExactBounds,
    target: SimplifyTarget,
    scope: &Scope,
    samples: usize,
    seed: u64,
) -> Result<Verification> {
    let n = robot.dof();
    let mean = &exact.gim_mean;
    let (joints, pairs) = (&scope.joints, &scope.pairs);
    let scale = scope.scale(mean);
    let gim_target = target.gim != GimTarget::Any;
    let weight_scale = robot.gravity().norm() * robot.total_mass() * arm_length_scale(robot);
    let relative_gravity = |g: f64| if weight_scale > 0.0 { g / weight_scale } else { g };
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let mut ws = Workspace::new(robot);
    let (mut max_variation, mut max_coriolis, mut max_gravity) = (0.0f64, 0.0f64, 0.0f64);
    for s in 0..samples {
        let q = random_q(robot, &mut rng);
        if gim_target {
            let m = dynamics::gim(robot, &mut ws, &q)?.to_dmatrix();
            for &(i, j) in pairs {
                max_variation = max_variation.max((m[(i, j)] - mean[(i, j)]).abs() / scale);
            }
            if s % 5 == 0 && !scope.elements {
                let mut qd = vec![0.0f64; n];
                for &j in joints {
                    qd[j] = rng.gen_range(-1.0..1.0);
                }
                let qd_max = qd.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                let c = dynamics::coriolis(robot, &mut ws, &q, &qd)?.to_dmatrix();
                if qd_max > 0.0 {
                    for &(i, j) in pairs {
                        max_coriolis = max_coriolis.max(c[(i, j)].abs() / (scale * qd_max));
                    }
                }
            }
        }
        if target.balanced {
            let g = dynamics::gravity(robot, &mut ws, &q)?;
            for &j in joints {
                max_gravity = max_gravity.max(relative_gravity(g[j].abs()));
            }
        }
    }
    let exact_variation = if gim_target {
        pairs.iter().map(|&(i, j)| exact.gim_variation[(i, j)] / scale).fold(0.0, f64::max)
    } else {
        0.0
    };
    let dmin = joints.iter().map(|&i| mean[(i, i)]).fold(f64::INFINITY, f64::min);
    let max_off_diagonal =
        pairs.iter().filter(|(i, j)| i != j).map(|&(i, j)| mean[(i, j)].abs() / dmin).fold(0.0, f64::max);
    let exact_gravity = if target.balanced {
        joints.iter().map(|&j| relative_gravity(exact.gravity[j])).fold(0.0, f64::max)
    } else {
        0.0
    };
    let spec = robot.to_spec();
    let problems: Vec<String> = Robot::check(&spec)
        .iter()
        .map(|p| {
            let level = if p.severity == Severity::Error { "error" } else { "warning" };
            format!("{level}: {} {}: {}", p.name, p.field, p.message)
        })
        .collect();
    let passed = max_variation <= MAX_VARIATION
        && exact_variation <= MAX_VARIATION
        && max_coriolis <= MAX_CORIOLIS
        && max_gravity <= MAX_GRAVITY
        && exact_gravity <= MAX_GRAVITY
        && problems.is_empty()
        && (target.gim != GimTarget::Decoupled || max_off_diagonal <= MAX_VARIATION);
    Ok(Verification {
        samples,
        max_variation,
        exact_variation,
        max_coriolis,
        max_off_diagonal,
        max_gravity,
        exact_gravity,
        problems,
        passed,
    })
}

fn term(c: f64, i: usize) -> String {
    if (c - 1.0).abs() < 1e-9 {
        format!("θ{}", i + 1)
    } else {
        format!("{c:.6}·θ{}", i + 1)
    }
}

/// Random joint values: revolute over a full turn, prismatic within limits (or ±1 m).
fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI),
            JointKind::Prismatic => match j.limits {
                Some(l) if l.lower.is_finite() && l.upper.is_finite() && l.upper > l.lower => {
                    rng.gen_range(l.lower..l.upper)
                }
                _ => rng.gen_range(-1.0..1.0),
            },
        })
        .collect()
}

/// The arm's length scale: distances between consecutive joint origins plus twice the last
/// link's mass-centre distance from its joint (roughly the reach), or 1 m for a point arm.
fn arm_length_scale(robot: &Robot) -> f64 {
    let joints: f64 = robot.joints().iter().skip(1).map(|j| j.placement.translation.norm()).sum();
    let tip = robot.links().last().map(|l| 2.0 * l.inertial.com.norm()).unwrap_or(0.0);
    let l = joints + tip;
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

/// Pairs of revolute joints whose axes are parallel at several random configurations.
fn parallel_axis_pairs(robot: &Robot, seed: u64) -> Result<Vec<(usize, usize)>> {
    let n = robot.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9a11);
    let mut ws = Workspace::new(robot);
    let revolute: Vec<bool> = robot.joints().iter().map(|j| j.kind == JointKind::Revolute).collect();
    let mut parallel = vec![vec![true; n]; n];
    for _ in 0..5 {
        let q = random_q(robot, &mut rng);
        let frames = dynamics::forward_kinematics(robot, &mut ws, &q)?;
        let axes: Vec<Vec3> = frames.iter().map(|f| f.rotation.col(2)).collect();
        for i in 0..n {
            for j in (i + 1)..n {
                if axes[i].cross(&axes[j]).norm() > PARALLEL_TOLERANCE {
                    parallel[i][j] = false;
                }
            }
        }
    }
    Ok((0..n)
        .flat_map(|i| ((i + 1)..n).map(move |j| (i, j)))
        .filter(|&(i, j)| revolute[i] && revolute[j] && parallel[i][j])
        .collect())
}

/// The change table.
fn link_changes(
    before: &Robot,
    after: &Robot,
    pi0: &DVector<f64>,
    pi: &DVector<f64>,
    mode: DesignMode,
) -> Vec<LinkChange> {
    (0..before.dof())
        .map(|k| {
            let (b, a) = (&before.links()[k].inertial, &after.links()[k].inertial);
            let counter_masses = if mode == DesignMode::GainOnly {
                let block = |v: &DVector<f64>| -> [f64; 10] { std::array::from_fn(|i| v[10 * k + i]) };
                let delta = PseudoInertia::from_matrix(
                    &(PseudoInertia::from_parameters(&block(pi)).matrix()
                        - PseudoInertia::from_parameters(&block(pi0)).matrix()),
                );
                realize(&delta).ok().filter(|c| c.mass > 1e-9 * b.mass)
            } else {
                None
            };
            LinkChange {
                link: k,
                name: before.links()[k].name.clone(),
                mass: [b.mass, a.mass],
                com: [b.com.clone(), a.com.clone()],
                inertia: [b.inertia.clone(), a.inertia.clone()],
                counter_masses,
            }
        })
        .collect()
}
