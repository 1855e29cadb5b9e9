//! The step-size control of `rodas.f`: the elementary controller `h_new = h / fac` with
//! `fac = err^(1/4) / safety` clamped to `[1/max_factor, 1/min_factor]`, and on accepted steps
//! Gustafsson's predictive controller (Gustafsson 1994, ACM TOMS 20, 496-517; HNW II,
//! Sec. IV.8, Eq. (8.21)), which takes the smaller of the two proposals.
//!
//! The predictive controller uses the previous accepted step and error, `fac_gus = (h_acc / h)
//! (err^2 / err_acc)^(1/4) / safety`. It damps the step-size oscillations that an elementary
//! controller shows when stiff components sit at the edge of the error test, as the paper's
//! friction does at every stick-slip transition.

use crate::ode::controller::{Control, Decision};

/// State of `rodas.f`'s controller across steps.
#[derive(Debug, Clone)]
pub struct PredictiveController {
    safety: f64,
    /// `1/min_factor` (`FAC1` of `rodas.f`): largest allowed shrink divisor.
    fac1: f64,
    /// `1/max_factor` (`FAC2`): smallest allowed divisor, i.e. largest growth.
    fac2: f64,
    /// Exponent `1/(q+1)` of the order-3 estimator (`0.25`).
    expo: f64,
    /// Last accepted step and its error (`HACC`, `ERRACC`), once there is one.
    previous: Option<(f64, f64)>,
    /// Whether the previous attempt was rejected (`REJECT`).
    rejected: bool,
}

impl PredictiveController {
    /// Floor of the remembered error (`rodas.f`'s `MAX(1.0D-2, ERR)`).
    const ERR_FLOOR: f64 = 1e-2;

    /// A controller for an error estimator of order `error_order`.
    pub fn new(safety: f64, min_factor: f64, max_factor: f64, error_order: u32) -> Self {
        Self {
            safety,
            fac1: 1.0 / min_factor,
            fac2: 1.0 / max_factor,
            expo: 1.0 / (error_order as f64 + 1.0),
            previous: None,
            rejected: false,
        }
    }
}

impl Control for PredictiveController {
    fn decide(&mut self, err: f64, h: f64) -> Decision {
        if !err.is_finite() {
            // A step that produced NaN, or a singular W: retreat as far as allowed.
            self.rejected = true;
            return Decision::Reject {
                h_next: h / self.fac1,
            };
        }
        let mut fac = (err.powf(self.expo) / self.safety).clamp(self.fac2, self.fac1);
        if err > 1.0 {
            self.rejected = true;
            return Decision::Reject { h_next: h / fac };
        }
        if let Some((h_acc, err_acc)) = self.previous {
            let gus = (h_acc / h) * (err * err / err_acc).powf(self.expo) / self.safety;
            fac = fac.max(gus.clamp(self.fac2, self.fac1));
        }
        self.previous = Some((h, err.max(Self::ERR_FLOOR)));
        let mut h_next = h / fac;
        if self.rejected {
            h_next = h_next.abs().min(h.abs()).copysign(h);
        }
        self.rejected = false;
        Decision::Accept { h_next }
    }

    fn reset(&mut self) {
        self.previous = None;
        self.rejected = false;
    }
}
