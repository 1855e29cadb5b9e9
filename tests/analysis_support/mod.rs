//! Test systems with known dynamics for the `analysis_*` tests: the Lorenz system (known
//! Lyapunov spectrum), the Van der Pol oscillator (a known limit cycle), a linear system (known
//! exponents), and a relay oscillator whose vector field jumps (saltation).

// Each test binary uses a different subset.
#![allow(dead_code)]

use std::cell::Cell;

use stickslip::analysis::Jacobian;
use stickslip::ode::System;

/// The Lorenz system `x' = s (y - x)`, `y' = x (r - z) - y`, `z' = x y - b z`. With `s = 10`,
/// `r = 28`, `b = 8/3` its exponents are about `0.9056, 0, -14.5723` (Sprott, *Chaos and
/// Time-Series Analysis*, Oxford 2003, Table A.1; Wolf et al. 1985: 0.90, 0, -14.57), and
/// `trace J = -(s + 1 + b)` everywhere.
#[derive(Debug, Clone, Copy)]
pub struct Lorenz {
    pub sigma: f64,
    pub rho: f64,
    pub beta: f64,
}

impl Default for Lorenz {
    fn default() -> Self {
        Self {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
}

impl System for Lorenz {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = self.sigma * (y[1] - y[0]);
        dydt[1] = y[0] * (self.rho - y[2]) - y[1];
        dydt[2] = y[0] * y[1] - self.beta * y[2];
    }
}

impl Jacobian for Lorenz {
    fn tangent_jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) {
        let j = [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - y[2], -1.0, -y[0]],
            [y[1], y[0], -self.beta],
        ];
        for (row, out) in j.iter().zip(jac.chunks_exact_mut(3)) {
            out.copy_from_slice(row);
        }
    }
}

/// Van der Pol `x'' - mu (1 - x^2) x' + x = 0`. For `mu = 1` its limit cycle has period
/// `6.663286859323130` (Grimshaw, *Nonlinear Ordinary Differential Equations*, 1990; computed
/// to many digits by e.g. Strogatz's references); the non-trivial Floquet multiplier is
/// `exp(int_0^T mu (1 - x^2) dt)`.
#[derive(Debug, Clone, Copy)]
pub struct VanDerPol {
    pub mu: f64,
}

impl System for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
}

impl Jacobian for VanDerPol {
    fn tangent_jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) {
        jac.copy_from_slice(&[
            0.0,
            1.0,
            -2.0 * self.mu * y[0] * y[1] - 1.0,
            self.mu * (1.0 - y[0] * y[0]),
        ]);
    }
}

/// The linear system `y' = A y` with a block-diagonal `A`: a damped rotation `[[a, -w], [w,
/// a]]` and a decay `-d`. Its exponents are exactly `a, a, -d`.
#[derive(Debug, Clone, Copy)]
pub struct Linear {
    pub a: f64,
    pub w: f64,
    pub d: f64,
}

impl Linear {
    fn matrix(&self) -> [f64; 9] {
        [self.a, -self.w, 0.0, self.w, self.a, 0.0, 0.0, 0.0, -self.d]
    }
}

impl System for Linear {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        let m = self.matrix();
        for i in 0..3 {
            dydt[i] = (0..3).map(|j| m[3 * i + j] * y[j]).sum();
        }
    }
}

impl Jacobian for Linear {
    fn tangent_jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        jac.copy_from_slice(&self.matrix());
    }
}

/// A relay oscillator `x' = v`, `v' = -x - c v - F s` with `s = +1` while `v > 0` and `-1`
/// while `v < 0`, held as a discrete mode (like a dry-friction model's slip direction): its
/// vector field jumps by `2 F` in `v'` where `v` crosses zero, so the flow's derivative across
/// that surface needs the saltation matrix.
#[derive(Debug, Clone)]
pub struct Relay {
    pub c: f64,
    pub force: f64,
    pub sign: Cell<f64>,
}

impl Relay {
    pub fn new(c: f64, force: f64) -> Self {
        Self {
            c,
            force,
            sign: Cell::new(1.0),
        }
    }
}

impl System for Relay {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -y[0] - self.c * y[1] - self.force * self.sign.get();
    }
    fn n_switches(&self) -> usize {
        1
    }
    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = y[1];
    }
    fn start(&self, _t: f64, y: &mut [f64]) {
        self.sign.set(if y[1] >= 0.0 { 1.0 } else { -1.0 });
    }
    fn on_switch(&self, _index: usize, sign: i32, _t: f64, _y: &mut [f64]) {
        self.sign.set(f64::from(sign));
    }
    fn mode(&self) -> u64 {
        u64::from(self.sign.get() > 0.0)
    }
}

impl Jacobian for Relay {
    fn tangent_jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        jac.copy_from_slice(&[0.0, 1.0, -1.0, -self.c]);
    }
}
