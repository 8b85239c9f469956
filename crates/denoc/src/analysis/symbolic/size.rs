//! An up-front bound on the size of a symbolic analysis, so that an arm too large for the
//! memory is refused before the kernels run (a 12-joint arm with symbolic inertial
//! parameters would need tens of gigabytes).
//!
//! # The bound on the number of terms
//! Link k's share of element (r, c), k ≥ r ≥ c (0-based), depends only on joints c+1..=k,
//! with degree ≤ 1 in joints c+1..=r and ≤ 2 in joints r+1..=k (the degree facts of
//! [`crate::analysis`], `docs/theory.md`). In canonical form (`S² → 1 − C²`) a function of
//! trigonometric degree ≤ 1 in a revolute joint has at most 3 monomials in (C, S) — 1, C,
//! S — and one of degree ≤ 2 at most 5 — 1, C, S, C², CS; a prismatic joint gives 2 or 3
//! powers of its displacement. Its parameter monomials are those of the link's spatial
//! inertia about its origin (16 for the ten standard symbols m, d, I: m, m·d_x, ..., I_xx,
//! ..., m·d_x², m·d_x·d_y, ...) times products of at most two monomials of the joint
//! placements c+1..=k (symbolic lengths). So
//!
//! ```text
//! terms(r, c) ≤ Σ_{k ≥ r} P_k · C(ℓ_{c+1..=k} + 2, 2) · Π_{j=c+1..=r} 3 · Π_{j=r+1..=k} 5
//! ```
//!
//! (2 and 3 for prismatic joints), `P_k` the parameter monomials of link k (links without
//! symbols share the monomial 1 and count once), `ℓ` the distinct symbolic monomials of the
//! placements. The composite inertias M̃_r the kernel keeps (10 entries, degree ≤ 2 in
//! joints r+1..) and the gravity vector (degree ≤ 1 in every joint up to the link) are
//! bounded the same way. The total is an upper bound of the number of terms the analysis
//! holds at once in its polynomials; the text forms and the multiple-angle forms are
//! proportional to it.
//!
//! # Bytes
//! `bytes = terms × BYTES_PER_TERM_AT_7_JOINTS × BYTES_GROWTH_PER_JOINT^(n−7) + BASE_BYTES`,
//! calibrated against the peak resident memory (`/usr/bin/time -v`) of
//! `denoc analyze MODEL --symbolic` in a release build, every inertial parameter symbolic:
//!
//! | arm          | n | term bound | estimate  | measured peak        |
//! |--------------|---|------------|-----------|----------------------|
//! | PUMA 560     | 6 |    987 228 |   249 MiB |   9.6 MiB            |
//! | UR5          | 6 |    987 228 |   249 MiB |  12.9 MiB            |
//! | Stanford     | 6 |    613 668 |   158 MiB |   7.7 MiB            |
//! | Panda        | 7 |  4 928 432 | 1 813 MiB |  44.4 MiB            |
//! | iiwa         | 7 |  4 928 432 | 1 813 MiB |   414 MiB            |
//! | random chain | 6 |    987 228 |   249 MiB |   128 MiB            |
//! | random chain | 7 |  4 928 432 | 1 813 MiB |   926 MiB            |
//! | random chain | 8 | 24 590 864 |  13.2 GiB | ≥ 6.7 GiB, unfinished |
//!
//! (random chains: `crate::model::samples::random_chain(n, 1, 0.0)`). The estimate is an
//! upper bound on every arm measured and within a factor 2 of the peak for generic geometry
//! (random chains); arms with many zero or parallel twists use far less than the bound.
//! Beyond 8 joints the growth is extrapolated: a 10-joint chain is estimated at 740 GiB, a
//! 12-joint one at 41 TiB, and both are refused at once.

use crate::spatial::JointKind;
use crate::symbolic::{Monomial, Poly};
use crate::Robot;
use std::collections::BTreeSet;

/// Default largest estimated memory of a symbolic analysis (2 GiB).
pub const DEFAULT_MAX_MEMORY_BYTES: u64 = 2 << 30;

/// Bytes per bounded term of a 7-joint arm. A term record with its coefficient takes 64
/// bytes, its packed factors 8 bytes each; its multiple-angle twin, its share of the
/// printed forms and of the conditions solver's work come on top, and the share grows with
/// the number of joints by about [`BYTES_GROWTH_PER_JOINT`] (measured: 133, 192 and at least
/// 285 bytes per bounded term on random 6-, 7- and 8-joint chains). This value is twice the
/// measured 7-joint figure.
pub const BYTES_PER_TERM_AT_7_JOINTS: f64 = 384.0;

/// Factor by which the bytes per bounded term grow with each joint.
pub const BYTES_GROWTH_PER_JOINT: f64 = 1.5;

/// Memory of the program before the analysis starts (the binary, the model).
pub const BASE_BYTES: u64 = 8 << 20;

/// The estimated size of a symbolic analysis ([`estimate_size`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizeEstimate {
    /// Upper bound of the number of terms of the largest GIM element.
    pub largest_element_terms: u64,
    /// Upper bound of the number of terms held at once: every GIM element, the composite
    /// inertias and the gravity vector.
    pub terms: u64,
    /// Estimated peak memory, bytes
    /// (`terms × BYTES_PER_TERM_AT_7_JOINTS × BYTES_GROWTH_PER_JOINT^(n−7) + BASE_BYTES`).
    pub bytes: u64,
}

/// Bound the size of the symbolic analysis of a model's `Robot<Poly>` (see the module
/// documentation).
///
/// Cost: O(n³) set operations on the placements' monomials, no polynomial arithmetic.
///
/// ```
/// use denoc::analysis::symbolic::estimate_size;
/// use denoc::model::SymbolicModel;
/// let puma = denoc::model::bundled("puma560").unwrap();
/// let mut model = SymbolicModel::from_robot(&puma);
/// let numeric = estimate_size(&model.robot);
/// model.make_all_inertial_symbolic().unwrap();
/// let symbolic = estimate_size(&model.robot);
/// // ten symbols per link multiply the terms; the PUMA still fits in a few hundred MB
/// assert!(symbolic.terms > 10 * numeric.terms);
/// assert!(symbolic.bytes < 1 << 30);
/// ```
pub fn estimate_size(robot: &Robot<Poly>) -> SizeEstimate {
    let n = robot.dof();
    let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
    // monomials (1, C, S) of degree ≤ 1 and (1, C, S, C², CS) of degree ≤ 2 per joint
    let degree_1 = |j: usize| if kinds[j] == JointKind::Revolute { 3.0 } else { 2.0 };
    let degree_2 = |j: usize| if kinds[j] == JointKind::Revolute { 5.0 } else { 3.0 };
    let inertia: Vec<Vec<&Poly>> = robot
        .spatial_inertias()
        .iter()
        .map(|s| {
            let (h, i) = (&s.h, &s.inertia);
            vec![&s.mass, &h.x, &h.y, &h.z, &i.xx, &i.yy, &i.zz, &i.xy, &i.xz, &i.yz]
        })
        .collect();
    let moments: Vec<Vec<&Poly>> = inertia.iter().map(|e| e[..4].to_vec()).collect();
    let lengths: Vec<BTreeSet<Monomial>> = robot
        .joints()
        .iter()
        .map(|j| {
            let t = &j.placement.translation;
            monomials(&[&t.x, &t.y, &t.z]).into_iter().filter(|m| !m.is_one()).collect()
        })
        .collect();
    // C(ℓ + 2, 2): products of at most two of ℓ symbolic length monomials (and 1)
    let length_products = |from: usize, to: usize| {
        let l = (from..=to).flat_map(|j| lengths[j].iter()).collect::<BTreeSet<_>>().len() as f64;
        (l + 1.0) * (l + 2.0) / 2.0
    };
    let length_linear = |from: usize, to: usize| {
        1.0 + (from..=to).flat_map(|j| lengths[j].iter()).collect::<BTreeSet<_>>().len() as f64
    };
    // Σ over links k ≥ first of P_k · lengths(k) · joints(k), the monomial 1 counted once
    let over_links = |first: usize, entries: &[Vec<&Poly>], per_link: &dyn Fn(usize) -> f64| {
        let (mut sum, mut one) = (0.0, 0.0_f64);
        for k in first..n {
            let m = monomials(&entries[k]);
            let has_one = m.iter().any(Monomial::is_one);
            sum += (m.len() - usize::from(has_one)) as f64 * per_link(k);
            if has_one {
                one = one.max(per_link(k));
            }
        }
        sum + one
    };
    let (mut largest, mut total) = (0.0_f64, 0.0);
    for r in 0..n {
        for c in 0..=r {
            let between: f64 = (c + 1..=r).map(degree_1).product();
            let element = over_links(r, &inertia, &|k| {
                let beyond: f64 = (r + 1..=k).map(degree_2).product();
                length_products(c + 1, k) * between * beyond
            });
            largest = largest.max(element);
            total += element;
        }
        // the composite inertia M̃_r, 10 entries
        total += 10.0
            * over_links(r, &inertia, &|k| {
                let beyond: f64 = (r + 1..=k).map(degree_2).product();
                length_products(r + 1, k) * beyond
            });
        // gravity component r: degree ≤ 1 in joints 0..=k
        total += over_links(r, &moments, &|k| length_linear(0, k) * (0..=k).map(degree_1).product::<f64>());
    }
    let saturate = |x: f64| if x >= u64::MAX as f64 { u64::MAX } else { x.ceil() as u64 };
    let terms = saturate(total);
    SizeEstimate {
        largest_element_terms: saturate(largest),
        terms,
        bytes: saturate(total * BYTES_PER_TERM_AT_7_JOINTS * BYTES_GROWTH_PER_JOINT.powi(n as i32 - 7))
            .saturating_add(BASE_BYTES),
    }
}

/// The distinct monomials of some polynomials.
fn monomials(polys: &[&Poly]) -> BTreeSet<Monomial> {
    polys.iter().flat_map(|p| p.terms().map(|t| t.monomial())).collect()
}
