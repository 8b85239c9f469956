//! `denoc dynamics MODEL --q Q [--qd QD] [--qdd QDD] [--tau TAU] [--derivatives] [--json]`.

use crate::format::{joints, matrix, num, Align, Table};
use anyhow::bail;
use denoc::dynamics::{self, check_vector, DerivativeWorkspace, JointMatrix, Workspace};
use denoc::text::terminal_safe;
use denoc::Robot;
use serde::Serialize;

/// The joint state given on the command line.
pub struct State<'a> {
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint rates q̇ (zero when absent).
    pub qd: Option<&'a [f64]>,
    /// Joint accelerations q̈ (with q̇ = 0 when absent).
    pub qdd: Option<&'a [f64]>,
    /// Joint forces τ.
    pub tau: Option<&'a [f64]>,
    /// Also the first derivatives of the dynamics ([`Derivatives`]).
    pub derivatives: bool,
}

/// Everything `dynamics` prints; the JSON object has exactly the keys `dof`, `joints`, `gim`,
/// `coriolis`, `gravity`, `inverse`, `forward` (and those of [`Derivatives`] with
/// `--derivatives`); `inverse` and `forward` are `null` when their inputs were not given,
/// `forward` also when the GIM is singular at `q` (see [`Self::singular`]).
#[derive(Serialize)]
pub struct Dynamics {
    /// Number of joints n.
    pub dof: usize,
    /// Joint names, base to tip.
    pub joints: Vec<String>,
    /// I(q), n x n rows.
    pub gim: Vec<Vec<f64>>,
    /// C(q, q̇) in Christoffel form, n x n rows (zero without q̇).
    pub coriolis: Vec<Vec<f64>>,
    /// g(q).
    pub gravity: Vec<f64>,
    /// τ = I q̈ + C q̇ + g, when q̈ is given (q̇ = 0 when absent).
    pub inverse: Option<Vec<f64>>,
    /// q̈ = I⁻¹(τ − C q̇ − g), when τ is given (q̇ = 0 when absent) and I(q) is invertible.
    pub forward: Option<Vec<f64>>,
    /// The first derivatives, with `--derivatives` (their keys are absent otherwise).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub derivatives: Option<Derivatives>,
    /// Why `forward` is missing although `--tau` was given: the GIM's failing pivot.
    #[serde(skip)]
    pub singular: Option<Singular>,
}

/// The first derivatives of the dynamics (`--derivatives`), n x n row-major nested lists,
/// entry (i, j) = ∂output_i/∂input_j; a key is `null` when its inputs were not given or the
/// GIM is singular at `q`.
#[derive(Serialize)]
pub struct Derivatives {
    /// ∂τ/∂q of the inverse dynamics at (q, q̇, q̈), when q̈ is given.
    pub dtau_dq: Option<Vec<Vec<f64>>>,
    /// ∂τ/∂q̇ at (q, q̇, q̈), when q̈ is given.
    pub dtau_dqd: Option<Vec<Vec<f64>>>,
    /// ∂q̈/∂q of the forward dynamics at (q, q̇, τ), when τ is given.
    pub dqdd_dq: Option<Vec<Vec<f64>>>,
    /// ∂q̈/∂q̇ at (q, q̇, τ), when τ is given.
    pub dqdd_dqd: Option<Vec<Vec<f64>>>,
    /// M⁻¹(q) = ∂q̈/∂τ.
    pub minv: Option<Vec<Vec<f64>>>,
}

impl Derivatives {
    /// The derivatives the inputs allow; a singular GIM leaves the forward ones and M⁻¹ `None`.
    fn compute(robot: &Robot, s: &State, qd: &[f64], singular: bool) -> anyhow::Result<Derivatives> {
        let mut ws = DerivativeWorkspace::new(robot);
        let (mut dtau_dq, mut dtau_dqd, mut dqdd_dq, mut dqdd_dqd, mut minv) = (None, None, None, None, None);
        if let Some(qdd) = s.qdd {
            let (dq, dqd) = dynamics::inverse_derivatives(robot, &mut ws, s.q, qd, qdd)?;
            (dtau_dq, dtau_dqd) = (Some(dq.to_rows()), Some(dqd.to_rows()));
        }
        if !singular {
            match s.tau {
                Some(tau) => {
                    let (_, dq, dqd, m) = dynamics::forward_derivatives(robot, &mut ws, s.q, qd, tau)?;
                    (dqdd_dq, dqdd_dqd, minv) = (Some(dq.to_rows()), Some(dqd.to_rows()), Some(m.to_rows()));
                }
                None => match dynamics::minverse(robot, &mut ws, s.q) {
                    Ok(m) => minv = Some(m.to_rows()),
                    Err(denoc::Error::SingularInertia { .. }) => {}
                    Err(e) => return Err(e.into()),
                },
            }
        }
        let d = Derivatives { dtau_dq, dtau_dqd, dqdd_dq, dqdd_dqd, minv };
        for (name, m, flags) in d.named() {
            if let Some(m) = m {
                let inputs: Vec<(&str, &[f64])> =
                    [("--q", Some(s.q)), ("--qd", s.qd), ("--qdd", s.qdd), ("--tau", s.tau)]
                        .into_iter()
                        .filter(|(f, _)| flags.contains(f))
                        .filter_map(|(f, v)| v.map(|v| (f, v)))
                        .collect();
                finite(robot, name, robot.dof(), m.iter().flatten(), &inputs)?;
            }
        }
        Ok(d)
    }

    /// (title, matrix, the inputs it depends on) in print order.
    #[allow(clippy::type_complexity)]
    fn named(&self) -> [(&'static str, Option<&Vec<Vec<f64>>>, &'static [&'static str]); 5] {
        const INVERSE: &[&str] = &["--q", "--qd", "--qdd"];
        const FORWARD: &[&str] = &["--q", "--qd", "--tau"];
        [
            ("the inverse-dynamics derivative ∂τ/∂q", self.dtau_dq.as_ref(), INVERSE),
            ("the inverse-dynamics derivative ∂τ/∂q̇", self.dtau_dqd.as_ref(), INVERSE),
            ("the forward-dynamics derivative ∂q̈/∂q", self.dqdd_dq.as_ref(), FORWARD),
            ("the forward-dynamics derivative ∂q̈/∂q̇", self.dqdd_dqd.as_ref(), FORWARD),
            ("the inverse GIM M⁻¹(q) = ∂q̈/∂τ", self.minv.as_ref(), &["--q"]),
        ]
    }
}

/// The pivot of the LDLᵀ/Cholesky factorization of I(q) that is not positive.
#[derive(Clone, Copy, Debug)]
pub struct Singular {
    /// 1-based joint of the failing pivot.
    pub joint: usize,
    /// Its value.
    pub value: f64,
}

impl std::fmt::Display for Singular {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "forward dynamics undefined: the GIM is singular at this q (pivot of joint {} is {}); \
             the GIM, gravity and inverse dynamics are still given",
            self.joint,
            num(self.value)
        )
    }
}

/// Check every vector's length, compute the kernels the inputs allow and check that each
/// result is finite.
///
/// # Errors
/// A wrong length (naming the option and the number of joints); a result that is not finite
/// (naming the quantity, the inputs it depends on and their largest entries: the arithmetic
/// overflowed); a kernel's error. A singular GIM is not an error: `forward` is `None` and
/// [`Dynamics::singular`] says why.
pub fn compute(robot: &Robot, s: &State) -> anyhow::Result<Dynamics> {
    let n = robot.dof();
    check_vector(robot, "--q", s.q)?;
    for (what, v) in [("--qd", s.qd), ("--qdd", s.qdd), ("--tau", s.tau)] {
        if let Some(v) = v {
            check_vector(robot, what, v)?;
        }
    }
    let zero = vec![0.0; n];
    let qd = s.qd.unwrap_or(&zero);
    let mut ws = Workspace::new(robot);
    let inputs = |flags: &[&'static str]| -> Vec<(&'static str, &[f64])> {
        let all: [(&'static str, Option<&[f64]>); 4] =
            [("--q", Some(s.q)), ("--qd", s.qd), ("--qdd", s.qdd), ("--tau", s.tau)];
        all.into_iter().filter(|(f, _)| flags.contains(f)).filter_map(|(f, v)| v.map(|v| (f, v))).collect()
    };
    let gim = dynamics::gim(robot, &mut ws, s.q)?.to_rows();
    finite(robot, "the generalized inertia matrix I(q)", n, gim.iter().flatten(), &inputs(&["--q"]))?;
    let coriolis = if s.qd.is_some() {
        dynamics::coriolis(robot, &mut ws, s.q, qd)?.to_rows()
    } else {
        JointMatrix::zeros(n).to_rows()
    };
    finite(robot, "the Coriolis matrix C(q, q̇)", n, coriolis.iter().flatten(), &inputs(&["--q", "--qd"]))?;
    let gravity = dynamics::gravity(robot, &mut ws, s.q)?.to_vec();
    finite(robot, "the gravity vector g(q)", 1, gravity.iter(), &inputs(&["--q"]))?;
    let inverse = match s.qdd {
        Some(qdd) => Some(dynamics::inverse_dynamics(robot, &mut ws, s.q, qd, qdd)?.to_vec()),
        None => None,
    };
    if let Some(v) = &inverse {
        finite(robot, "the inverse dynamics τ", 1, v.iter(), &inputs(&["--q", "--qd", "--qdd"]))?;
    }
    let mut singular = None;
    let forward = match s.tau {
        Some(tau) => match dynamics::forward_dynamics(robot, &mut ws, s.q, qd, tau) {
            Ok(qdd) => Some(qdd.to_vec()),
            Err(denoc::Error::SingularInertia { joint, value, .. }) => {
                singular = Some(Singular { joint, value });
                None
            }
            Err(e) => return Err(e.into()),
        },
        None => None,
    };
    if let Some(v) = &forward {
        finite(robot, "the forward dynamics q̈", 1, v.iter(), &inputs(&["--q", "--qd", "--tau"]))?;
    }
    let derivatives = if s.derivatives { Some(Derivatives::compute(robot, s, qd, singular.is_some())?) } else { None };
    Ok(Dynamics {
        dof: n,
        joints: robot.joint_names(),
        gim,
        coriolis,
        gravity,
        inverse,
        forward,
        derivatives,
        singular,
    })
}

/// Refuse a result with a NaN or an infinity: the inputs (or the model's numbers) are so large
/// that the arithmetic overflowed. The message names the quantity, its first bad entry, the
/// largest entry of each input it depends on and the model's largest mass. `values` are the
/// entries row by row, `columns` a row (1 for a vector).
fn finite<'a>(
    robot: &Robot,
    quantity: &str,
    columns: usize,
    values: impl Iterator<Item = &'a f64>,
    inputs: &[(&str, &[f64])],
) -> anyhow::Result<()> {
    let Some((index, bad)) = values.enumerate().find(|(_, x)| !x.is_finite()) else {
        return Ok(());
    };
    let mut causes: Vec<String> = inputs
        .iter()
        .filter_map(|(flag, v)| {
            // an input of zeros is no cause
            let (i, x) =
                v.iter().enumerate().filter(|(_, x)| **x != 0.0).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
            Some(format!("{flag} (largest: {} at joint {})", num(*x), i + 1))
        })
        .collect();
    if let Some(l) = robot.links().iter().max_by(|a, b| a.inertial.mass.total_cmp(&b.inertial.mass)) {
        causes.push(format!(
            "the model's masses, inertias and lengths (largest mass: {} kg, link '{}')",
            num(l.inertial.mass),
            terminal_safe(&l.name)
        ));
    }
    bail!(
        "{quantity} is not finite (entry {} is {}): the arithmetic overflowed the range of f64 (about 1.8e308); \
         it depends on {}; give values of a physical size",
        if columns > 1 {
            format!("({}, {})", index / columns + 1, index % columns + 1)
        } else {
            (index + 1).to_string()
        },
        num(*bad),
        causes.join(", ")
    )
}

/// The readable form: the two matrices, then one table of the joint-space vectors.
pub fn render(robot: &Robot, s: &State, d: &Dynamics) -> String {
    let mut out = format!(
        "{} ({}): {}, SI units (rad, m, N·m, N)\n",
        terminal_safe(robot.name()),
        terminal_safe(robot.source()),
        joints(d.dof)
    );
    out.push_str("\nGeneralized inertia matrix I(q)\n");
    out.push_str(&matrix(&d.joints, &d.gim));
    if s.qd.is_some() {
        out.push_str("\nCoriolis matrix C(q, q̇) (Christoffel form)\n");
    } else {
        out.push_str("\nCoriolis matrix C(q, q̇) (Christoffel form; zero: no --qd given)\n");
    }
    out.push_str(&matrix(&d.joints, &d.coriolis));
    let optional: [(&str, Option<&[f64]>); 6] = [
        ("qd", s.qd),
        ("qdd", s.qdd),
        ("gravity g", Some(&d.gravity)),
        ("inverse tau", d.inverse.as_deref()),
        ("tau", s.tau),
        ("forward qdd", d.forward.as_deref()),
    ];
    let mut columns: Vec<(&str, Align)> = vec![("#", Align::Right), ("joint", Align::Left), ("q", Align::Right)];
    let mut vectors: Vec<&[f64]> = vec![s.q];
    for (name, v) in optional {
        if let Some(v) = v {
            columns.push((name, Align::Right));
            vectors.push(v);
        }
    }
    let mut t = Table::new(&columns);
    for (i, name) in d.joints.iter().enumerate() {
        let mut row = vec![(i + 1).to_string(), name.clone()];
        row.extend(vectors.iter().map(|v| num(v[i])));
        t.row(row);
    }
    out.push_str("\nJoint-space vectors\n");
    out.push_str(&t.render());
    if d.inverse.is_none() {
        out.push_str("  (inverse dynamics needs --qdd)\n");
    }
    match (d.forward.is_none(), d.singular) {
        (true, Some(_)) => out.push_str("  (forward dynamics undefined: the GIM is singular at this q)\n"),
        (true, None) => out.push_str("  (forward dynamics needs --tau)\n"),
        (false, _) => {}
    }
    if let Some(derivatives) = &d.derivatives {
        let singular = "(undefined: the GIM is singular at this q)";
        let missing = ["(needs --qdd)", "(needs --qdd)", "(needs --tau)", "(needs --tau)", singular];
        for (k, (title, m, _)) in derivatives.named().into_iter().enumerate() {
            let title = title.trim_start_matches("the ");
            let title = title[..1].to_uppercase() + &title[1..];
            match m {
                Some(m) => {
                    out.push_str(&format!("\n{title}\n"));
                    out.push_str(&matrix(&d.joints, m));
                }
                None if k >= 2 && d.singular.is_some() => out.push_str(&format!("\n{title}: {singular}\n")),
                None => out.push_str(&format!("\n{title}: {}\n", missing[k])),
            }
        }
    }
    out
}
