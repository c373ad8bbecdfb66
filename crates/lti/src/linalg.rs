//! Small dense linear-algebra helpers shared by the LTI core: validation, conversions between
//! nalgebra and faer, norms, guarded solves, SVD-based rank, null spaces and pseudo-inverses.
//!
//! The factorizations themselves come from nalgebra (LU, QR, Cholesky) and faer (SVD); this module
//! only adds the tolerance conventions of l1sd.

use crate::{LtiError, Mat, Result};

/// Machine epsilon for `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Fails with [`LtiError::NonFinite`] if any entry of `m` is NaN or infinite.
pub fn check_finite(what: &str, m: &Mat) -> Result<()> {
    if m.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(LtiError::NonFinite { what: what.into() })
    }
}

/// Fails with [`LtiError::Dimension`] unless `m` is `rows x cols`.
pub fn check_shape(what: &str, m: &Mat, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(LtiError::dim(
            what,
            format!("{rows}x{cols}"),
            format!("{}x{}", m.nrows(), m.ncols()),
        ))
    }
}

/// Fails unless `m` is square; returns its order.
pub fn check_square(what: &str, m: &Mat) -> Result<usize> {
    if m.nrows() == m.ncols() {
        Ok(m.nrows())
    } else {
        Err(LtiError::dim(
            what,
            "a square matrix",
            format!("{}x{}", m.nrows(), m.ncols()),
        ))
    }
}

/// Copies a nalgebra matrix into a faer matrix.
pub fn to_faer(m: &Mat) -> faer::Mat<f64> {
    faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Copies a faer matrix view into a nalgebra matrix.
pub fn from_faer(m: faer::MatRef<'_, f64>) -> Mat {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Induced ∞-norm ‖M‖∞ = max over rows of the absolute row sum (the norm of Def. 2.1 on vectors).
pub fn norm_inf(m: &Mat) -> f64 {
    (0..m.nrows())
        .map(|i| m.row(i).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Induced 1-norm ‖M‖₁ = max over columns of the absolute column sum.
pub fn norm_1(m: &Mat) -> f64 {
    (0..m.ncols())
        .map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Singular values of `m` in decreasing order (faer SVD). Empty for an empty matrix.
pub fn singular_values(m: &Mat) -> Result<Vec<f64>> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    check_finite("matrix", m)?;
    let f = to_faer(m);
    let mut s = f
        .singular_values()
        .map_err(|_| LtiError::NoConvergence { what: "SVD".into() })?;
    s.sort_by(|a, b| b.partial_cmp(a).unwrap_or(std::cmp::Ordering::Equal));
    Ok(s)
}

/// Spectral norm ‖M‖₂ (largest singular value); 0 for an empty matrix.
pub fn norm_2(m: &Mat) -> Result<f64> {
    Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
}

/// Full SVD `M = U Σ Vᵀ` with square orthogonal `U` (rows×rows) and `V` (cols×cols), and the
/// singular values in decreasing order.
pub fn svd_full(m: &Mat) -> Result<(Mat, Vec<f64>, Mat)> {
    check_finite("matrix", m)?;
    let (r, c) = (m.nrows(), m.ncols());
    if r == 0 || c == 0 {
        return Ok((Mat::identity(r, r), Vec::new(), Mat::identity(c, c)));
    }
    let f = to_faer(m);
    let svd = f
        .svd()
        .map_err(|_| LtiError::NoConvergence { what: "SVD".into() })?;
    let u = from_faer(svd.U());
    let v = from_faer(svd.V());
    let s: Vec<f64> = (0..r.min(c)).map(|i| svd.S()[i]).collect();
    Ok((u, s, v))
}

/// Default rank tolerance for a matrix with singular values `s`: `max(r, c) · ε · σ₁`.
pub fn default_rank_tol(rows: usize, cols: usize, s: &[f64]) -> f64 {
    rows.max(cols) as f64 * EPS * s.first().copied().unwrap_or(0.0)
}

/// Numerical rank: the number of singular values above `tol` (or the default tolerance).
pub fn rank(m: &Mat, tol: Option<f64>) -> Result<usize> {
    let s = singular_values(m)?;
    let t = tol.unwrap_or_else(|| default_rank_tol(m.nrows(), m.ncols(), &s));
    Ok(s.iter().filter(|&&x| x > t).count())
}

/// Orthonormal basis of the (right) null space of `m`, as columns; `tol` as in [`rank`].
pub fn null_space(m: &Mat, tol: Option<f64>) -> Result<Mat> {
    let (_, s, v) = svd_full(m)?;
    let t = tol.unwrap_or_else(|| default_rank_tol(m.nrows(), m.ncols(), &s));
    let r = s.iter().filter(|&&x| x > t).count();
    Ok(v.columns(r, m.ncols() - r).into_owned())
}

/// Moore–Penrose pseudo-inverse M† by SVD, discarding singular values below `tol`.
pub fn pinv(m: &Mat, tol: Option<f64>) -> Result<Mat> {
    let (u, s, v) = svd_full(m)?;
    let t = tol.unwrap_or_else(|| default_rank_tol(m.nrows(), m.ncols(), &s));
    let mut out = Mat::zeros(m.ncols(), m.nrows());
    for (k, &sk) in s.iter().enumerate() {
        if sk > t {
            out += (v.column(k) * u.column(k).transpose()) / sk;
        }
    }
    Ok(out)
}

/// Reciprocal 2-norm condition number σ_min / σ_max of a square matrix (0 when singular).
pub fn rcond(m: &Mat) -> Result<f64> {
    let s = singular_values(m)?;
    match (s.first(), s.last()) {
        (Some(&hi), Some(&lo)) if hi > 0.0 => Ok(lo / hi),
        (None, None) => Ok(1.0),
        _ => Ok(0.0),
    }
}

/// Solves `A X = B` by LU with partial pivoting; fails with [`LtiError::Singular`] when `A` is
/// singular to working precision (reciprocal condition below `n·ε`).
pub fn solve(what: &str, a: &Mat, b: &Mat) -> Result<Mat> {
    let n = check_square(what, a)?;
    if b.nrows() != n {
        return Err(LtiError::dim(
            what,
            format!("{n} right-hand-side rows"),
            format!("{}", b.nrows()),
        ));
    }
    if n == 0 {
        return Ok(Mat::zeros(0, b.ncols()));
    }
    check_finite(what, a)?;
    check_finite(what, b)?;
    if rcond(a)? < (n as f64) * EPS {
        return Err(LtiError::Singular { what: what.into() });
    }
    let lu = a.clone().lu();
    lu.solve(b)
        .ok_or_else(|| LtiError::Singular { what: what.into() })
}

/// Inverse of a square matrix, failing with [`LtiError::Singular`] as [`solve`] does.
pub fn inverse(what: &str, a: &Mat) -> Result<Mat> {
    let n = check_square(what, a)?;
    solve(what, a, &Mat::identity(n, n))
}

/// Block matrix `[[a, b], [c, d]]`; blocks must conform.
pub fn block2(a: &Mat, b: &Mat, c: &Mat, d: &Mat) -> Mat {
    let (r1, c1) = (a.nrows(), a.ncols());
    let (r2, c2) = (c.nrows(), b.ncols());
    let mut m = Mat::zeros(r1 + r2, c1 + c2);
    m.view_mut((0, 0), (r1, c1)).copy_from(a);
    m.view_mut((0, c1), (r1, c2)).copy_from(b);
    m.view_mut((r1, 0), (r2, c1)).copy_from(c);
    m.view_mut((r1, c1), (r2, c2)).copy_from(d);
    m
}

/// Block-diagonal matrix `diag(a, b)`.
pub fn block_diag(a: &Mat, b: &Mat) -> Mat {
    block2(
        a,
        &Mat::zeros(a.nrows(), b.ncols()),
        &Mat::zeros(b.nrows(), a.ncols()),
        b,
    )
}

/// Horizontal concatenation `[a, b]` (equal row counts).
pub fn hcat(a: &Mat, b: &Mat) -> Mat {
    let mut m = Mat::zeros(a.nrows(), a.ncols() + b.ncols());
    m.view_mut((0, 0), (a.nrows(), a.ncols())).copy_from(a);
    m.view_mut((0, a.ncols()), (b.nrows(), b.ncols()))
        .copy_from(b);
    m
}

/// Vertical concatenation `[a; b]` (equal column counts).
pub fn vcat(a: &Mat, b: &Mat) -> Mat {
    let mut m = Mat::zeros(a.nrows() + b.nrows(), a.ncols());
    m.view_mut((0, 0), (a.nrows(), a.ncols())).copy_from(a);
    m.view_mut((a.nrows(), 0), (b.nrows(), b.ncols()))
        .copy_from(b);
    m
}
