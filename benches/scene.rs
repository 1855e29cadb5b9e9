//! Whole runs of the paper's cases, one Dormand-Prince step, and the integrator overhead.
//!
//! Criterion part (`cargo bench --bench scene`):
//!
//! * `scene/default_rtol1e-6`, `scene/default_rtol1e-10`: the paper's default case
//!   (`Params::default()`), 20 s from the zero state, output at every step, no events;
//! * `scene/fig11_rtol1e-6`: the Fig. 11 case (`m = 0.1`, `kappa = 0.35`, `v_dr = 0.01`), whose
//!   stick phases bound the explicit step by stability (about 77 000 steps);
//! * `step/*`: one `rk_step` (six rhs evaluations and the stage combinations) at a representative
//!   state, the error norm, the dense-output coefficients, and six bare rhs calls for reference.
//!
//! Tolerances: `atol = 1e-3 rtol` everywhere (1e-9 with rtol 1e-6, 1e-13 with rtol 1e-10), the
//! pairing `benches/compare.py` uses; other options are the driver's defaults (as in
//! `stickslip.simulate`).
//!
//! After criterion, an overhead report (skipped under `cargo test` and when
//! `STICKSLIP_BENCH_NO_REPORT` is set) times each run against the same number of rhs
//! evaluations at exactly the states the run visited (recorded once), interleaved, medians:
//! `overhead = (run time - n_rhs * rhs time) / run time` (target <= 30 %).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, Criterion, SamplingMode};
use stickslip::model::{rhs, Params, StickSlip, N_STATES};
use stickslip::ode::step::{error_norm, rk_step, StepWork, Tolerances};
use stickslip::ode::{DenseSegment, System, DOPRI5};

mod common;
use common::{fig11_params, options, recorded_run, run, Y_SLIP};

/// A typical accepted step of the default case at rtol 1e-6 (20 s / 1213 steps).
const H_STEP: f64 = 0.0165;

/// One benchmarked scene.
struct Case {
    name: &'static str,
    params: Params,
    rtol: f64,
    /// Criterion samples.
    samples: usize,
    /// Repetitions of the overhead measurement.
    reps: usize,
}

fn cases() -> [Case; 3] {
    [
        Case {
            name: "default_rtol1e-6",
            params: Params::default(),
            rtol: 1e-6,
            samples: 30,
            reps: 41,
        },
        Case {
            name: "default_rtol1e-10",
            params: Params::default(),
            rtol: 1e-10,
            samples: 20,
            reps: 21,
        },
        Case {
            name: "fig11_rtol1e-6",
            params: fig11_params(),
            rtol: 1e-6,
            samples: 10,
            reps: 9,
        },
    ]
}

fn bench_scenes(c: &mut Criterion) {
    let mut g = c.benchmark_group("scene");
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(4));
    for case in cases() {
        let sys = StickSlip::new(case.params).expect("valid parameters");
        let opts = options(case.rtol);
        let sol = run(&sys, &opts);
        assert!(sol.success(), "{}: {:?}", case.name, sol.outcome);
        eprintln!("{}: {}", case.name, sol.stats);
        g.sample_size(case.samples);
        g.bench_function(case.name, |b| {
            b.iter(|| run(black_box(&sys), black_box(&opts)))
        });
    }
    g.finish();
}

fn bench_step(c: &mut Criterion) {
    let sys = StickSlip::default();
    let n = sys.dim();
    let mut work = StepWork::new(n);
    sys.rhs(0.0, &Y_SLIP, &mut work.k[0]);
    let tol = Tolerances::new(&[1e-6], &[1e-9], n);
    let mut seg = DenseSegment::new(n);

    let mut g = c.benchmark_group("step");
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(3));
    // rk_step reads k[0] and overwrites k[1..7] and y_new: every iteration does the same work.
    g.bench_function("rk_step", |b| {
        b.iter(|| {
            rk_step(
                black_box(&sys),
                &DOPRI5,
                0.0,
                black_box(&Y_SLIP),
                black_box(H_STEP),
                &mut work,
            );
            black_box(&work.y_new);
        })
    });
    g.bench_function("six_rhs", |b| {
        let mut d = [0.0; N_STATES];
        b.iter(|| {
            for _ in 0..6 {
                rhs(black_box(&sys.params), black_box(&Y_SLIP), &mut d);
                black_box(&d);
            }
        })
    });
    g.bench_function("error_norm", |b| {
        b.iter(|| {
            error_norm(
                &DOPRI5,
                black_box(H_STEP),
                black_box(&Y_SLIP),
                black_box(&work),
                &tol,
            )
        })
    });
    g.bench_function("dense_build", |b| {
        b.iter(|| {
            seg.build(&DOPRI5, 0.0, black_box(H_STEP), black_box(&Y_SLIP), &work);
            black_box(&seg.r);
        })
    });
    g.finish();
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// Times each run against `n_rhs` evaluations of the rhs at the states the run visited.
fn overhead_report() {
    println!();
    println!("Integrator overhead: (run - n_rhs * rhs) / run, rhs timed at the states the run");
    println!("visited, right after each run; run and ns/rhs are medians over the rounds, the");
    println!("overhead is the median of the per-round values, ns/step = overhead * run / steps.");
    println!(
        "Throughput: rhs over the recorded states back to back (what a criterion loop measures);"
    );
    println!("chained: each rhs input depends on the previous output, as inside a step (+16 FMA).");
    println!("{:<43} | {:^25} | {:^25}", "", "throughput", "chained");
    println!(
        "{:<18} {:>7} {:>6} {:>9} | {:>7} {:>8} {:>8} | {:>7} {:>8} {:>8}",
        "case",
        "n_rhs",
        "steps",
        "run [ms]",
        "ns/rhs",
        "overhead",
        "ns/step",
        "ns/rhs",
        "overhead",
        "ns/step"
    );
    for case in cases() {
        let sys = StickSlip::new(case.params).expect("valid parameters");
        let opts = options(case.rtol);
        let (sol, states) = recorded_run(&sys, &opts);
        let mut t_run = Vec::with_capacity(case.reps);
        let mut t_rhs = Vec::with_capacity(case.reps);
        let mut t_chain = Vec::with_capacity(case.reps);
        let (mut ov_rhs, mut ov_chain) = (Vec::new(), Vec::new());
        let mut d = [0.0; N_STATES];
        let mut y_in = [0.0; N_STATES];
        let zero = black_box(0.0);
        // One untimed round of each first, to warm caches and the allocator.
        for rep in 0..=case.reps {
            let t0 = Instant::now();
            let s = run(black_box(&sys), black_box(&opts));
            let dt_run = t0.elapsed().as_secs_f64();
            black_box(&s);
            drop(s);
            let t0 = Instant::now();
            for y in black_box(&states) {
                rhs(black_box(&sys.params), y, &mut d);
                black_box(&d);
            }
            let dt_rhs = t0.elapsed().as_secs_f64();
            // The same evaluations chained: each input waits for the previous output, as the
            // stages of a step do (`+ 0 * f`, the 0 hidden from the compiler).
            let t0 = Instant::now();
            for y in black_box(&states) {
                for ((a, yi), di) in y_in.iter_mut().zip(y).zip(&d) {
                    *a = yi + zero * di;
                }
                rhs(black_box(&sys.params), &y_in, &mut d);
            }
            black_box(&d);
            let dt_chain = t0.elapsed().as_secs_f64();
            if rep > 0 {
                t_run.push(dt_run);
                t_rhs.push(dt_rhs);
                t_chain.push(dt_chain);
                ov_rhs.push((dt_run - dt_rhs) / dt_run);
                ov_chain.push((dt_run - dt_chain) / dt_run);
            }
        }
        let (run_s, rhs_s) = (median(&mut t_run), median(&mut t_rhs));
        let chain_s = median(&mut t_chain);
        // Overheads as medians of the per-round values (run and rhs timed back to back), which
        // a change of the machine's load between rounds does not bias.
        let (ov_r, ov_c) = (median(&mut ov_rhs), median(&mut ov_chain));
        let n_rhs = sol.stats.n_rhs;
        let steps = sol.stats.n_steps;
        let per_step = |ov: f64| ov * run_s / steps as f64 * 1e9;
        println!(
            "{:<18} {:>7} {:>6} {:>9.3} | {:>7.1} {:>7.1}% {:>8.0} | {:>7.1} {:>7.1}% {:>8.0}",
            case.name,
            n_rhs,
            steps,
            run_s * 1e3,
            rhs_s / n_rhs as f64 * 1e9,
            ov_r * 100.0,
            per_step(ov_r),
            chain_s / n_rhs as f64 * 1e9,
            ov_c * 100.0,
            per_step(ov_c),
        );
    }
}

criterion_group!(benches, bench_scenes, bench_step);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench` passes `--bench`; `cargo test --benches` does not (criterion's test mode).
    let bench_mode = std::env::args().any(|a| a == "--bench");
    if bench_mode && std::env::var_os("STICKSLIP_BENCH_NO_REPORT").is_none() {
        overhead_report();
    }
}
