//! The exact Jacobian by dual numbers against central finite differences, a closed-form trace,
//! and its block structure.

use std::f64::consts::PI;
use stickslip::model::{
    jacobian, rhs, rhs_and_jacobian, rhs_and_jacobian_flat, static_jacobian, Forces, Params,
};

const N: usize = 16;

/// Deterministic xorshift64* generator.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// A random state away from every kink and singularity: pendulums longer than 30 % of their
/// rest length, bobs farther than 20 % of `L_i` from their bodies, normal forces above 1 N and
/// belt-relative velocities above 0.05 m/s in magnitude.
fn smooth_state(rng: &mut Rng, p: &Params) -> [f64; N] {
    loop {
        let mut y = [0.0; N];
        for i in [0, 4] {
            y[i] = rng.uniform(-0.3, 0.3);
            y[i + 1] = rng.uniform(-0.2, 0.2);
            y[i + 2] = rng.uniform(-PI, PI);
            y[i + 3] = rng.uniform(-0.2, 0.2);
        }
        for v in &mut y[8..] {
            *v = rng.uniform(-1.0, 1.0);
        }
        let f = Forces::new(p, &y);
        let ok = f.rho1 > 0.3 * p.l10
            && f.rho2 > 0.3 * p.l20
            && f.r1 > 0.2 * p.L1
            && f.r2 > 0.2 * p.L2
            && f.N1.abs() > 1.0
            && f.N2.abs() > 1.0
            && f.v_rel1.abs() > 0.05
            && f.v_rel2.abs() > 0.05;
        if ok {
            return y;
        }
    }
}

fn eval(p: &Params, y: &[f64; N]) -> [f64; N] {
    let mut d = [0.0; N];
    rhs(p, y, &mut d);
    d
}

/// Parameter sets: the paper's (tanh saturated on the belt's scale), a smooth friction law
/// (`eps = 0.1`, so the tanh slope is exercised), and no friction or repulsion.
fn parameter_sets() -> Vec<Params> {
    let paper = Params::default();
    let smooth = Params { eps: 0.1, ..paper };
    let plain = Params {
        mu1_st: 0.0,
        mu2_st: 0.0,
        kappa1: 0.0,
        kappa2: 0.0,
        ..paper
    };
    vec![paper, smooth, plain]
}

#[test]
fn jacobian_matches_central_differences() {
    let mut rng = Rng(0x5eed_1234);
    for p in parameter_sets() {
        for _ in 0..40 {
            let y = smooth_state(&mut rng, &p);
            let mut jac = [[0.0; N]; N];
            jacobian(&p, &y, &mut jac);
            for j in 0..N {
                let h = 1e-6 * (1.0 + y[j].abs());
                let (mut yp, mut ym) = (y, y);
                yp[j] += h;
                ym[j] -= h;
                let (fp, fm) = (eval(&p, &yp), eval(&p, &ym));
                for i in 0..N {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let exact = jac[i][j];
                    assert!(
                        (fd - exact).abs() <= 1e-6 * exact.abs().max(1.0),
                        "d f{i} / d y{j}: exact {exact:e}, central difference {fd:e} at {y:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn block_structure_and_value_part() {
    let mut rng = Rng(77);
    let p = Params::default();
    for _ in 0..20 {
        let y = smooth_state(&mut rng, &p);
        let mut dydt = [0.0; N];
        let mut jac = [[0.0; N]; N];
        rhs_and_jacobian(&p, &y, &mut dydt, &mut jac);
        // The value part of the dual evaluation is the f64 right-hand side, bit for bit.
        assert_eq!(dydt.map(f64::to_bits), eval(&p, &y).map(f64::to_bits));
        for (i, row) in jac.iter().enumerate().take(8) {
            for (j, &v) in row.iter().enumerate() {
                assert_eq!(v, if j == i + 8 { 1.0 } else { 0.0 }, "entry ({i}, {j})");
            }
        }
        // The static Jacobian is the bottom-left block at zero velocity.
        let mut rest = y;
        rest[8..].fill(0.0);
        let q: [f64; 8] = rest[..8].try_into().unwrap();
        let (mut acc, mut block) = ([0.0; 8], [[0.0; 8]; 8]);
        static_jacobian(&p, &q, &mut acc, &mut block);
        jacobian(&p, &rest, &mut jac);
        assert_eq!(acc, eval(&p, &rest)[8..]);
        for i in 0..8 {
            assert_eq!(block[i], jac[i + 8][..8]);
        }
    }
}

/// The divergence of the vector field in closed form. Only the damping terms, the Coriolis
/// term `-2 rho' phi' / rho` and the friction slope survive on the diagonal of the velocity
/// block; the pendulum damper also acts on the block through `Q_x = T sin(phi)` and on the
/// friction through `Q_y = T cos(phi)`.
fn trace_formula(p: &Params, y: &[f64; N]) -> f64 {
    let f = Forces::new(p, y);
    let osc = [
        (
            p.M1, p.m1, p.B1, p.c1x, p.c1, p.c1y, p.l1x, p.l1y, p.cp1, p.mu1_st, p.delta1,
        ),
        (
            p.M2, p.m2, p.B2, p.c2x, p.c2, p.c2y, p.l2x, p.l2y, p.cp2, p.mu2_st, p.delta2,
        ),
    ];
    let per = [
        (f.N1, f.v_rel1, f.sin_phi1, f.cos_phi1, f.rho1, y[11]),
        (f.N2, f.v_rel2, f.sin_phi2, f.cos_phi2, f.rho2, y[15]),
    ];
    let mut trace = 0.0;
    for ((big_m, m, b, cx, ct, cy, lx, ly, cp, mu, delta), (n, v, s, c, rho, rho_dot)) in
        osc.into_iter().zip(per)
    {
        let (law, slope) = if n > 0.0 {
            let den = 1.0 + delta * v.abs();
            let t = (v / p.eps).tanh();
            let law = t * mu / den;
            let slope = mu * ((1.0 - t * t) / p.eps / den - t * delta * v.signum() / (den * den));
            (law, slope)
        } else {
            (0.0, 0.0)
        };
        // x'': -c - c_ix from the dampers, -N f'(v_rel) from friction (v_rel = v_dr - x').
        let dxdd_dxdot = (-p.c - cx - n * slope) / big_m;
        // dx'' = ... - x'' sin(phi) - T / m: x'' feels c_p through Q_x and through N in F_fr.
        let dxdd_ddxdot = cp * (s + law * c) / big_m;
        // theta'': -c_i - l_iy^2 c_ix - l_ix^2 c_iy over B_i.
        trace += dxdd_dxdot + (-ct - cx * ly * ly - cy * lx * lx) / b
            - 2.0 * rho_dot / rho
            - s * dxdd_ddxdot
            - cp / m;
    }
    trace
}

#[test]
fn trace_matches_closed_form() {
    let mut rng = Rng(4242);
    for p in parameter_sets() {
        for _ in 0..30 {
            let y = smooth_state(&mut rng, &p);
            let mut jac = [[0.0; N]; N];
            jacobian(&p, &y, &mut jac);
            let trace: f64 = (0..N).map(|i| jac[i][i]).sum();
            let expected = trace_formula(&p, &y);
            assert!(
                (trace - expected).abs() <= 1e-10 * expected.abs().max(1.0),
                "trace {trace} vs closed form {expected}"
            );
        }
    }
}

#[test]
fn kinks_follow_the_documented_branch() {
    let p = Params::default();
    let mut y = [0.0; N];
    y[8] = p.v_dr; // v_rel1 = 0 exactly.
    y[12] = p.v_dr - 0.3;
    let mut jac = [[0.0; N]; N];
    jacobian(&p, &y, &mut jac);
    let n1 = Forces::new(&p, &y).N1;
    // Two-sided derivative of N tanh(v / eps) mu / (1 + delta |v|) at v = 0 is N mu / eps.
    let expected = (-p.c - p.c1x - n1 * p.mu1_st / p.eps) / p.M1;
    assert!((jac[8][8] - expected).abs() <= 1e-12 * expected.abs());

    // Contact lost (N1 < 0, via a strongly negative theta1): friction contributes nothing.
    let mut lifted = y;
    lifted[1] = -1.0;
    lifted[8] = p.v_dr - 0.2;
    assert!(Forces::new(&p, &lifted).N1 < 0.0);
    jacobian(&p, &lifted, &mut jac);
    assert_eq!(jac[8][8], (-p.c - p.c1x) / p.M1);
}

// ------------------------------------------------------------------------------------------------

/// Random parameters around the defaults (every stiffness, damping and the repulsion varied,
/// `kappa_i = 0` and `mu = 0` included), so that the sparsity the compressed Jacobian relies on
/// is tested beyond the paper's cases.
fn random_params(rng: &mut Rng) -> Params {
    let d = Params::default();
    let mut f = |v: f64| v * rng.uniform(0.3, 3.0);
    let mut p = Params {
        k: f(d.k),
        c: f(d.c),
        k1x: f(d.k1x),
        k2x: f(d.k2x),
        c1x: f(d.c1x),
        c2x: f(d.c2x),
        kp1: f(d.kp1),
        kp2: f(d.kp2),
        cp1: f(d.cp1),
        cp2: f(d.cp2),
        m1: f(d.m1),
        m2: f(d.m2),
        M1: f(d.M1),
        B2: f(d.B2),
        k1y: f(d.k1y),
        c2y: f(d.c2y),
        k1: f(d.k1),
        c2: f(d.c2),
        delta1: f(d.delta1),
        delta2: f(d.delta2),
        v_dr: rng.uniform(-1.0, 1.0),
        ..d
    };
    p.kappa1 = if rng.unit() < 0.2 {
        0.0
    } else {
        rng.uniform(0.0, 2.0)
    };
    p.kappa2 = if rng.unit() < 0.2 {
        0.0
    } else {
        rng.uniform(0.0, 2.0)
    };
    if rng.unit() < 0.2 {
        p.mu1_st = 0.0;
    }
    p
}

/// The 10-seed Jacobian the stiff method uses against the 16-seed one: the structural zeros it
/// assumes hold exactly at random states and parameters (slip, stick-range `|v_rel| < eps` and
/// lost contact included), and every entry is the same number, since a shared seed only adds
/// exact zeros to a derivative.
#[test]
fn compressed_jacobian_equals_the_full_one() {
    let mut rng = Rng(0x51ed_2701_9e37_79b9);
    for trial in 0..400 {
        let p = random_params(&mut rng);
        let mut y = smooth_state(&mut rng, &Params::default());
        if trial % 4 == 1 {
            // A stick-range velocity: tanh not saturated, the friction slope mu N / eps.
            y[8] = p.v_dr - 0.3 * p.eps;
            y[12] = p.v_dr + 0.7 * p.eps;
        }
        let (mut full, mut dydt) = ([[0.0; N]; N], [0.0; N]);
        rhs_and_jacobian(&p, &y, &mut dydt, &mut full);
        let (mut flat, mut dydt_flat) = ([0.0; N * N], [0.0; N]);
        rhs_and_jacobian_flat(&p, &y, &mut dydt_flat, &mut flat);
        assert_eq!(dydt, dydt_flat, "trial {trial}: value parts");
        for i in 0..N {
            for j in 0..N {
                let (a, b) = (full[i][j], flat[i * N + j]);
                // Equal as numbers (a structural zero may come out as -0.0 on one side).
                assert!(
                    a == b,
                    "trial {trial}: J[{i}][{j}] full {a:e} vs compressed {b:e}"
                );
            }
        }
    }
}
