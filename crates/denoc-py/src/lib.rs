//! The Python module `denoc._denoc`, wrapped by the package `denoc` (`python/denoc/`).
//!
//! The Rust library `denoc` does the work; this crate only converts: NumPy arrays in and out
//! (`arrays`), the library's errors as the exceptions of `denoc.errors` (`errors`), and one
//! Python class or function per library capability.

mod analysis;
mod arrays;
mod derivatives;
mod design;
mod design_args;
mod design_text;
mod errors;
mod kernels;
mod report;
mod robot;
mod simulate;
mod simulation;
mod simulation_text;

use pyo3::prelude::*;

/// The native part of the `denoc` package.
#[pymodule]
fn _denoc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<robot::Robot>()?;
    m.add_function(wrap_pyfunction!(robot::load, m)?)?;
    m.add_function(wrap_pyfunction!(robot::loads, m)?)?;
    m.add_function(wrap_pyfunction!(robot::check, m)?)?;
    m.add_function(wrap_pyfunction!(robot::_unpickle_robot, m)?)?;
    m.add_function(wrap_pyfunction!(bundled_models, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(simulation::_unpickle_simulation, m)?)?;
    m.add_class::<analysis::Analysis>()?;
    m.add_class::<analysis::Element>()?;
    m.add_function(wrap_pyfunction!(analysis::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::analyze_inputs, m)?)?;
    m.add_class::<design::Design>()?;
    m.add_function(wrap_pyfunction!(design::simplify, m)?)?;
    m.add_function(wrap_pyfunction!(design::_unpickle_design, m)?)?;
    m.add_function(wrap_pyfunction!(report::report, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// The names of the bundled models, for :func:`denoc.load`.
#[pyfunction]
fn bundled_models() -> Vec<&'static str> {
    denoc::model::samples::names().to_vec()
}
