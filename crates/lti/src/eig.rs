//! Eigenvalues and generalized eigenvalues (faer's real Schur / QZ).
//!
//! Eigenvalues are returned sorted (by real part, then imaginary part) so that results are
//! deterministic and comparable with reference values.

use crate::linalg::{check_finite, check_square, to_faer};
use crate::{Complex64, LtiError, Mat, Result};

/// Sorts complex numbers by real part, then imaginary part.
pub fn sort_complex(v: &mut [Complex64]) {
    v.sort_by(|a, b| {
        a.re.partial_cmp(&b.re)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.im.partial_cmp(&b.im).unwrap_or(std::cmp::Ordering::Equal))
    });
}

/// Eigenvalues of a real square matrix, sorted.
pub fn eigenvalues(a: &Mat) -> Result<Vec<Complex64>> {
    let n = check_square("eigenvalues", a)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    check_finite("eigenvalues", a)?;
    let f = to_faer(a);
    let mut ev: Vec<Complex64> = f
        .eigenvalues()
        .map_err(|_| LtiError::NoConvergence {
            what: "eigenvalues (real Schur)".into(),
        })?
        .into_iter()
        .map(|c| Complex64::new(c.re, c.im))
        .collect();
    sort_complex(&mut ev);
    Ok(ev)
}

/// A generalized eigenvalue λ = α/β of a pencil (A, E); β = 0 (to working precision) is an
/// infinite eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenEig {
    /// Numerator α.
    pub alpha: Complex64,
    /// Denominator β ≥ 0.
    pub beta: f64,
}

impl GenEig {
    /// The finite eigenvalue α/β, or `None` when |β| ≤ tol·|α|.
    pub fn finite(&self, tol: f64) -> Option<Complex64> {
        if self.beta.abs() <= tol * self.alpha.norm() || self.beta == 0.0 {
            None
        } else {
            Some(self.alpha / self.beta)
        }
    }
}

/// Generalized eigenvalues of the square pencil A − λE by the real QZ algorithm (faer).
pub fn generalized_eigenvalues(a: &Mat, e: &Mat) -> Result<Vec<GenEig>> {
    let n = check_square("generalized eigenvalues: A", a)?;
    crate::linalg::check_shape("generalized eigenvalues: E", e, n, n)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    check_finite("generalized eigenvalues: A", a)?;
    check_finite("generalized eigenvalues: E", e)?;
    let fa = to_faer(a);
    let fe = to_faer(e);
    let g = faer::linalg::solvers::GeneralizedEigen::new_from_real(fa.as_ref(), fe.as_ref())
        .map_err(|_| LtiError::NoConvergence {
            what: "generalized eigenvalues (QZ)".into(),
        })?;
    let sa = g.S_a();
    let sb = g.S_b();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let alpha = Complex64::new(sa[i].re, sa[i].im);
        let b = Complex64::new(sb[i].re, sb[i].im);
        // faer returns complex β for the real problem (with zero imaginary part); normalize so
        // that β is real and non-negative.
        let (alpha, beta) = if b.norm() == 0.0 {
            (alpha, 0.0)
        } else {
            let phase = b / b.norm();
            (alpha / phase, b.norm())
        };
        out.push(GenEig { alpha, beta });
    }
    Ok(out)
}
