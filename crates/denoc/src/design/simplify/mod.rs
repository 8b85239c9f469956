//! `denoc simplify`: redesign an arm's mass distribution so that its GIM is constant
//! (configuration-invariant), constant and diagonal (decoupled), and/or its gravity vector
//! identically zero (balanced) — for the whole arm, for chosen joints, or for the proximal
//! joints with the distal links locked as one rigid payload — with the result verified and,
//! when the target is impossible, the reason and what is achievable instead.
//!
//! # Method
//!
//! 1. **Targets as linear equations.** Every GIM element and every gravity torque is linear
//!    in the standard parameters π (10 per link, [`crate::model::LinkParameters`]), and so are their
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
//!    with [`SimplifyRequest::allow_free`], otherwise offered as an alternative.
//!    Every link is kept non-degenerate with the solver's default margin.
//!    [`Redesign::mode`] says which succeeded.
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
//!    distal ones from link k on, the same target with links k..n lumped; and
//!    the nearest realizable design with its residual variation.
//!
//! # Result and files
//!
//! [`simplify`] returns a [`SimplifyReport`] whose [`Outcome`] is either `Feasible` (a
//! verified [`Redesign`]) or `Infeasible` ([`Reason`]s and [`Alternative`]s, each with its
//! sentence by `Display`); [`SimplifyReport::to_json`] is the JSON of `denoc simplify --json`.
//! The files follow the steps: `request` (what is asked, checked), `rows` (targets and rules
//! as equations), `verify` (step 4), `reasons` and `alternatives` (step 5), `outcome`.

mod alternatives;
pub mod options;
mod outcome;
mod reasons;
mod request;
mod rows;
mod verify;

pub use alternatives::{Alternative, LumpedResult};
pub use outcome::{DesignMode, LinkChange, Outcome, Redesign, SimplifyReport, Udu};
pub use reasons::{NamedLink, Reason};
pub use request::{AlternativeRequest, GimTarget, LinkRule, Lump, SimplifyRequest, SimplifyTarget, MAX_SAMPLES};
pub use verify::{verify, Verification};

use super::{robot_parameters, robot_with_parameters, solve, Constraint, DesignProblem, Status};
use crate::analysis;
use crate::{Result, Robot};
use nalgebra::DVector;
use request::Scope;

/// Largest accepted GIM variation of a design, relative to the mean GIM's largest entry.
pub const MAX_VARIATION: f64 = 1e-9;
/// Largest accepted Coriolis matrix of a constant design, relative to `max|M| · max|θ̇|`.
pub const MAX_CORIOLIS: f64 = 1e-9;
/// Largest accepted gravity torque of a balanced design, relative to `|g| · total mass · L`.
pub const MAX_GRAVITY: f64 = 1e-9;
/// Singular values of the normalized target rows below this fraction of the largest count
/// as zero.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Redesign `robot`'s mass distribution to meet `request` (module documentation).
///
/// # Errors
/// [`crate::Error::InvalidOption`] for no samples, a reach factor that is not positive and
/// finite, an empty joint or element list, a bad weight or bound of a link rule (naming the
/// link and field); [`crate::Error::TooLarge`] for more than [`MAX_SAMPLES`] samples or an
/// arm too large for the exact coefficient grids; [`crate::Error::OutOfRange`] for a joint,
/// element or link the (lumped) arm does not have; [`crate::Error::Conflict`] for both
/// joints and elements, or a rule holding the inertia while the mass centre moves;
/// [`Robot::lumped`]'s errors; errors of the kernels and the solver (none expected on a
/// valid model).
///
/// ```
/// use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let report = simplify(&robot, &SimplifyRequest::new(SimplifyTarget::CONSTANT)).unwrap();
/// assert!(report.is_feasible());
/// let new = report.robot().unwrap();
/// // the mass centre of link 2 is now on joint axis 2
/// assert!(new.links()[1].inertial.com.x.abs() < 1e-9);
/// ```
pub fn simplify(robot: &Robot, request: &SimplifyRequest) -> Result<SimplifyReport> {
    request.check()?;
    let work = match &request.lump {
        Some(l) => robot.lumped(l.keep, &l.at)?,
        None => robot.clone(),
    };
    let scope = Scope::new(&work, &request::targeted_joints(&work, request)?, Some(request))?;
    request::check_rules(&work, request)?;
    let parallel_axes: Vec<(usize, usize)> = crate::analysis::parallel_axes(&work)?
        .iter()
        .map(|p| (p.joints[0], p.joints[1]))
        .filter(|&(i, j)| scope.pairs.contains(&(j, i)))
        .collect();
    let search = search(&work, request, &scope)?;
    let original = analysis::exact_bounds(&work)?;
    let outcome = match search.found {
        Some((mode, design)) => feasible(robot, &work, &original, request, mode, design)?,
        None => infeasible(robot, &work, &original, request, &scope, &parallel_axes, search.evidence)?,
    };
    Ok(SimplifyReport {
        model: robot.name().to_string(),
        target: request.target,
        joints: scope.joints.clone(),
        elements: if scope.elements { scope.lower() } else { vec![] },
        lump: request.lump.clone(),
        parallel_axes,
        solver_log: search.log,
        outcome,
    })
}

/// A design that passed its verification, with what was computed on the way.
struct Design {
    robot: Robot,
    exact: analysis::ExactBounds,
    verification: Verification,
    pi: DVector<f64>,
}

/// What the solver runs left for an infeasible target.
#[derive(Default)]
struct Evidence {
    forced_degenerate: Vec<usize>,
    blocking: Vec<usize>,
    /// The constraints that hold the blocking links (last run that counts).
    holding: Vec<Constraint>,
    /// The nearest realizable parameters of the last failed run.
    nearest: Option<DVector<f64>>,
    /// The free mode's design when only counter-masses were allowed.
    free_alternative: Option<Design>,
}

/// The solver runs of both modes (module documentation, step 3).
struct Search {
    found: Option<(DesignMode, Design)>,
    evidence: Evidence,
    log: Vec<String>,
}

/// Try the gain-only mode, then the free one; the first design that passes its verification
/// is the design (a free one only with [`SimplifyRequest::allow_free`], else it is kept as an
/// alternative).
fn search(work: &Robot, request: &SimplifyRequest, scope: &Scope) -> Result<Search> {
    let pi0 = robot_parameters(work);
    let target_rows = rows::target_rows(work, request.target, scope)?;
    let (rule_a, rule_b) = rows::rule_rows(work, &request.links);
    let a = rows::stack(&[&target_rows, &rule_a]);
    let b =
        DVector::from_iterator(a.nrows(), std::iter::repeat_n(0.0, target_rows.nrows()).chain(rule_b.iter().copied()));
    let mut log = Vec::new();
    let mut evidence = Evidence::default();
    for mode in [DesignMode::GainOnly, DesignMode::Free] {
        let problem = design_problem(work, request, DesignProblem::new(a.clone(), b.clone(), pi0.clone())?, mode);
        let sol = solve(&problem, &request.solver)?;
        log.push(format!("{mode}: {}", sol.explain()));
        if sol.status != Status::Converged || request.allow_free || mode == DesignMode::GainOnly {
            // the diagnostics of the runs that count for the target
            evidence.forced_degenerate = sol.forced_degenerate();
            evidence.blocking = sol.blocking();
            evidence.holding = evidence.blocking.iter().flat_map(|&k| sol.links[k].active.iter().cloned()).collect();
        }
        if sol.status != Status::Converged {
            evidence.nearest = Some(sol.pi_realizable.clone());
            continue;
        }
        let pi = restore_fixed(&problem, &sol.pi, &pi0);
        let Ok(new_work) = robot_with_parameters(work, &pi) else {
            log.push(format!("{mode}: the design does not compile as a model"));
            continue;
        };
        let exact = analysis::exact_bounds(&new_work)?;
        let verification =
            verify::verify_with(&new_work, &exact, request.target, scope, request.samples, request.seed)?;
        if verification.passed {
            let design = Design { robot: new_work, exact, verification, pi };
            if mode == DesignMode::Free && !request.allow_free {
                evidence.free_alternative = Some(design);
                return Ok(Search { found: None, evidence, log });
            }
            return Ok(Search { found: Some((mode, design)), evidence, log });
        }
        let v = &verification;
        log.push(format!(
            "{mode}: verification failed (variation {:.2e}, exact {:.2e}, Coriolis {:.2e}, off-diagonal {:.2e}, \
             gravity {:.2e}, {} problem(s))",
            v.max_variation,
            v.exact_variation,
            v.max_coriolis,
            v.max_off_diagonal,
            v.max_gravity,
            v.problems.len()
        ));
    }
    Ok(Search { found: None, evidence, log })
}

/// The solver's problem in one mode: each link's rule applied, and in the gain-only mode (or
/// for links marked counter-masses-only) the link only gains material within the reach
/// `reach_factor · max(ℓ_k, L)`.
fn design_problem(
    work: &Robot,
    request: &SimplifyRequest,
    mut problem: DesignProblem,
    mode: DesignMode,
) -> DesignProblem {
    let length = verify::arm_length_scale(work);
    for (k, link) in problem.links.iter_mut().enumerate() {
        link.name = work.links()[k].name.clone();
        let rule = request.links.iter().rev().find(|r| r.link == k).cloned().unwrap_or_else(|| LinkRule::new(k));
        request::apply_rule(link, &rule);
        if (mode == DesignMode::GainOnly || rule.counter_masses_only) && !rule.is_fixed() {
            link.gain_only = true;
            link.added_reach = Some(request.reach_factor * link.scale.length.max(length));
        }
    }
    problem
}

/// The solver's parameters with those held fixed restored exactly (its round trip through
/// its scaled coordinates changes them by rounding).
fn restore_fixed(problem: &DesignProblem, pi: &DVector<f64>, pi0: &DVector<f64>) -> DVector<f64> {
    let mut pi = pi.clone();
    for (k, link) in problem.links.iter().enumerate() {
        for (p, &fixed) in link.fixed.iter().enumerate() {
            if fixed {
                pi[10 * k + p] = pi0[10 * k + p];
            }
        }
    }
    pi
}

/// The verified design carried over to the full arm (a lumped design's change added to
/// links 1..=keep), with its change table and motor inertias.
fn feasible(
    robot: &Robot,
    work: &Robot,
    original: &analysis::ExactBounds,
    request: &SimplifyRequest,
    mode: DesignMode,
    design: Design,
) -> Result<Outcome> {
    let Design { robot: new_work, exact, verification, pi } = design;
    let pi0 = robot_parameters(work);
    let full_pi0 = robot_parameters(robot);
    let mut full_pi = full_pi0.clone();
    for j in 0..pi.len() {
        full_pi[j] += pi[j] - pi0[j];
    }
    let full = outcome::renamed(robot_with_parameters(robot, &full_pi)?, request.target)?;
    let gim = rows::chop(exact.gim_mean);
    let before = &original.gim_mean;
    let design = Redesign {
        mode,
        changes: outcome::link_changes(robot, &full, &full_pi0, &full_pi, mode),
        added_mass: full.total_mass() - robot.total_mass(),
        motor_inertia: (0..work.dof()).map(|i| [before[(i, i)], gim[(i, i)]]).collect(),
        factors: Udu::factor(&gim).ok(),
        gim,
        verification,
        target_robot: if request.lump.is_some() { new_work } else { full.clone() },
        robot: full,
    };
    Ok(Outcome::Feasible { design: Box::new(design) })
}

/// The reasons of an infeasible target and the alternatives, each computed and verified.
fn infeasible(
    robot: &Robot,
    work: &Robot,
    original: &analysis::ExactBounds,
    request: &SimplifyRequest,
    scope: &Scope,
    parallel_axes: &[(usize, usize)],
    evidence: Evidence,
) -> Result<Outcome> {
    let unbalanceable = reasons::unbalanceable_prismatic(work, &scope.joints, request)?;
    let blocked = reasons::Blocked {
        degenerate: &evidence.forced_degenerate,
        blocking: &evidence.blocking,
        holding: &evidence.holding,
    };
    let mut reasons = reasons::reasons(work, request, parallel_axes, &blocked, &unbalanceable);
    let mut alternatives = Vec::new();
    if let Some(design) = evidence.free_alternative {
        alternatives.push(alternatives::free_mode_alternative(work, design, &robot_parameters(work), request));
    }
    if request.target.gim == GimTarget::Decoupled && !scope.elements {
        alternatives.extend(alternatives::decoupled_alternatives(robot, request, parallel_axes)?);
    }
    // with parallel axes no realizable design lowers the off-diagonal mean, and the
    // degenerate links follow from them: the coordinate change is the alternative
    let hopeless = request.target.gim == GimTarget::Decoupled && !parallel_axes.is_empty();
    if !hopeless {
        alternatives.extend(alternatives::lumped_alternative(robot, request, &evidence.forced_degenerate)?);
    }
    if let Some(pi) = evidence.nearest.filter(|_| !hopeless) {
        alternatives.extend(alternatives::nearest_alternative(work, original, request, scope, &pi)?);
    }
    let varying: Vec<(usize, usize)> =
        alternatives.iter().flat_map(|a| a.varying_elements().iter().map(|&(e, _)| e)).collect();
    if !varying.is_empty() {
        reasons.push(Reason::StillVarying { elements: varying });
    }
    Ok(Outcome::Infeasible { reasons, alternatives, forced_degenerate: evidence.forced_degenerate })
}
