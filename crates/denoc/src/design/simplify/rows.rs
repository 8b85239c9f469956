//! The target and the link rules as linear equations on the standard parameters (module
//! documentation of [`super`], steps 1 and 3).

use super::request::{GimTarget, LinkRule, Objective, Scope, SimplifyTarget};
use super::RANK_TOLERANCE;
use crate::analysis::{self, Target};
use crate::{Result, Robot};
use nalgebra::{DMatrix, DVector};

/// Affine rows `A π = b` of the holds that are not plain fixed parameters: mass centre held
/// while the mass changes (`h − m c₀ = 0`), and then the inertia about it
/// (`I_O − m S(c₀) = I_C₀`).
pub(super) fn rule_rows(work: &Robot, rules: &[LinkRule]) -> (DMatrix<f64>, DVector<f64>) {
    let cols = 10 * work.dof();
    let mut rows: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
    let mut seen = vec![false; work.dof()];
    for rule in rules.iter().rev() {
        let k = rule.link;
        if std::mem::replace(&mut seen[k], true) {
            continue;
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
    (a, b)
}

/// Rows of several matrices with the same number of columns, stacked.
pub(super) fn stack(parts: &[&DMatrix<f64>]) -> DMatrix<f64> {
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
/// With `near_constant`, the GIM part is left out (it becomes inequalities,
/// [`coefficient_rows`]).
pub(super) fn target_rows(
    work: &Robot,
    target: SimplifyTarget,
    scope: &Scope,
    near_constant: bool,
) -> Result<DMatrix<f64>> {
    let n = work.dof();
    let joints = &scope.joints;
    let mut parts = Vec::new();
    if let Some(t) = gim_target(n, target, scope).filter(|_| !near_constant) {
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

/// The analysis target of the GIM part of a simplify target.
fn gim_target(n: usize, target: SimplifyTarget, scope: &Scope) -> Option<Target> {
    let decoupled = target.gim == GimTarget::Decoupled;
    match (target.gim, scope.joints.len() == n) {
        (GimTarget::Any, _) => None,
        _ if scope.elements => Some(Target::Elements { elements: scope.lower(), zero: decoupled }),
        (GimTarget::Constant, true) => Some(Target::Constant),
        (GimTarget::Decoupled, true) => Some(Target::Decoupled),
        (_, false) => Some(Target::Block { joints: scope.joints.to_vec(), decoupled }),
    }
}

/// The Fourier coefficients of each targeted GIM element (row ≥ column), for a
/// near-constant target: per element its non-constant coefficients as rows `c = A π`, in
/// the order of [`Scope::lower`]; and the mean of the element [`Scope::scale`] takes at the
/// original arm (`mean`), as a row with the sign that makes it `+|M̄|` there.
pub(super) fn coefficient_rows(
    work: &Robot,
    scope: &Scope,
    mean: &DMatrix<f64>,
) -> Result<(Vec<DMatrix<f64>>, DVector<f64>)> {
    let elements = scope.lower();
    let reference = scope.scale_element(mean);
    let mut all = elements.clone();
    all.push(reference);
    let mut coefficients = analysis::element_coefficients(work, &all)?;
    let (reference_mean, _) = coefficients.pop().expect("the reference element was pushed");
    let sign = if mean[reference] < 0.0 { -1.0 } else { 1.0 };
    Ok((coefficients.into_iter().map(|(_, rows)| rows).collect(), reference_mean * sign))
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
pub(super) fn chop(mut m: DMatrix<f64>) -> DMatrix<f64> {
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

/// The linear cost of an [`Objective`] on the parameters π (10 per link), each part
/// normalized by its value on the original (`pi0`): added mass over the arm's mass, the sum of
/// the GIM diagonal's means over the original's; `None` for the nearest design.
pub(super) fn objective_cost(work: &Robot, objective: Objective, pi0: &DVector<f64>) -> Result<Option<DVector<f64>>> {
    let n = work.dof();
    let (mass_weight, inertia_weight) = match objective {
        Objective::Nearest => return Ok(None),
        Objective::AddedMass => (1.0, 0.0),
        Objective::ReflectedInertia => (0.0, 1.0),
        Objective::Mix(w) => (w, 1.0 - w),
    };
    let mut cost = DVector::zeros(10 * n);
    if mass_weight > 0.0 {
        let total = work.total_mass().max(f64::MIN_POSITIVE);
        for k in 0..n {
            cost[10 * k] += mass_weight / total;
        }
    }
    if inertia_weight > 0.0 {
        let diagonal: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        let mut rows = DVector::zeros(10 * n);
        for (mean, _) in analysis::element_coefficients(work, &diagonal)? {
            rows += mean;
        }
        let at_original = rows.dot(pi0).abs().max(f64::MIN_POSITIVE);
        cost += rows * (inertia_weight / at_original);
    }
    Ok(Some(cost))
}
