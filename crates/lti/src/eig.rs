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
    let mut fa = to_faer(a);
    let mut fe = to_faer(e);
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut s_b = faer::diag::Diag::<f64>::zeros(n);
    // Eigenvalues only: faer 0.24's `GeneralizedEigen::new_from_real` also computes right
    // eigenvectors, whose workspace is under-sized by `gevd_scratch` (it panics, e.g. on 1×1
    // pencils), so the QZ driver is called directly without eigenvectors.
    let par = faer::Par::Seq;
    let req = faer::linalg::gevd::gevd_scratch::<f64>(
        n,
        faer::linalg::evd::ComputeEigenvectors::No,
        faer::linalg::evd::ComputeEigenvectors::No,
        par,
        Default::default(),
    );
    let mut buf = faer::dyn_stack::MemBuffer::new(req);
    faer::linalg::gevd::gevd_real(
        fa.as_mut(),
        fe.as_mut(),
        s_re.as_mut(),
        s_im.as_mut(),
        s_b.as_mut(),
        None,
        None,
        par,
        faer::dyn_stack::MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| LtiError::NoConvergence {
        what: "generalized eigenvalues (QZ)".into(),
    })?;
    // faer stores a complex-conjugate pair in entry j only (as its own `real_to_cplx` reads it):
    // α_j = re_j + i·im_j, α_{j+1} = conj(α_j), both over β_j.
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let (re, im, b) = (s_re[i], s_im[i], s_b[i]);
        if !(re.is_finite() && im.is_finite() && b.is_finite()) {
            return Err(LtiError::NoConvergence {
                what: "generalized eigenvalues (QZ)".into(),
            });
        }
        // Normalize so that β ≥ 0.
        let (sg, beta) = if b < 0.0 { (-1.0, -b) } else { (1.0, b) };
        let alpha = Complex64::new(sg * re, sg * im);
        out.push(GenEig { alpha, beta });
        if im != 0.0 && i + 1 < n {
            out.push(GenEig {
                alpha: alpha.conj(),
                beta,
            });
            i += 2;
        } else {
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generalized_eigenvalues_small_and_infinite() {
        // 1×1 pencils (faer's eigenvector path used to panic on these).
        let g =
            generalized_eigenvalues(&Mat::from_element(1, 1, 3.0), &Mat::from_element(1, 1, 2.0))
                .unwrap();
        assert!((g[0].finite(1e-12).unwrap() - Complex64::new(1.5, 0.0)).norm() < 1e-15);
        let g = generalized_eigenvalues(&Mat::from_element(1, 1, 3.0), &Mat::zeros(1, 1)).unwrap();
        assert!(g[0].finite(1e-12).is_none());
        // diag(1, 2) − λ diag(1, 0): one finite eigenvalue 1, one infinite.
        let a = Mat::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
        let e = Mat::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        let g = generalized_eigenvalues(&a, &e).unwrap();
        let fin: Vec<_> = g.iter().filter_map(|x| x.finite(1e-12)).collect();
        assert_eq!(fin.len(), 1);
        assert!((fin[0] - Complex64::new(1.0, 0.0)).norm() < 1e-14);
        // Complex pair: rotation generator with E = I.
        let a = Mat::from_row_slice(2, 2, &[0.0, 2.0, -2.0, 0.0]);
        let mut ev: Vec<_> = generalized_eigenvalues(&a, &Mat::identity(2, 2))
            .unwrap()
            .iter()
            .filter_map(|x| x.finite(1e-12))
            .collect();
        sort_complex(&mut ev);
        assert!((ev[0] - Complex64::new(0.0, -2.0)).norm() < 1e-14);
        assert!((ev[1] - Complex64::new(0.0, 2.0)).norm() < 1e-14);
        assert!(generalized_eigenvalues(&a, &Mat::identity(3, 3)).is_err());
    }

    #[test]
    fn eigenvalues_sorted() {
        let a = Mat::from_row_slice(3, 3, &[-3.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, -1.0, -1.0]);
        let ev = eigenvalues(&a).unwrap();
        assert!((ev[0] - Complex64::new(-3.0, 0.0)).norm() < 1e-14);
        assert!((ev[1] - Complex64::new(-1.0, -1.0)).norm() < 1e-14);
        assert!((ev[2] - Complex64::new(-1.0, 1.0)).norm() < 1e-14);
    }
}
