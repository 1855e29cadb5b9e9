//! [`Variational`]: a system together with `k` tangent vectors, as one ODE for the integrator.
//!
//! The state `y` of dimension `n` and tangent vectors `v_1..v_k` obey
//!
//! ```text
//! y' = f(t, y),    v_j' = J(t, y) v_j,    (optionally) s' = trace J(t, y)
//! ```
//!
//! (the variational equations, HNW I, Sec. I.14). Integrating them with the trajectory by the
//! same adaptive method means that one error control covers both, and that the tangent vectors
//! see exactly the trajectory that is reported. The extra component `s` accumulates the
//! phase-space contraction `int trace J dt`, which by Liouville's formula equals the growth of
//! `ln |det|` of the full set of tangent vectors, hence the sum of all Lyapunov exponents times
//! the elapsed time: an independent check of Benettin's bookkeeping.
//!
//! Switching surfaces of the underlying system are switching surfaces of this one; at a crossing
//! the tangent vectors are corrected by the saltation matrix ([`crate::analysis::saltation`]),
//! which is the identity where the vector field is continuous.
//!
//! Layout: `[y (n), v_1 (n), ..., v_k (n), s (if traced)]`.

use std::cell::RefCell;

use super::jacobian::Jacobian;
use super::saltation::{apply_saltation, surface_gradient};
use crate::ode::System;

/// Scratch buffers, so that the right-hand side does not allocate.
#[derive(Debug, Clone)]
struct Scratch {
    jac: Vec<f64>,
    f_minus: Vec<f64>,
    f_plus: Vec<f64>,
    grad: Vec<f64>,
    y_tmp: Vec<f64>,
    g_tmp: Vec<f64>,
}

/// A system `S` with `k` tangent vectors (and optionally the integral of the Jacobian's trace).
#[derive(Debug)]
pub struct Variational<S> {
    sys: S,
    n: usize,
    k: usize,
    trace: bool,
    use_jvp: bool,
    scratch: RefCell<Scratch>,
}

impl<S: Jacobian> Variational<S> {
    /// `sys` with `k` tangent vectors; `trace` adds the component `int trace J dt`.
    pub fn new(sys: S, k: usize, trace: bool) -> Self {
        let n = sys.dim();
        let m = sys.n_switches();
        // k directional derivatives cost about 2k right-hand sides; one full dual Jacobian about
        // n of them plus the k matrix-vector products. The trace needs the full matrix anyway.
        let use_jvp = sys.cheap_jvp() && !trace && 2 * k < n;
        Self {
            sys,
            n,
            k,
            trace,
            use_jvp,
            scratch: RefCell::new(Scratch {
                jac: vec![0.0; if use_jvp { 0 } else { n * n }],
                f_minus: vec![0.0; n],
                f_plus: vec![0.0; n],
                grad: vec![0.0; n],
                y_tmp: vec![0.0; n],
                g_tmp: vec![0.0; m],
            }),
        }
    }

    /// The underlying system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// Dimension `n` of the underlying system.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of tangent vectors `k`.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The full initial vector from a state `y` (length `n`) and `k` tangent vectors stored
    /// consecutively in `vectors` (length `n k`); the trace integral starts at 0.
    ///
    /// # Panics
    ///
    /// If the lengths do not match.
    pub fn pack(&self, y: &[f64], vectors: &[f64]) -> Vec<f64> {
        assert_eq!(y.len(), self.n, "Variational::pack: state length");
        assert_eq!(
            vectors.len(),
            self.n * self.k,
            "Variational::pack: vectors length"
        );
        let mut out = Vec::with_capacity(self.dim());
        out.extend_from_slice(y);
        out.extend_from_slice(vectors);
        if self.trace {
            out.push(0.0);
        }
        out
    }

    /// Splits a full vector into `(state, tangent vectors, trace integral)`; the last is 0 when
    /// the trace is not integrated.
    pub fn unpack<'v>(&self, full: &'v [f64]) -> (&'v [f64], &'v [f64], f64) {
        let (y, rest) = full.split_at(self.n);
        let (v, rest) = rest.split_at(self.n * self.k);
        (y, v, rest.first().copied().unwrap_or(0.0))
    }
}

impl<S: Jacobian> System for Variational<S> {
    fn dim(&self) -> usize {
        self.n * (1 + self.k) + usize::from(self.trace)
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.n;
        let (x, rest) = y.split_at(n);
        let (dx, drest) = dydt.split_at_mut(n);
        let (v, _) = rest.split_at(n * self.k);
        let (dv, dtrace) = drest.split_at_mut(n * self.k);
        if self.use_jvp {
            self.sys.rhs(t, x, dx);
            for (vj, dvj) in v.chunks_exact(n).zip(dv.chunks_exact_mut(n)) {
                self.sys.tangent_jvp(t, x, vj, dvj);
            }
            return;
        }
        let mut scratch = self.scratch.borrow_mut();
        let jac = &mut scratch.jac;
        self.sys.tangent_rhs_and_jacobian(t, x, dx, jac);
        for (vj, dvj) in v.chunks_exact(n).zip(dv.chunks_exact_mut(n)) {
            for (row, o) in jac.chunks_exact(n).zip(dvj.iter_mut()) {
                *o = row.iter().zip(vj).map(|(a, b)| a * b).sum();
            }
        }
        if let Some(s) = dtrace.first_mut() {
            *s = (0..n).map(|i| jac[i * n + i]).sum();
        }
    }

    fn n_switches(&self) -> usize {
        self.sys.n_switches()
    }

    fn switches(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.sys.switches(t, &y[..self.n], out)
    }

    fn start(&self, t: f64, y: &mut [f64]) {
        self.sys.start(t, &mut y[..self.n])
    }

    fn on_switch(&self, index: usize, sign: i32, t: f64, y: &mut [f64]) {
        let n = self.n;
        let (x, rest) = y.split_at_mut(n);
        let mut guard = self.scratch.borrow_mut();
        let s = &mut *guard;
        // The far side of the surface, still with the old mode: f-, and the surface's normal.
        self.sys.rhs(t, x, &mut s.f_minus);
        let dg_dt = surface_gradient(
            &self.sys,
            index,
            t,
            x,
            &mut s.grad,
            &mut s.y_tmp,
            &mut s.g_tmp,
        );
        self.sys.on_switch(index, sign, t, x);
        self.sys.rhs(t, x, &mut s.f_plus);
        apply_saltation(
            &s.f_minus,
            &s.f_plus,
            &s.grad,
            dg_dt,
            &mut rest[..n * self.k],
        );
    }

    fn mode(&self) -> u64 {
        self.sys.mode()
    }

    fn check_state(&self, t: f64, y: &[f64]) -> Result<(), String> {
        self.sys.check_state(t, &y[..self.n])
    }
}
