//! The linear algebra of a Rosenbrock step: the LU decomposition of `W = I/(h gamma) - J` and
//! the solves with it, by nalgebra's partial-pivoting LU.
//!
//! `rodas.f` factors `W` once per attempted step and solves six systems with it (its `DECOMR`
//! and `SLVROD`). For the paper's model (`n = 16`) the matrix is a fixed-size nalgebra matrix on
//! the stack, so a step allocates nothing; other dimensions (the classic test problems) use a
//! `DMatrix`, whose factorisation allocates the matrix and its permutation each time, a cost
//! that only small systems pay.

use nalgebra::{DMatrix, DVector, SMatrix, SVector, LU, U16};

/// The dimension with a stack-allocated factorisation: the paper's 16 states.
const FIXED: usize = 16;

/// An LU factorisation of `W = fac I - J`, reused for every solve of a step.
#[derive(Debug, Clone)]
pub struct WMatrix {
    n: usize,
    storage: Storage,
}

#[derive(Debug, Clone)]
enum Storage {
    Fixed {
        // Boxed once at construction (the factorisation is 2 KiB), written in place after.
        lu: Box<Option<LU<f64, U16, U16>>>,
        rhs: SVector<f64, FIXED>,
    },
    Dynamic {
        lu: Option<LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
        rhs: DVector<f64>,
    },
}

impl WMatrix {
    /// An unfactored matrix for dimension `n`.
    pub fn new(n: usize) -> Self {
        let storage = if n == FIXED {
            Storage::Fixed {
                lu: Box::new(None),
                rhs: SVector::zeros(),
            }
        } else {
            Storage::Dynamic {
                lu: None,
                rhs: DVector::zeros(n),
            }
        };
        Self { n, storage }
    }

    /// Factors `fac I - J` for the row-major Jacobian `jac` (`n * n`); returns `false` if the
    /// matrix is singular (or not finite), in which case the step must be retried smaller.
    pub fn factor(&mut self, jac: &[f64], fac: f64) -> bool {
        let n = self.n;
        if !fac.is_finite() || jac.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let entry = |i: usize, j: usize| {
            let diag = if i == j { fac } else { 0.0 };
            diag - jac[i * n + j]
        };
        match &mut self.storage {
            Storage::Fixed { lu, .. } => {
                let m = SMatrix::<f64, FIXED, FIXED>::from_fn(entry);
                let f = LU::new(m);
                let ok = f.is_invertible();
                **lu = Some(f);
                ok
            }
            Storage::Dynamic { lu, .. } => {
                let m = DMatrix::from_fn(n, n, entry);
                let f = LU::new(m);
                let ok = f.is_invertible();
                *lu = Some(f);
                ok
            }
        }
    }

    /// Overwrites `b` with the solution `x` of `W x = b`.
    ///
    /// # Panics
    ///
    /// If called before a successful [`WMatrix::factor`].
    pub fn solve(&mut self, b: &mut [f64]) {
        match &mut self.storage {
            Storage::Fixed { lu, rhs } => {
                rhs.as_mut_slice().copy_from_slice(b);
                (**lu).as_ref().expect("factored").solve_mut(rhs);
                b.copy_from_slice(rhs.as_slice());
            }
            Storage::Dynamic { lu, rhs } => {
                rhs.as_mut_slice().copy_from_slice(b);
                lu.as_ref().expect("factored").solve_mut(rhs);
                b.copy_from_slice(rhs.as_slice());
            }
        }
    }
}
