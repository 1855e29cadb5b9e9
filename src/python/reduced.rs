//! Binding of the reduced models (`crate::model::parts`, `crate::model::reduced`): state names
//! of a set of parts, the reduced right-hand side, quantities along a trajectory and the run.
//! Parts cross the boundary as the list of present part names; nothing else is decided here.

use std::time::Instant;

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::import_exception;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::error::BindingError;
use super::solve::{params_from, solution_dict};
use super::watch::{guarded, SIGNAL_POLL};
use crate::model::mode::MODE_QUANTITY_NAMES;
use crate::model::reduced_run::{ObservableEval, ReducedQuantity};
use crate::model::{
    simulate_reduced, Mode, Parts, PartsError, Reduced, ReducedError, ReducedRunError,
};
use crate::ode::{Method, Options, Output, System};
use crate::simulate::{EventSpec, Friction};

import_exception!(stickslip.errors, OptionError);
import_exception!(stickslip.errors, EventError);

fn parts_error(e: &PartsError) -> PyErr {
    OptionError::new_err((e.to_string(), "parts"))
}

fn parts_from(names: &[String]) -> PyResult<Parts> {
    Parts::from_present(names).map_err(|e| parts_error(&e))
}

fn reduced_error(e: ReducedError) -> PyErr {
    match e {
        ReducedError::Param(p) => BindingError::from(p).into(),
        ReducedError::Parts(p) => parts_error(&p),
    }
}

/// The state names of the model with the present parts `parts`, in state order.
#[pyfunction(name = "reduced_state_names")]
pub fn reduced_state_names_py(parts: Vec<String>) -> PyResult<Vec<&'static str>> {
    Ok(parts_from(&parts)?.layout().names())
}

/// The right-hand side of the reduced model at reduced state `y`.
#[pyfunction(name = "reduced_rhs")]
pub fn reduced_rhs_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    parts: Vec<String>,
    y: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = params_from(&params)?;
    let sys = Reduced::new(p, parts_from(&parts)?).map_err(reduced_error)?;
    let y = y.as_slice()?.to_vec();
    if y.len() != sys.dim() {
        return Err(BindingError::Shape(format!(
            "y must have shape ({},), got ({},)",
            sys.dim(),
            y.len()
        ))
        .into());
    }
    let mut dydt = vec![0.0; sys.dim()];
    guarded("reduced_rhs", || sys.rhs(0.0, &y, &mut dydt))?;
    Ok(dydt.into_pyarray(py))
}

/// A state or observable of the reduced model along `ys` of shape `(m, n)`; with `modes` (from a
/// `friction="switch"` run) the friction forces and power of each row's mode, and `stick1`,
/// `stick2`.
#[pyfunction(name = "reduced_quantity")]
#[pyo3(signature = (params, parts, name, ys, modes=None))]
pub fn reduced_quantity_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    parts: Vec<String>,
    name: &str,
    ys: PyReadonlyArray2<'py, f64>,
    modes: Option<PyReadonlyArray1<'py, u64>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = params_from(&params)?;
    let sys = Reduced::new(p, parts_from(&parts)?).map_err(reduced_error)?;
    let n = sys.dim();
    let modes: Option<Vec<Mode>> = match &modes {
        Some(codes) => Some(
            codes
                .as_slice()?
                .iter()
                .map(|&c| {
                    Mode::from_code(c).ok_or_else(|| {
                        PyErr::from(BindingError::Shape(format!(
                            "modes: {c} is not a mode code"
                        )))
                    })
                })
                .collect::<PyResult<_>>()?,
        ),
        None => None,
    };
    if ys.ndim() != 2 || ys.shape()[1] != n || !ys.is_c_contiguous() {
        return Err(BindingError::Shape(format!(
            "states must be a C-contiguous (m, {n}) array, got shape {:?}",
            ys.shape()
        ))
        .into());
    }
    let rows = ys.shape()[0];
    if modes.as_ref().is_some_and(|m| m.len() != rows) {
        return Err(BindingError::Shape("modes must have one entry per row of ys".into()).into());
    }
    let flat = ys.as_slice()?;
    if let Some(block) = MODE_QUANTITY_NAMES.iter().position(|&q| q == name) {
        let Some(m) = modes else {
            return Err(PyValueError::new_err(format!(
                "'{name}' needs the modes of a friction=\"switch\" run"
            )));
        };
        let out: Vec<f64> = m
            .iter()
            .map(|mode| f64::from(u8::from(mode.0[block].is_stick())))
            .collect();
        return Ok(out.into_pyarray(py));
    }
    let q = ReducedQuantity::from_name(&sys.model, name).map_err(PyValueError::new_err)?;
    let eval = ObservableEval::new(&sys.model);
    let out: Vec<f64> = guarded("reduced_quantity", || {
        flat.chunks_exact(n)
            .enumerate()
            .map(|(k, y)| eval.eval(q, y, modes.as_ref().map(|m| m[k])))
            .collect()
    })?;
    Ok(out.into_pyarray(py))
}

/// Integrates the reduced model of `parts` from the reduced state `y0`; the same options and
/// result as `solve`.
#[pyfunction(name = "solve_reduced")]
#[pyo3(signature = (
    params, parts, t_span, y0, *, rtol, atol, t_eval=None, dense_output=false,
    max_step=f64::INFINITY, first_step=None, max_steps=100_000, events=Vec::new(),
    stiffness_interval=1000, stop_on_stiffness=false, event_scan=4, friction="tanh",
    method="dopri5"
))]
#[allow(clippy::too_many_arguments)]
pub fn solve_reduced_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    parts: Vec<String>,
    t_span: (f64, f64),
    y0: PyReadonlyArray1<'py, f64>,
    rtol: Vec<f64>,
    atol: Vec<f64>,
    t_eval: Option<PyReadonlyArray1<'py, f64>>,
    dense_output: bool,
    max_step: f64,
    first_step: Option<f64>,
    max_steps: u64,
    events: Vec<(String, f64, i32, bool)>,
    stiffness_interval: u64,
    stop_on_stiffness: bool,
    event_scan: usize,
    friction: &str,
    method: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params)?;
    let parts = parts_from(&parts)?;
    let friction = Friction::from_name(friction).ok_or_else(|| {
        BindingError::Option(
            "friction",
            format!(
                "friction must be one of {:?}, got '{friction}'",
                Friction::NAMES
            ),
        )
    })?;
    let method = Method::from_name(method).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        BindingError::Option(
            "method",
            format!("method must be one of {names:?}, got '{method}'"),
        )
    })?;
    let y0 = y0.as_slice()?.to_vec();
    let output = match &t_eval {
        Some(a) => Output::Times(a.as_slice()?.to_vec()),
        None => Output::Steps,
    };
    let opts = Options {
        rtol,
        atol,
        max_step,
        first_step,
        max_steps,
        stiffness_interval,
        stop_on_stiffness,
        event_scan,
        ..Options::for_method(method)
    };
    let specs: Vec<EventSpec> = events
        .into_iter()
        .map(|(name, level, direction, terminal)| EventSpec {
            name,
            level,
            direction,
            terminal,
        })
        .collect();
    let (result, signal) = py.detach(|| {
        let mut signal: Option<PyErr> = None;
        let mut last_poll = Instant::now();
        let mut interrupt = || {
            if last_poll.elapsed() < SIGNAL_POLL {
                return false;
            }
            last_poll = Instant::now();
            match Python::attach(|py| py.check_signals()) {
                Ok(()) => false,
                Err(e) => {
                    signal = Some(e);
                    true
                }
            }
        };
        let r = guarded("solve_reduced", || {
            simulate_reduced(
                &p,
                parts,
                friction,
                t_span,
                &y0,
                &opts,
                &output,
                &specs,
                dense_output,
                &mut interrupt,
            )
        });
        (r, signal)
    });
    if let Some(err) = signal {
        return Err(err);
    }
    let sol = result?.map_err(|e| match e {
        ReducedRunError::Simulate(s) => PyErr::from(BindingError::from(s)),
        ReducedRunError::Parts(p) => parts_error(&p),
        ReducedRunError::Event { .. } => EventError::new_err((e.to_string(), "events")),
    })?;
    solution_dict(py, sol, friction, t_span.1 >= t_span.0)
}

/// Seconds taken by `n` evaluations of the right-hand side at `y`, in a loop in Rust (for
/// `benches/reduced.py`: the cost of one evaluation without Python's call overhead). `parts`
/// `None` is the full model's own right-hand side (`crate::model::rhs`), a list the reduced
/// model of those parts (all of them: the reduced code on the full layout).
#[pyfunction(name = "time_rhs")]
#[pyo3(signature = (params, parts, y, n))]
pub fn time_rhs_py(
    py: Python<'_>,
    params: PyReadonlyArray1<'_, f64>,
    parts: Option<Vec<String>>,
    y: PyReadonlyArray1<'_, f64>,
    n: u64,
) -> PyResult<f64> {
    use std::hint::black_box;
    let p = params_from(&params)?;
    let y = y.as_slice()?.to_vec();
    let reduced = match &parts {
        Some(names) => Some(Reduced::new(p, parts_from(names)?).map_err(reduced_error)?),
        None => None,
    };
    let dim = reduced.as_ref().map_or(crate::model::N_STATES, |s| s.dim());
    if y.len() != dim {
        return Err(BindingError::Shape(format!("y must have shape ({dim},)")).into());
    }
    let mut dydt = vec![0.0; dim];
    let seconds = py.detach(|| {
        let start = Instant::now();
        for _ in 0..n {
            match &reduced {
                Some(sys) => sys.rhs(0.0, black_box(&y), &mut dydt),
                None => crate::model::rhs(&p, black_box(&y), &mut dydt),
            }
            black_box(&mut dydt);
        }
        start.elapsed().as_secs_f64()
    });
    Ok(seconds)
}
