//! The parsers of `simplify`'s own arguments (`--link`, `--com-box`, `--com-ellipsoid`,
//! `--max-added-mass`, `--weight`, `--joints`, `--elements`, `--lump`, `--lump-at`,
//! `--target`) live in the library, [`denoc::design::simplify::options`], where the Python
//! package's keyword arguments use them too; here they are clap value parsers.

pub use denoc::design::simplify::options::{
    com_box_arg, com_ellipsoid_arg, element_list, envelope_option, joint_list, link_arg, lump_at_arg, lump_range,
    material_arg, max_added_mass_arg, shape_arg, target_arg, weight_arg, ElementList, Freedom, JointList, LumpAt,
    LumpRange, MaxAddedMass, PerLink,
};
