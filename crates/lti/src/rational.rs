//! SISO rational transfer functions n(s)/d(s) with real coefficients in DESCENDING powers.
//!
//! A [`Rational`] is only an input/output format: all arithmetic between transfer functions is
//! done on descriptor realizations in [`crate::algebra`], never on polynomial coefficients (which
//! loses digits when poles span several decades, e.g. −0.2 … −15000 and a zero at −1e5).
//!
//! * [`Rational::to_state_space`] realizes a PROPER rational in controllable canonical form, then
//!   balances it (diagonal similarity) and removes common factors of n and d by a minimal
//!   realization. Improper rationals give [`LtiError::Improper`]; they are realized exactly as
//!   descriptor systems by [`crate::algebra::TransferMatrix::from_rational_matrix`].
//! * [`Rational::from_state_space`] goes the other way for one entry of a (MIMO) model: minimal
//!   realization, poles (eigenvalues), finite transmission zeros, and the gain k obtained by
//!   evaluating the entry at a point away from poles and zeros, giving
//!   n(s) = k Π(s − zᵢ), d(s) = Π(s − pᵢ) (d monic).

use crate::linalg::check_finite;
use crate::ss::StateSpace;
use crate::{Complex64, LtiError, Mat, Result};

/// A feedthrough |d| ≤ `NEGLIGIBLE_D` · ‖c‖‖b‖/‖A‖ is treated as zero by
/// [`Rational::from_state_space`].
pub const NEGLIGIBLE_D: f64 = 1e-12;

/// Polynomial with real coefficients in descending powers: `[c0, c1, …, cn]` is
/// c0 sⁿ + c1 sⁿ⁻¹ + … + cn.
pub type Poly = Vec<f64>;

/// A SISO rational function `num(s) / den(s)` (coefficients in descending powers, leading zeros
/// trimmed, `den` not identically zero). The zero function is `num = [0.0]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rational {
    /// Numerator coefficients, descending powers.
    pub num: Poly,
    /// Denominator coefficients, descending powers.
    pub den: Poly,
}

/// Removes leading zeros (keeps at least one coefficient).
fn trim(p: &[f64]) -> Poly {
    let first = p.iter().position(|&c| c != 0.0);
    match first {
        Some(i) => p[i..].to_vec(),
        None => vec![0.0],
    }
}

/// Evaluates a polynomial (descending powers) at a complex point by Horner's rule.
pub fn poly_eval(p: &[f64], s: Complex64) -> Complex64 {
    p.iter()
        .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * s + c)
}

/// Monic polynomial Π(s − rᵢ) with the given roots (complex roots must come in conjugate pairs;
/// the imaginary parts of the product's coefficients are discarded).
pub fn poly_from_roots(roots: &[Complex64]) -> Poly {
    let mut c = vec![Complex64::new(1.0, 0.0)];
    for &r in roots {
        let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
        for (i, &ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= ci * r;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

impl Rational {
    /// A rational function from numerator and denominator coefficients (descending powers).
    /// Fails on empty or non-finite coefficients and on a zero denominator.
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Result<Self> {
        if num.is_empty() || den.is_empty() {
            return Err(LtiError::Invalid(
                "rational: numerator and denominator need at least one coefficient".into(),
            ));
        }
        check_finite(
            "rational numerator",
            &Mat::from_row_slice(1, num.len(), &num),
        )?;
        check_finite(
            "rational denominator",
            &Mat::from_row_slice(1, den.len(), &den),
        )?;
        let den = trim(&den);
        if den == [0.0] {
            return Err(LtiError::Invalid("rational: denominator is zero".into()));
        }
        Ok(Rational {
            num: trim(&num),
            den,
        })
    }

    /// The constant `k` (= k/1).
    pub fn constant(k: f64) -> Result<Self> {
        Self::new(vec![k], vec![1.0])
    }

    /// Degree of the numerator (0 for the zero function).
    pub fn num_degree(&self) -> usize {
        self.num.len() - 1
    }

    /// Degree of the denominator.
    pub fn den_degree(&self) -> usize {
        self.den.len() - 1
    }

    /// `true` when the numerator is identically zero.
    pub fn is_zero(&self) -> bool {
        self.num == [0.0]
    }

    /// Proper: deg num ≤ deg den (the zero function is proper).
    pub fn is_proper(&self) -> bool {
        self.is_zero() || self.num_degree() <= self.den_degree()
    }

    /// Value num(s)/den(s) at a complex point (infinite or NaN at a root of den).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        poly_eval(&self.num, s) / poly_eval(&self.den, s)
    }

    /// Minimal continuous-time state-space realization of a PROPER rational function:
    /// controllable canonical form, diagonal balancing, then removal of common factors of num and
    /// den (minimal realization). Fails with [`LtiError::Improper`] if deg num > deg den.
    pub fn to_state_space(&self) -> Result<StateSpace> {
        if !self.is_proper() {
            return Err(LtiError::Improper {
                what: "Rational::to_state_space".into(),
            });
        }
        let n = self.den_degree();
        let lead = self.den[0];
        let dn: Vec<f64> = self.den.iter().map(|c| c / lead).collect();
        let mut np = vec![0.0; n + 1];
        if !self.is_zero() {
            let off = n + 1 - self.num.len();
            for (i, &c) in self.num.iter().enumerate() {
                np[off + i] = c / lead;
            }
        }
        let d = np[0];
        if n == 0 {
            return StateSpace::static_gain(Mat::from_element(1, 1, d), crate::Domain::Continuous);
        }
        // x = [s^{n-1} ξ, …, ξ], d(s) ξ = u, y = r(s) ξ + d u with r = num − d·den.
        let mut a = Mat::zeros(n, n);
        for j in 0..n {
            a[(0, j)] = -dn[j + 1];
        }
        for i in 1..n {
            a[(i, i - 1)] = 1.0;
        }
        let mut b = Mat::zeros(n, 1);
        b[(0, 0)] = 1.0;
        let c = Mat::from_fn(1, n, |_, j| np[j + 1] - d * dn[j + 1]);
        let sys = StateSpace::new(a, b, c, Mat::from_element(1, 1, d))?;
        crate::algebra::minreal_ss(&sys, None)
    }

    /// The (`out`, `inp`) entry of a continuous-time model as a rational function: minimal
    /// realization of the SISO entry, poles, finite transmission zeros, and the gain from one
    /// evaluation at a point away from poles and zeros. The denominator is monic.
    pub fn from_state_space(sys: &StateSpace, out: usize, inp: usize) -> Result<Rational> {
        sys.require_continuous("Rational::from_state_space")?;
        if out >= sys.outputs() || inp >= sys.inputs() {
            return Err(LtiError::dim(
                "Rational::from_state_space: entry",
                format!("index below {}x{}", sys.outputs(), sys.inputs()),
                format!("({out}, {inp})"),
            ));
        }
        let siso = StateSpace::new(
            sys.a().clone(),
            sys.b().columns(inp, 1).into_owned(),
            sys.c().rows(out, 1).into_owned(),
            Mat::from_element(1, 1, sys.d()[(out, inp)]),
        )?;
        let m = crate::algebra::minreal_ss(&siso, None)?;
        if m.order() == 0 {
            return Rational::new(vec![m.d()[(0, 0)]], vec![1.0]);
        }
        // A feedthrough at rounding level (relative to ‖c‖‖b‖/‖A‖, the size of the strictly proper
        // part) is noise from the conversion; keeping it would create a spurious huge zero.
        let na = crate::linalg::norm_2(m.a())?;
        let dscale = m.c().norm() * m.b().norm() / na.max(f64::MIN_POSITIVE);
        let m = if m.d()[(0, 0)].abs() <= NEGLIGIBLE_D * dscale {
            StateSpace::new_strictly_proper(m.a().clone(), m.b().clone(), m.c().clone())?
        } else {
            m
        };
        let poles = m.poles()?;
        let zeros = siso_zeros(&m)?;
        let s0 = pick_point(&poles, &zeros);
        let g = m.eval(s0)?[(0, 0)];
        let mut ratio = g;
        for p in &poles {
            ratio *= s0 - p;
        }
        for z in &zeros {
            ratio /= s0 - z;
        }
        let k = ratio.re;
        let num: Poly = poly_from_roots(&zeros).iter().map(|c| c * k).collect();
        Rational::new(num, poly_from_roots(&poles))
    }
}

/// Finite zeros of a MINIMAL SISO model (A, b, c, d) from its zero dynamics, using only
/// standard eigenvalues (real Schur):
/// * d ≠ 0: eig(A − b c / d);
/// * d = 0, relative degree r (first k with |c Aᵏ⁻¹ b| > 1e-9 ‖c Aᵏ⁻¹‖ ‖b‖): the output-zeroing
///   feedback gives P A with P = I − b c Aʳ⁻¹ / (c Aʳ⁻¹ b); ker [c; cA; …; cAʳ⁻¹] is P A-invariant and
///   the zeros are eig(Vᵀ P A V) for an orthonormal basis V of that kernel.
fn siso_zeros(sys: &StateSpace) -> Result<Vec<Complex64>> {
    let n = sys.order();
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let d = sys.d()[(0, 0)];
    if n == 0 {
        return Ok(Vec::new());
    }
    if d != 0.0 {
        return crate::eig::eigenvalues(&(a - b * c / d));
    }
    let mut rows: Vec<Mat> = Vec::new();
    let mut ck = c.clone();
    let mut r = None;
    for k in 0..n {
        let mk = (&ck * b)[(0, 0)];
        let nrm = ck.norm();
        rows.push(&ck / nrm.max(f64::MIN_POSITIVE));
        if mk.abs() > 1e-9 * nrm * b.norm() {
            r = Some((k + 1, ck.clone(), mk));
            break;
        }
        ck = &ck * a;
    }
    let Some((r, car, mk)) = r else {
        return Err(LtiError::Invalid(
            "Rational::from_state_space: zero SISO entry of positive order (not minimal)".into(),
        ));
    };
    if r == n {
        return Ok(Vec::new());
    }
    let p = Mat::identity(n, n) - b * &car / mk;
    let pa = p * a;
    let mut o = Mat::zeros(r, n);
    for (i, row) in rows.iter().enumerate() {
        o.row_mut(i).copy_from(&row.row(0));
    }
    let v = crate::linalg::null_space(&o, Some(0.0))?;
    let v = v.columns(v.ncols() - (n - r), n - r).into_owned();
    crate::eig::eigenvalues(&(v.transpose() * pa * &v))
}

/// A complex evaluation point far (relatively) from all the given poles and zeros.
fn pick_point(poles: &[Complex64], zeros: &[Complex64]) -> Complex64 {
    let all: Vec<Complex64> = poles.iter().chain(zeros.iter()).copied().collect();
    let mags: Vec<f64> = all.iter().map(|z| z.norm()).filter(|&m| m > 0.0).collect();
    let geo = if mags.is_empty() {
        1.0
    } else {
        (mags.iter().map(|m| m.ln()).sum::<f64>() / mags.len() as f64).exp()
    };
    let mut best = Complex64::new(0.0, geo);
    let mut best_score = f64::NEG_INFINITY;
    for &rho in &[geo, 1.0, geo * 10.0, geo / 10.0] {
        for k in 1..12 {
            let th = std::f64::consts::PI * (k as f64) / 12.0;
            let s = Complex64::from_polar(rho, th);
            let score = all
                .iter()
                .map(|z| (s - z).norm() / (s.norm() + z.norm()))
                .fold(f64::INFINITY, f64::min);
            if score > best_score {
                best_score = score;
                best = s;
            }
        }
    }
    best
}
