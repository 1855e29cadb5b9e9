//! Cost of one evaluation of the model: the right-hand side of Eq. (1), its building block
//! `Forces::new`, the observable `N1`, and the per-step extras the driver calls on the model
//! (switching functions, state check).
//!
//! `bare` is the yardstick: the same eight accelerations written as one straight-line function
//! with the minimum of operations (2 sin, 2 cos, 2 sqrt, 2 tanh, no intermediate struct, shared
//! reciprocals) and the same `&Params` input. `rhs / bare` is the price of the abstraction
//! (`Forces` struct, helper functions, slices); the target is at most 1.5.
//!
//! Run: `cargo bench --bench rhs`. Every input goes through `black_box`, so nothing is folded at
//! compile time; the results of `rhs` and `bare` are checked against each other before timing.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use stickslip::model::{normal_forces, rhs, Forces, Observable, Params, StickSlip, N_STATES};
use stickslip::ode::System;

#[allow(dead_code)]
mod common;
use common::{options, recorded_run, Y_SLIP};

/// `Y_SLIP` with both blocks nearly stuck to the belt (`v_rel = +-0.5 eps`): `tanh` is evaluated
/// in its polynomial range, as in the stick phases of the Fig. 11 case.
fn y_stick(p: &Params) -> [f64; N_STATES] {
    let mut y = Y_SLIP;
    y[8] = p.v_dr - 0.5 * p.eps;
    y[12] = p.v_dr + 0.5 * p.eps;
    y
}

/// The accelerations of Eq. (1) by hand, straight-line: the yardstick for [`rhs`].
///
/// Same formulas as `src/model/` (see `rhs.rs` for the projection of the bob equations), written
/// with the fewest operations: one reciprocal of each bob mass, `1(N)` as one select, the
/// `kappa == 0` guard of the model left out (it never fires here and is a predicted branch).
#[inline]
#[allow(non_snake_case)]
fn bare(p: &Params, y: &[f64; N_STATES], d: &mut [f64; N_STATES]) {
    let [x1, th1, ph1, dx1, x2, th2, ph2, dx2, v1, w1, om1, u1, v2, w2, om2, u2] = *y;
    let (s1, c1) = ph1.sin_cos();
    let (s2, c2) = ph2.sin_cos();
    let rho1 = p.l10 + dx1;
    let rho2 = p.l20 + dx2;
    let t1 = p.kp1 * dx1 + p.cp1 * u1;
    let t2 = p.kp2 * dx2 + p.cp2 * u2;
    // Offsets of the bobs from their repelling bodies at (0, -L_i), and the Coulomb forces.
    let rx1 = x1 + rho1 * s1;
    let ry1 = p.L1 - rho1 * c1;
    let rx2 = x2 + rho2 * s2;
    let ry2 = p.L2 - rho2 * c2;
    let q1 = rx1 * rx1 + ry1 * ry1;
    let q2 = rx2 * rx2 + ry2 * ry2;
    let f1 = p.kappa1 / (q1 * q1.sqrt());
    let f2 = p.kappa2 / (q2 * q2.sqrt());
    let (f1x, f1y, f2x, f2y) = (f1 * rx1, f1 * ry1, f2 * rx2, f2 * ry2);
    // Coupling, pressing bodies, normal forces, friction.
    let pc = p.k * (x2 - x1) + p.c * (v2 - v1);
    let p1x = p.k1x * (p.l1y * th1 + x1) + p.c1x * (p.l1y * w1 + v1);
    let p2x = p.k2x * (p.l2y * th2 - x2) + p.c2x * (p.l2y * w2 - v2);
    let p1y = p.l1x * (p.k1y * th1 + p.c1y * w1);
    let p2y = p.l2x * (p.k2y * th2 + p.c2y * w2);
    let n1 = p.M1 * p.g + p1y + t1 * c1;
    let n2 = p.M2 * p.g + p2y + t2 * c2;
    let vr1 = p.v_dr - v1;
    let vr2 = p.v_dr - v2;
    let fr1 = (vr1 / p.eps).tanh() * p.mu1_st * n1 / (1.0 + p.delta1 * vr1.abs());
    let fr2 = (vr2 / p.eps).tanh() * p.mu2_st * n2 / (1.0 + p.delta2 * vr2.abs());
    let fr1 = if n1 > 0.0 { fr1 } else { 0.0 };
    let fr2 = if n2 > 0.0 { fr2 } else { 0.0 };
    // Accelerations.
    let a1 = (pc - p1x + t1 * s1 + fr1) / p.M1;
    let a2 = (p2x - pc + t2 * s2 + fr2) / p.M2;
    let b1 = -(p.c1 * w1 + p.k1 * th1 + p.l1y * p1x + p.l1x * p1y) / p.B1;
    let b2 = -(p.c2 * w2 + p.k2 * th2 + p.l2y * p2x + p.l2x * p2y) / p.B2;
    let im1 = 1.0 / p.m1;
    let im2 = 1.0 / p.m2;
    let e1 = rho1 * om1 * om1 - a1 * s1 + p.g * c1 + (f1x * s1 - f1y * c1 - t1) * im1;
    let e2 = rho2 * om2 * om2 - a2 * s2 + p.g * c2 + (f2x * s2 - f2y * c2 - t2) * im2;
    let g1 = (-2.0 * u1 * om1 - a1 * c1 - p.g * s1 + (f1x * c1 + f1y * s1) * im1) / rho1;
    let g2 = (-2.0 * u2 * om2 - a2 * c2 - p.g * s2 + (f2x * c2 + f2y * s2) * im2) / rho2;
    *d = [
        v1, w1, om1, u1, v2, w2, om2, u2, a1, b1, g1, e1, a2, b2, g2, e2,
    ];
}

/// Panics unless `bare` reproduces `rhs` at `y` (to rounding).
fn check_bare(p: &Params, y: &[f64; N_STATES]) {
    let mut a = [0.0; N_STATES];
    let mut b = [0.0; N_STATES];
    rhs(p, y, &mut a);
    bare(p, y, &mut b);
    for i in 0..N_STATES {
        let tol = 1e-12 * a[i].abs().max(1.0);
        assert!(
            (a[i] - b[i]).abs() <= tol,
            "bare differs from rhs in component {i}: {} vs {}",
            a[i],
            b[i]
        );
    }
}

fn bench_rhs(c: &mut Criterion) {
    let p = Params::default();
    let stick = y_stick(&p);
    check_bare(&p, &Y_SLIP);
    check_bare(&p, &stick);

    let mut g = c.benchmark_group("rhs");
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(3));
    for (name, y) in [("slip", Y_SLIP), ("stick", stick)] {
        g.bench_function(format!("model/{name}"), |b| {
            let mut d = [0.0; N_STATES];
            b.iter(|| {
                rhs(black_box(&p), black_box(&y), &mut d);
                black_box(&d);
            })
        });
        g.bench_function(format!("bare/{name}"), |b| {
            let mut d = [0.0; N_STATES];
            b.iter(|| {
                bare(black_box(&p), black_box(&y), &mut d);
                black_box(&d);
            })
        });
    }
    // Latency rather than throughput: each input depends on the previous output (`y += 0 * f`,
    // the 0 hidden from the compiler), as the stages of a Runge-Kutta step do, so consecutive
    // evaluations cannot overlap in the CPU. The 16 extra multiply-adds are included.
    let zero = black_box(0.0);
    g.bench_function("model/slip_chained", |b| {
        let mut y = Y_SLIP;
        let mut d = [0.0; N_STATES];
        b.iter(|| {
            rhs(black_box(&p), &y, &mut d);
            for (yi, di) in y.iter_mut().zip(&d) {
                *yi += zero * di;
            }
        });
        black_box(&y);
    });
    g.bench_function("bare/slip_chained", |b| {
        let mut y = Y_SLIP;
        let mut d = [0.0; N_STATES];
        b.iter(|| {
            bare(black_box(&p), &y, &mut d);
            for (yi, di) in y.iter_mut().zip(&d) {
                *yi += zero * di;
            }
        });
        black_box(&y);
    });
    // One iteration = every state at which the default run (rtol 1e-6) evaluates the rhs, once;
    // criterion reports the rate in elements/s, i.e. 1 / (time per rhs).
    let sys = StickSlip::new(p).expect("valid parameters");
    let (_, states) = recorded_run(&sys, &options(1e-6));
    g.throughput(Throughput::Elements(states.len() as u64));
    g.bench_function("model/default_run_states", |b| {
        let mut d = [0.0; N_STATES];
        b.iter(|| {
            for y in black_box(&states) {
                rhs(black_box(&p), y, &mut d);
                black_box(&d);
            }
        })
    });
    g.bench_function("bare/default_run_states", |b| {
        let mut d = [0.0; N_STATES];
        b.iter(|| {
            for y in black_box(&states) {
                bare(black_box(&p), y, &mut d);
                black_box(&d);
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("model");
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(3));
    g.bench_function("forces_new", |b| {
        b.iter(|| black_box(Forces::new(black_box(&p), black_box(&Y_SLIP))))
    });
    g.bench_function("observable_N1", |b| {
        b.iter(|| black_box(Observable::N1.eval(black_box(&p), black_box(&Y_SLIP))))
    });
    // What the driver calls on the model besides rhs: the switching functions (at 4 points per
    // accepted step with the default event_scan) and the state check (once per accepted step).
    g.bench_function("normal_forces", |b| {
        b.iter(|| black_box(normal_forces(black_box(&p), black_box(&Y_SLIP))))
    });
    g.bench_function("check_state", |b| {
        b.iter(|| black_box(sys.check_state(0.0, black_box(&Y_SLIP)).is_ok()))
    });
    g.finish();
}

criterion_group!(benches, bench_rhs);
criterion_main!(benches);
