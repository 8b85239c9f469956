//! What is achievable instead of an infeasible target (module documentation of [`super`],
//! step 5): each [`Alternative`] computed and verified here.

use super::outcome::{DesignMode, Udu};
use super::reasons::{joined, span, Reason};
use super::request::{AlternativeRequest, GimTarget, Lump, Scope, SimplifyRequest, SimplifyTarget};
use super::verify::verify_with;
use super::{simplify, Design, MAX_VARIATION};
use crate::analysis;
use crate::design::robot_with_parameters;
use crate::dynamics::{self, Workspace};
use crate::{Result, Robot};
use nalgebra::{DMatrix, DVector};

use crate::model::sampling::{ConfigurationSampler, JointSpace};
use std::fmt;

mod json;

/// An achievable alternative to an infeasible target. [`fmt::Display`] gives its summary
/// for people; the accessors give what every kind has or lacks.
#[derive(Clone, Debug)]
pub enum Alternative {
    /// Letting mass centres and inertias move (the free mode, material possibly removed)
    /// meets the target: the design was found and verified, but only counter-masses were
    /// allowed.
    FreeMode {
        /// The links whose parameters changed (0-based).
        moved: Vec<usize>,
        /// Net material added (kg; negative when removed).
        added_mass: f64,
        /// The constant coefficients of that design's GIM.
        gim: DMatrix<f64>,
        /// Its verified GIM variation (relative, as [`super::Verification::max_variation`]).
        max_variation: f64,
        /// It passed its verification.
        verified: bool,
        /// The request that asks for it (the same, with the free mode accepted).
        request: AlternativeRequest,
    },
    /// For `decoupled`: make the GIM constant, then change coordinates `φ = Uᵀ θ` with the
    /// `U D Uᵀ` factors of the constant GIM, in which the inertia is D, diagonal.
    CoordinateChange {
        /// The freedoms of the constant design.
        mode: DesignMode,
        /// The new coordinates, e.g. `φ3 = θ2 + θ3`.
        coordinates: Vec<String>,
        /// Their mechanical meaning (how to drive the joints).
        meaning: Vec<String>,
        /// The constant GIM of the targeted block.
        gim: DMatrix<f64>,
        /// Its factors.
        factors: Udu,
        /// Verified: largest off-diagonal entry of `U⁻¹ M(q) U⁻ᵀ` over random configurations
        /// relative to the smallest diagonal entry of D.
        max_off_diagonal: f64,
        /// Verified GIM variation of the constant design.
        max_variation: f64,
        /// `max_off_diagonal` within [`MAX_VARIATION`].
        verified: bool,
        /// The request of the constant design, when it needs the free mode not yet accepted.
        request: Option<AlternativeRequest>,
    },
    /// For `decoupled`: not even a constant GIM is achievable, so no constant change of
    /// coordinates diagonalizes it.
    NoConstantGim,
    /// The same target with the distal links from `lump.keep + 1` on lumped as a rigid
    /// payload at the zero configuration.
    Lumped {
        /// The target.
        target: SimplifyTarget,
        /// The lock.
        lump: Lump,
        /// What that request gives.
        result: LumpedResult,
        /// The request that asks for it.
        request: AlternativeRequest,
    },
    /// A constant GIM is out of reach inside the envelopes; the tightest near-constant target
    /// of a sweep (fractions of the original's variation, loosest first) that is met with
    /// counter-masses inside them.
    NearConstant {
        /// The GIM variation accepted (relative).
        tolerance: f64,
        /// The variation the design achieves, bounded from its exact coefficients (relative).
        variation: f64,
        /// Material added (kg).
        added_mass: f64,
        /// Parts that build it.
        parts: usize,
        /// The request that asks for it (the same, with that tolerance).
        request: AlternativeRequest,
    },
    /// The nearest physically realizable design of the last solver run (targets not met).
    Nearest {
        /// Random configurations of its measured variation.
        samples: usize,
        /// The original's GIM variation (relative).
        variation_before: f64,
        /// The nearest design's GIM variation (relative).
        variation_after: f64,
        /// For `decoupled`: the largest off-diagonal entry relative to the smallest diagonal
        /// one, before and after.
        off_diagonal: Option<[f64; 2]>,
        /// The targeted elements (row ≥ column, 0-based) that still vary there, with the
        /// bound of their variation from the exact coefficients (relative), largest first —
        /// the elements that cannot be made constant with realizable links.
        varying_elements: Vec<((usize, usize), f64)>,
    },
}

/// What the lumped request gives.
#[derive(Clone, Debug)]
pub enum LumpedResult {
    /// Feasible and verified.
    Feasible {
        /// Its freedoms.
        mode: DesignMode,
        /// The constant GIM of the lumped arm.
        gim: DMatrix<f64>,
        /// Its verified variation.
        max_variation: f64,
    },
    /// Not feasible either.
    Infeasible {
        /// Why.
        reasons: Vec<Reason>,
    },
}

impl Alternative {
    /// The request that asks for it, when it is a different request.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// // the constant design needs no free mode: nothing else to ask for
    /// assert!(a.request().is_none());
    /// ```
    pub fn request(&self) -> Option<&AlternativeRequest> {
        match self {
            Alternative::FreeMode { request, .. }
            | Alternative::Lumped { request, .. }
            | Alternative::NearConstant { request, .. } => Some(request),
            Alternative::CoordinateChange { request, .. } => request.as_ref(),
            Alternative::NoConstantGim | Alternative::Nearest { .. } => None,
        }
    }
    /// The constant GIM of that design, when it has one.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// let gim = a.gim().unwrap();
    /// assert!((gim[(1, 0)] - gim[(1, 1)]).abs() < 1e-9 * gim[(1, 1)]); // i21 = i22: parallel axes
    /// ```
    pub fn gim(&self) -> Option<&DMatrix<f64>> {
        match self {
            Alternative::FreeMode { gim, .. } | Alternative::CoordinateChange { gim, .. } => Some(gim),
            Alternative::Lumped { result: LumpedResult::Feasible { gim, .. }, .. } => Some(gim),
            _ => None,
        }
    }
    /// Its `U D Uᵀ` factors (coordinate changes).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// let f = a.factors().unwrap();
    /// assert!((f.u[(0, 1)] - 1.0).abs() < 1e-9 && f.d.iter().all(|&d| d > 0.0));
    /// ```
    pub fn factors(&self) -> Option<&Udu> {
        match self {
            Alternative::CoordinateChange { factors, .. } => Some(factors),
            _ => None,
        }
    }
    /// The new coordinates (coordinate changes).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert_eq!(a.coordinates(), ["φ2 = θ1 + θ2"]);
    /// ```
    pub fn coordinates(&self) -> &[String] {
        match self {
            Alternative::CoordinateChange { coordinates, .. } => coordinates,
            _ => &[],
        }
    }
    /// The mechanical meaning (coordinate changes).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert!(a.meaning()[0].contains("absolute angle θ1+θ2"));
    /// ```
    pub fn meaning(&self) -> &[String] {
        match self {
            Alternative::CoordinateChange { meaning, .. } => meaning,
            _ => &[],
        }
    }
    /// Verified off-diagonal size: in the new coordinates (coordinate changes), or of the
    /// nearest design (decoupled targets).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert!(a.max_off_diagonal().unwrap() <= 1e-9);
    /// ```
    pub fn max_off_diagonal(&self) -> Option<f64> {
        match self {
            Alternative::CoordinateChange { max_off_diagonal, .. } => Some(*max_off_diagonal),
            Alternative::Nearest { off_diagonal, .. } => off_diagonal.map(|o| o[0]),
            _ => None,
        }
    }
    /// Verified GIM variation of that design (relative).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert!(a.max_variation().unwrap() <= 1e-9);
    /// ```
    pub fn max_variation(&self) -> Option<f64> {
        match self {
            Alternative::FreeMode { max_variation, .. } | Alternative::CoordinateChange { max_variation, .. } => {
                Some(*max_variation)
            }
            Alternative::Lumped { result: LumpedResult::Feasible { max_variation, .. }, .. } => Some(*max_variation),
            Alternative::Nearest { variation_after, .. } => Some(*variation_after),
            Alternative::NearConstant { variation, .. } => Some(*variation),
            _ => None,
        }
    }
    /// The elements that still vary at the nearest design, largest first.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert!(a.varying_elements().is_empty()); // only the nearest design lists them
    /// ```
    pub fn varying_elements(&self) -> &[((usize, usize), f64)] {
        match self {
            Alternative::Nearest { varying_elements, .. } => varying_elements,
            _ => &[],
        }
    }
    /// Checked by the f64 kernels: a design meeting a (partial) target passed its
    /// verification, a coordinate change diagonalized the GIM at random configurations, the
    /// nearest design's residual variation was measured.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert!(a.verified());
    /// ```
    pub fn verified(&self) -> bool {
        match self {
            Alternative::FreeMode { verified, .. } | Alternative::CoordinateChange { verified, .. } => *verified,
            Alternative::Lumped { result, .. } => matches!(result, LumpedResult::Feasible { .. }),
            Alternative::Nearest { .. } | Alternative::NearConstant { .. } => true,
            Alternative::NoConstantGim => false,
        }
    }
    /// The kind, as serialized: `free_mode`, `coordinate_change`, `no_constant_gim`,
    /// `lumped`, `near_constant`, `nearest`.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest as Q, SimplifyTarget as T}; let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // planar 2R, decoupled: the coordinate change of its constant design
    /// let a = &simplify(&robot, &Q::new(T::DECOUPLED)).unwrap().alternatives()[0].clone();
    /// assert_eq!(a.kind(), "coordinate_change");
    /// assert!(a.to_string().starts_with("make the GIM constant"));
    /// ```
    pub fn kind(&self) -> &'static str {
        match self {
            Alternative::FreeMode { .. } => "free_mode",
            Alternative::CoordinateChange { .. } => "coordinate_change",
            Alternative::NoConstantGim => "no_constant_gim",
            Alternative::Lumped { .. } => "lumped",
            Alternative::NearConstant { .. } => "near_constant",
            Alternative::Nearest { .. } => "nearest",
        }
    }
}

impl fmt::Display for Alternative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Alternative::FreeMode { moved, added_mass, .. } => write!(
                f,
                "letting mass centres and inertias move (links {}; {:.4} kg of material {} in all) meets the \
                 target, verified",
                moved.iter().map(|k| (k + 1).to_string()).collect::<Vec<_>>().join(", "),
                added_mass.abs(),
                if *added_mass >= 0.0 { "added" } else { "removed" }
            ),
            Alternative::CoordinateChange { mode, .. } => write!(
                f,
                "make the GIM constant ({mode}), then use the coordinates φ = Uᵀ θ of its U D Uᵀ factors: the \
                 inertia is D, diagonal"
            ),
            Alternative::NoConstantGim => f.write_str(
                "no constant GIM is achievable either, so no constant change of coordinates diagonalizes it",
            ),
            Alternative::Lumped { target, lump, result, .. } => {
                let (first, n) = (lump.keep, lump.keep + lump.at.len());
                let what = if first + 1 == n {
                    format!("link {n} lumped as a rigid payload on link {first} (joint {n} locked at 0)")
                } else {
                    let r = format!("{}-{n}", first + 1);
                    format!("links {r} lumped as one rigid payload on link {first} (joints {r} locked at 0)")
                };
                match result {
                    LumpedResult::Feasible { mode, .. } => write!(
                        f,
                        "with {what}, the {target} target on {} is feasible ({mode}), verified",
                        span("joint", 1, first)
                    ),
                    LumpedResult::Infeasible { reasons } => {
                        write!(f, "with {what}, the {target} target is not feasible either: {}", joined(reasons))
                    }
                }
            }
            Alternative::NearConstant { tolerance, variation, added_mass, parts, .. } => write!(
                f,
                "a GIM that varies by at most {tolerance:.3e} (relative) is met with counter-masses inside the \
                 envelopes: {added_mass:.4} kg in {parts} part(s), variation {variation:.3e} from the exact \
                 coefficients, verified"
            ),
            Alternative::Nearest { samples, variation_before, variation_after, off_diagonal, varying_elements } => {
                write!(
                    f,
                    "the nearest physically realizable design (targets not met) leaves a GIM variation of \
                     {variation_after:.3e} (relative) against {variation_before:.3e} for the original"
                )?;
                if let Some([after, before]) = off_diagonal {
                    write!(
                        f,
                        " and a largest off-diagonal entry of {after:.3e} of the smallest diagonal one (original \
                         {before:.3e})"
                    )?;
                }
                write!(f, ", over {samples} random configurations")?;
                let listed: Vec<String> = varying_elements
                    .iter()
                    .take(6)
                    .map(|&((r, c), v)| format!("i{}{} ({v:.1e})", r + 1, c + 1))
                    .collect();
                if !listed.is_empty() {
                    write!(f, "; still varying there: {}", listed.join(", "))?;
                    if varying_elements.len() > listed.len() {
                        write!(f, " and {} more", varying_elements.len() - listed.len())?;
                    }
                }
                Ok(())
            }
        }
    }
}

/// For an infeasible target whose degenerate links are the distal ones from link k+1 on:
/// the same target with those links lumped at the zero configuration.
pub(super) fn lumped_alternative(
    robot: &Robot,
    request: &SimplifyRequest,
    degenerate: &[usize],
) -> Result<Option<Alternative>> {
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
    let sub = SimplifyRequest { lump: Some(lump.clone()), joints, links, ..request.clone() };
    let report = super::simplify_with(robot, &sub, super::Explore::NoNearConstant)?;
    let result = match report.design() {
        Some(d) => {
            LumpedResult::Feasible { mode: d.mode, gim: d.gim.clone(), max_variation: d.verification.max_variation }
        }
        None => LumpedResult::Infeasible { reasons: report.reasons().to_vec() },
    };
    Ok(Some(Alternative::Lumped { target: request.target, lump, result, request: sub.asking() }))
}

/// The design of the free mode when only counter-masses were allowed: what moving material
/// would achieve.
pub(super) fn free_mode_alternative(
    work: &Robot,
    design: Design,
    pi0: &DVector<f64>,
    request: &SimplifyRequest,
) -> Alternative {
    let Design { robot: new_work, exact, verification, pi, .. } = design;
    let moved: Vec<usize> = (0..work.dof()).filter(|&k| (0..10).any(|p| pi[10 * k + p] != pi0[10 * k + p])).collect();
    Alternative::FreeMode {
        moved,
        added_mass: new_work.total_mass() - work.total_mass(),
        gim: super::rows::chop(exact.gim_mean),
        max_variation: verification.max_variation,
        verified: verification.passed,
        request: SimplifyRequest { allow_free: true, ..request.clone() }.asking(),
    }
}

/// The nearest realizable design of the last solver run (targets not met): how much of the
/// variation it removes.
pub(super) fn nearest_alternative(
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
    let before = verify_with(work, work_exact, request.target, scope, samples, request.seed, None)?;
    let after = verify_with(&near, &exact, request.target, scope, samples, request.seed, None)?;
    if after.max_variation.is_nan() || after.max_variation >= before.max_variation {
        return Ok(None);
    }
    let decoupled = request.target.gim == GimTarget::Decoupled;
    // which elements still vary there (exact coefficients of the nearest design itself)
    let scale = scope.scale(&exact.gim_mean);
    let mut varying: Vec<((usize, usize), f64)> = scope
        .lower()
        .into_iter()
        .map(|(r, c)| ((r, c), exact.gim_variation[(r, c)] / scale))
        .filter(|&(_, v)| v > MAX_VARIATION)
        .collect();
    varying.sort_by(|a, b| b.1.total_cmp(&a.1));
    Ok(Some(Alternative::Nearest {
        samples,
        variation_before: before.max_variation,
        variation_after: after.max_variation,
        off_diagonal: decoupled.then_some([after.max_off_diagonal, before.max_off_diagonal]),
        varying_elements: varying,
    }))
}

/// For an infeasible `decoupled` target: the constant design and the coordinates that
/// diagonalize its GIM.
pub(super) fn decoupled_alternatives(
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
    let Some(design) = report.design() else {
        return Ok(vec![Alternative::NoConstantGim]);
    };
    let (new, gim) = (&design.target_robot, &design.gim);
    // the coordinate change acts on the targeted block
    let joints = &report.joints;
    let block = DMatrix::from_fn(joints.len(), joints.len(), |i, j| gim[(joints[i], joints[j])]);
    let factors = Udu::factor(&block)?;
    let (coordinates, meaning) = coordinates_of(&factors, joints, parallel);
    let max_off_diagonal = diagonal_in_coordinates(new, joints, &factors, request.samples, request.seed)?;
    Ok(vec![Alternative::CoordinateChange {
        mode: design.mode,
        coordinates,
        meaning,
        gim: block,
        factors,
        max_off_diagonal,
        max_variation: design.verification.max_variation,
        verified: max_off_diagonal <= MAX_VARIATION,
        request: (design.mode == DesignMode::Free && !request.allow_free).then(|| constant.asking()),
    }])
}

/// The coordinates `φ_j = Σ U_ij θ_i + θ_j` of the coupled columns of U, and what each means
/// mechanically: an absolute angle over parallel axes, or a constant transmission.
fn coordinates_of(factors: &Udu, joints: &[usize], parallel: &[(usize, usize)]) -> (Vec<String>, Vec<String>) {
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
    (coordinates, meaning)
}

/// Largest off-diagonal entry of `U⁻¹ M_JJ(q) U⁻ᵀ` (J the targeted joints) over random
/// configurations relative to the smallest entry of D (infinite if U could not be inverted,
/// which a unit triangular U always can).
fn diagonal_in_coordinates(robot: &Robot, joints: &[usize], f: &Udu, samples: usize, seed: u64) -> Result<f64> {
    let b = joints.len();
    let Some(uinv) = f.u.clone().try_inverse() else {
        return Ok(f64::INFINITY);
    };
    let dmin = f.d.min();
    let mut ws = Workspace::new(robot);
    let mut sampler = ConfigurationSampler::new(robot, JointSpace::FullTurn, seed ^ 0xd1a6);
    let mut worst = 0.0f64;
    for _ in 0..samples {
        let q = sampler.next().unwrap_or_default();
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

fn term(c: f64, i: usize) -> String {
    if (c - 1.0).abs() < 1e-9 {
        format!("θ{}", i + 1)
    } else {
        format!("{c:.6}·θ{}", i + 1)
    }
}
