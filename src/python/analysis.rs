//! The binding of the dynamics analyses (`crate::analysis`): Lyapunov exponents, the flow
//! derivative, periodic orbits by shooting, and the Lyapunov map over parameter points. Each
//! function converts its arguments, runs the core with the interpreter lock released (watching
//! for Ctrl-C from this thread), and converts the result into a dict.

use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

use numpy::{
    Complex64, IntoPyArray, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::error::BindingError;
use super::solve::{guarded, params_from, state_from};
use crate::analysis::{
    lyapunov_map, model_divergence, model_flow_derivative, model_lyapunov, model_periodic_orbit,
    AnalysisError, DivergenceOptions, LyapunovOptions, MapMethod, ShootingOptions,
};
use crate::model::N_STATES;
use crate::ode::{Options, Stats};
use crate::simulate::{EventSpec, Friction};
use crate::sweep::Points;

/// How often the watching thread looks for Ctrl-C (as in `solve` and `sweep_chunk`).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

fn friction_from(name: &str) -> Result<Friction, BindingError> {
    Friction::from_name(name).ok_or_else(|| {
        BindingError::Option(
            "friction",
            format!(
                "friction must be one of {:?}, got '{name}'",
                Friction::NAMES
            ),
        )
    })
}

fn ode_options(rtol: Vec<f64>, atol: Vec<f64>, max_step: f64, max_steps: u64) -> Options {
    Options {
        rtol,
        atol,
        max_step,
        max_steps,
        ..Options::default()
    }
}

/// Runs `f` (given the cancel flag) on a helper thread while this thread watches for Ctrl-C:
/// Python's signal handlers run only on the main thread. A signal sets the flag, which the core
/// polls; the signal's exception is returned beside the result.
fn watched<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce(&AtomicBool) -> T + Send,
) -> (PyResult<T>, Option<PyErr>) {
    py.detach(|| {
        let cancel = AtomicBool::new(false);
        let watcher = thread::current();
        thread::scope(|s| {
            let worker = s.spawn(|| {
                let r = guarded(what, || f(&cancel));
                watcher.unpark();
                r
            });
            let mut signal = None;
            while !worker.is_finished() {
                thread::park_timeout(SIGNAL_POLL);
                if signal.is_none() && !worker.is_finished() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        signal = Some(e);
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
            }
            let r = worker.join().unwrap_or_else(|_| {
                Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "internal error: the analysis thread panicked",
                ))
            });
            (r, signal)
        })
    })
}

/// The result of a watched core call: the signal first, then the core's error.
fn finish<T>(r: (PyResult<Result<T, AnalysisError>>, Option<PyErr>)) -> PyResult<T> {
    let (result, signal) = r;
    if let Some(err) = signal {
        return Err(err);
    }
    Ok(result?.map_err(BindingError::from)?)
}

fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n_rhs", s.n_rhs)?;
    d.set_item("n_steps", s.n_steps)?;
    d.set_item("n_accepted", s.n_accepted)?;
    d.set_item("n_rejected", s.n_rejected)?;
    d.set_item("n_switches", s.n_switches)?;
    Ok(d)
}

/// The `k` largest Lyapunov exponents (Benettin) or the largest (two trajectories); a dict.
#[pyfunction(name = "lyapunov")]
#[pyo3(signature = (
    params, t_span, y0, *, rtol, atol, friction="tanh", method="variational", n_exponents=1,
    transient=0.0, renorm_interval=1.0, max_spread=12.0, history_points=400, trace=false,
    d0=1e-8, max_step=f64::INFINITY, max_steps=100_000_000
))]
#[allow(clippy::too_many_arguments)]
pub fn lyapunov_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    t_span: (f64, f64),
    y0: PyReadonlyArray1<'py, f64>,
    rtol: Vec<f64>,
    atol: Vec<f64>,
    friction: &str,
    method: &str,
    n_exponents: usize,
    transient: f64,
    renorm_interval: f64,
    max_spread: f64,
    history_points: usize,
    trace: bool,
    d0: f64,
    max_step: f64,
    max_steps: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params)?;
    let friction = friction_from(friction)?;
    let y0 = state_from(&y0, "y0")?;
    let ode = ode_options(rtol, atol, max_step, max_steps);
    let d = PyDict::new(py);
    match method {
        "variational" => {
            let opts = LyapunovOptions {
                n_exponents,
                transient,
                renorm_interval,
                max_spread,
                history_points,
                trace,
                ode,
            };
            let r = finish(watched(py, "lyapunov", |cancel| {
                let mut stop = || cancel.load(Ordering::Relaxed);
                model_lyapunov(&p, friction, t_span, &y0, &opts, &mut stop)
            }))?;
            let m = r.history_t.len();
            d.set_item("exponents", r.exponents.into_pyarray(py))?;
            d.set_item("history_t", r.history_t.into_pyarray(py))?;
            d.set_item(
                "history",
                r.history.into_pyarray(py).reshape([m, n_exponents])?,
            )?;
            d.set_item("trace_mean", r.trace_mean)?;
            d.set_item("t_start", r.t_start)?;
            d.set_item("t_end", r.t_end)?;
            d.set_item("y_end", r.y_end.into_pyarray(py))?;
            d.set_item("n_renorm", r.n_renorm)?;
            d.set_item("n_redone", r.n_redone)?;
            d.set_item("n_unresolved", r.n_unresolved)?;
            d.set_item("stats", stats_dict(py, &r.stats)?)?;
        }
        "divergence" => {
            let opts = DivergenceOptions {
                d0,
                renorm_interval,
                transient,
                history_points,
                ode,
            };
            let r = finish(watched(py, "lyapunov", |cancel| {
                let mut stop = || cancel.load(Ordering::Relaxed);
                model_divergence(&p, friction, t_span, &y0, &opts, &mut stop)
            }))?;
            let m = r.history_t.len();
            d.set_item("exponents", vec![r.exponent].into_pyarray(py))?;
            d.set_item("history_t", r.history_t.into_pyarray(py))?;
            d.set_item("history", r.history.into_pyarray(py).reshape([m, 1])?)?;
            d.set_item("trace_mean", py.None())?;
            d.set_item("t_start", r.t_start)?;
            d.set_item("t_end", r.t_end)?;
            d.set_item("y_end", r.y_end.into_pyarray(py))?;
            d.set_item("n_renorm", r.n_renorm)?;
            d.set_item("n_redone", 0)?;
            d.set_item("n_unresolved", 0)?;
            d.set_item("stats", stats_dict(py, &r.stats)?)?;
        }
        other => {
            return Err(BindingError::Option(
                "method",
                format!("method must be 'variational' or 'divergence', got '{other}'"),
            )
            .into())
        }
    }
    Ok(d)
}

/// The flow `phi_T(y0)` and its derivative `d phi_T / d y0` over `t_span`; a dict.
#[pyfunction(name = "flow_derivative")]
#[pyo3(signature = (
    params, t_span, y0, *, rtol, atol, friction="tanh", max_step=f64::INFINITY,
    max_steps=100_000_000
))]
#[allow(clippy::too_many_arguments)]
pub fn flow_derivative_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    t_span: (f64, f64),
    y0: PyReadonlyArray1<'py, f64>,
    rtol: Vec<f64>,
    atol: Vec<f64>,
    friction: &str,
    max_step: f64,
    max_steps: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params)?;
    let friction = friction_from(friction)?;
    let y0 = state_from(&y0, "y0")?;
    let ode = ode_options(rtol, atol, max_step, max_steps);
    let r = finish(watched(py, "flow_derivative", |cancel| {
        let mut stop = || cancel.load(Ordering::Relaxed);
        model_flow_derivative(&p, friction, t_span, &y0, &ode, &mut stop)
    }))?;
    let d = PyDict::new(py);
    d.set_item("y", r.y.into_pyarray(py))?;
    d.set_item("m", r.m.into_pyarray(py).reshape([N_STATES, N_STATES])?)?;
    d.set_item("trace_integral", r.trace_integral)?;
    d.set_item("stats", stats_dict(py, &r.stats)?)?;
    Ok(d)
}

/// A periodic orbit through the section `(quantity, level, direction)` by shooting; a dict.
#[pyfunction(name = "periodic_orbit")]
#[pyo3(signature = (
    params, y0, section, *, rtol, atol, friction="tanh", n_returns=1, max_return_time=100.0,
    tol=1e-8, max_iter=20, max_step=f64::INFINITY, max_steps=100_000_000
))]
#[allow(clippy::too_many_arguments)]
pub fn periodic_orbit_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    y0: PyReadonlyArray1<'py, f64>,
    section: (String, f64, i32),
    rtol: Vec<f64>,
    atol: Vec<f64>,
    friction: &str,
    n_returns: usize,
    max_return_time: f64,
    tol: f64,
    max_iter: usize,
    max_step: f64,
    max_steps: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params)?;
    let friction = friction_from(friction)?;
    let y0 = state_from(&y0, "y0")?;
    let (name, level, direction) = section;
    let spec = EventSpec {
        name,
        level,
        direction,
        terminal: false,
    };
    let opts = ShootingOptions {
        n_returns,
        max_return_time,
        tol,
        max_iter,
        ode: ode_options(rtol, atol, max_step, max_steps),
    };
    let r = finish(watched(py, "periodic_orbit", |cancel| {
        let mut stop = || cancel.load(Ordering::Relaxed);
        model_periodic_orbit(&p, friction, &y0, &spec, &opts, &mut stop)
    }))?;
    let d = PyDict::new(py);
    let mu: Vec<Complex64> = r
        .multipliers
        .iter()
        .map(|z| Complex64::new(z.re, z.im))
        .collect();
    d.set_item("y0", r.y0.into_pyarray(py))?;
    d.set_item("t0", r.t0)?;
    d.set_item("period", r.period)?;
    d.set_item(
        "monodromy",
        r.monodromy.into_pyarray(py).reshape([N_STATES, N_STATES])?,
    )?;
    d.set_item("multipliers", mu.into_pyarray(py))?;
    d.set_item("trivial", r.trivial)?;
    d.set_item("stable", r.stable)?;
    d.set_item("trace_integral", r.trace_integral)?;
    d.set_item("residual", r.residual)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("stats", stats_dict(py, &r.stats)?)?;
    Ok(d)
}

/// The exponents at every row of a table of parameter overrides, in parallel; a dict of arrays.
#[pyfunction(name = "lyapunov_map")]
#[pyo3(signature = (
    params, y0, param_index, param_values, t_span, *, rtol, atol, friction="tanh",
    method="variational", n_exponents=1, transient=0.0, renorm_interval=1.0, max_spread=12.0,
    d0=1e-8, max_step=f64::INFINITY, max_steps=100_000_000, threads=None
))]
#[allow(clippy::too_many_arguments)]
pub fn lyapunov_map_py<'py>(
    py: Python<'py>,
    params: PyReadonlyArray1<'py, f64>,
    y0: PyReadonlyArray1<'py, f64>,
    param_index: Vec<usize>,
    param_values: PyReadonlyArray2<'py, f64>,
    t_span: (f64, f64),
    rtol: Vec<f64>,
    atol: Vec<f64>,
    friction: &str,
    method: &str,
    n_exponents: usize,
    transient: f64,
    renorm_interval: f64,
    max_spread: f64,
    d0: f64,
    max_step: f64,
    max_steps: u64,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(&params)?;
    let friction = friction_from(friction)?;
    let y0 = state_from(&y0, "y0")?;
    if !param_values.is_c_contiguous() || param_values.shape()[1] != param_index.len() {
        return Err(BindingError::Shape(format!(
            "param_values must be a C-contiguous (n, {}) array",
            param_index.len()
        ))
        .into());
    }
    let n = param_values.shape()[0];
    let values = param_values
        .as_slice()
        .map_err(|_| BindingError::Shape("param_values must be C-contiguous".into()))?
        .to_vec();
    let points = Points::new(p, y0, param_index, values, Vec::new(), Vec::new(), n)
        .map_err(BindingError::from)?;
    let ode = ode_options(rtol, atol, max_step, max_steps);
    let spec = match method {
        "variational" => MapMethod::Variational(LyapunovOptions {
            n_exponents,
            transient,
            renorm_interval,
            max_spread,
            history_points: 0,
            trace: false,
            ode,
        }),
        "divergence" => MapMethod::Divergence(DivergenceOptions {
            d0,
            renorm_interval,
            transient,
            history_points: 0,
            ode,
        }),
        other => {
            return Err(BindingError::Option(
                "method",
                format!("method must be 'variational' or 'divergence', got '{other}'"),
            )
            .into())
        }
    };
    let k = spec.n_exponents();
    let found = finish(watched(py, "lyapunov_map", |cancel| {
        lyapunov_map(&points, friction, t_span, &spec, threads, cancel)
    }))?;
    let mut exponents = Vec::with_capacity(n * k);
    let (mut status, mut message, mut nfev) = (Vec::new(), Vec::new(), Vec::new());
    for point in found {
        exponents.extend_from_slice(&point.exponents);
        status.push(point.status.code());
        message.push(point.message);
        nfev.push(point.n_rhs);
    }
    let d = PyDict::new(py);
    d.set_item("exponents", exponents.into_pyarray(py).reshape([n, k])?)?;
    d.set_item("status", status.into_pyarray(py))?;
    d.set_item("message", message)?;
    d.set_item("nfev", nfev.into_pyarray(py))?;
    Ok(d)
}
