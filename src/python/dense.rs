//! `DenseSolution`: the continuous solution of a run as a Python callable (`sol.sol(t)`).

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::ode::{DenseKind, DenseOutput};

/// Piecewise polynomial interpolant of a run: each step's continuous extension (DOPRI5's
/// quartic, DOP853's degree-7 one, RODAS's cubic), tagged with its kind.
#[pyclass(module = "stickslip._core", name = "DenseSolution", frozen)]
pub struct DenseSolution {
    pub(crate) inner: DenseOutput,
}

#[pymethods]
impl DenseSolution {
    /// Rebuilds from `parts()` (used by pickling); without `kinds` every segment is DOPRI5's.
    #[staticmethod]
    #[pyo3(signature = (n, t_start, t_end, h, r, kinds=None))]
    fn from_parts(
        n: usize,
        t_start: Vec<f64>,
        t_end: Vec<f64>,
        h: Vec<f64>,
        r: Vec<f64>,
        kinds: Option<Vec<u8>>,
    ) -> PyResult<Self> {
        let kinds = match kinds {
            Some(codes) => codes
                .into_iter()
                .map(DenseKind::from_code)
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| PyValueError::new_err("unknown dense-output kind"))?,
            None => vec![DenseKind::Dopri5; h.len()],
        };
        DenseOutput::from_parts_with_kinds(n, t_start, t_end, h, r, kinds)
            .map(|inner| Self { inner })
            .ok_or_else(|| PyValueError::new_err("inconsistent dense-output parts"))
    }

    /// `(n, t_start, t_end, h, r, kinds)`.
    #[allow(clippy::type_complexity)]
    fn parts(&self) -> (usize, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<u8>) {
        let (a, b, h, r) = self.inner.parts();
        let kinds = self.inner.kinds().iter().map(|k| k.code()).collect();
        (
            self.inner.dim(),
            a.to_vec(),
            b.to_vec(),
            h.to_vec(),
            r.to_vec(),
            kinds,
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let ctor = slf.getattr("from_parts")?;
        let args = slf.call_method0("parts")?;
        Ok((ctor, args))
    }

    /// The covered interval `(t_first, t_last)`.
    #[getter]
    fn span(&self) -> Option<(f64, f64)> {
        self.inner.span()
    }

    /// Number of segments (accepted steps).
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// States at the times `t` (1-D array): shape `(n, len(t))`.
    fn eval<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let times = t.as_slice()?;
        // Every time is checked before anything is allocated, so that an absurd object (built
        // by `from_parts`) is an error, not an allocation failure.
        if let Some(&bad) = times.iter().find(|&&tj| !self.inner.contains(tj)) {
            return Err(self.outside(bad));
        }
        let n = self.inner.dim();
        let m = times.len();
        // Row-major (n x m): row i is component i at every requested time.
        let mut out = vec![0.0; n * m];
        let mut col = vec![0.0; n];
        for (j, &tj) in times.iter().enumerate() {
            self.inner.eval(tj, &mut col);
            for (i, v) in col.iter().enumerate() {
                out[i * m + j] = *v;
            }
        }
        out.into_pyarray(py).reshape([n, m])
    }

    /// State at one time `t`: shape `(n,)`.
    fn eval_one<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if !self.inner.contains(t) {
            return Err(self.outside(t));
        }
        let mut out = vec![0.0; self.inner.dim()];
        self.inner.eval(t, &mut out);
        Ok(out.into_pyarray(py))
    }
}

impl DenseSolution {
    fn outside(&self, t: f64) -> PyErr {
        match self.inner.span() {
            Some((a, b)) => {
                PyValueError::new_err(format!("t = {t} is outside the solution's span [{a}, {b}]"))
            }
            None => {
                PyValueError::new_err(format!("t = {t} is outside the solution's span (empty)"))
            }
        }
    }
}
