//! L1 norm of continuous-time and l1 norm of discrete-time LTI systems: the induced
//! L∞ → L∞ (ℓ∞ → ℓ∞) gains that enter the L1 stability conditions (3.22).
//!
//! # Definition
//!
//! For a stable continuous-time model G = (A, B, C, D) with impulse response entries
//! `h_ij(t) = c_i e^{At} b_j` (c_i the i-th row of C, b_j the j-th column of B),
//!
//! ```text
//!   ‖G‖_L1 = max_i ( ∫₀^∞ Σ_j |h_ij(t)| dt + Σ_j |d_ij| ).
//! ```
//!
//! This is the exact induced L∞ gain (for every row i, the input u_j(t) = sign h_ij(T − t)
//! together with the sign of d_ij attains it as T → ∞). The formula printed after Def. 2.3 of the
//! dissertation, `max_i ∫ Σ_j |c_i e^{At} b_j| dt + ‖D‖∞`, takes the maximum of the integral and
//! of the D row sums separately; it is an upper bound of the expression above and coincides with
//! it when D = 0 (the usual case) or when both maxima are attained in the same row.
//!
//! For a stable discrete-time model the l1 norm is
//! `‖G‖_l1 = max_i Σ_{k≥0} Σ_j |h_ij[k]|` with `h[0] = D`, `h[k] = C A^{k−1} B` (k ≥ 1).
//!
//! # Continuous-time method
//!
//! Written here by hand (no crate offers it):
//!
//! * **Piecewise Chebyshev interpolation.** On each interval `[t_k, t_k + h]` every entry
//!   `h_ij(t_k + hτ)`, τ ∈ [0, 1], is interpolated at the N + 1 = 17 Chebyshev–Lobatto points
//!   τ_g = (1 − cos(πg/N))/2. The state is propagated exactly:
//!   `X(t_k + hτ_g) = e^{Ahτ_g} X(t_k)`, `X(0) = B`, with the node exponentials `e^{Ahτ_g}`
//!   precomputed once per step-size level (from [`crate::expm::expm_t`], or by squaring the
//!   matrices of the level with half the step: `e^{2Ahτ} = (e^{Ahτ})²`).
//! * **Exact integral of |p|.** The Chebyshev coefficients a_k of the interpolant p follow from a
//!   discrete cosine transform of the node values. If `|a_0| > Σ_{k≥1} |a_k|`, p has no zero on
//!   the interval. Otherwise p is sampled densely (Clenshaw) and every sign change is refined by
//!   the Illinois (modified regula falsi) method. Between consecutive roots r_s, r_{s+1} the
//!   integral is `|P(r_{s+1}) − P(r_s)|` with P the Chebyshev antiderivative
//!   (`P = Σ b_k T_k`, `b_1 = a_0 − a_2/2`, `b_k = (a_{k−1} − a_{k+1})/(2k)`), so the kinks of
//!   |h| cost no accuracy.
//! * **Adaptive step.** The local error estimate of an entry is `h (|a_{N−1}| + |a_N|)`
//!   (an estimate of `∫|h − p|`, which bounds the error of `∫|p|`). The first step is
//!   1/ρ(A) (spectral radius); a step is halved when under-resolved and doubled after a step whose
//!   estimate is far below the local tolerance. The local tolerance is relative to the interval's
//!   own contribution, so the summed integration error stays below a fraction of `rtol·value`.
//! * **Rigorous tail bound.** With x_j(T) = e^{AT} b_j and 0 < α < −max Re λ(A)
//!   (α = half the stability margin),
//!
//!   ```text
//!   ∫_T^∞ |c_i e^{At} b_j| dt = ∫₀^∞ e^{−αs} |c_i e^{(A+αI)s} x_j(T)| ds
//!                             ≤ sqrt(1/(2α)) · sqrt( x_j(T)ᵀ W_i x_j(T) )        (Cauchy–Schwarz)
//!   ```
//!
//!   where `W_i = ∫₀^∞ e^{(A+αI)ᵀs} c_iᵀ c_i e^{(A+αI)s} ds` solves the Lyapunov equation
//!   `(A+αI)ᵀ W + W (A+αI) + c_iᵀ c_i = 0`. The march stops at the first interval end T where
//!   `max_i (integration error estimate_i + Σ_j tail bound_ij) ≤ rtol · value`; that sum is the
//!   reported `error_bound` and T the reported `horizon`.
//!
//! The tail bound is rigorous (up to the rounding of W); the integration part of `error_bound` is
//! an a-posteriori estimate (trailing Chebyshev coefficients), not a proof. Floating-point
//! rounding of the state propagation is not included: on the stiff reference system of the
//! fixtures (poles −0.2 … −15000) the actual error against 50-digit arithmetic is 2.2e−11
//! relative. Rounding in the
//! propagated exponentials is not part of `error_bound`: it is about 1e-15 relative for
//! well-scaled models and reaches ~1e-12 for stiff, badly scaled realizations (e.g. a companion
//! form with poles −0.2 and −15000). Tolerances below that level are honoured only formally and
//! cost many small steps; `rtol` ≥ 1e-10 is the intended range. Estimates below the rounding level
//! of the node values (`16 (n+4) ε ‖c_i‖₁ ‖e^{Ahτ}‖∞ ‖x_j‖∞` per unit time) are accepted as resolved,
//! and steps are never halved below 2⁻⁸/‖A‖₁.
//!
//! # Discrete-time method
//!
//! The impulse response is summed term by term, `x[1] = B`, `x[k+1] = A x[k]`. After K terms the
//! remainder is bounded rigorously by scaling with ρ, r(A) < ρ < 1 (r the spectral radius,
//! ρ = (1 + r)/2):
//!
//! ```text
//!   Σ_{s≥0} |c_i A^s y| = Σ_s ρ^s |c_i (A/ρ)^s y| ≤ sqrt(1/(1 − ρ²)) · sqrt(yᵀ W_i y),
//!   (A/ρ)ᵀ W_i (A/ρ) − W_i + c_iᵀ c_i = 0,          y = x_j[K+1],
//! ```
//!
//! and the sum stops once `max_i tail_i ≤ rtol · value`. The reported `horizon` is K·Ts
//! (seconds).

use crate::linalg::norm_inf;
use crate::{LtiError, Mat, Result, StateSpace};
use std::collections::BTreeMap;

/// Default relative tolerance of [`l1_norm`] and [`l1_norm_rows`].
pub const DEFAULT_RTOL: f64 = 1e-9;

/// Smallest relative tolerance honoured; smaller requests are raised to it.
pub const MIN_RTOL: f64 = 1e-13;

/// Chebyshev degree of the piecewise interpolant.
const DEG: usize = 16;
/// Number of uniform samples of an interpolant used to locate its sign changes.
const ROOT_SAMPLES: usize = 4 * DEG;
/// Fraction of `rtol·value` granted to the integration error.
const KAPPA: f64 = 0.25;
/// A step is doubled when its error estimate is below `GROW ·` local tolerance.
const GROW: f64 = 1e-3;
/// Limits that turn a runaway computation into [`LtiError::NoConvergence`].
const MAX_INTERVALS: usize = 200_000;
const MAX_DISCRETE_STEPS: usize = 20_000_000;
/// Levels of halving allowed below the step 1/‖A‖₁ (finest step 2^{−8}/‖A‖₁).
const EXTRA_LEVELS: i32 = 8;

/// An estimate of a norm with its error bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormEstimate {
    /// The norm value.
    pub value: f64,
    /// Bound of |value − true norm|: integration error estimate plus the rigorous tail bound
    /// (continuous) or the rigorous tail bound (discrete).
    pub error_bound: f64,
    /// Time (s) up to which the impulse response was integrated (discrete: K·Ts).
    pub horizon: f64,
}

/// Per-row values with their error bounds (internal result).
#[derive(Debug, Clone)]
struct RowsEstimate {
    rows: Vec<f64>,
    errors: Vec<f64>,
    horizon: f64,
}

impl RowsEstimate {
    fn to_estimate(&self) -> NormEstimate {
        let value = self.rows.iter().copied().fold(0.0, f64::max);
        // |max_i a_i − max_i b_i| ≤ max_i |a_i − b_i|.
        let error_bound = self.errors.iter().copied().fold(0.0, f64::max);
        NormEstimate {
            value,
            error_bound,
            horizon: self.horizon,
        }
    }
}

/// ‖G‖_L1 (continuous time) or ‖G‖_l1 (discrete time) of a stable model, to the relative
/// tolerance [`DEFAULT_RTOL`] (see the module documentation for the definition and the method).
///
/// Errors: [`LtiError::Unstable`] for an unstable model; [`LtiError::NoConvergence`] if the
/// impulse response cannot be resolved within the internal limits.
pub fn l1_norm(sys: &StateSpace) -> Result<f64> {
    Ok(l1_norm_with_error(sys, DEFAULT_RTOL)?.value)
}

/// ‖G‖_L1 / ‖G‖_l1 with its error bound and integration horizon. The computation stops when
/// `error_bound ≤ rtol · value`; `rtol` must lie in (0, 1) and is raised to [`MIN_RTOL`] if smaller.
/// If that cannot be reached (rounding), the honest, larger `error_bound` is returned.
pub fn l1_norm_with_error(sys: &StateSpace, rtol: f64) -> Result<NormEstimate> {
    Ok(rows_estimate(sys, rtol)?.to_estimate())
}

/// The per-output-row values `∫₀^∞ Σ_j |h_ij| dt + Σ_j |d_ij|` (discrete: `Σ_k Σ_j |h_ij[k]|`);
/// their maximum is the norm. Each row is accurate to about `DEFAULT_RTOL · ‖G‖` (absolute error
/// relative to the largest row).
pub fn l1_norm_rows(sys: &StateSpace) -> Result<Vec<f64>> {
    Ok(rows_estimate(sys, DEFAULT_RTOL)?.rows)
}

fn rows_estimate(sys: &StateSpace, rtol: f64) -> Result<RowsEstimate> {
    if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
        return Err(LtiError::Invalid(format!(
            "L1 norm: relative tolerance must lie in (0, 1), got {rtol}"
        )));
    }
    let rtol = rtol.max(MIN_RTOL);
    let (p, m, n) = (sys.outputs(), sys.inputs(), sys.order());
    let d_rows: Vec<f64> = (0..p)
        .map(|i| (0..m).map(|j| sys.d()[(i, j)].abs()).sum())
        .collect();
    if n == 0 || p == 0 || m == 0 {
        return Ok(RowsEstimate {
            rows: d_rows,
            errors: vec![0.0; p],
            horizon: 0.0,
        });
    }
    let what = if sys.is_continuous() {
        "L1 norm"
    } else {
        "l1 norm"
    };
    sys.require_stable(what)?;
    if norm_inf(sys.b()) == 0.0 || norm_inf(sys.c()) == 0.0 {
        return Ok(RowsEstimate {
            rows: d_rows,
            errors: vec![0.0; p],
            horizon: 0.0,
        });
    }
    match sys.ts() {
        None => continuous_rows(sys, rtol, d_rows),
        Some(ts) => discrete_rows(sys, rtol, ts, d_rows),
    }
}

// ---------------------------------------------------------------------------------------------
// Lyapunov equations for the tail bounds.
// ---------------------------------------------------------------------------------------------

/// Solves A X + X Aᵀ + Q = 0 (A stable), Bartels–Stewart ([`crate::lyapunov::lyap`]).
fn lyap_c(a: &Mat, q: &Mat) -> Result<Mat> {
    crate::lyapunov::lyap(a, q)
}

/// Solves A X Aᵀ − X + Q = 0 (A Schur stable), [`crate::lyapunov::dlyap`].
fn lyap_d(a: &Mat, q: &Mat) -> Result<Mat> {
    crate::lyapunov::dlyap(a, q)
}

/// Quadratic-form tail bounds `Σ_j sqrt(max(0, x_jᵀ W_i x_j) · scale)` for every row i.
fn tail_rows(w: &[Mat], x: &Mat, scale: f64, out: &mut [f64]) {
    let n = x.nrows();
    for (i, wi) in w.iter().enumerate() {
        let mut s = 0.0;
        for j in 0..x.ncols() {
            let xj = x.column(j);
            let mut q = 0.0;
            for c in 0..n {
                let mut r = 0.0;
                for l in 0..n {
                    r += wi[(l, c)] * xj[l];
                }
                q += r * xj[c];
            }
            s += (q.max(0.0) * scale).sqrt();
        }
        out[i] = s;
    }
}

/// The matrices W_i of the tail bounds, one per output row, for the Lyapunov solver `solve`
/// applied to (`at`, c_iᵀ c_i).
fn row_gramians(at: &Mat, c: &Mat, solve: fn(&Mat, &Mat) -> Result<Mat>) -> Result<Vec<Mat>> {
    (0..c.nrows())
        .map(|i| {
            let ci = c.row(i).into_owned();
            let q = ci.transpose() * &ci;
            let w = solve(at, &q)?;
            if w.iter().all(|v| v.is_finite()) {
                Ok(w)
            } else {
                Err(LtiError::NoConvergence {
                    what: "L1 norm: Lyapunov equation of the tail bound".into(),
                })
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Chebyshev machinery.
// ---------------------------------------------------------------------------------------------

/// Chebyshev–Lobatto interpolation on [−1, 1] with increasing nodes x_g = −cos(πg/N).
struct Cheb {
    /// Nodes mapped to [0, 1]: τ_g = (1 + x_g)/2.
    tau: Vec<f64>,
    /// Row-major (N+1)×(N+1) matrix mapping node values to Chebyshev coefficients.
    dct: Vec<f64>,
}

impl Cheb {
    fn new() -> Self {
        let n = DEG;
        let nf = n as f64;
        let tau = (0..=n)
            .map(|g| {
                // (1 − cos θ)/2 = sin²(θ/2), exact at both ends and free of cancellation.
                let s = (std::f64::consts::PI * g as f64 / (2.0 * nf)).sin();
                s * s
            })
            .collect();
        let mut dct = vec![0.0; (n + 1) * (n + 1)];
        for k in 0..=n {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let rowscale = if k == 0 || k == n { 0.5 } else { 1.0 };
            for g in 0..=n {
                let w = if g == 0 || g == n { 0.5 } else { 1.0 };
                let ang = std::f64::consts::PI * ((k * g) % (2 * n)) as f64 / nf;
                dct[k * (n + 1) + g] = 2.0 / nf * w * rowscale * sign * ang.cos();
            }
        }
        Cheb { tau, dct }
    }

    /// Chebyshev coefficients a_0..a_N of the interpolant of `vals` (at the increasing nodes).
    fn coeffs(&self, vals: &[f64], out: &mut [f64]) {
        let n1 = DEG + 1;
        for (k, o) in out.iter_mut().enumerate().take(n1) {
            let row = &self.dct[k * n1..(k + 1) * n1];
            *o = row.iter().zip(vals).map(|(a, b)| a * b).sum();
        }
    }
}

/// Clenshaw evaluation of Σ a_k T_k(x).
fn clenshaw(a: &[f64], x: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ak in a.iter().skip(1).rev() {
        let b0 = 2.0 * x * b1 - b2 + ak;
        b2 = b1;
        b1 = b0;
    }
    x * b1 - b2 + a[0]
}

/// Coefficients of an antiderivative of Σ_{k≤N} a_k T_k (length N + 2, constant term 0).
fn antiderivative(a: &[f64], out: &mut [f64]) {
    let n = a.len() - 1;
    let get = |k: usize| if k <= n { a[k] } else { 0.0 };
    out[0] = 0.0;
    out[1] = a[0] - 0.5 * get(2);
    for (k, o) in out.iter_mut().enumerate().take(n + 2).skip(2) {
        *o = (get(k - 1) - get(k + 1)) / (2.0 * k as f64);
    }
}

/// Root of the Chebyshev series `a` in [lo, hi] given f(lo)·f(hi) < 0 (Illinois method).
fn illinois(a: &[f64], mut lo: f64, mut flo: f64, mut hi: f64, mut fhi: f64) -> f64 {
    let mut c = 0.5 * (lo + hi);
    for _ in 0..100 {
        c = hi - fhi * (hi - lo) / (fhi - flo);
        if !(c > lo.min(hi) && c < lo.max(hi)) {
            c = 0.5 * (lo + hi);
        }
        let fc = clenshaw(a, c);
        if fc == 0.0 {
            return c;
        }
        if fc * fhi < 0.0 {
            lo = hi;
            flo = fhi;
        } else {
            flo *= 0.5;
        }
        hi = c;
        fhi = fc;
        if (hi - lo).abs() <= 4.0 * f64::EPSILON {
            break;
        }
    }
    c
}

/// ∫_{−1}^{1} |Σ a_k T_k(x)| dx, exact up to the location of the sign changes.
fn abs_integral(a: &[f64], anti: &mut [f64], pts: &mut Vec<f64>) -> f64 {
    antiderivative(a, anti);
    let rest: f64 = a.iter().skip(1).map(|v| v.abs()).sum();
    if a[0].abs() > rest {
        // No sign change on [−1, 1].
        return (clenshaw(anti, 1.0) - clenshaw(anti, -1.0)).abs();
    }
    pts.clear();
    pts.push(-1.0);
    let mut xp = -1.0;
    let mut fp = clenshaw(a, -1.0);
    for s in 1..=ROOT_SAMPLES {
        let x = if s == ROOT_SAMPLES {
            1.0
        } else {
            -1.0 + 2.0 * s as f64 / ROOT_SAMPLES as f64
        };
        let f = clenshaw(a, x);
        if f == 0.0 {
            pts.push(x);
        } else if fp * f < 0.0 {
            pts.push(illinois(a, xp, fp, x, f));
        }
        xp = x;
        fp = f;
    }
    pts.push(1.0);
    let mut total = 0.0;
    let mut prev = clenshaw(anti, pts[0]);
    for &x in pts.iter().skip(1) {
        let v = clenshaw(anti, x);
        total += (v - prev).abs();
        prev = v;
    }
    total
}

// ---------------------------------------------------------------------------------------------
// Continuous time.
// ---------------------------------------------------------------------------------------------

/// One interpolated interval: contributions and error estimates per row, end state.
struct Interval {
    integral: Vec<f64>,
    estimate: Vec<f64>,
    floor: Vec<f64>,
    x_end: Mat,
}

struct Marcher<'a> {
    a: &'a Mat,
    c: &'a Mat,
    h0: f64,
    cheb: Cheb,
    /// Per level: the node exponentials and max_g ‖e^{Ahτ_g}‖∞.
    levels: BTreeMap<i32, (Vec<Mat>, f64)>,
    c_row_norms: Vec<f64>,
    min_level: i32,
}

impl<'a> Marcher<'a> {
    fn step(&self, level: i32) -> f64 {
        self.h0 * 2f64.powi(level)
    }

    /// Node exponentials e^{A h τ_g} of a level (lazily computed and cached).
    fn nodes(&mut self, level: i32) -> Result<&(Vec<Mat>, f64)> {
        if !self.levels.contains_key(&level) {
            let mats: Vec<Mat> = if let Some((finer, _)) = self.levels.get(&(level - 1)) {
                finer.iter().map(|e| e * e).collect()
            } else {
                let h = self.step(level);
                self.cheb
                    .tau
                    .iter()
                    .map(|&t| crate::expm::expm_t(self.a, h * t))
                    .collect::<Result<Vec<Mat>>>()?
            };
            let emax = mats.iter().map(norm_inf).fold(0.0, f64::max);
            self.levels.insert(level, (mats, emax));
        }
        Ok(&self.levels[&level])
    }

    fn interval(&mut self, level: i32, x: &Mat) -> Result<Interval> {
        let h = self.step(level);
        let (p, m) = (self.c.nrows(), x.ncols());
        let n1 = DEG + 1;
        let mut vals = vec![0.0; p * m * n1];
        let mut xmax = vec![0.0f64; m];
        let mut x_end = x.clone();
        let enorm;
        {
            let c = self.c;
            let (nodes, en) = self.nodes(level)?;
            enorm = *en;
            for (g, e) in nodes.iter().enumerate() {
                let xg = if g == 0 { x.clone() } else { e * x };
                let y = c * &xg;
                for j in 0..m {
                    let mx = xg.column(j).amax();
                    xmax[j] = xmax[j].max(mx);
                    for i in 0..p {
                        vals[(i * m + j) * n1 + g] = y[(i, j)];
                    }
                }
                if g == DEG {
                    x_end = xg;
                }
            }
        }
        let mut coef = vec![0.0; n1];
        let mut anti = vec![0.0; n1 + 1];
        let mut pts = Vec::with_capacity(ROOT_SAMPLES + 2);
        let mut integral = vec![0.0; p];
        let mut estimate = vec![0.0; p];
        let mut floor = vec![0.0; p];
        // Rounding level of the node values: n·eps·‖c_i‖₁·‖e^{Ahτ}‖∞·‖x_j‖∞ (with the
        // accuracy of the exponentials); estimates below a multiple of it cannot be improved.
        let xsum: f64 = xmax.iter().sum::<f64>() * enorm.max(1.0);
        let noise = 16.0 * (x.nrows() + 4) as f64 * f64::EPSILON;
        for i in 0..p {
            for j in 0..m {
                let v = &vals[(i * m + j) * n1..(i * m + j + 1) * n1];
                self.cheb.coeffs(v, &mut coef);
                integral[i] += 0.5 * h * abs_integral(&coef, &mut anti, &mut pts);
                estimate[i] += h * (coef[DEG - 1].abs() + coef[DEG].abs());
            }
            floor[i] = noise * h * self.c_row_norms[i] * xsum;
        }
        if integral.iter().chain(&estimate).any(|v| !v.is_finite())
            || x_end.iter().any(|v| !v.is_finite())
        {
            return Err(LtiError::NoConvergence {
                what: "L1 norm: impulse response overflows".into(),
            });
        }
        Ok(Interval {
            integral,
            estimate,
            floor,
            x_end,
        })
    }
}

fn continuous_rows(sys: &StateSpace, rtol: f64, d_rows: Vec<f64>) -> Result<RowsEstimate> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let n = a.nrows();
    let poles = sys.poles()?;
    let margin = -poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let rho = poles.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let alpha = 0.5 * margin;
    let shifted_t = a.transpose() + Mat::identity(n, n) * alpha;
    let w = row_gramians(&shifted_t, c, lyap_c)?;
    let c_row_norms = (0..c.nrows())
        .map(|i| c.row(i).iter().map(|v| v.abs()).sum())
        .collect();
    let h0 = 1.0 / rho;
    let anorm = crate::linalg::norm_1(a).max(rho);
    let min_level = -((h0 * anorm).log2().ceil() as i32).max(0) - EXTRA_LEVELS;
    let mut marcher = Marcher {
        a,
        c,
        h0,
        cheb: Cheb::new(),
        levels: BTreeMap::new(),
        c_row_norms,
        min_level,
    };
    let mut kappa = KAPPA;
    let mut last = None;
    for _attempt in 0..3 {
        let (est, ok) = march(&mut marcher, b, &w, alpha, margin, rtol, kappa, &d_rows)?;
        if ok {
            return Ok(est);
        }
        last = Some(est);
        kappa /= 8.0;
    }
    Ok(last.expect("at least one attempt"))
}

/// Marches over [0, T] until the error bound meets `rtol`. Returns the estimate and whether the
/// requested tolerance was met.
#[allow(clippy::too_many_arguments)]
fn march(
    mk: &mut Marcher<'_>,
    b: &Mat,
    w: &[Mat],
    alpha: f64,
    margin: f64,
    rtol: f64,
    kappa: f64,
    d_rows: &[f64],
) -> Result<(RowsEstimate, bool)> {
    let p = d_rows.len();
    let tail_scale = 1.0 / (2.0 * alpha);
    let mut integ = vec![0.0; p];
    let mut err = vec![0.0; p];
    let mut tail = vec![0.0; p];
    let mut x = b.clone();
    let mut t = 0.0;
    let mut level = 0i32;
    let t_scale_min = 40.0 / margin;
    for _ in 0..MAX_INTERVALS {
        tail_rows(w, &x, tail_scale, &mut tail);
        let value = integ
            .iter()
            .zip(d_rows)
            .map(|(a, b)| a + b)
            .fold(0.0, f64::max);
        let bound = (0..p).map(|i| err[i] + tail[i]).fold(0.0, f64::max);
        let max_err = err.iter().copied().fold(0.0, f64::max);
        let max_tail = tail.iter().copied().fold(0.0, f64::max);
        let done = bound <= rtol * value || bound <= f64::MIN_POSITIVE;
        let stuck = max_err > rtol * value && max_tail <= 1e-3 * rtol * value;
        if done || stuck {
            let rows = (0..p).map(|i| integ[i] + d_rows[i]).collect();
            let errors = (0..p).map(|i| err[i] + tail[i]).collect();
            return Ok((
                RowsEstimate {
                    rows,
                    errors,
                    horizon: t,
                },
                done,
            ));
        }
        let mut halved = false;
        let (iv, tau) = loop {
            let h = mk.step(level);
            let iv = mk.interval(level, &x)?;
            let imax = iv.integral.iter().copied().fold(0.0, f64::max);
            let t_scale = (t + h).max(t_scale_min);
            let tau = kappa * rtol * (imax / p as f64).max(h * value / t_scale);
            let ok = (0..p).all(|i| iv.estimate[i] <= tau + iv.floor[i]);
            if ok || level <= mk.min_level {
                break (iv, tau);
            }
            level -= 1;
            halved = true;
        };
        let h = mk.step(level);
        for i in 0..p {
            integ[i] += iv.integral[i];
            err[i] += iv.estimate[i];
        }
        t += h;
        x = iv.x_end;
        let emax = iv.estimate.iter().copied().fold(0.0, f64::max);
        if !halved && emax <= GROW * tau {
            level += 1;
        }
    }
    Err(LtiError::NoConvergence {
        what: format!("L1 norm: impulse response not resolved within {MAX_INTERVALS} intervals"),
    })
}

// ---------------------------------------------------------------------------------------------
// Discrete time.
// ---------------------------------------------------------------------------------------------

fn discrete_rows(sys: &StateSpace, rtol: f64, ts: f64, d_rows: Vec<f64>) -> Result<RowsEstimate> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let p = c.nrows();
    let r = sys.stability_margin()?;
    let rho = 0.5 * (1.0 + r);
    let scaled_t = a.transpose() / rho;
    let w = row_gramians(&scaled_t, c, lyap_d)?;
    let tail_scale = 1.0 / (1.0 - rho * rho);
    let mut sums = vec![0.0; p];
    let mut tail = vec![0.0; p];
    let mut x = b.clone();
    for k in 1..=MAX_DISCRETE_STEPS {
        // x = x[k] = A^{k−1} B; add h[k] = C x[k].
        let y = c * &x;
        for (i, s) in sums.iter_mut().enumerate() {
            *s += y.row(i).iter().map(|v| v.abs()).sum::<f64>();
        }
        x = a * &x;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(LtiError::NoConvergence {
                what: "l1 norm: impulse response overflows".into(),
            });
        }
        tail_rows(&w, &x, tail_scale, &mut tail);
        let value = (0..p).map(|i| sums[i] + d_rows[i]).fold(0.0, f64::max);
        let bound = tail.iter().copied().fold(0.0, f64::max);
        if bound <= rtol * value || bound <= f64::MIN_POSITIVE {
            return Ok(RowsEstimate {
                rows: (0..p).map(|i| sums[i] + d_rows[i]).collect(),
                errors: tail.clone(),
                horizon: k as f64 * ts,
            });
        }
    }
    Err(LtiError::NoConvergence {
        what: format!("l1 norm: tail bound not met within {MAX_DISCRETE_STEPS} terms"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Controllable canonical form of num(s)/den(s), den monic of degree n, num of degree < n
    /// (coefficients in ascending powers), plus feedthrough d.
    fn ccf(num: &[f64], den: &[f64], d: f64) -> StateSpace {
        let n = den.len() - 1;
        assert!((den[n] - 1.0).abs() < 1e-15);
        let mut a = Mat::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -den[j];
        }
        let mut b = Mat::zeros(n, 1);
        b[(n - 1, 0)] = 1.0;
        let mut c = Mat::zeros(1, n);
        for (j, v) in num.iter().enumerate() {
            c[(0, j)] = *v;
        }
        StateSpace::new(a, b, c, Mat::from_element(1, 1, d)).unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn first_order() {
        for &a in &[0.01, 1.0, 7.0, 1e4] {
            let g = ccf(&[1.0], &[a, 1.0], 0.0);
            let v = l1_norm(&g).unwrap();
            assert!(rel(v, 1.0 / a) < 1e-9, "a={a}: {v}");
            let g = ccf(&[a], &[a, 1.0], 0.0);
            let e = l1_norm_with_error(&g, 1e-9).unwrap();
            assert!(rel(e.value, 1.0) < 1e-9, "a={a}: {e:?}");
            assert!(e.error_bound <= 1e-9 * e.value);
        }
    }

    #[test]
    fn second_order_coth() {
        for &w in &[1.0, 50.0] {
            for &z in &[0.1, 0.5, 0.9] {
                let g = ccf(&[w * w], &[w * w, 2.0 * z * w, 1.0], 0.0);
                let exact = 1.0 / (std::f64::consts::PI * z / (2.0 * (1.0 - z * z).sqrt())).tanh();
                let e = l1_norm_with_error(&g, 1e-10).unwrap();
                assert!(rel(e.value, exact) < 1e-8, "w={w} z={z}: {e:?} vs {exact}");
            }
        }
    }

    #[test]
    fn sign_change_response() {
        // (s − 1)/(s + 1)²: h = (1 − 2t) e^{−t}, ∫|h| = 4 e^{−1/2} − 1.
        let g = ccf(&[-1.0, 1.0], &[1.0, 2.0, 1.0], 0.0);
        let exact = 4.0 * (-0.5f64).exp() - 1.0;
        let v = l1_norm(&g).unwrap();
        assert!(rel(v, exact) < 1e-9, "{v} vs {exact}");
        // With feedthrough d = 0.3 the value adds |d|.
        let g = ccf(&[-1.0, 1.0], &[1.0, 2.0, 1.0], -0.3);
        assert!(rel(l1_norm(&g).unwrap(), exact + 0.3) < 1e-9);
    }

    #[test]
    fn stiff_sum_of_exponentials() {
        // h = a e^{−p1 t} − b e^{−p2 t}, poles −0.2 and −15000, one sign change at
        // t* = ln(b/a)/(p2 − p1). ∫|h| = ∫h − 2 F(t*) with F(t) = ∫₀ᵗ h (F(t*) < 0).
        let (a, b, p1, p2) = (1.0f64, 45000.0f64, 0.2f64, 15000.0f64);
        let ts = (b / a).ln() / (p2 - p1);
        let f = |t: f64| a * (-(-p1 * t).exp_m1()) / p1 - b * (-(-p2 * t).exp_m1()) / p2;
        let exact = (a / p1 - b / p2) - 2.0 * f(ts);
        let g = ccf(&[a * p2 - b * p1, a - b], &[p1 * p2, p1 + p2, 1.0], 0.0);
        let e = l1_norm_with_error(&g, 1e-9).unwrap();
        assert!(rel(e.value, exact) < 1e-8, "{e:?} vs {exact}");
        // The bound excludes rounding in the propagated exponentials (≈ 2e-12 relative here,
        // the realization has ‖c‖·‖x(t)‖ ≫ |h(t)|).
        assert!(
            (e.value - exact).abs() <= e.error_bound + 1e-11 * exact,
            "{e:?} vs {exact}"
        );
        let e6 = l1_norm_with_error(&g, 1e-6).unwrap();
        assert!(rel(e6.value, exact) < 1e-6, "{e6:?} vs {exact}");
    }

    #[test]
    fn error_bound_is_honest() {
        for &z in &[0.05, 0.3, 0.7] {
            let g = ccf(&[1.0], &[1.0, 2.0 * z, 1.0], 0.0);
            let exact = 1.0 / (std::f64::consts::PI * z / (2.0 * (1.0 - z * z).sqrt())).tanh();
            for &rtol in &[1e-4, 1e-6, 1e-9] {
                let e = l1_norm_with_error(&g, rtol).unwrap();
                assert!(e.error_bound <= rtol * e.value, "{e:?}");
                assert!(
                    (e.value - exact).abs() <= e.error_bound,
                    "z={z} rtol={rtol}: {e:?}"
                );
                assert!(e.horizon > 0.0);
            }
        }
    }

    /// Deterministic stable 10-state 3×3 test system (same formula as the Python reference).
    fn test_mimo() -> StateSpace {
        let f = |i: usize, j: usize, s: f64| {
            let (i, j) = ((i + 1) as f64, (j + 1) as f64);
            (0.9 * i * j.powf(0.7) + 0.37 * i * i + s).sin()
        };
        let n = 10;
        let a = Mat::from_fn(n, n, |i, j| {
            1.5 * f(i, j, 0.0) - if i == j { 2.5 } else { 0.0 }
        });
        let b = Mat::from_fn(n, 3, |i, j| f(i, j, 1.0));
        let c = Mat::from_fn(3, n, |i, j| f(i, j, 2.0));
        StateSpace::new_strictly_proper(a, b, c).unwrap()
    }

    #[test]
    fn mimo_against_reference() {
        // python3 /tmp/l1ref/ref.py: eigen-decomposition impulse response, roots by brentq on a
        // 200001-point grid, scipy.integrate.quad (epsrel 1e-13) between sign changes.
        let reference = [6.506431901715551, 3.479252031908596, 5.882257885928768];
        let g = test_mimo();
        let rows = l1_norm_rows(&g).unwrap();
        for (r, e) in rows.iter().zip(reference) {
            assert!(rel(*r, e) < 1e-8, "{rows:?}");
        }
        let e = l1_norm_with_error(&g, 1e-6).unwrap();
        assert!(rel(e.value, reference[0]) < 1e-6, "{e:?}");
        assert!(rel(l1_norm(&g).unwrap(), reference[0]) < 1e-8);
    }

    #[test]
    fn lower_bounds_dc_and_frequency() {
        let g = test_mimo();
        let v = l1_norm(&g).unwrap();
        for &w in &[0.0, 0.3, 1.0, 2.28, 5.0, 30.0] {
            let gw = g.eval(crate::Complex64::new(0.0, w)).unwrap();
            for i in 0..3 {
                let s: f64 = (0..3).map(|j| gw[(i, j)].norm()).sum();
                assert!(v >= s * (1.0 - 1e-12), "w={w}: {v} < {s}");
            }
        }
        let dc = g.dc_gain().unwrap();
        assert!(v >= (0..3).map(|j| dc[(0, j)].abs()).sum::<f64>());
        // Resonant SISO: the L1 norm dominates the Hinf peak 1/(2ζ√(1−ζ²)).
        let z: f64 = 0.05;
        let g = ccf(&[1.0], &[1.0, 2.0 * z, 1.0], 0.0);
        assert!(l1_norm(&g).unwrap() >= 1.0 / (2.0 * z * (1.0 - z * z).sqrt()));
    }

    #[test]
    fn mimo_row_maximum_with_feedthrough() {
        // G = [[1/(s+1), 2/(s+2)], [−3/(s+0.5), 0]] + D, D = [[0, 0.5], [1, −1]]:
        // rows 1 + 1 + 0.5 = 2.5 and 6 + 2 = 8.
        let a = Mat::from_diagonal(&crate::Vector::from_vec(vec![-1.0, -2.0, -0.5]));
        let b = Mat::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 2.0, -3.0, 0.0]);
        let c = Mat::from_row_slice(2, 3, &[1.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let d = Mat::from_row_slice(2, 2, &[0.0, 0.5, 1.0, -1.0]);
        let g = StateSpace::new(a, b, c, d).unwrap();
        let rows = l1_norm_rows(&g).unwrap();
        assert!(
            rel(rows[0], 2.5) < 1e-9 && rel(rows[1], 8.0) < 1e-9,
            "{rows:?}"
        );
        assert!(rel(l1_norm(&g).unwrap(), 8.0) < 1e-9);
    }

    #[test]
    fn degenerate_models() {
        use crate::Domain;
        let d = Mat::from_row_slice(2, 2, &[1.0, -2.0, 3.0, 0.5]);
        let g = StateSpace::static_gain(d.clone(), Domain::Continuous).unwrap();
        assert_eq!(l1_norm(&g).unwrap(), 3.5);
        assert_eq!(l1_norm_rows(&g).unwrap(), vec![3.0, 3.5]);
        let gd = StateSpace::static_gain(d.clone(), Domain::Discrete { ts: 0.1 }).unwrap();
        assert_eq!(l1_norm(&gd).unwrap(), 3.5);
        // B = 0 and C = 0.
        let a = Mat::from_row_slice(2, 2, &[-1.0, 2.0, 0.0, -3.0]);
        let g =
            StateSpace::new(a.clone(), Mat::zeros(2, 2), Mat::identity(2, 2), d.clone()).unwrap();
        assert_eq!(l1_norm(&g).unwrap(), 3.5);
        let g = StateSpace::new(a, Mat::identity(2, 2), Mat::zeros(2, 2), d).unwrap();
        assert_eq!(l1_norm(&g).unwrap(), 3.5);
        // One zero row of C.
        let a = Mat::from_row_slice(1, 1, &[-2.0]);
        let c = Mat::from_row_slice(2, 1, &[0.0, 4.0]);
        let g = StateSpace::new_strictly_proper(a, Mat::identity(1, 1), c).unwrap();
        let rows = l1_norm_rows(&g).unwrap();
        assert_eq!(rows[0], 0.0);
        assert!(rel(rows[1], 2.0) < 1e-9);
    }

    #[test]
    fn unstable_and_invalid() {
        let g = ccf(&[1.0], &[-1.0, 1.0], 0.0);
        assert!(matches!(l1_norm(&g), Err(LtiError::Unstable { .. })));
        let g = ccf(&[1.0], &[0.0, 1.0], 0.0);
        assert!(matches!(l1_norm(&g), Err(LtiError::Unstable { .. })));
        let g = ccf(&[1.0], &[1.0, 0.0, 1.0], 0.0);
        assert!(matches!(l1_norm(&g), Err(LtiError::Unstable { .. })));
        let one = Mat::from_element(1, 1, 1.0);
        let gd = StateSpace::new_discrete(one.clone(), one.clone(), one.clone(), one.clone(), 1.0)
            .unwrap();
        assert!(matches!(l1_norm(&gd), Err(LtiError::Unstable { .. })));
        let g = ccf(&[1.0], &[1.0, 1.0], 0.0);
        for rtol in [0.0, -1.0, 1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                l1_norm_with_error(&g, rtol),
                Err(LtiError::Invalid(_))
            ));
        }
    }

    fn dss(a: &[f64], b: &[f64], c: &[f64], d: f64, n: usize) -> StateSpace {
        StateSpace::new_discrete(
            Mat::from_row_slice(n, n, a),
            Mat::from_row_slice(n, 1, b),
            Mat::from_row_slice(1, n, c),
            Mat::from_element(1, 1, d),
            0.01,
        )
        .unwrap()
    }

    #[test]
    fn discrete_first_order() {
        // 0.5/(z − 0.5): h[k] = 0.5·0.5^{k−1}, Σ = 1.
        let g = dss(&[0.5], &[1.0], &[0.5], 0.0, 1);
        let e = l1_norm_with_error(&g, 1e-12).unwrap();
        assert!(rel(e.value, 1.0) < 1e-12, "{e:?}");
        assert!(e.error_bound <= 1e-12 * e.value);
        // −0.9/(z + 0.9) + 0.2: Σ 0.9^k + 0.2 = 9.2 (alternating signs).
        let g = dss(&[-0.9], &[1.0], &[-0.9], 0.2, 1);
        assert!(rel(l1_norm(&g).unwrap(), 9.2) < 1e-9);
    }

    #[test]
    fn discrete_fir() {
        // x[k+1] = shift x[k]: h = [d, c2, c1, c0] exactly (nilpotent A).
        let a = [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let g = dss(&a, &[0.0, 0.0, 1.0], &[0.25, -1.5, 2.0], -0.5, 3);
        let e = l1_norm_with_error(&g, 1e-12).unwrap();
        assert!((e.value - 4.25).abs() < 1e-14, "{e:?}");
        // Moving average (1 + z⁻¹ + z⁻² + z⁻³)/4 realized with D = 1/4.
        let g = dss(&a, &[0.0, 0.0, 1.0], &[0.25, 0.25, 0.25], 0.25, 3);
        assert!((l1_norm(&g).unwrap() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn discrete_oscillatory_and_mimo() {
        // (z + 0.5)/(z² − 2·0.9 cos(0.3) z + 0.81) + 0.25; reference by direct summation of
        // 2000 terms in numpy (python3, x ← A x): 33.26789351871555.
        let a1 = -2.0 * 0.9 * 0.3f64.cos();
        let g = dss(&[0.0, 1.0, -0.81, -a1], &[0.0, 1.0], &[0.5, 1.0], 0.25, 2);
        let e = l1_norm_with_error(&g, 1e-12).unwrap();
        assert!(rel(e.value, 33.26789351871555) < 1e-11, "{e:?}");
        // Discretized MIMO test model: rows bounded below by the DC gain row sums.
        let gc = test_mimo();
        let gd = crate::discretize::zoh(&gc, 0.05).unwrap();
        let rows = l1_norm_rows(&gd).unwrap();
        let dc = gd.dc_gain().unwrap();
        for i in 0..3 {
            let s: f64 = (0..3).map(|j| dc[(i, j)].abs()).sum();
            assert!(rows[i] >= s);
        }
    }

    #[test]
    fn f16_lateral_plant() {
        // Dissertation §3.4.1 (Ap, Bp, Cp, D = 0); slowest pole −0.01417. Reference:
        // python3 /tmp/l1ref/f16.py (eigen-decomposition impulse response, brentq sign changes on a
        // 400001-point grid to T = 2822, scipy.integrate.quad epsrel 1e-13 between them).
        let a = Mat::from_row_slice(
            4,
            4,
            &[
                -0.3320, 0.064, 0.0364, -0.9917, 0.0, 0.0, 1.0, 0.0393, -30.6490, 0.0, -3.6784,
                0.6646, 8.5395, 0.0, -0.0254, -0.4764,
            ],
        );
        let b = Mat::from_row_slice(
            4,
            2,
            &[0.0, 0.0, 0.0, 0.0, -0.7331, 0.1315, -0.0319, -0.0620],
        );
        let c = Mat::from_row_slice(2, 4, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let g = StateSpace::new_strictly_proper(a, b, c).unwrap();
        let rows = l1_norm_rows(&g).unwrap();
        let reference = [0.08779543711749505, 16.492805047951187];
        assert!(rel(rows[0], reference[0]) < 1e-8, "{rows:?}");
        assert!(rel(rows[1], reference[1]) < 1e-9, "{rows:?}");
    }

    #[test]
    fn repeated_pole_and_light_damping() {
        // 1/(s+1)^6: positive impulse response, L1 = G(0) = 1 (Jordan block of size 6).
        let g = ccf(&[1.0], &[1.0, 6.0, 15.0, 20.0, 15.0, 6.0, 1.0], 0.0);
        assert!(rel(l1_norm(&g).unwrap(), 1.0) < 1e-9);
        // ζ = 0.005: ≈ 127 periods before the response decays by e^{-4}.
        let z: f64 = 0.005;
        let g = ccf(&[1.0], &[1.0, 2.0 * z, 1.0], 0.0);
        let exact = 1.0 / (std::f64::consts::PI * z / (2.0 * (1.0 - z * z).sqrt())).tanh();
        let e = l1_norm_with_error(&g, 1e-9).unwrap();
        assert!(rel(e.value, exact) < 1e-8, "{e:?} vs {exact}");
    }
}
