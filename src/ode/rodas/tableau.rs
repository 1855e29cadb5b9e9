//! The coefficients of RODAS as data: the stiffly accurate, L-stable Rosenbrock method of order 4
//! with an embedded method of order 3 and a dense output of order 3 (Hairer & Wanner, HNW II,
//! Sec. VI.4, Table 4.3 and Eq. (4.23); the `METH = 1` set of `rodas.f`'s `ROCOE`).
//!
//! They are kept in the transformed form in which `rodas.f` uses them (HNW II, Eq. (IV.7.25)):
//! with `W = I/(h gamma) - J` the stages `u_i` solve
//! `W u_i = f(t + alpha_i h, y + sum_j a_ij u_j) + sum_j (c_ij / h) u_j + h d_i f_t`, and the
//! solution is `y1 = y + sum_j m_j u_j` with `m = (a_51, a_52, a_53, a_54, 1, 1)`: the arguments
//! of stages 5 and 6 are the two embedded solutions (stiff accuracy), and `u_6` is the error
//! estimate. The dense output is `y(s) = (1 - s) y0 + s (y1 + (1 - s) (q1 + s q2))` with
//! `q_k = sum_j dense_kj u_j` (`CONTRO`). Validated structurally here; the order conditions
//! of the original (untransformed) method are checked by `tests/ode_rodas_tableau.rs`.

// The literals keep every digit of the listing so that they can be compared with it.
#![allow(clippy::excessive_precision)]

use super::super::tableau::TableauDefect;

/// Number of stages.
pub const N_STAGES: usize = 6;

/// The coefficients of a Rosenbrock method in `rodas.f`'s transformed form.
#[derive(Debug, Clone)]
pub struct RodasTableau {
    /// The diagonal `gamma` of the method (`W = I/(h gamma) - J`).
    pub gamma: f64,
    /// Stage-argument coefficients `a_ij`, strictly lower triangular.
    pub a: [[f64; N_STAGES]; N_STAGES],
    /// Coefficients `c_ij` of the previous stages on the right-hand sides, strictly lower.
    pub c: [[f64; N_STAGES]; N_STAGES],
    /// Nodes `alpha_i = sum_j alpha_ij` of the original method: the stages' times.
    pub alpha: [f64; N_STAGES],
    /// `d_i = sum_j gamma_ij`: the weights of `h f_t` (non-autonomous problems).
    pub d: [f64; N_STAGES],
    /// Weights `m_j` of the order-4 solution.
    pub m: [f64; N_STAGES],
    /// Weights of the order-3 embedded solution (`m` without the last stage).
    pub m_hat: [f64; N_STAGES],
    /// Dense-output weights (`D21..D25`, `D31..D35` of `ROCOE`).
    pub dense: [[f64; N_STAGES]; 2],
}

const A51: f64 = 0.1221224509226641e+01;
const A52: f64 = 0.6019134481288629e+01;
const A53: f64 = 0.1253708332932087e+02;
const A54: f64 = -0.6878860361058950e+00;

/// RODAS (`rodas.f`, `METH = 1`).
pub const RODAS: RodasTableau = RodasTableau {
    gamma: 0.25,
    a: [
        [0.0; N_STAGES],
        [0.1544e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            0.9466785280815826e+00,
            0.2557011698983284e+00,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            0.3314825187068521e+01,
            0.2896124015972201e+01,
            0.9986419139977817e+00,
            0.0,
            0.0,
            0.0,
        ],
        [A51, A52, A53, A54, 0.0, 0.0],
        [A51, A52, A53, A54, 1.0, 0.0],
    ],
    c: [
        [0.0; N_STAGES],
        [-0.56688e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            -0.2430093356833875e+01,
            -0.2063599157091915e+00,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            -0.1073529058151375e+00,
            -0.9594562251023355e+01,
            -0.2047028614809616e+02,
            0.0,
            0.0,
            0.0,
        ],
        [
            0.7496443313967647e+01,
            -0.1024680431464352e+02,
            -0.3399990352819905e+02,
            0.1170890893206160e+02,
            0.0,
            0.0,
        ],
        [
            0.8083246795921522e+01,
            -0.7981132988064893e+01,
            -0.3152159432874371e+02,
            0.1631930543123136e+02,
            -0.6058818238834054e+01,
            0.0,
        ],
    ],
    alpha: [0.0, 0.386, 0.21, 0.63, 1.0, 1.0],
    d: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
    m: [A51, A52, A53, A54, 1.0, 1.0],
    m_hat: [A51, A52, A53, A54, 1.0, 0.0],
    dense: [
        [
            0.1012623508344586e+02,
            -0.7487995877610167e+01,
            -0.3480091861555747e+02,
            -0.7992771707568823e+01,
            0.1025137723295662e+01,
            0.0,
        ],
        [
            -0.6762803392801253e+00,
            0.6087714651680015e+01,
            0.1643084320892478e+02,
            0.2476722511418386e+02,
            -0.6594389125716872e+01,
            0.0,
        ],
    ],
};

impl RodasTableau {
    /// Checks the structure `rodas.f` relies on: `a` and `c` strictly lower triangular, the last
    /// two stages at `alpha = 1` with no `f_t` weight, stiff accuracy (stage 6's argument is the
    /// embedded solution `y + sum m_hat_j u_j`, and `y1 = ` stage 6's argument `+ u_6`), and
    /// `m - m_hat = e_6` (the error estimate is `u_6`).
    pub fn validate(&self, tol: f64) -> Result<(), TableauDefect> {
        let check = |what: String, residual: f64| {
            if residual.abs() > tol {
                Err(TableauDefect { what, residual })
            } else {
                Ok(())
            }
        };
        for i in 0..N_STAGES {
            for j in i..N_STAGES {
                check(format!("a[{i}][{j}] not strictly lower"), self.a[i][j])?;
                check(format!("c[{i}][{j}] not strictly lower"), self.c[i][j])?;
            }
            check(
                format!("m_hat[{i}] != a[5][{i}]"),
                self.m_hat[i] - self.a[5][i],
            )?;
            let unit = if i == N_STAGES - 1 { 1.0 } else { 0.0 };
            check(
                format!("m[{i}] - m_hat[{i}] != e6"),
                self.m[i] - self.m_hat[i] - unit,
            )?;
        }
        for i in 4..N_STAGES {
            check(format!("alpha[{i}] != 1"), self.alpha[i] - 1.0)?;
            check(format!("d[{i}] != 0"), self.d[i])?;
        }
        check("gamma <= 0".into(), (self.gamma <= 0.0) as u8 as f64)?;
        Ok(())
    }
}
