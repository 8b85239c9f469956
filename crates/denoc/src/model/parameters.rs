//! The inertial parameters of a link: the one home of their order, their names and their
//! meaning.
//!
//! Two parameter sets describe the same body, and each has its own names so that a name
//! means one thing wherever denoc prints it (k is the 1-based link):
//!
//! | set | parameters | names | used by |
//! |---|---|---|---|
//! | **standard** (about the link-frame origin O_k) | m, h = m c, I_O | `m{k}`, `h{k}x`…, `IO{k}xx`… | numeric analysis, design, linear conditions |
//! | **as written** (about the mass centre C_k) | m, c, I_C | `m{k}`, `d{k}x`…, `I{k}xx`… | model files, symbolic models and analysis |
//!
//! The standard set is linear in the dynamics (every GIM element, gravity term and joint
//! force is linear in it; `docs/theory.md#standard-parameters`); the set as written is what
//! URDF and TOML files hold. They are related by `h = m c` and the parallel-axis theorem
//! `I_O = I_C + m (|c|² 1 − c cᵀ)`. Off-diagonal entries are entries of the inertia *matrix*
//! (`I_xy = −∫ x y dm`), as in [`Sym3`].

use crate::spatial::{SpatialInertia, Sym3, Vec3};
use crate::Robot;
use serde::Serialize;

/// One of the 10 standard inertial parameters of a link (about the link-frame origin).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum StandardParameter {
    /// Mass m (kg).
    M,
    /// First moment h_x = m c_x (kg·m).
    Hx,
    /// First moment h_y = m c_y (kg·m).
    Hy,
    /// First moment h_z = m c_z (kg·m).
    Hz,
    /// Inertia entry I_xx about the link-frame origin (kg·m²).
    Ixx,
    /// Inertia entry I_yy about the link-frame origin.
    Iyy,
    /// Inertia entry I_zz about the link-frame origin.
    Izz,
    /// Inertia entry I_xy about the link-frame origin (the matrix entry).
    Ixy,
    /// Inertia entry I_xz about the link-frame origin.
    Ixz,
    /// Inertia entry I_yz about the link-frame origin.
    Iyz,
}

/// The ten standard parameters of one link, in [`StandardParameter::ALL`] order:
/// (m, h_x, h_y, h_z, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz), inertia about the origin.
pub type LinkParameters = [f64; 10];

impl StandardParameter {
    /// The 10 parameters in the order of π_k.
    pub const ALL: [StandardParameter; 10] = [
        StandardParameter::M,
        StandardParameter::Hx,
        StandardParameter::Hy,
        StandardParameter::Hz,
        StandardParameter::Ixx,
        StandardParameter::Iyy,
        StandardParameter::Izz,
        StandardParameter::Ixy,
        StandardParameter::Ixz,
        StandardParameter::Iyz,
    ];

    /// Its name for link `link` (1-based): `m2`, `h2x`, `IO2xy` — `IO` for "inertia about the
    /// origin O", never to be read as the central inertia `I2xy` of a model file.
    ///
    /// ```
    /// use denoc::model::StandardParameter;
    /// let names: Vec<String> = StandardParameter::ALL.iter().map(|p| p.name(3)).collect();
    /// assert_eq!(names, ["m3", "h3x", "h3y", "h3z", "IO3xx", "IO3yy", "IO3zz", "IO3xy", "IO3xz", "IO3yz"]);
    /// ```
    pub fn name(self, link: usize) -> String {
        let suffix = match self {
            StandardParameter::M => return format!("m{link}"),
            StandardParameter::Hx => return format!("h{link}x"),
            StandardParameter::Hy => return format!("h{link}y"),
            StandardParameter::Hz => return format!("h{link}z"),
            StandardParameter::Ixx => "xx",
            StandardParameter::Iyy => "yy",
            StandardParameter::Izz => "zz",
            StandardParameter::Ixy => "xy",
            StandardParameter::Ixz => "xz",
            StandardParameter::Iyz => "yz",
        };
        format!("IO{link}{suffix}")
    }

    /// Whether it is a first moment (h_x, h_y or h_z).
    pub fn is_first_moment(self) -> bool {
        matches!(self, StandardParameter::Hx | StandardParameter::Hy | StandardParameter::Hz)
    }
}

/// The standard parameters of a spatial inertia (mass, first moment, inertia about the origin).
///
/// ```
/// use denoc::model::{standard_parameters_of, spatial_inertia_of};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let p = standard_parameters_of(&robot.spatial_inertias()[0]);
/// assert_eq!(p[0], 2.0); // the first rod's mass
/// assert_eq!(spatial_inertia_of(&p), robot.spatial_inertias()[0]);
/// ```
pub fn standard_parameters_of(si: &SpatialInertia) -> LinkParameters {
    let i = &si.inertia;
    [si.mass, si.h.x, si.h.y, si.h.z, i.xx, i.yy, i.zz, i.xy, i.xz, i.yz]
}

/// The spatial inertia with these standard parameters (inverse of [`standard_parameters_of`]).
///
/// ```
/// use denoc::model::{spatial_inertia_of, StandardParameter};
/// // a 2 kg point mass 0.5 m along x: h = (1, 0, 0), IO_yy = IO_zz = m x² = 0.5
/// let si = spatial_inertia_of(&[2.0, 1.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0]);
/// assert_eq!(si.com().x, 0.5);
/// assert!(si.inertia_about_com().max_abs() < 1e-15);
/// ```
pub fn spatial_inertia_of(p: &LinkParameters) -> SpatialInertia {
    SpatialInertia {
        mass: p[0],
        h: Vec3::new(p[1], p[2], p[3]),
        inertia: Sym3::new(p[4], p[5], p[6], p[7], p[8], p[9]),
    }
}

impl Robot {
    /// The standard parameters of every link, base to tip, about each compiled link-frame
    /// origin (the frames the kernels use: z along the joint axis).
    ///
    /// ```
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let pi = robot.standard_parameters();
    /// assert_eq!(pi.len(), 2);
    /// assert_eq!(pi[1][0], 1.5); // m2
    /// ```
    pub fn standard_parameters(&self) -> Vec<LinkParameters> {
        self.spatial_inertias().iter().map(standard_parameters_of).collect()
    }
}

/// The names of the ten parameters of `link` (0-based; names 1-based) *as written* in a model
/// file, about the mass centre: `m{k}`, `d{k}x..z` (mass centre), `I{k}xx..yz` (inertia about
/// the mass centre); the default names of [`crate::model::SymbolicModel::make_inertial_symbolic`].
///
/// ```
/// let names = denoc::model::written_parameter_names(2);
/// assert_eq!(names[0], "m3");
/// assert_eq!(names[3], "d3z");
/// assert_eq!(names[9], "I3yz");
/// ```
pub fn written_parameter_names(link: usize) -> [String; 10] {
    let k = link + 1;
    ["m_", "d_x", "d_y", "d_z", "I_xx", "I_yy", "I_zz", "I_xy", "I_xz", "I_yz"].map(|t| t.replace('_', &k.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_and_written_names_never_coincide() {
        for k in 1..=12 {
            let standard: Vec<String> = StandardParameter::ALL.iter().map(|p| p.name(k)).collect();
            for w in written_parameter_names(k - 1) {
                // only the mass means the same in both sets
                assert!(!standard.contains(&w) || w == format!("m{k}"), "{w}");
            }
        }
    }

    #[test]
    fn round_trip_on_every_bundled_link() {
        for name in ["puma560", "ur5", "panda", "stanford"] {
            let robot = crate::model::bundled(name).unwrap();
            for (si, p) in robot.spatial_inertias().iter().zip(robot.standard_parameters()) {
                assert_eq!(&spatial_inertia_of(&p), si, "{name}");
            }
        }
    }
}
