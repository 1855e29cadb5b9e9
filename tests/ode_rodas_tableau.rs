//! The coefficients of RODAS and Rodas5P against the theory, independently of the stepper.
//!
//! Both are stored in `rodas.f`'s transformed form (`a = alpha Gamma^-1`, `c = diag(1/gamma) -
//! Gamma^-1`, `m = b Gamma^-1`; HNW II, Eq. (IV.7.25)). Transforming back gives the original
//! Rosenbrock coefficients `alpha_ij`, `gamma_ij`, `b_i`, on which the order conditions are
//! checked two ways:
//! - for RODAS, the conditions up to order 4 as HNW II, Table IV.7.1 writes them (with
//!   `beta_ij = alpha_ij + gamma_ij` below the diagonal and `beta'_i = sum_j beta_ij`);
//! - for both, by rooted trees (HNW II, Sec. IV.7; Butcher's B-series): `b^T Phi(t) = 1/gamma(t)`
//!   for every tree `t` up to the order, with the elementary weights of a Rosenbrock method,
//!   `Phi(leaf) = 1`, `Phi([t1]) = (alpha + Gamma) Phi(t1)` for a root with one child (the
//!   Jacobian term sees the diagonal `gamma` too) and `Phi([t1, ..., tm]) = prod_l alpha
//!   Phi(t_l)` for more. The tree generator is checked against Table IV.7.1 on RODAS (the two
//!   agree to rounding), and against the number of rooted trees of each order (1, 1, 2, 4, 9,
//!   20).
//!
//! Then: order 4 (RODAS) and 5 (Rodas5P) for `b`, one less for the embedded `bhat` and not
//! more; the nodes `alpha_i` and time weights `gamma_i = sum_j gamma_ij` of the tables follow
//! from the coefficients; both methods are stiffly accurate and L-stable (`R(z) -> 0` as
//! `z -> -inf`, `|R(iy)| <= 1`, `|R(x)| <= 1` on the negative axis); and the dense outputs
//! reproduce the step end and have order 3 and 4 inside the step (the same tree conditions with
//! `s^|t| / gamma(t)`).

// Matrix formulas (products, triangular inverses, order conditions) read best with indices.
#![allow(clippy::needless_range_loop)]

use stickslip::ode::rodas::tableau::{RodasTableau, MAX_STAGES, RODAS, RODAS5P};

const S: usize = MAX_STAGES;
type Mat = [[f64; S]; S];
type Vector = [f64; S];

/// The inverse of a lower-triangular matrix (the padding beyond the stages has a unit
/// diagonal here, see [`original`]).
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

fn vec_mat(v: &Vector, m: &Mat) -> Vector {
    std::array::from_fn(|j| (0..S).map(|k| v[k] * m[k][j]).sum())
}

fn mat_vec(m: &Mat, v: &Vector) -> Vector {
    std::array::from_fn(|i| (0..S).map(|k| m[i][k] * v[k]).sum())
}

fn dot(a: &Vector, b: &Vector) -> f64 {
    (0..S).map(|k| a[k] * b[k]).sum()
}

/// The untransformed method: `alpha`, `Gamma` (diagonal included), `b`, `bhat`.
struct Original {
    alpha: Mat,
    gamma: Mat,
    b: Vector,
    bhat: Vector,
}

/// `(alpha, Gamma, b, bhat)` of the untransformed method. Beyond the method's stages the
/// padding rows get a unit diagonal in `Gamma^-1`, which leaves them decoupled (their weights
/// in `m` are zero, so they contribute nothing).
fn original(t: &RodasTableau) -> Original {
    let mut g_inv = [[0.0; S]; S];
    for i in 0..S {
        for j in 0..S {
            g_inv[i][j] = if i == j {
                if i < t.stages {
                    1.0 / t.gamma
                } else {
                    1.0
                }
            } else {
                -t.c[i][j]
            };
        }
    }
    let gamma = lower_inverse(&g_inv);
    Original {
        alpha: mat_mul(&t.a, &gamma),
        b: vec_mat(&t.m, &gamma),
        bhat: vec_mat(&t.m_hat, &gamma),
        gamma,
    }
}

/// A rooted tree as the list of its root's subtrees (each sorted, so that equal trees have equal
/// representations).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Debug)]
struct Tree(Vec<Tree>);

impl Tree {
    fn order(&self) -> usize {
        1 + self.0.iter().map(Tree::order).sum::<usize>()
    }

    /// The density `gamma(t) = |t| prod gamma(t_l)`: the exact solution's coefficient is
    /// `1/gamma(t)`.
    fn density(&self) -> f64 {
        self.order() as f64 * self.0.iter().map(Tree::density).product::<f64>()
    }

    /// The elementary weights of the Rosenbrock method (see the module docs).
    fn weights(&self, m: &Original) -> Vector {
        match self.0.as_slice() {
            [] => [1.0; S],
            [only] => {
                let mut beta = m.alpha;
                for i in 0..S {
                    for j in 0..S {
                        beta[i][j] += m.gamma[i][j];
                    }
                }
                mat_vec(&beta, &only.weights(m))
            }
            children => {
                let mut w = [1.0; S];
                for c in children {
                    let a = mat_vec(&m.alpha, &c.weights(m));
                    for i in 0..S {
                        w[i] *= a[i];
                    }
                }
                w
            }
        }
    }
}

/// Every rooted tree of order `n`.
fn trees(n: usize) -> Vec<Tree> {
    if n == 1 {
        return vec![Tree(vec![])];
    }
    // The root's subtrees: multisets of trees with orders summing to n - 1, built in
    // non-decreasing order so that each multiset comes once.
    fn forests(rem: usize, min: Option<&Tree>, out: &mut Vec<Vec<Tree>>, cur: &mut Vec<Tree>) {
        if rem == 0 {
            out.push(cur.clone());
            return;
        }
        for k in 1..=rem {
            for t in trees(k) {
                if min.is_some_and(|m| (t.order(), &t) < (m.order(), m)) {
                    continue;
                }
                cur.push(t.clone());
                forests(rem - k, Some(&t), out, cur);
                cur.pop();
            }
        }
    }
    let mut all = Vec::new();
    forests(n - 1, None, &mut all, &mut Vec::new());
    let mut out: Vec<Tree> = all
        .into_iter()
        .map(|mut f| {
            f.sort();
            Tree(f)
        })
        .collect();
    out.sort();
    out.dedup();
    out
}

/// The largest residual `|b^T Phi(t) - scale^|t| / gamma(t)|` over the trees of order `p`.
fn residual(m: &Original, b: &Vector, p: usize, scale: f64) -> f64 {
    trees(p)
        .iter()
        .map(|t| (dot(b, &t.weights(m)) - scale.powi(p as i32) / t.density()).abs())
        .fold(0.0, f64::max)
}

/// Residuals of the 8 order conditions up to order 4 of HNW II, Table IV.7.1 (the first 4 are
/// those up to order 3).
fn table_conditions(m: &Original, b: &Vector, g: f64) -> [f64; 8] {
    let (alpha, gamma) = (&m.alpha, &m.gamma);
    let beta = |i: usize, j: usize| {
        if j < i {
            alpha[i][j] + gamma[i][j]
        } else {
            0.0
        }
    };
    let al: Vector = std::array::from_fn(|i| alpha[i].iter().sum());
    let bp: Vector = std::array::from_fn(|i| (0..i).map(|j| beta(i, j)).sum());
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

const METHODS: [(&str, &RodasTableau); 2] = [("RODAS", &RODAS), ("Rodas5P", &RODAS5P)];

#[test]
fn the_tree_generator_counts_the_rooted_trees() {
    let counts: Vec<usize> = (1..=6).map(|n| trees(n).len()).collect();
    assert_eq!(counts, [1, 1, 2, 4, 9, 20]);
}

#[test]
fn tree_conditions_agree_with_hairer_wanners_table_on_rodas() {
    // The same conditions two ways: the residuals of Table IV.7.1 (grouped by order) and of
    // the trees, on b and on bhat (which fails the order-4 ones, so the comparison is not
    // only of zeros).
    let m = original(&RODAS);
    for b in [m.b, m.bhat] {
        let table = table_conditions(&m, &b, RODAS.gamma);
        let by_order = [
            table[..1].to_vec(),
            table[1..2].to_vec(),
            table[2..4].to_vec(),
            table[4..8].to_vec(),
        ];
        for (p, rows) in by_order.iter().enumerate() {
            let table_max = rows.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let tree_max = residual(&m, &b, p + 1, 1.0);
            assert!(
                (table_max - tree_max).abs() <= 1e-12 * (1.0 + table_max),
                "order {}: table {table_max:e}, trees {tree_max:e}",
                p + 1
            );
        }
    }
}

#[test]
fn the_tableaus_are_structurally_consistent() {
    for (name, t) in METHODS {
        t.validate(1e-15)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    }
    let mut broken = RODAS.clone();
    broken.m[4] = 0.9;
    assert!(broken.validate(1e-15).is_err());
    let mut broken = RODAS5P.clone();
    broken.a[2][5] = 1.0;
    assert!(broken.validate(1e-15).is_err());
    let mut broken = RODAS.clone();
    broken.dense[2][0] = 1.0;
    assert!(broken.validate(1e-15).is_err());
}

#[test]
fn nodes_and_time_weights_follow_from_the_coefficients() {
    for (name, t) in METHODS {
        let m = original(t);
        for i in 0..t.stages {
            let a_i: f64 = m.alpha[i].iter().sum();
            let g_i: f64 = m.gamma[i].iter().sum();
            assert!(
                (a_i - t.alpha[i]).abs() < 1e-12,
                "{name} alpha_{i}: {a_i} vs {}",
                t.alpha[i]
            );
            assert!(
                (g_i - t.d[i]).abs() < 1e-12,
                "{name} gamma_{i}: {g_i} vs {}",
                t.d[i]
            );
        }
    }
}

/// Checks that the weights `b` satisfy the conditions of every order up to `p` and not those of
/// order `p + 1`.
fn assert_exact_order(name: &str, m: &Original, b: &Vector, p: usize) {
    for q in 1..=p {
        let r = residual(m, b, q, 1.0);
        assert!(r < 1e-12, "{name}: fails order {q} (residual {r:e})");
    }
    let r = residual(m, b, p + 1, 1.0);
    assert!(r > 1e-6, "{name}: has order {} ({r:e})", p + 1);
}

#[test]
fn the_solutions_and_the_embedded_ones_have_their_orders() {
    for (name, t) in METHODS {
        let m = original(t);
        assert_exact_order(&format!("{name} b"), &m, &m.b, t.order as usize);
        assert_exact_order(&format!("{name} bhat"), &m, &m.bhat, t.error_order as usize);
    }
}

#[test]
fn rodas5ps_stability_function_has_order_6() {
    // R(z) = 1 + z b^T (I - z B)^-1 1 = sum_k z^k b^T B^(k-1) 1 with B = alpha + Gamma: its
    // Taylor coefficients match e^z's up to z^6 (the linear-problem order of
    // ode_rodas5p_convergence.rs), not z^7.
    let m = original(&RODAS5P);
    let mut beta = m.alpha;
    for i in 0..S {
        for j in 0..S {
            beta[i][j] += m.gamma[i][j];
        }
    }
    let (mut v, mut factorial) = ([1.0; S], 1.0);
    for k in 1..=7 {
        factorial *= k as f64;
        let r = dot(&m.b, &v) - 1.0 / factorial;
        if k <= 6 {
            assert!(r.abs() < 1e-13, "z^{k}: residual {r:e}");
        } else {
            assert!(r.abs() > 1e-7, "z^{k} matches too: {r:e}");
        }
        v = mat_vec(&beta, &v);
    }
}

/// The stability function `R(z) = 1 + z b^T (I - z (alpha + Gamma))^-1 1`.
fn stability(m: &Original, stages: usize, z: (f64, f64)) -> (f64, f64) {
    // Complex forward substitution of the lower-triangular system (I - z B) x = 1.
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut x = [(0.0, 0.0); S];
    for i in 0..stages {
        let mut rhs = (1.0, 0.0);
        for j in 0..i {
            let t = mul(z, (m.alpha[i][j] + m.gamma[i][j], 0.0));
            let p = mul(t, x[j]);
            rhs = (rhs.0 + p.0, rhs.1 + p.1);
        }
        let d = (1.0 - z.0 * m.gamma[i][i], -z.1 * m.gamma[i][i]);
        let den = d.0 * d.0 + d.1 * d.1;
        x[i] = (
            (rhs.0 * d.0 + rhs.1 * d.1) / den,
            (rhs.1 * d.0 - rhs.0 * d.1) / den,
        );
    }
    let mut s = (0.0, 0.0);
    for i in 0..stages {
        s = (s.0 + m.b[i] * x[i].0, s.1 + m.b[i] * x[i].1);
    }
    let zs = mul(z, s);
    (1.0 + zs.0, zs.1)
}

#[test]
fn the_methods_are_l_stable() {
    for (name, t) in METHODS {
        let m = original(t);
        let abs = |c: (f64, f64)| c.0.hypot(c.1);
        let r_inf = abs(stability(&m, t.stages, (-1e12, 0.0)));
        assert!(r_inf < 1e-9, "{name}: |R(-inf)| = {r_inf}");
        for k in 0..200 {
            let y = 10f64.powf(-3.0 + 9.0 * k as f64 / 199.0);
            let r = abs(stability(&m, t.stages, (0.0, y)));
            assert!(r <= 1.0 + 1e-12, "{name}: |R(i {y})| = {r}");
            let r = abs(stability(&m, t.stages, (-y, 0.0)));
            assert!(r <= 1.0 + 1e-12, "{name}: |R({})| = {r}", -y);
        }
    }
}

/// The weights of the original stages `k_j` in `y(s) - y0` of the dense output:
/// `w(s) = s m + s (1 - s) (q1 + s q2 + s^2 q3)` in the transformed stages `u = Gamma k`.
fn dense_weights(t: &RodasTableau, m: &Original, s: f64) -> Vector {
    let w: Vector = std::array::from_fn(|j| {
        let inner = (0..t.n_dense)
            .rev()
            .fold(0.0, |acc, k| acc * s + t.dense[k][j]);
        s * t.m[j] + s * (1.0 - s) * inner
    });
    vec_mat(&w, &m.gamma)
}

#[test]
fn the_dense_outputs_end_at_the_solution_and_have_their_orders() {
    // At s = 1 the weights are b; inside the step the tree conditions with s^|t| / gamma(t)
    // hold up to the dense order (3 for RODAS, 4 for Rodas5P) and fail beyond it.
    for (name, t, order) in [("RODAS", &RODAS, 3), ("Rodas5P", &RODAS5P, 4)] {
        let m = original(t);
        let end = dense_weights(t, &m, 1.0);
        for j in 0..S {
            assert!((end[j] - m.b[j]).abs() < 1e-12, "{name}: w_{j}(1) != b_{j}");
        }
        for s in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let w = dense_weights(t, &m, s);
            for p in 1..=order {
                let r = residual(&m, &w, p, s);
                assert!(r < 1e-12, "{name} s = {s}: dense order {p} residual {r:e}");
            }
            let r = residual(&m, &w, order + 1, s);
            assert!(r > 1e-6, "{name} s = {s}: dense order {} holds", order + 1);
        }
    }
}
