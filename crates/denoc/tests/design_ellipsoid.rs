//! The mass-centre ellipsoid of the design solver ([`ComEllipsoid`]), through the public API,
//! on the bundled planar 2R arm (link 2: 1.5 kg, mass centre at (0.4, 0, 0) m in its frame).

use denoc::design::solver::ComEllipsoid;
use denoc::design::{
    robot_parameters, robot_with_parameters, solve, Constraint, DesignProblem, Solution, SolverOptions, Status,
};
use denoc::Robot;
use nalgebra::{DMatrix, DVector};

/// Agreement of two solver runs that must find the same design (relative).
const SAME_DESIGN_RTOL: f64 = 1e-8;
/// Slack on positions in the ellipsoid's unit-ball coordinates.
const UNIT_TOL: f64 = 1e-9;

fn planar_2r() -> Robot {
    denoc::model::bundled("planar-2r").unwrap()
}

/// Link 2's mass and mass centre in a design (through the public model constructor).
fn link2_mass_com(robot: &Robot, pi: &DVector<f64>) -> (f64, [f64; 3]) {
    let designed = robot_with_parameters(robot, pi).unwrap();
    let inertial = &designed.links()[1].inertial;
    (inertial.mass, [inertial.com.x, inertial.com.y, inertial.com.z])
}

/// ‖diag(1/a)(c − c₀)‖: at most 1 inside the ellipsoid.
fn unit_norm(e: &ComEllipsoid, c: [f64; 3]) -> f64 {
    (0..3).map(|j| ((c[j] - e.centre[j]) / e.semi_axes[j]).powi(2)).sum::<f64>().sqrt()
}

/// Targets on link 2's first moment: h_x = b[0], h_y = b[1].
fn first_moment_problem(robot: &Robot, b: [f64; 2]) -> DesignProblem {
    let mut a = DMatrix::zeros(2, 20);
    a[(0, 11)] = 1.0;
    a[(1, 12)] = 1.0;
    DesignProblem::new(a, DVector::from_row_slice(&b), robot_parameters(robot)).unwrap()
}

fn solve_with(problem: &DesignProblem, ellipsoid: Option<ComEllipsoid>) -> Solution {
    let mut problem = problem.clone();
    problem.links[1].com_ellipsoid = ellipsoid;
    solve(&problem, &SolverOptions::default()).unwrap()
}

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn ellipsoid_containing_the_target_leaves_the_design_unchanged() {
    // Balance link 2 about its joint (mass centre to the origin): an anisotropic ellipsoid
    // around the origin, however thin (1 cm along z), contains that design and must not
    // change it.
    let robot = planar_2r();
    let problem = first_moment_problem(&robot, [0.0, 0.0]);
    let e = ComEllipsoid { centre: [0.0; 3], semi_axes: [0.3, 0.05, 0.01] };
    let free = solve_with(&problem, None);
    let bounded = solve_with(&problem, Some(e));
    assert_eq!(bounded.status, Status::Converged, "{}", bounded.explain());
    let (_, c) = link2_mass_com(&robot, &bounded.pi);
    assert!(unit_norm(&e, c) <= UNIT_TOL, "mass centre {c:?}");
    assert!(!bounded.links[1].active.contains(&Constraint::ComEllipsoid));
    assert!(rel(&bounded.pi, &free.pi) <= SAME_DESIGN_RTOL, "an inactive bound changed the design");
}

#[test]
fn ellipsoid_excluding_the_target_is_infeasible() {
    // The targets put the mass centre on the joint axis (c_x = c_y = 0, unless m = 0); the
    // ellipsoid keeps it within 0.1 m of (0.5, 0, 0). No realizable design meets both.
    let robot = planar_2r();
    let problem = first_moment_problem(&robot, [0.0, 0.0]);
    assert!(!problem.links[1].gain_only);
    let e = ComEllipsoid { centre: [0.5, 0.0, 0.0], semi_axes: [0.1; 3] };
    let sol = solve_with(&problem, Some(e));
    assert_eq!(sol.status, Status::Infeasible, "{}", sol.explain());
    assert_eq!(sol.blocking(), vec![1], "{}", sol.explain());
    assert!(sol.links[1].active.contains(&Constraint::ComEllipsoid), "{:?}", sol.links[1].active);
    assert!(sol.explain().contains("mass-centre ellipsoid"), "{}", sol.explain());
    // The realizable compromise keeps the mass centre in the ellipsoid.
    let (_, c) = link2_mass_com(&robot, &sol.pi_realizable);
    assert!(unit_norm(&e, c) <= 1.0 + UNIT_TOL, "mass centre {c:?}");
}

#[test]
fn active_ellipsoid_holds_the_mass_centre_on_its_axis_face() {
    // h_x = 0.9 kg·m (was 0.6). Unbounded, the nearest design moves the mass centre out to
    // about 0.46 m and adds mass; an ellipsoid of 0.05 m around the original mass centre
    // stops it at c_x = 0.4 + 0.05 ρ (the polytope's +x face), so more mass must be added.
    let robot = planar_2r();
    let problem = first_moment_problem(&robot, [0.9, 0.0]);
    let e = ComEllipsoid { centre: [0.4, 0.0, 0.0], semi_axes: [0.05; 3] };
    let rho = ComEllipsoid::INSCRIBED_RADIUS;

    let free = solve_with(&problem, None);
    assert_eq!(free.status, Status::Converged, "{}", free.explain());
    let (_, c_free) = link2_mass_com(&robot, &free.pi);
    assert!(unit_norm(&e, c_free) > 1.0, "the test needs the unbounded design outside: {c_free:?}");

    let sol = solve_with(&problem, Some(e));
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    let (m, c) = link2_mass_com(&robot, &sol.pi);
    assert!(sol.links[1].active.contains(&Constraint::ComEllipsoid), "{:?}", sol.links[1].active);
    assert_eq!(sol.links[1].active.iter().filter(|&&a| a == Constraint::ComEllipsoid).count(), 1);
    assert!((c[0] - (0.4 + 0.05 * rho)).abs() <= 0.05 * UNIT_TOL, "c = {c:?}");
    assert!(c[1].abs() <= 0.05 * UNIT_TOL && c[2].abs() <= 0.05 * UNIT_TOL, "c = {c:?}");
    assert!((m * c[0] - 0.9).abs() <= 1e-12, "target h_x");
    assert!(sol.distance > free.distance);

    // Independent route: only the +x face is active, so the design is the one with the box
    // c_x ≤ 0.4 + 0.05 ρ (y and z free).
    let mut boxed = problem.clone();
    boxed.links[1].com_box = Some([[-10.0, 0.4 + 0.05 * rho], [-10.0, 10.0], [-10.0, 10.0]]);
    let by_box = solve(&boxed, &SolverOptions::default()).unwrap();
    assert_eq!(by_box.status, Status::Converged, "{}", by_box.explain());
    assert!(rel(&sol.pi, &by_box.pi) <= SAME_DESIGN_RTOL, "ellipsoid and box designs differ");
}

/// Squared unit-ball distance from the ellipsoid's centre to the mass centres the targets
/// h_x = b₀, h_y = b₁ allow: `c = (t b₀, t b₁, z)`, t = 1/m > 0, z free (h_z is not targeted).
/// At most ρ²: some allowed mass centre is in the ρ-scaled ellipsoid (feasible for the
/// solver); above 1: none is in the ellipsoid (infeasible).
fn target_ray_distance2(e: &ComEllipsoid, b: [f64; 2]) -> f64 {
    let w = |j: usize| 1.0 / (e.semi_axes[j] * e.semi_axes[j]);
    let t =
        ((b[0] * e.centre[0] * w(0) + b[1] * e.centre[1] * w(1)) / (b[0] * b[0] * w(0) + b[1] * b[1] * w(1))).max(0.0);
    (0..2).map(|j| (t * b[j] - e.centre[j]).powi(2) * w(j)).sum()
}

#[test]
fn anisotropic_off_axis_ellipsoids_bound_every_design() {
    // Targets pushing the mass centre off the x axis; anisotropic ellipsoids placed on the
    // target ray short of or beyond the unbounded design's mass centre c_f (which they
    // exclude), shifted across the ray and along z. Where the ray passes through the ρ-scaled
    // ellipsoid the design converges, with the mass centre on the polytope (between the
    // ρ-scaled ellipsoid and the ellipsoid) and the bound active; where it misses the
    // ellipsoid the problem is infeasible.
    let robot = planar_2r();
    let rho = ComEllipsoid::INSCRIBED_RADIUS;
    let (mut n_active, mut n_infeasible) = (0, 0);
    for b in [[0.9, 0.1], [0.5, -0.15], [0.75, 0.3], [0.3, 0.2]] {
        let problem = first_moment_problem(&robot, b);
        let free = solve_with(&problem, None);
        assert_eq!(free.status, Status::Converged, "{b:?}: {}", free.explain());
        let (_, c_f) = link2_mass_com(&robot, &free.pi);
        let norm_b = b[0].hypot(b[1]);
        let across = [-b[1] / norm_b, b[0] / norm_b, 0.0];
        for along in [0.7, 1.4] {
            for semi_axes in [[0.03, 0.06, 0.02], [0.06, 0.02, 0.05]] {
                for shift in [0.0, 0.02, 0.1] {
                    let centre = [0, 1, 2].map(|j| along * c_f[j] + shift * across[j] + [0.0, 0.0, 0.01][j]);
                    let e = ComEllipsoid { centre, semi_axes };
                    assert!(unit_norm(&e, c_f) > 1.0, "the ellipsoid must exclude c_f");
                    let sol = solve_with(&problem, Some(e));
                    let d2 = target_ray_distance2(&e, b);
                    let case = format!("targets {b:?}, {e:?}, ray at {:.3}", d2.sqrt());
                    if d2 > 1.0 {
                        n_infeasible += 1;
                        assert_eq!(sol.status, Status::Infeasible, "{case}: {}", sol.explain());
                    } else if d2 <= rho * rho * (1.0 - 1e-6) {
                        n_active += 1;
                        assert_eq!(sol.status, Status::Converged, "{case}: {}", sol.explain());
                        let (_, c) = link2_mass_com(&robot, &sol.pi);
                        let r = unit_norm(&e, c);
                        assert!((rho - UNIT_TOL..=1.0 + UNIT_TOL).contains(&r), "{case}: {c:?} at {r}");
                        assert!(sol.links[1].active.contains(&Constraint::ComEllipsoid), "{case}");
                        assert!(sol.distance >= free.distance, "{case}");
                    } // in between the polytope and the ellipsoid either outcome is right
                }
            }
        }
    }
    assert!(n_active >= 24 && n_infeasible >= 12, "{n_active} active and {n_infeasible} infeasible cases");
}

#[test]
fn bad_ellipsoid_is_an_error_naming_the_link() {
    let robot = planar_2r();
    let problem = first_moment_problem(&robot, [0.0, 0.0]);
    let mut bad = problem.clone();
    bad.links[1].com_ellipsoid = Some(ComEllipsoid { centre: [0.0; 3], semi_axes: [0.1, 0.0, 0.1] });
    let err = solve(&bad, &SolverOptions::default()).unwrap_err().to_string();
    assert!(err.contains("link 2") && err.contains("com_ellipsoid"), "{err}");
}

/// Regression: Dykstra holds this feasible problem still, with a constant gap, from cycle
/// ~500 to ~1000 while it unwinds the increment of a polytope face active earlier; the stall
/// rule used to call that infeasible at cycle 1000. It converges at cycle ~1200.
#[test]
fn plateau_while_a_face_unwinds_is_not_infeasible() {
    let robot = planar_2r();
    let mut problem = first_moment_problem(&robot, [0.75, 0.3]);
    let e =
        ComEllipsoid { centre: [0.265_903_302_303_672_5, 0.138_672_309_764_276, 0.01], semi_axes: [0.03, 0.06, 0.02] };
    assert!(target_ray_distance2(&e, [0.75, 0.3]) < 0.3, "well inside the polytope's reach");
    problem.links[1].com_ellipsoid = Some(e);
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    assert!(sol.cycles > 1000, "no longer a plateau past the first stall check ({} cycles)", sol.cycles);
    let (_, c) = link2_mass_com(&robot, &sol.pi);
    let r = unit_norm(&e, c);
    assert!((ComEllipsoid::INSCRIBED_RADIUS - UNIT_TOL..=1.0 + UNIT_TOL).contains(&r), "{c:?} at {r}");
}
