//! The symbolic scalar: ring axioms, the canonical S² rule, exactness, the Fourier form,
//! and the generic kernels run on `Robot<Poly>` compared with the f64 kernels.

use denoc::dynamics::{self, Workspace};
use denoc::model::{self, samples, Inertial, Link};
use denoc::spatial::JointPosition;
use denoc::spatial::{JointKind, Sym3, Vec3};
use denoc::symbolic::{Atom, AtomNames, Coefficient, Monomial, Poly};
use denoc::{Robot, Scalar};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Relative agreement of a symbolic element evaluated in f64 with the f64 kernel, relative
/// to the largest entry of the matrix (or vector) at that configuration.
const KERNEL_RTOL: f64 = 1e-12;
/// Agreement of two f64 evaluations of the same function (random polynomials with O(1)
/// coefficients, a few dozen terms).
const EVAL_TOL: f64 = 1e-12;

fn atom_poly(a: Atom) -> Poly {
    Poly::atom(a)
}

/// A random polynomial in C1, S1, C2, S2, q3, P1, P2 with exact short-decimal coefficients
/// (and, when `inexact`, some irrational ones).
fn random_poly(rng: &mut ChaCha8Rng, inexact: bool) -> Poly {
    let atoms =
        [Atom::Cos(0), Atom::Sin(0), Atom::Cos(1), Atom::Sin(1), Atom::Displacement(2), Atom::Param(0), Atom::Param(1)];
    let terms = rng.gen_range(0..6);
    let mut p = Poly::zero();
    for _ in 0..terms {
        let factors: Vec<(Atom, u32)> =
            (0..rng.gen_range(0..4)).map(|_| (atoms[rng.gen_range(0..atoms.len())], rng.gen_range(1..3))).collect();
        let coef = if inexact && rng.gen_bool(0.3) {
            Coefficient::from_f64(rng.gen_range(-2.0..2.0))
        } else {
            Coefficient::from_f64(rng.gen_range(-20..=20) as f64 / 4.0)
        };
        p += Poly::monomial(&Monomial::new(&factors), coef);
    }
    p
}

/// A random point with C_i² + S_i² = 1.
fn random_point(rng: &mut ChaCha8Rng) -> impl Fn(Atom) -> f64 {
    let theta: Vec<f64> = (0..3).map(|_| rng.gen_range(-3.2..3.2)).collect();
    let other: Vec<f64> = (0..3).map(|_| rng.gen_range(-1.5..1.5)).collect();
    move |a| match a {
        Atom::Cos(i) => theta[i].cos(),
        Atom::Sin(i) => theta[i].sin(),
        Atom::Displacement(i) => other[i],
        Atom::Param(k) => other[k],
    }
}

#[test]
fn ring_axioms_hold_exactly_on_random_polynomials() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..200 {
        let (a, b, c) = (random_poly(&mut rng, false), random_poly(&mut rng, false), random_poly(&mut rng, false));
        assert_eq!(&a + &b, &b + &a);
        assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        assert_eq!(&a * &b, &b * &a);
        assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        assert_eq!(&a + &Poly::zero(), a);
        assert_eq!(&a * &Poly::one(), a);
        assert!((&a * &Poly::zero()).is_zero());
        assert!((&a - &a).is_zero());
        assert_eq!(-(-a.clone()), a);
        assert_eq!(&a - &b, &a + &(-&b));
        let mut d = a.clone();
        d += &b;
        d -= &c;
        d *= &a;
        assert_eq!(d, &(&(&a + &b) - &c) * &a);
        assert!(a.is_exact() && (&a * &b).is_exact());
        // canonical: no power of a sine above 1
        for t in (&a * &b).terms() {
            assert!(t.degree(Atom::Sin(0)) <= 1 && t.degree(Atom::Sin(1)) <= 1);
        }
    }
}

#[test]
fn sine_squared_rule_makes_the_representation_canonical() {
    let (c1, s1) = (atom_poly(Atom::Cos(0)), atom_poly(Atom::Sin(0)));
    assert!((&s1 * &s1 - (Poly::one() - &c1 * &c1)).is_zero());
    // sin²θ cos²θ + sin⁴θ = sin²θ
    let s2 = &s1 * &s1;
    assert_eq!(&s2 * &(&c1 * &c1) + &s2 * &s2, s2);
    // (C1 S2 + S1 C2)² + (C1 C2 − S1 S2)² = 1 (angle-sum identity squared)
    let (c2, s2) = (atom_poly(Atom::Cos(1)), atom_poly(Atom::Sin(1)));
    let s12 = &c1 * &s2 + &s1 * &c2;
    let c12 = &c1 * &c2 - &s1 * &s2;
    assert_eq!(&s12 * &s12 + &c12 * &c12, Poly::one());
}

#[test]
fn evaluation_is_a_ring_homomorphism_on_the_circle() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..200 {
        let (a, b) = (random_poly(&mut rng, true), random_poly(&mut rng, true));
        let at = random_point(&mut rng);
        let (va, vb) = (a.eval(&at), b.eval(&at));
        let scale = 1.0 + va.abs() * vb.abs();
        assert!(((&a * &b).eval(&at) - va * vb).abs() <= EVAL_TOL * scale * 10.0, "{a} * {b}");
        assert!(((&a + &b).eval(&at) - (va + vb)).abs() <= EVAL_TOL * (1.0 + va.abs() + vb.abs()));
        assert!(((&a - &b).eval(&at) - (va - vb)).abs() <= EVAL_TOL * (1.0 + va.abs() + vb.abs()));
    }
}

#[test]
fn fourier_form_is_the_same_function_and_round_trips_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..150 {
        let p = &random_poly(&mut rng, false) * &random_poly(&mut rng, false);
        let f = p.fourier();
        assert_eq!(f.to_poly(), p, "round trip of {p}");
        let theta: Vec<f64> = (0..3).map(|_| rng.gen_range(-3.2..3.2)).collect();
        let other = [0.7, -1.1, 0.4];
        let at = |a: Atom| match a {
            Atom::Cos(i) => theta[i].cos(),
            Atom::Sin(i) => theta[i].sin(),
            Atom::Displacement(i) => other[i],
            Atom::Param(k) => other[k],
        };
        let (vp, vf) = (p.eval(&at), f.eval(&|j| theta[j], &at));
        assert!((vp - vf).abs() <= EVAL_TOL * (1.0 + vp.abs()) * 10.0, "{p}: {vp} vs {vf}");
        // the constant harmonic is the mean over the torus of the trig part
        if p.atoms().iter().all(|a| a.is_trig()) {
            assert!(f.mean().is_constant());
        }
    }
}

#[test]
fn fourier_mean_is_the_torus_average() {
    // mean of (1 + C1)² S2² = (1 + 1/2)·(1/2) = 3/4, by a 16 x 16 grid (exact for degree < 16)
    let (c1, s2) = (atom_poly(Atom::Cos(0)), atom_poly(Atom::Sin(1)));
    let one_c = Poly::one() + c1;
    let p = &(&one_c * &one_c) * &(&s2 * &s2);
    assert_eq!(p.fourier().mean(), Poly::rational(3, 4).unwrap());
    let n = 16;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (i as f64 * std::f64::consts::TAU / n as f64, j as f64 * std::f64::consts::TAU / n as f64);
            sum += p.eval(&|x| match x {
                Atom::Cos(0) => a.cos(),
                Atom::Sin(0) => a.sin(),
                Atom::Cos(1) => b.cos(),
                Atom::Sin(1) => b.sin(),
                _ => 0.0,
            });
        }
    }
    assert!((sum / (n * n) as f64 - 0.75).abs() < 1e-14);
    assert!(!p.fourier().is_constant());
}

#[test]
fn short_decimals_are_exact() {
    assert_eq!(Poly::from_f64(0.1) + Poly::from_f64(0.2), Poly::from_f64(0.3));
    assert!(Poly::from_f64(0.4318).is_exact());
    assert_eq!(
        Poly::from_f64(0.4318).constant().and_then(|c| c.rational()).map(|r| (r.num(), r.den())),
        Some((2159, 5000))
    );
    assert_eq!(Poly::from_f64(9.81) * Poly::from_f64(100.0), Poly::from_f64(981.0));
    assert_eq!(Poly::from_f64(1e-3) * Poly::from_f64(1e3), Poly::one());
    // not short: the f64 sum 0.1 + 0.2 prints as 0.30000000000000004 and is inexact
    assert!(!Poly::from_f64(0.1 + 0.2).is_exact());
    assert!(!Poly::from_f64(std::f64::consts::PI).is_exact());
    // an inexact term taints only itself
    let p = Poly::from_f64(std::f64::consts::PI) * atom_poly(Atom::Cos(0)) + Poly::from_f64(0.5);
    let exact: Vec<bool> = p.terms().map(|t| t.coefficient().is_exact()).collect();
    assert_eq!(exact, [true, false]);
}

/// Atoms C_i, S_i (revolute) or q_i (prismatic) for every joint.
fn symbolic_positions<S: Scalar>(robot: &Robot<S>) -> Vec<JointPosition<Poly>> {
    robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| match j.kind {
            JointKind::Revolute => JointPosition::Angle { cos: atom_poly(Atom::Cos(i)), sin: atom_poly(Atom::Sin(i)) },
            JointKind::Prismatic => JointPosition::Displacement(atom_poly(Atom::Displacement(i))),
        })
        .collect()
}

fn joint_values(q: &[f64]) -> impl Fn(Atom) -> f64 + '_ {
    |a| match a {
        Atom::Cos(i) => q[i].cos(),
        Atom::Sin(i) => q[i].sin(),
        Atom::Displacement(i) => q[i],
        Atom::Param(k) => panic!("no parameter P{} expected", k + 1),
    }
}

/// Symbolic GIM and gravity of `robot`, evaluated at random configurations, against the
/// f64 kernels. Returns the number of GIM terms (to show the test did something).
fn check_against_f64(robot: &Robot, seed: u64) -> usize {
    let sym = robot.map(|x| Poly::from_f64(*x));
    let mut ws = Workspace::new(&sym);
    let pos = symbolic_positions(robot);
    let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap().clone();
    let grav = dynamics::gravity_from_positions(&sym, &mut ws, &pos).unwrap().to_vec();
    let n = robot.dof();
    // M_IJ (I ≤ J) does not depend on joints 1..I, has degree ≤ 1 in joints I+1..J and
    // ≤ 2 in joints J+1..n (trigonometric or polynomial degree; docs/theory.md#degree-bounds): exact
    for i in 0..n {
        for j in 0..n {
            let (first, last) = (i.min(j), i.max(j));
            let e = gim.at(i, j);
            let name = robot.name();
            assert!(e.depends_on_joints().iter().all(|&k| k > first), "{name}: M{}{}", i + 1, j + 1);
            for k in first + 1..n {
                let bound = if k <= last { 1 } else { 2 };
                let d = e.joint_degree(k);
                assert!(d <= bound, "{name}: M{}{} has degree {d} in joint {}", i + 1, j + 1, k + 1);
            }
        }
    }
    let mut wf = Workspace::new(robot);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..10 {
        let q: Vec<f64> = robot
            .joints()
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => rng.gen_range(-3.2..3.2),
                JointKind::Prismatic => rng.gen_range(-0.5..0.5),
            })
            .collect();
        let at = joint_values(&q);
        let m = dynamics::gim(robot, &mut wf, &q).unwrap().clone();
        let scale = m.max_abs();
        for i in 0..n {
            for j in 0..n {
                let (s, f) = (gim.at(i, j).eval(&at), m.get(i, j));
                assert!(
                    (s - f).abs() <= KERNEL_RTOL * scale,
                    "{} M{}{} at {q:?}: {s} vs {f}",
                    robot.name(),
                    i + 1,
                    j + 1
                );
            }
        }
        let g = dynamics::gravity(robot, &mut wf, &q).unwrap().to_vec();
        let gscale = g.iter().fold(0.0_f64, |a, x| a.max(x.abs())).max(1e-300);
        for i in 0..n {
            let s = grav[i].eval(&at);
            assert!((s - g[i]).abs() <= KERNEL_RTOL * gscale, "{} g{} at {q:?}: {s} vs {}", robot.name(), i + 1, g[i]);
        }
    }
    gim.as_slice().iter().map(Poly::len).sum()
}

#[test]
fn symbolic_gim_and_gravity_equal_the_f64_kernels_on_bundled_arms() {
    let wanted = ["planar-2r", "planar-3r", "saha2006-fig3", "puma560", "stanford", "scara", "ur5", "panda", "iiwa"];
    let mut checked = 0;
    for name in wanted.iter().filter(|n| samples::names().contains(n)) {
        let robot = model::bundled(name).unwrap();
        let terms = check_against_f64(&robot, 3);
        assert!(terms > 0, "{name}");
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} arms bundled");
}

#[test]
fn symbolic_gim_and_gravity_equal_the_f64_kernels_on_random_chains() {
    for n in 1..=6 {
        for seed in 0..3 {
            let robot = Robot::new(samples::random_chain(n, 100 * n as u64 + seed, 0.3)).unwrap();
            check_against_f64(&robot, seed);
        }
    }
}

fn bundled_symbolic(name: &str) -> (Robot, Robot<Poly>, Vec<JointPosition<Poly>>) {
    let robot = model::bundled(name).unwrap();
    let sym = robot.map(|x| Poly::from_f64(*x));
    let pos = symbolic_positions(&robot);
    (robot, sym, pos)
}

#[test]
fn planar_2r_structure_is_decided_exactly() {
    let (_, sym, pos) = bundled_symbolic("planar-2r");
    let mut ws = Workspace::new(&sym);
    let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap();
    assert!(gim.at(1, 1).is_constant(), "M22 = {}", gim.at(1, 1));
    assert_eq!(gim.at(0, 0).depends_on_joints().into_iter().collect::<Vec<_>>(), [1]);
    assert_eq!(gim.at(0, 1).depends_on_joints().into_iter().collect::<Vec<_>>(), [1]);
    for e in gim.as_slice() {
        assert!(!e.depends_on_joints().contains(&0), "{e}");
    }
    // M11 = const + 2 m2 a1 (a2/2) C2 = const + 2·1.5·1·0.4·C2: the C2 coefficient is exact
    let c2 = Monomial::new(&[(Atom::Cos(1), 1)]);
    let coef = gim.at(0, 0).coefficient_of(&c2);
    assert!(coef.is_exact());
    assert_eq!(coef.rational().map(|r| (r.num(), r.den())), Some((6, 5)));
    assert!(gim.at(0, 0).fourier().varying().count() == 1);
}

#[test]
fn saha_fig3_has_vanishing_i21_and_i31_exactly() {
    let (_, sym, pos) = bundled_symbolic("saha2006-fig3");
    let mut ws = Workspace::new(&sym);
    let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap();
    assert!(gim.at(1, 0).is_zero(), "i21 = {}", gim.at(1, 0));
    assert!(gim.at(2, 0).is_zero(), "i31 = {}", gim.at(2, 0));
    // i33 is a constant, i32 varies with θ3 only
    assert!(gim.at(2, 2).is_constant());
    assert_eq!(gim.at(2, 1).depends_on_joints().into_iter().collect::<Vec<_>>(), [2]);
    assert!(gim.as_slice().iter().all(Poly::is_exact), "short-decimal model gives exact coefficients");
}

/// `robot` over `Poly` with link `k`'s mass replaced by the parameter `m`.
fn with_symbolic_mass(robot: &Robot, k: usize, m: Atom) -> Robot<Poly> {
    let sym = robot.map(|x| Poly::from_f64(*x));
    let mut links: Vec<Link<Poly>> = sym.links().to_vec();
    links[k].inertial.mass = atom_poly(m);
    Robot::from_compiled(
        sym.name().to_string(),
        sym.source().to_string(),
        sym.base().to_string(),
        sym.joints().to_vec(),
        links,
        sym.gravity().clone(),
        sym.dh().cloned(),
        Vec::new(),
    )
}

#[test]
fn gim_is_linear_in_a_symbolic_mass() {
    for (name, k) in [("planar-3r", 1), ("saha2006-fig3", 2), ("puma560", 2)] {
        let robot = model::bundled(name).unwrap();
        let mut names = AtomNames::new();
        let m = names.param(&format!("m{}", k + 1));
        let sym = with_symbolic_mass(&robot, k, m);
        let pos = symbolic_positions(&robot);
        let mut ws = Workspace::new(&sym);
        let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap().clone();
        let true_mass = robot.links()[k].inertial.mass;
        let mut wf = Workspace::new(&robot);
        let q: Vec<f64> = (0..robot.dof()).map(|i| 0.3 + 0.7 * i as f64).collect();
        let num = dynamics::gim(&robot, &mut wf, &q).unwrap().clone();
        let mut depends = 0;
        for i in 0..robot.dof() {
            for j in 0..robot.dof() {
                let e = gim.at(i, j);
                assert!(e.degree(m) <= 1, "{name} M{}{} = {}", i + 1, j + 1, e.to_text(&names));
                let lin = e.linear_in(&[m]).unwrap();
                assert_eq!(&lin.recombine(), e);
                // elements of joints beyond link k do not see its mass
                if i > k || j > k {
                    assert!(lin.coefficient(m).is_zero());
                }
                if !lin.coefficient(m).is_zero() {
                    depends += 1;
                }
                // substituting the true mass gives the f64 kernel's value
                let at = |a: Atom| if a == m { true_mass } else { joint_values(&q)(a) };
                let v = e.eval(&at);
                assert!((v - num.get(i, j)).abs() <= KERNEL_RTOL * num.max_abs(), "{name} M{}{}", i + 1, j + 1);
                let sub = e.substitute_value(m, true_mass).eval(&joint_values(&q));
                assert!((sub - num.get(i, j)).abs() <= KERNEL_RTOL * num.max_abs());
            }
        }
        assert!(depends > 0, "{name}: no element depends on m{}", k + 1);
    }
}

/// Every (m, c, I_C) of every link replaced by a named parameter.
fn fully_symbolic(robot: &Robot, names: &mut AtomNames) -> (Robot<Poly>, Vec<(Atom, f64)>) {
    let sym = robot.map(|x| Poly::from_f64(*x));
    let mut values = Vec::new();
    let mut param = |names: &mut AtomNames, label: String, v: f64| {
        let a = names.param(&label);
        values.push((a, v));
        atom_poly(a)
    };
    let links: Vec<Link<Poly>> = robot
        .links()
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let n = k + 1;
            let (c, i) = (&l.inertial.com, &l.inertial.inertia);
            Link {
                name: l.name.clone(),
                inertial: Inertial {
                    mass: param(names, format!("m{n}"), l.inertial.mass),
                    com: Vec3::new(
                        param(names, format!("cx{n}"), c.x),
                        param(names, format!("cy{n}"), c.y),
                        param(names, format!("cz{n}"), c.z),
                    ),
                    inertia: Sym3::new(
                        param(names, format!("I{n}xx"), i.xx),
                        param(names, format!("I{n}yy"), i.yy),
                        param(names, format!("I{n}zz"), i.zz),
                        param(names, format!("I{n}xy"), i.xy),
                        param(names, format!("I{n}xz"), i.xz),
                        param(names, format!("I{n}yz"), i.yz),
                    ),
                },
                geometry: Vec::new(),
            }
        })
        .collect();
    let robot = Robot::from_compiled(
        sym.name().to_string(),
        sym.source().to_string(),
        sym.base().to_string(),
        sym.joints().to_vec(),
        links,
        sym.gravity().clone(),
        sym.dh().cloned(),
        Vec::new(),
    );
    (robot, values)
}

#[test]
fn fully_symbolic_inertial_parameters_evaluate_to_the_f64_kernels() {
    for name in ["planar-2r", "saha2006-fig3", "stanford"] {
        let robot = model::bundled(name).unwrap();
        let mut names = AtomNames::new();
        let (sym, values) = fully_symbolic(&robot, &mut names);
        let pos = symbolic_positions(&robot);
        let mut ws = Workspace::new(&sym);
        let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap().clone();
        let grav = dynamics::gravity_from_positions(&sym, &mut ws, &pos).unwrap().to_vec();
        let q: Vec<f64> = (0..robot.dof()).map(|i| -0.4 + 0.9 * i as f64).collect();
        let at = |a: Atom| match a {
            Atom::Param(_) => values.iter().find(|(p, _)| *p == a).map(|(_, v)| *v).unwrap(),
            _ => joint_values(&q)(a),
        };
        let mut wf = Workspace::new(&robot);
        let m = dynamics::gim(&robot, &mut wf, &q).unwrap().clone();
        for i in 0..robot.dof() {
            for j in 0..robot.dof() {
                assert!(
                    (gim.at(i, j).eval(&at) - m.get(i, j)).abs() <= KERNEL_RTOL * m.max_abs(),
                    "{name} M{}{}",
                    i + 1,
                    j + 1
                );
            }
        }
        let g = dynamics::gravity(&robot, &mut wf, &q).unwrap().to_vec();
        let gscale = g.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        for i in 0..robot.dof() {
            assert!((grav[i].eval(&at) - g[i]).abs() <= KERNEL_RTOL * gscale, "{name} g{}", i + 1);
        }
        // the inertia about the mass centre enters linearly; no element is of degree > 1 in it
        let moments: Vec<Atom> = names.params().filter(|(_, n)| n.starts_with('I')).map(|(a, _)| a).collect();
        for e in gim.as_slice() {
            assert!(e.linear_in(&moments).is_ok());
        }
    }
}

#[test]
fn printing_uses_parameter_names_and_paper_numbering() {
    let robot = model::bundled("planar-2r").unwrap();
    let mut names = AtomNames::new();
    let m2 = names.param("m2");
    let sym = with_symbolic_mass(&robot, 1, m2);
    let pos = symbolic_positions(&robot);
    let mut ws = Workspace::new(&sym);
    let gim = dynamics::gim_from_positions(&sym, &mut ws, &pos).unwrap();
    let text = gim.at(0, 1).to_text(&names);
    assert!(text.contains("m2") && text.contains("C2") && !text.contains("C1"), "{text}");
    // M12 = I2zz + m2 (a2²/4 + a1 a2/2 C2) = I2zz + m2 (0.16 + 0.4 C2)
    let grouped = gim.at(0, 1).to_grouped_text(&names, &[m2]);
    assert!(grouped.contains("m2*(0.16 + 0.4*C2)"), "{grouped}");
    let latex = gim.at(0, 1).to_latex(&names);
    assert!(latex.contains("m_{2}") && latex.contains("C_{2}"), "{latex}");
    let fourier = gim.at(0, 1).fourier().to_text(&names);
    assert!(fourier.contains("cos(θ2)"), "{fourier}");
}

#[test]
fn inexact_cancellation_uses_the_stated_relative_tolerance() {
    use denoc::symbolic::INEXACT_RELATIVE_TOLERANCE;
    // a rotation by an angle that is not a short decimal: R Rᵀ = 1 only up to rounding
    let (c, s) = (Poly::from_f64(0.9_f64.cos()), Poly::from_f64(0.9_f64.sin()));
    assert!(!c.is_exact() && !s.is_exact());
    let r = [[c.clone(), -s.clone()], [s.clone(), c.clone()]];
    for i in 0..2 {
        for j in 0..2 {
            let rrt = &r[i][0] * &r[j][0] + &r[i][1] * &r[j][1];
            let expected = if i == j { Poly::one() } else { Poly::zero() };
            assert!((rrt - expected).is_zero(), "(R Rᵀ){i}{j}");
        }
    }
    // a residue well above the tolerance survives, one below it vanishes
    let x = Poly::from_f64(std::f64::consts::PI);
    let above = Poly::from_f64(std::f64::consts::PI * (1.0 + 1e3 * INEXACT_RELATIVE_TOLERANCE));
    let below = Poly::from_f64(std::f64::consts::PI * (1.0 + 1e-3 * INEXACT_RELATIVE_TOLERANCE));
    assert!(!(&above - &x).is_zero());
    assert!((&below - &x).is_zero());
    // exact coefficients are never rounded away
    let tiny = Poly::rational(1, 10_i128.pow(30)).unwrap();
    assert!(!(&(Poly::one() + &tiny) - &Poly::one()).is_zero());
}

#[test]
fn poly_is_send_and_sync() {
    fn shareable<T: Send + Sync>() {}
    shareable::<Poly>();
}
