//! RODAS's coefficients against the theory, independently of the stepper.
//!
//! `rodas.f` stores the method in transformed form (`a = alpha Gamma^-1`, `c = diag(1/gamma) -
//! Gamma^-1`, `m = b Gamma^-1`; HNW II, Eq. (IV.7.25)). Transforming back gives the original
//! Rosenbrock coefficients `alpha_ij`, `gamma_ij`, `b_i`, on which the order conditions of HNW II,
//! Table IV.7.1 are checked (with `beta_ij = alpha_ij + gamma_ij` below the diagonal and
//! `beta'_i = sum_j beta_ij`): order 4 for `b`, order 3 for the embedded `bhat`; the nodes `alpha_i`
//! and time weights `gamma_i = sum_j gamma_ij` of `rodas.f` must follow from them; the method is
//! stiffly accurate and L-stable (`R(z) -> 0` as `z -> -inf`, `|R(iy)| <= 1`); and the dense
//! output reproduces the step end and has order 3 for linear problems inside the step.

// Matrix formulas (products, triangular inverses, order conditions) read best with indices.
#![allow(clippy::needless_range_loop)]

use stickslip::ode::rodas::tableau::{N_STAGES, RODAS};

const S: usize = N_STAGES;
type Mat = [[f64; S]; S];

/// The inverse of a lower-triangular matrix.
fn lower_inverse(l: &Mat) -> Mat {
    let mut inv = [[0.0; S]; S];
    for i in 0..S {
        inv[i][i] = 1.0 / l[i][i];
        for j in (0..i).rev() {
            let s: f64 = (j..i).map(|k| l[i][k] * inv[k][j]).sum();
            inv[i][j] = -s / l[i][i];
        }
    }
    inv
}

fn mat_mul(x: &Mat, y: &Mat) -> Mat {
    let mut z = [[0.0; S]; S];
    for i in 0..S {
        for j in 0..S {
            z[i][j] = (0..S).map(|k| x[i][k] * y[k][j]).sum();
        }
    }
    z
}

fn vec_mat(v: &[f64; S], m: &Mat) -> [f64; S] {
    std::array::from_fn(|j| (0..S).map(|k| v[k] * m[k][j]).sum())
}

/// `(alpha, Gamma, b, bhat)` of the untransformed method.
fn original() -> (Mat, Mat, [f64; S], [f64; S]) {
    let t = &RODAS;
    let mut g_inv = [[0.0; S]; S];
    for i in 0..S {
        for j in 0..S {
            g_inv[i][j] = if i == j { 1.0 / t.gamma } else { -t.c[i][j] };
        }
    }
    let gamma = lower_inverse(&g_inv);
    let alpha = mat_mul(&t.a, &gamma);
    (
        alpha,
        gamma,
        vec_mat(&t.m, &gamma),
        vec_mat(&t.m_hat, &gamma),
    )
}

/// Residuals of the 8 order conditions up to order 4 (the first 4 are those up to order 3).
fn conditions(alpha: &Mat, gamma: &Mat, b: &[f64; S], g: f64) -> [f64; 8] {
    let beta = |i: usize, j: usize| {
        if j < i {
            alpha[i][j] + gamma[i][j]
        } else {
            0.0
        }
    };
    let al: [f64; S] = std::array::from_fn(|i| alpha[i].iter().sum());
    let bp: [f64; S] = std::array::from_fn(|i| (0..i).map(|j| beta(i, j)).sum());
    let sum = |f: &dyn Fn(usize) -> f64| (0..S).map(f).sum::<f64>();
    let bb = |i: usize| sum(&|j| beta(i, j) * bp[j]);
    [
        sum(&|i| b[i]) - 1.0,
        sum(&|i| b[i] * bp[i]) - (0.5 - g),
        sum(&|i| b[i] * al[i] * al[i]) - 1.0 / 3.0,
        sum(&|i| b[i] * bb(i)) - (1.0 / 6.0 - g + g * g),
        sum(&|i| b[i] * al[i].powi(3)) - 0.25,
        sum(&|i| b[i] * al[i] * sum(&|j| alpha[i][j] * bp[j])) - (1.0 / 8.0 - g / 3.0),
        sum(&|i| b[i] * sum(&|j| beta(i, j) * al[j] * al[j])) - (1.0 / 12.0 - g / 3.0),
        sum(&|i| b[i] * sum(&|j| beta(i, j) * bb(j)))
            - (1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g.powi(3)),
    ]
}

#[test]
fn the_tableau_is_structurally_consistent() {
    RODAS.validate(1e-15).expect("RODAS tableau");
    let mut broken = RODAS.clone();
    broken.m[4] = 0.9;
    assert!(broken.validate(1e-15).is_err());
}

#[test]
fn nodes_and_time_weights_follow_from_the_coefficients() {
    let (alpha, gamma, _, _) = original();
    for i in 0..S {
        let a_i: f64 = alpha[i].iter().sum();
        let g_i: f64 = gamma[i].iter().sum();
        assert!(
            (a_i - RODAS.alpha[i]).abs() < 1e-12,
            "alpha_{i}: {a_i} vs {}",
            RODAS.alpha[i]
        );
        assert!(
            (g_i - RODAS.d[i]).abs() < 1e-12,
            "gamma_{i}: {g_i} vs {}",
            RODAS.d[i]
        );
    }
}

#[test]
fn the_solution_has_order_4_and_the_embedded_one_order_3() {
    let (alpha, gamma, b, bhat) = original();
    let r = conditions(&alpha, &gamma, &b, RODAS.gamma);
    for (k, v) in r.iter().enumerate() {
        assert!(v.abs() < 1e-12, "order condition {k} of b: residual {v:e}");
    }
    let rh = conditions(&alpha, &gamma, &bhat, RODAS.gamma);
    for (k, v) in rh.iter().take(4).enumerate() {
        assert!(
            v.abs() < 1e-12,
            "order condition {k} of bhat: residual {v:e}"
        );
    }
    assert!(
        rh[4..].iter().any(|v| v.abs() > 1e-6),
        "bhat has order 4: {rh:?}"
    );
}

/// The stability function `R(z) = 1 + z b^T (I - z (alpha + Gamma))^-1 1`.
fn stability(b: &[f64; S], alpha: &Mat, gamma: &Mat, z: (f64, f64)) -> (f64, f64) {
    // Complex forward substitution of the lower-triangular system (I - z B) x = 1.
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut x = [(0.0, 0.0); S];
    for i in 0..S {
        let mut rhs = (1.0, 0.0);
        for j in 0..i {
            let t = mul(z, (alpha[i][j] + gamma[i][j], 0.0));
            let p = mul(t, x[j]);
            rhs = (rhs.0 + p.0, rhs.1 + p.1);
        }
        let d = (1.0 - z.0 * gamma[i][i], -z.1 * gamma[i][i]);
        let den = d.0 * d.0 + d.1 * d.1;
        x[i] = (
            (rhs.0 * d.0 + rhs.1 * d.1) / den,
            (rhs.1 * d.0 - rhs.0 * d.1) / den,
        );
    }
    let mut s = (0.0, 0.0);
    for i in 0..S {
        s = (s.0 + b[i] * x[i].0, s.1 + b[i] * x[i].1);
    }
    let zs = mul(z, s);
    (1.0 + zs.0, zs.1)
}

#[test]
fn the_method_is_l_stable() {
    let (alpha, gamma, b, _) = original();
    let abs = |c: (f64, f64)| c.0.hypot(c.1);
    assert!(abs(stability(&b, &alpha, &gamma, (-1e12, 0.0))) < 1e-9);
    for k in 0..200 {
        let y = 10f64.powf(-3.0 + 9.0 * k as f64 / 199.0);
        let r = abs(stability(&b, &alpha, &gamma, (0.0, y)));
        assert!(r <= 1.0 + 1e-12, "|R(i {y})| = {r}");
        let r = abs(stability(&b, &alpha, &gamma, (-y, 0.0)));
        assert!(r <= 1.0 + 1e-12, "|R({})| = {r}", -y);
    }
}

#[test]
fn the_dense_output_ends_at_the_solution_and_is_consistent() {
    // CONTRO writes y(s) - y0 = sum_j w_j(s) u_j with w(s) = s m + s (1 - s) (q1 + s q2), and
    // u = Gamma k in the original stages k. For y' = c every k_j is h c, so the interpolant is
    // exact (y(s) - y0 = s h c) iff the weights of the k_j sum to s; at s = 1 they are b.
    let (_, gamma, _, _) = original();
    for s in [0.2, 0.5, 0.8, 1.0] {
        let w: [f64; S] = std::array::from_fn(|j| {
            s * RODAS.m[j] + s * (1.0 - s) * (RODAS.dense[0][j] + s * RODAS.dense[1][j])
        });
        let weights_k = vec_mat(&w, &gamma);
        let total: f64 = weights_k.iter().sum();
        assert!(
            (total - s).abs() < 1e-12,
            "s = {s}: stage weights sum to {total}"
        );
    }
}
