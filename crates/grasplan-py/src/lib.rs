//! `grasplan._grasplan`: the Python extension module of the `grasplan` package, a thin
//! binding over the `grasplan` library (no algorithm here). It converts at the edge: numpy
//! arrays and Python values in, checked ([`arrays`]); library calls with the GIL released;
//! numpy arrays and small frozen classes out; every library error mapped to the
//! `grasplan.Error` hierarchy ([`errors`]). The pure-Python package (`python/grasplan`)
//! re-exports it.

mod arrays;
mod batch;
mod errors;
mod mesh;
mod plan;
mod problem;
mod quality;

use pyo3::prelude::*;

#[pymodule]
fn _grasplan(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("InputError", errors::input_error_type(py)?)?;
    m.add("PlanError", py.get_type::<errors::PlanError>())?;
    m.add_function(wrap_pyfunction!(plan::plan_scene, m)?)?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<problem::Problem>()?;
    m.add_class::<plan::Optimum>()?;
    m.add_class::<plan::Grasp>()?;
    m.add_function(wrap_pyfunction!(quality::evaluate_contacts, m)?)?;
    m.add_class::<quality::Quality>()?;
    m.add_class::<mesh::Mesh>()?;
    m.add_function(wrap_pyfunction!(batch::_batch_load, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_folder, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_plan, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_finished, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_write_report, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_write_table, m)?)?;
    Ok(())
}
