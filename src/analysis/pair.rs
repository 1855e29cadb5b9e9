//! [`Pair`]: two copies of a system integrated side by side as one ODE.
//!
//! The two-trajectory (Benettin divergence) estimate of the largest Lyapunov exponent follows a
//! reference and a perturbed trajectory. Integrating them as one system of dimension `2n` gives
//! both the same step sequence, so their integration errors are nearly equal and cancel in the
//! difference that is measured; two separate runs would leave a noise floor of the order of the
//! tolerance in the separation. Each copy keeps its own discrete mode (hybrid systems hold it
//! in the system value, so the two copies must be two values, not one value twice), and each
//! copy's switching surfaces are switching surfaces of the pair.

use crate::ode::System;

/// Two copies of a system side by side; state `[y_a (n), y_b (n)]`.
#[derive(Debug, Clone, Copy)]
pub struct Pair<'s, S: ?Sized> {
    a: &'s S,
    b: &'s S,
}

impl<'s, S: System + ?Sized> Pair<'s, S> {
    /// The pair of `a` and `b`, two values of the same system (for a hybrid system, two
    /// separate values, each holding its own mode).
    ///
    /// # Panics
    ///
    /// If the dimensions differ.
    pub fn new(a: &'s S, b: &'s S) -> Self {
        assert_eq!(
            a.dim(),
            b.dim(),
            "Pair: both copies must have the same dimension"
        );
        Self { a, b }
    }
}

impl<S: System + ?Sized> System for Pair<'_, S> {
    fn dim(&self) -> usize {
        2 * self.a.dim()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.a.dim();
        let (ya, yb) = y.split_at(n);
        let (da, db) = dydt.split_at_mut(n);
        self.a.rhs(t, ya, da);
        self.b.rhs(t, yb, db);
    }

    fn n_switches(&self) -> usize {
        self.a.n_switches() + self.b.n_switches()
    }

    fn switches(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let (n, m) = (self.a.dim(), self.a.n_switches());
        let (oa, ob) = out.split_at_mut(m);
        self.a.switches(t, &y[..n], oa);
        self.b.switches(t, &y[n..], ob);
    }

    fn start(&self, t: f64, y: &mut [f64]) {
        let n = self.a.dim();
        let (ya, yb) = y.split_at_mut(n);
        self.a.start(t, ya);
        self.b.start(t, yb);
    }

    fn on_switch(&self, index: usize, sign: i32, t: f64, y: &mut [f64]) {
        let (n, m) = (self.a.dim(), self.a.n_switches());
        let (ya, yb) = y.split_at_mut(n);
        if index < m {
            self.a.on_switch(index, sign, t, ya);
        } else {
            self.b.on_switch(index - m, sign, t, yb);
        }
    }

    fn mode(&self) -> u64 {
        // Distinct for distinct pairs of (small) mode codes.
        self.a.mode() ^ self.b.mode().rotate_left(32)
    }

    fn check_state(&self, t: f64, y: &[f64]) -> Result<(), String> {
        let n = self.a.dim();
        self.a.check_state(t, &y[..n])?;
        self.b.check_state(t, &y[n..])
    }
}
