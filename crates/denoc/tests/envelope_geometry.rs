//! `--envelope geometry` end to end on a URDF written here: a box link, a cylinder link, a
//! sphere link (visual only), a link with an STL mesh written beside the URDF, and a link
//! whose mesh cannot be found (its default capsule, with a warning). The geometry is checked
//! in the compiled frames against the URDF's own numbers (through the forward kinematics at
//! q = 0, where every URDF link frame is its joint origins added up), and the parts of the
//! redesign against the URDF's solids.

#[path = "support/inside.rs"]
mod inside;

use denoc::design::{geometry_envelopes, simplify, Envelope, Reason, SimplifyRequest, SimplifyTarget};
use denoc::dynamics::{self, Workspace};
use denoc::model::{self, Element, Shape};
use denoc::spatial::{Mat3, TwistPropagation, Vec3};
use denoc::{Error, Robot};
use std::path::{Path, PathBuf};

/// Where each URDF link frame is at q = 0 (base frame): every joint origin has rpy 0.
const URDF_FRAMES: [[f64; 3]; 5] =
    [[0.0, 0.0, 0.1], [0.3, 0.0, 0.1], [0.7, 0.0, 0.1], [0.9, 0.0, 0.1], [1.05, 0.0, 0.1]];
/// The STL's vertices span this box (m, mesh frame).
const MESH_BOX: [[f32; 3]; 2] = [[-0.05, -0.04, -0.03], [0.15, 0.04, 0.03]];
/// The mesh element's yaw (rad).
const MESH_YAW: f64 = 0.5;
/// The box element: size, centre, yaw.
const BOX: ([f64; 3], [f64; 3], f64) = ([0.4, 0.12, 0.1], [0.15, 0.0, 0.0], 0.3);

fn inertial(mass: f64, x: f64, moments: [f64; 3]) -> String {
    format!(
        "<inertial><origin xyz=\"{x} 0 0\"/><mass value=\"{mass}\"/><inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" \
         ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
        moments[0], moments[1], moments[2]
    )
}

fn joint(name: &str, parent: &str, child: &str, x: f64, z: f64, axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{x} 0 {z}\"/><axis xyz=\"{axis}\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"1\"/></joint>"
    )
}

/// A binary STL of the 12 triangles of the box `MESH_BOX`.
fn box_stl() -> Vec<u8> {
    let [lo, hi] = MESH_BOX;
    let corner = |i: usize| [0, 1, 2].map(|a| if i >> a & 1 == 0 { lo[a] } else { hi[a] });
    let faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
    let mut out = vec![0u8; 80];
    out.extend(12u32.to_le_bytes());
    for f in faces {
        for t in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
            out.extend([0u8; 12]);
            for v in t {
                for x in corner(v) {
                    out.extend(x.to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
    }
    out
}

/// The URDF and its mesh, in `dir`, every solid `grow` times its size about its centre
/// (the mesh by its scale); the URDF's path.
fn fixture(dir: &Path, grow: f64) -> PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/tool.stl"), box_stl()).unwrap();
    let ([bx, by, bz], [cx, _, _], yaw) = BOX;
    let ([bx, by, bz], r_cylinder, l_cylinder, r_sphere) =
        ([bx * grow, by * grow, bz * grow], 0.05 * grow, 0.4 * grow, 0.12 * grow);
    let urdf = format!(
        "<robot name=\"geometry-arm\"><link name=\"base\"/>\
         {j1}<link name=\"box_link\">{i1}<collision><origin xyz=\"{cx} 0 0\" rpy=\"0 0 {yaw}\"/>\
           <geometry><box size=\"{bx} {by} {bz}\"/></geometry></collision></link>\
         {j2}<link name=\"cyl_link\">{i2}<collision><origin xyz=\"0.2 0 0\" rpy=\"0 1.5707963267948966 0\"/>\
           <geometry><cylinder radius=\"{r_cylinder}\" length=\"{l_cylinder}\"/></geometry></collision></link>\
         {j3}<link name=\"sphere_link\">{i3}<visual><origin xyz=\"0.1 0 0\"/>\
           <geometry><sphere radius=\"{r_sphere}\"/></geometry></visual></link>\
         {j4}<link name=\"mesh_link\">{i4}<collision><origin xyz=\"0 0 0\" rpy=\"0 0 {MESH_YAW}\"/>\
           <geometry><mesh filename=\"meshes/tool.stl\" scale=\"{grow} {grow} {grow}\"/></geometry></collision>\
           <visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>\
         {j5}<link name=\"lost_link\">{i5}<collision>\
           <geometry><mesh filename=\"package://nowhere/meshes/lost.stl\"/></geometry></collision></link>\
         <joint name=\"flange_mount\" type=\"fixed\"><parent link=\"lost_link\"/><child link=\"flange\"/>\
           <origin xyz=\"0.04 0 0\"/></joint>\
         <link name=\"flange\"><collision><geometry><box size=\"0.02 0.02 0.02\"/></geometry></collision></link>\
         </robot>",
        j1 = joint("j1", "base", "box_link", 0.0, 0.1, "0 0 1"),
        i1 = inertial(2.0, 0.15, [0.002, 0.03, 0.03]),
        j2 = joint("j2", "box_link", "cyl_link", 0.3, 0.0, "0 1 0"),
        i2 = inertial(1.5, 0.2, [0.001, 0.02, 0.02]),
        j3 = joint("j3", "cyl_link", "sphere_link", 0.4, 0.0, "0 1 0"),
        i3 = inertial(1.0, 0.1, [0.005, 0.005, 0.005]),
        j4 = joint("j4", "sphere_link", "mesh_link", 0.2, 0.0, "1 0 0"),
        i4 = inertial(0.5, 0.05, [0.001, 0.001, 0.001]),
        j5 = joint("j5", "mesh_link", "lost_link", 0.15, 0.0, "0 0 1"),
        i5 = inertial(0.3, 0.02, [0.0005, 0.0005, 0.0005]),
    );
    let path = dir.join("arm.urdf");
    std::fs::write(&path, urdf).unwrap();
    path
}

fn load(path: &Path) -> Robot {
    model::load(path.to_str().unwrap(), &Default::default()).unwrap()
}

/// The link frames at q = 0, in the base frame.
fn frames(robot: &Robot) -> Vec<TwistPropagation> {
    dynamics::forward_kinematics(robot, &mut Workspace::new(robot), &vec![0.0; robot.dof()]).unwrap().to_vec()
}

fn close(a: &Vec3, b: &[f64; 3]) -> bool {
    (a - &Vec3::from_array(*b)).max_abs() < 1e-12
}

#[test]
fn the_loader_keeps_each_links_geometry_in_its_compiled_frame() {
    let dir = tempfile::tempdir().unwrap();
    let robot = load(&fixture(dir.path(), 1.0));
    let frames = frames(&robot);
    let kinds: Vec<Vec<(Element, &str)>> =
        robot.links().iter().map(|l| l.geometry.iter().map(|g| (g.element, g.link.as_str())).collect()).collect();
    assert_eq!(kinds[0], [(Element::Collision, "box_link")]);
    assert_eq!(kinds[2], [(Element::Visual, "sphere_link")]); // no collision element: the visual one
    assert_eq!(kinds[3], [(Element::Collision, "mesh_link")]); // the visual box is not kept
    assert_eq!(kinds[4], [(Element::Collision, "lost_link"), (Element::Collision, "flange")]); // welded
                                                                                               // each element's origin, placed in the base frame by the compiled frames, is where the URDF puts it
    let expected = [[0.15, 0.0, 0.0], [0.2, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
    for k in 0..5 {
        let at = frames[k].point_to_parent(&robot.links()[k].geometry[0].origin.translation);
        let urdf = std::array::from_fn(|i| URDF_FRAMES[k][i] + expected[k][i]);
        assert!(close(&at, &urdf), "link {}: {at:?} against {urdf:?}", k + 1);
    }
    // and so are its axes: the cylinder's z (its axis) is the base x
    let cylinder = &robot.links()[1].geometry[0];
    let axis = frames[1].rotation.mul_vec(&cylinder.origin.rotation.col(2));
    assert!(close(&axis, &[1.0, 0.0, 0.0]) || close(&axis, &[-1.0, 0.0, 0.0]), "{axis:?}");
    let flange = frames[4].point_to_parent(&robot.links()[4].geometry[1].origin.translation);
    assert!(close(&flange, &[1.09, 0.0, 0.1]), "{flange:?}");
    // locking joints 4-5 carries their elements onto link 3, where they are at q = 0
    let lumped = robot.lumped(3, &[0.0, 0.0]).unwrap();
    let g = &lumped.links()[2].geometry;
    assert_eq!(
        g.iter().map(|g| g.link.as_str()).collect::<Vec<_>>(),
        ["sphere_link", "mesh_link", "lost_link", "flange"]
    );
    let flange = frames[2].point_to_parent(&g[3].origin.translation);
    assert!(close(&flange, &[1.09, 0.0, 0.1]), "{flange:?}");
    // a TOML model has none
    assert!(model::bundled("saha2006-fig3").unwrap().links().iter().all(|l| l.geometry.is_empty()));
}

#[test]
fn each_link_gets_the_envelope_of_its_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let robot = load(&fixture(dir.path(), 1.0));
    let frames = frames(&robot);
    let g = geometry_envelopes(&robot, 0.1).unwrap();
    let from: Vec<&str> = g.sources.iter().map(|s| s.from.as_str()).collect();
    assert_eq!(from[0], "the collision box of 'box_link'");
    assert_eq!(from[1], "the collision cylinder of 'cyl_link'");
    assert_eq!(from[2], "the visual sphere of 'sphere_link'");
    assert_eq!(from[3], "the bounding box of the collision mesh 'meshes/tool.stl' of 'mesh_link'");
    assert!(from[4].starts_with("the default capsule, for the collision mesh"), "{}", from[4]);
    // the one warning names the link and the file
    let warnings: Vec<&String> = g.sources.iter().flat_map(|s| &s.warnings).collect();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].starts_with("link 5 ('lost_link'): collision mesh 'package://nowhere/meshes/lost.stl'"));
    assert!(warnings[0].contains("looked for"), "{}", warnings[0]);
    assert_eq!(g.envelopes[4], Envelope::defaults(&robot, 0.1)[4]);
    // the cylinder's ends are where the URDF puts them
    let Envelope::Cylinder { from, to, radius } = &g.envelopes[1] else { panic!("{}", g.envelopes[1]) };
    let ends = [frames[1].point_to_parent(from), frames[1].point_to_parent(to)];
    let (a, b) = ([0.3, 0.0, 0.1], [0.7, 0.0, 0.1]);
    assert!(
        *radius == 0.05
            && ((close(&ends[0], &a) && close(&ends[1], &b)) || (close(&ends[0], &b) && close(&ends[1], &a)))
    );
    // the sphere: a capsule with equal ends at its centre
    let Envelope::Capsule { from, to, radius } = &g.envelopes[2] else { panic!() };
    assert!(from == to && *radius == 0.12 && close(&frames[2].point_to_parent(from), &[0.8, 0.0, 0.1]));
    // the turned box and the mesh's box hold their corners as the URDF places them, and no more
    let urdf_box_corner = |k: usize, centre: [f64; 3], yaw: f64, y: [f64; 3]| {
        let turned = Mat3::from_rpy(0.0, 0.0, yaw).mul_vec(&Vec3::from_array(y));
        Vec3::from_array(std::array::from_fn(|i| URDF_FRAMES[k][i] + centre[i] + turned.to_array()[i]))
    };
    let ([bx, by, bz], centre, yaw) = BOX;
    let [lo, hi] = MESH_BOX.map(|v| v.map(f64::from));
    for corner in 0..8 {
        let pick = |bit: usize, a: f64, b: f64| if corner & bit == 0 { a } else { b };
        let y = [pick(1, -bx, bx) / 2.0, pick(2, -by, by) / 2.0, pick(4, -bz, bz) / 2.0];
        let m = [pick(1, lo[0], hi[0]), pick(2, lo[1], hi[1]), pick(4, lo[2], hi[2])];
        for (k, world) in [(0, urdf_box_corner(0, centre, yaw, y)), (3, urdf_box_corner(3, [0.0; 3], MESH_YAW, m))] {
            let local = frames[k].inverse().point_to_parent(&world);
            assert!(g.envelopes[k].excess(&local).abs() < 1e-7, "link {}: corner {corner} {}", k + 1, g.envelopes[k]);
        }
    }
    assert!((g.envelopes[0].volume() - bx * by * bz).abs() < 1e-15);
}

/// `x` (compiled frame of link k, base frame at q = 0 by `frames`) inside the URDF solid of
/// link k of the fixture grown `grow` times, from the URDF's numbers (its link frames are
/// translations at q = 0).
fn inside_urdf_solid(k: usize, frames: &[TwistPropagation], x: &Vec3, grow: f64) -> bool {
    let world = frames[k].point_to_parent(x);
    let local = Vec3::from_array(std::array::from_fn(|i| world.to_array()[i] - URDF_FRAMES[k][i]));
    let tol = 1e-9;
    match k {
        0 => {
            let (size, centre, yaw) = BOX;
            let y = Mat3::from_rpy(0.0, 0.0, yaw).tr_mul_vec(&(&local - &Vec3::from_array(centre)));
            (0..3).all(|i| y.to_array()[i].abs() <= 0.5 * size[i] * grow + tol)
        }
        // the cylinder along x from 0.2 − 0.2 g to 0.2 + 0.2 g
        1 => (local.x - 0.2).abs() <= 0.2 * grow + tol && local.y.hypot(local.z) <= 0.05 * grow + tol,
        2 => (&local - &Vec3::new(0.1, 0.0, 0.0)).norm() <= 0.12 * grow + tol,
        _ => panic!("link {} has no solid of its own in this test", k + 1),
    }
}

/// The design's arm against the fixture: the target on joints 1-3, the wrist (links 4-5,
/// the mesh links) locked as a payload on link 3, whose envelope is then the largest of
/// the sphere, the mesh's box, the unread mesh's capsule and the flange.
fn wrist_locked() -> SimplifyRequest {
    let lump = Some(denoc::design::Lump { keep: 3, at: vec![0.0, 0.0] });
    SimplifyRequest { envelope_geometry: true, lump, ..SimplifyRequest::new(SimplifyTarget::CONSTANT) }
}

#[test]
fn tight_geometry_holds_the_constant_target_and_says_by_how_much() {
    let dir = tempfile::tempdir().unwrap();
    let robot = load(&fixture(dir.path(), 1.0));
    let report = simplify(&robot, &wrist_locked()).unwrap();
    assert!(!report.is_feasible());
    let growth = report.reasons().iter().find_map(|r| match r {
        Reason::EnvelopesTooSmall { growth, .. } => Some(*growth),
        _ => None,
    });
    let Some(Some(g)) = growth else { panic!("not the envelopes' reason: {:?}", report.reason()) };
    // measured: 4.00x
    assert!(g > 1.5 && g < 8.0, "{g}");
    let sources = &report.envelope_sources;
    assert_eq!(sources.len(), 3);
    assert!(sources[2].from.starts_with("the default capsule, for the collision mesh"), "{}", sources[2].from);
    assert!(sources[2].warnings[0].starts_with("link 3 ('sphere_link'): collision mesh 'package://nowhere"));
}

#[test]
fn a_constant_design_keeps_its_parts_inside_the_urdf_solids() {
    let dir = tempfile::tempdir().unwrap();
    let grow = 5.0;
    let robot = load(&fixture(dir.path(), grow));
    let frames = frames(&robot);
    // link 1's envelope given: it wins over its box
    let given = Envelope::Box { min: Vec3::new(-1.0, -1.0, -1.0), max: Vec3::new(1.5, 1.0, 1.0), rotation: None };
    let request = SimplifyRequest { envelopes: vec![(0, given.clone())], ..wrist_locked() };
    let report = simplify(&robot, &request).unwrap();
    let d = report.design().unwrap_or_else(|| panic!("{:?}\n{}", report.reason(), report.solver_log.join("\n")));
    let sources: Vec<&str> = report.envelope_sources.iter().map(|s| s.from.as_str()).collect();
    assert!(sources[0].starts_with("given for the link"), "{}", sources[0]);
    assert_eq!(&sources[1..], ["the collision cylinder of 'cyl_link'", "the visual sphere of 'sphere_link'"]);
    assert_eq!(d.envelopes[0], given);
    assert!(matches!(d.envelopes[1], Envelope::Cylinder { .. }) && matches!(d.envelopes[2], Envelope::Capsule { .. }));
    // every part inside its link's envelope, and those of links 2 and 3 inside the URDF's solids
    assert!(inside::outside(d.parts(), &d.envelopes).is_none());
    let mut checked = 0;
    for p in d.parts().filter(|p| p.link > 0) {
        for x in inside::corners(p) {
            let x = Vec3::new(x.x, x.y, x.z);
            assert!(inside_urdf_solid(p.link, &frames, &x, grow), "link {}: {p} corner {x:?}", p.link + 1);
            checked += 1;
        }
    }
    // measured: 4 steel blocks, 19.87 kg, on links 2 and 3
    assert!(checked >= 16, "{checked} corners");
}

#[test]
fn a_model_without_geometry_is_refused() {
    let puma = model::bundled("puma560").unwrap();
    let request = SimplifyRequest { envelope_geometry: true, ..SimplifyRequest::new(SimplifyTarget::CONSTANT) };
    let err = simplify(&puma, &request).unwrap_err();
    assert!(matches!(&err, Error::InvalidOption { what, .. } if what == "envelope source"), "{err}");
    let message = err.to_string();
    assert!(message.contains("'puma560'") && message.contains("no collision or visual geometry"), "{message}");
}

#[test]
fn meshes_without_volume_or_with_garbage_fall_back_without_panic() {
    let dir = tempfile::tempdir().unwrap();
    let path = fixture(dir.path(), 1.0);
    for garbage in [&b""[..], b"solid x\nvertex 1 2\n", &box_stl()[..100], b"\xff\xfe\x00garbage"] {
        std::fs::write(dir.path().join("meshes/tool.stl"), garbage).unwrap();
        let robot = load(&path);
        let g = geometry_envelopes(&robot, 0.1).unwrap();
        assert_eq!(g.envelopes[3], Envelope::defaults(&robot, 0.1)[3]);
        assert!(g.sources[3].warnings[0].contains("tool.stl"), "{:?}", g.sources[3]);
    }
    assert!(matches!(load(&path).links()[3].geometry[0].shape, Shape::Mesh { .. }));
}

#[test]
fn non_finite_geometry_is_refused_by_link_and_field() {
    let urdf = |geometry: &str| {
        format!(
            "<robot name=\"r\"><link name=\"base\"/>{}<link name=\"rod\">{}<visual>{geometry}</visual></link></robot>",
            joint("hinge", "base", "rod", 0.0, 0.0, "0 1 0"),
            inertial(1.0, 0.1, [0.01, 0.01, 0.001])
        )
    };
    for (geometry, field) in [
        ("<geometry><box size=\"nan 1 1\"/></geometry>", "<visual><geometry><box size>"),
        ("<geometry><cylinder radius=\"inf\" length=\"1\"/></geometry>", "<visual><geometry><cylinder>"),
        ("<origin xyz=\"0 nan 0\"/><geometry><sphere radius=\"1\"/></geometry>", "<visual><origin xyz>"),
        ("<geometry><mesh filename=\"a.stl\" scale=\"1 1 -inf\"/></geometry>", "<visual><geometry><mesh scale>"),
    ] {
        let err = model::urdf::parse_str(&urdf(geometry), "r.urdf", None).unwrap_err().to_string();
        assert!(err.contains("link 'rod'") && err.contains(field) && err.contains("not finite"), "{err}");
    }
    // finite ones load, degenerate sizes too (they only give no envelope)
    let spec = model::urdf::parse_str(&urdf("<geometry><box size=\"0 1 -1\"/></geometry>"), "r.urdf", None).unwrap();
    assert_eq!(spec.links[0].geometry[0].shape, Shape::Box([0.0, 1.0, -1.0]));
}
