//! Dense linear algebra this crate writes itself, each with the reason nalgebra's routine is
//! not used: the singular value decomposition ([`svd`]), the symmetric eigensolver
//! ([`symmetric_eigen`]) and the square-root-free LDLᵀ / UDUᵀ factorizations ([`ldl`], [`Udu`]).
//!
//! Each module documents the nalgebra problem it works around, and its tests include a canary
//! that shows the problem on nalgebra 0.33 and fails once upstream fixes it (then the module can
//! go). The LDLᵀ is here because it must run in place on preallocated buffers.

mod eigen;
mod ldl;
mod svd;

pub use eigen::symmetric_eigen;
pub use ldl::{ldl, ldl_solve, Udu, PIVOT_RTOL};
pub use svd::{svd, Svd};
