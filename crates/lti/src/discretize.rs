//! Discretization of continuous-time models: step-invariant ZOH (Def. 2.2, (2.2)), forward Euler
//! (as used in Theorem 6.2), Tustin (bilinear), multirate lifting ((5.11)–(5.12)) and the
//! pathological-sampling test (Def. 2.3).

use crate::expm::zoh_pair;
use crate::linalg::{inverse, vcat};
use crate::ss::check_ts;
use crate::{Complex64, Domain, LtiError, Mat, Result, StateSpace};

/// Step-invariant discrete-time equivalent (Def. 2.2, (2.2)):
/// `A_d = e^{A T}`, `B_d = ∫₀ᵀ e^{Aτ} dτ B`, `C_d = C`, `D_d = D`.
/// Valid for singular A and for T from 1e-15 s upward (Van Loan block exponential).
pub fn zoh(sys: &StateSpace, ts: f64) -> Result<StateSpace> {
    sys.require_continuous("zoh")?;
    check_ts(ts)?;
    let (ad, bd) = zoh_pair(sys.a(), sys.b(), ts)?;
    StateSpace::new_discrete(ad, bd, sys.c().clone(), sys.d().clone(), ts)
}

/// Forward-Euler discretization `(I + τA, τB, C, D)` (Theorem 6.2).
pub fn euler(sys: &StateSpace, tau: f64) -> Result<StateSpace> {
    sys.require_continuous("euler")?;
    check_ts(tau)?;
    let n = sys.order();
    StateSpace::new_discrete(
        Mat::identity(n, n) + sys.a() * tau,
        sys.b() * tau,
        sys.c().clone(),
        sys.d().clone(),
        tau,
    )
}

/// Tustin (bilinear) discretization, s = (2/T)(z − 1)/(z + 1), in the convention of
/// `scipy.signal.cont2discrete(method="bilinear")`:
/// `A_d = (I − AT/2)⁻¹(I + AT/2)`, `B_d = (I − AT/2)⁻¹ B T`, `C_d = C (I − AT/2)⁻¹`,
/// `D_d = D + C B_d / 2`. Fails if 2/T is a pole of the model.
pub fn tustin(sys: &StateSpace, ts: f64) -> Result<StateSpace> {
    sys.require_continuous("tustin")?;
    check_ts(ts)?;
    let n = sys.order();
    let i = Mat::identity(n, n);
    let w = inverse("tustin: I − A·T/2", &(&i - sys.a() * (ts / 2.0)))?;
    let ad = &w * (&i + sys.a() * (ts / 2.0));
    let bd = &w * sys.b() * ts;
    let cd = sys.c() * &w;
    let dd = sys.d() + sys.c() * &bd * 0.5;
    StateSpace::new_discrete(ad, bd, cd, dd, ts)
}

/// Multirate lifted model of (5.11)–(5.12): the input is held over `T`, the output is sampled
/// `N` times per hold interval, at `T/N`. With `A = e^{A_c T/N}`, `B = ∫₀^{T/N} e^{A_c τ} dτ B_c`:
///
/// `Ā = A^N`, `B̄ = Σ_{k<N} A^k B`, `C̄ = [C; CA; …; CA^{N−1}]`,
/// `D̄ = [D; CB + D; …; C Σ_{k≤N−2} A^k B + D]`.
///
/// (The dissertation's (5.11) has D = 0; the D blocks are added here for generality.) Each block
/// row is computed directly as `C e^{A_c iT/N}` and `C ∫₀^{iT/N} e^{A_c τ}dτ B_c + D` rather than by
/// accumulating powers, and `Ā`, `B̄` are the ZOH matrices at T, so N = 1 reproduces [`zoh`]
/// exactly. The result is a discrete-time model with sample time `T`, `m` inputs and `N·p`
/// outputs (output block i is y(kT + iT/N)).
pub fn lift(sys: &StateSpace, ts: f64, n_lift: usize) -> Result<StateSpace> {
    sys.require_continuous("lift")?;
    check_ts(ts)?;
    if n_lift == 0 {
        return Err(LtiError::Invalid("lift factor N must be at least 1".into()));
    }
    let (ad, bd) = zoh_pair(sys.a(), sys.b(), ts)?;
    let mut cbar = sys.c().clone();
    let mut dbar = sys.d().clone();
    for i in 1..n_lift {
        let t = ts * i as f64 / n_lift as f64;
        let (phi, gam) = zoh_pair(sys.a(), sys.b(), t)?;
        cbar = vcat(&cbar, &(sys.c() * phi));
        dbar = vcat(&dbar, &(sys.c() * gam + sys.d()));
    }
    StateSpace::new_discrete(ad, bd, cbar, dbar, ts)
}

/// Pathological sampling (Def. 2.3, (2.3)): `ω_s = 2π/T` is pathological if two eigenvalues of A
/// satisfy λ = λ' + j k ω_s for some integer k ≠ 0. Eigenvalues are compared with relative
/// tolerance `rtol` (scaled by max(1, |λ|, ω_s)). Returns the offending pairs and k.
pub fn pathological_pairs(
    sys: &StateSpace,
    ts: f64,
    rtol: f64,
) -> Result<Vec<(Complex64, Complex64, i64)>> {
    sys.require_continuous("pathological sampling test")?;
    check_ts(ts)?;
    let ev = sys.poles()?;
    let ws = 2.0 * std::f64::consts::PI / ts;
    let mut out = Vec::new();
    for (i, l1) in ev.iter().enumerate() {
        for l2 in ev.iter().skip(i + 1) {
            let scale = 1f64.max(l1.norm()).max(l2.norm()).max(ws);
            if (l1.re - l2.re).abs() > rtol * scale {
                continue;
            }
            let k = ((l1.im - l2.im) / ws).round();
            if k != 0.0 && (l1.im - l2.im - k * ws).abs() <= rtol * scale {
                out.push((*l1, *l2, k as i64));
            }
        }
    }
    Ok(out)
}

/// `true` if sampling at `ts` is pathological (Def. 2.3) with relative tolerance 1e-9.
pub fn is_pathological(sys: &StateSpace, ts: f64) -> Result<bool> {
    Ok(!pathological_pairs(sys, ts, 1e-9)?.is_empty())
}

/// The domain a discretization at `ts` produces.
pub fn discrete_domain(ts: f64) -> Result<Domain> {
    Ok(Domain::Discrete { ts: check_ts(ts)? })
}
