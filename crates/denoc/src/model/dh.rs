//! Denavit–Hartenberg tables, standard (distal) and modified (Craig, proximal), compiled to
//! denoc's joint form "fixed placement, then motion about/along local z".

use super::{Inertial, JointSpec, Limits, LinkSpec, RobotSpec};
use crate::scalar::exact_cos_sin;
use crate::spatial::{JointKind, Mat3, TwistPropagation, Vec3};
use serde::{Deserialize, Serialize};

/// Which DH convention a table follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard (distal) DH: `ᶦ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`; frame i sits at the far
    /// end of link i and joint i moves about z_{i−1}. Link mass properties are given in
    /// frame i (the Robotics Toolbox convention).
    Standard,
    /// Modified DH (Craig): `ᶦ⁻¹Tᵢ = Rx(αᵢ₋₁) Tx(aᵢ₋₁) Rz(θᵢ) Tz(dᵢ)`; frame i sits on joint
    /// axis i. Row i holds (aᵢ₋₁, αᵢ₋₁, dᵢ, θᵢ). Mass properties are given in frame i.
    Modified,
}

/// One row of a DH table. For a revolute joint θ = q + `theta`, for a prismatic one
/// d = q + `d`; lengths in metres, angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhRow {
    /// Link length a (metres).
    pub a: f64,
    /// Link twist α (radians).
    pub alpha: f64,
    /// Link offset d (metres); the offset of q for a prismatic joint.
    pub d: f64,
    /// Joint angle θ (radians); the offset of q for a revolute joint.
    pub theta: f64,
    /// Revolute or prismatic.
    pub kind: JointKind,
}

/// A DH table with its convention.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: DhConvention,
    /// One row per joint, base to tip.
    pub rows: Vec<DhRow>,
}

/// `Tx(a) Rx(α) Tz(d) Rz(θ)`: rotation `Rx(α) Rz(θ)`, translation `(a, −sin α · d, cos α · d)`.
fn x_then_z(a: f64, alpha: f64, d: f64, theta: f64) -> TwistPropagation {
    let (ca, sa) = exact_cos_sin(alpha);
    let (ct, st) = exact_cos_sin(theta);
    let rotation = Mat3::rot_x(ca, sa).mul_mat(&Mat3::rot_z(ct, st));
    TwistPropagation::new(rotation, Vec3::new(a, -sa * d, ca * d))
}

/// One link's DH data besides the row: name, mass properties (in the convention's link
/// frame) and limits.
#[derive(Clone, Debug, PartialEq)]
pub struct DhLink {
    /// Joint name.
    pub joint: String,
    /// Link name.
    pub link: String,
    /// Mass properties in DH frame i.
    pub inertial: Inertial<f64>,
    /// Limits of q.
    pub limits: Option<Limits>,
}

impl DhTable {
    /// Build the robot spec of this table. `links[i]` carries the names and mass
    /// properties of link i + 1 (given in DH frame i + 1 of the table's convention).
    ///
    /// ```
    /// use denoc::model::{dh::*, Inertial};
    /// use denoc::spatial::{JointKind, Sym3, Vec3};
    /// // a pendulum: one 1 m link with 2 kg at its far end, i.e. at the origin of DH frame 1
    /// let row = DhRow { a: 1.0, alpha: 0.0, d: 0.0, theta: 0.0, kind: JointKind::Revolute };
    /// let table = DhTable { convention: DhConvention::Standard, rows: vec![row] };
    /// let tiny = Sym3::new(1e-6, 1e-6, 1e-6, 0.0, 0.0, 0.0);
    /// let inertial = Inertial { mass: 2.0, com: Vec3::zero(), inertia: tiny };
    /// let link = DhLink { joint: "hinge".into(), link: "bob".into(), inertial, limits: None };
    /// let spec = table.to_spec("pendulum", "example", &[link], Vec3::new(0.0, -9.81, 0.0));
    /// // the mass centre moves from DH frame 1 to the link's frame on joint axis 1
    /// assert!((&spec.links[0].inertial.com - &Vec3::new(1.0, 0.0, 0.0)).max_abs() < 1e-15);
    /// let robot = denoc::Robot::new(spec).unwrap();
    /// let mut ws = denoc::dynamics::Workspace::new(&robot);
    /// let g = denoc::dynamics::gravity(&robot, &mut ws, &[0.0]).unwrap();
    /// assert!((g[0] - 2.0 * 9.81 * 1.0).abs() < 1e-12); // held out horizontally: m g a
    /// ```
    pub fn to_spec(&self, name: &str, source: &str, links: &[DhLink], gravity: Vec3) -> RobotSpec {
        let mut joints = Vec::with_capacity(self.rows.len());
        let mut link_specs = Vec::with_capacity(self.rows.len());
        for (i, (row, link)) in self.rows.iter().zip(links).enumerate() {
            let (placement, inertial) = match self.convention {
                DhConvention::Standard => {
                    // Body frame of link i: frame i−1 turned by θ and shifted by d, i.e. on
                    // joint axis i; frame i−1 is Tx(a_{i−1}) Rx(α_{i−1}) from body i−1.
                    let (a_prev, alpha_prev) =
                        if i == 0 { (0.0, 0.0) } else { (self.rows[i - 1].a, self.rows[i - 1].alpha) };
                    let placement = x_then_z(a_prev, alpha_prev, row.d, row.theta);
                    // Mass properties move from frame i = body · Tx(a_i) Rx(α_i) to the body frame.
                    let (ca, sa) = exact_cos_sin(row.alpha);
                    let r = Mat3::rot_x(ca, sa);
                    let com = &r.mul_vec(&link.inertial.com) + &Vec3::new(row.a, 0.0, 0.0);
                    let inertia = link.inertial.inertia.rotated(&r);
                    (placement, Inertial { mass: link.inertial.mass, com, inertia })
                }
                DhConvention::Modified => (x_then_z(row.a, row.alpha, row.d, row.theta), link.inertial.clone()),
            };
            joints.push(JointSpec {
                name: link.joint.clone(),
                kind: row.kind,
                placement,
                axis: Vec3::unit_z(),
                limits: link.limits,
            });
            link_specs.push(LinkSpec { name: link.link.clone(), inertial, geometry: Vec::new() });
        }
        RobotSpec {
            name: name.to_string(),
            source: source.to_string(),
            base: "base".to_string(),
            gravity,
            joints,
            links: link_specs,
            dh: Some(self.clone()),
        }
    }

    /// The mass properties of link `i` (0-based) back in the frame the table writes them in
    /// (DH frame i + 1 of the convention), from the body frame on joint axis i + 1 that
    /// [`DhTable::to_spec`] puts them in: the inverse of its change of frame. For modified
    /// DH the two frames are the same.
    ///
    /// ```
    /// let spec = denoc::model::bundled_spec("puma560").unwrap();
    /// let dh = spec.dh.as_ref().unwrap();
    /// // PUMA link 3 as the file writes it: r = (−0.0203, −0.0141, 0.070) m in DH frame 3
    /// let written = dh.inertial_as_written(2, &spec.links[2].inertial);
    /// let want = [-0.0203, -0.0141, 0.070];
    /// assert!(written.com.to_array().iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15));
    /// ```
    pub fn inertial_as_written(&self, i: usize, body: &Inertial<f64>) -> Inertial<f64> {
        match self.convention {
            DhConvention::Standard => {
                let row = &self.rows[i];
                let (ca, sa) = exact_cos_sin(row.alpha);
                let r = Mat3::rot_x(ca, sa);
                let com = r.tr_mul_vec(&(&body.com - &Vec3::new(row.a, 0.0, 0.0)));
                Inertial { mass: body.mass, com, inertia: body.inertia.rotated_tr(&r) }
            }
            DhConvention::Modified => body.clone(),
        }
    }
}

#[cfg(test)]
mod written_frame_tests {
    use super::*;
    use crate::spatial::{JointKind, Sym3};

    #[test]
    fn inertial_as_written_inverts_to_spec_for_both_conventions() {
        let inertia = Sym3::new(0.3, 0.2, 0.25, 0.01, -0.02, 0.03);
        let written = Inertial { mass: 1.5, com: Vec3::new(0.1, -0.2, 0.3), inertia: inertia.clone() };
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            let rows = vec![
                DhRow { a: 0.4, alpha: 0.7, d: 0.1, theta: 0.2, kind: JointKind::Revolute },
                DhRow { a: -0.3, alpha: -1.1, d: 0.5, theta: -0.4, kind: JointKind::Revolute },
            ];
            let table = DhTable { convention, rows };
            let links: Vec<DhLink> = (0..2)
                .map(|i| DhLink {
                    joint: format!("j{i}"),
                    link: format!("l{i}"),
                    inertial: written.clone(),
                    limits: None,
                })
                .collect();
            let spec = table.to_spec("t", "test", &links, Vec3::zero());
            for i in 0..2 {
                let back = table.inertial_as_written(i, &spec.links[i].inertial);
                assert!((&back.com - &written.com).max_abs() < 1e-15, "{convention:?}");
                let d = [back.inertia.xx - inertia.xx, back.inertia.xy - inertia.xy, back.inertia.yz - inertia.yz];
                assert!(d.iter().all(|x| x.abs() < 1e-15), "{convention:?}: {d:?}");
            }
            if convention == DhConvention::Standard {
                // the body frame differs from DH frame i here, so the test is not an identity
                assert!((&spec.links[0].inertial.com - &written.com).max_abs() > 0.1);
            }
        }
    }
}
