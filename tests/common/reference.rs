//! The classic problems of the reference runs (`tests/data/*_reference.json`), with exactly the
//! arithmetic of the Python generator `tests/python/make_dopri5_reference.py` (same bits on IEEE
//! doubles), and the loader of a reference file. Included by the reference tests with
//! `#[path = "common/reference.rs"] mod reference;` next to `mod json;`.

// Each test binary uses a different subset.
#![allow(dead_code)]

use stickslip::ode::System;

use super::json::{parse_json, Json};

/// The restricted three-body problem (Hairer's `FAREN`).
pub struct Arenstorf {
    pub mu: f64,
}

impl System for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        let mu = self.mu;
        let mup = 1.0 - mu;
        let mut r1 = (y[0] + mu) * (y[0] + mu) + y[1] * y[1];
        r1 *= r1.sqrt();
        let mut r2 = (y[0] - mup) * (y[0] - mup) + y[1] * y[1];
        r2 *= r2.sqrt();
        f[0] = y[2];
        f[1] = y[3];
        f[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / r1 - mu * (y[0] - mup) / r2;
        f[3] = y[1] - 2.0 * y[2] - mup * y[1] / r1 - mu * y[1] / r2;
    }
}

/// `y1' = y2`, `y2' = mu (1 - y1^2) y2 - y1`.
pub struct VanDerPol {
    pub mu: f64,
}

impl System for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
}

/// Hairer's `FVPOL`: `y2' = ((1 - y1^2) y2 - y1) / eps`.
pub struct VanDerPolScaled {
    pub eps: f64,
}

impl System for VanDerPolScaled {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
    }
}

/// The reference file `tests/data/{name}`, parsed.
pub fn load(name: &str) -> Json {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    parse_json(&text)
}

/// The system called `problem` in a reference file.
pub fn system(problem: &str, param: f64) -> Box<dyn System> {
    match problem {
        "arenstorf" => Box::new(Arenstorf { mu: param }),
        "van_der_pol" => Box::new(VanDerPol { mu: param }),
        "van_der_pol_scaled" => Box::new(VanDerPolScaled { eps: param }),
        other => panic!("unknown problem {other:?} in the reference file"),
    }
}
