//! Design inputs of the sampled-data L1 controller (Section 3.1).

use crate::error::{Context, DesignError};
use l1sd_lti::algebra::TransferMatrix;
use l1sd_lti::{Mat, StateSpace};

/// Desired dynamics M(s) (Assumption 3.2).
#[derive(Debug, Clone)]
pub enum Desired {
    /// (A_m, B_m, C_m) given explicitly: this realization is used for the predictor (3.9), Λ and
    /// C_m† (first case of Assumption 3.2: C_m B_m nonsingular, A_m Hurwitz, M minimum phase).
    StateSpace(StateSpace),
    /// M(s) given as a transfer matrix: realized as a balanced minimal realization.
    Transfer(TransferMatrix),
    /// M(s) = P(s) through (3.5): A_m = A_p − B_p F, B_m = B_p, C_m = C_p (second case of
    /// Assumption 3.2; C_m B_m may be rank deficient; requires a minimum-phase plant).
    Plant,
}

/// Which square root of P is used in (3.10), with P = √Pᵀ√P.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SqrtChoice {
    /// The symmetric positive-definite square root (default).
    #[default]
    Symmetric,
    /// The upper-triangular Cholesky factor R with P = RᵀR.
    Cholesky,
}

/// Known bounds of Assumption 3.1 and the design constants of (3.18), (3.22), (3.37).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// ρ0 ≥ ‖x0‖∞.
    pub rho_0: f64,
    /// M_r ≥ ‖r_d‖∞.
    pub m_r: f64,
    /// L0 ≥ ‖f(t, 0)‖∞.
    pub l_0: f64,
    /// K_δ: Lipschitz constant of f on the ball of radius γ̄1 + ρ_r (Assumption 3.1).
    pub k_delta: f64,
    /// γ̄0 > 0 of (3.37).
    pub gamma0_bar: f64,
    /// γ̄1 > 0 of (3.18), (3.37).
    pub gamma1_bar: f64,
    /// ρ_r > ρ0 of (3.22).
    pub rho_r: f64,
}

impl Bounds {
    /// Validates signs: all positive (L0, K_δ ≥ 0) and ρ_r > ρ0.
    pub fn validate(&self) -> Result<(), DesignError> {
        let pos = [
            ("bounds.rho_0", self.rho_0),
            ("bounds.m_r", self.m_r),
            ("bounds.gamma0_bar", self.gamma0_bar),
            ("bounds.gamma1_bar", self.gamma1_bar),
            ("bounds.rho_r", self.rho_r),
        ];
        for (f, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(DesignError::invalid(
                    f,
                    format!("must be positive, got {v}"),
                ));
            }
        }
        for (f, v) in [("bounds.l_0", self.l_0), ("bounds.k_delta", self.k_delta)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(DesignError::invalid(
                    f,
                    format!("must be non-negative, got {v}"),
                ));
            }
        }
        if self.rho_r <= self.rho_0 {
            return Err(DesignError::invalid(
                "bounds.rho_r",
                format!(
                    "must exceed rho_0 = {} (3.22), got {}",
                    self.rho_0, self.rho_r
                ),
            ));
        }
        Ok(())
    }
}

/// Everything the design and the verification of Chapter 3 need.
#[derive(Debug, Clone)]
pub struct SdL1Problem {
    /// Plant (A_p, B_p, C_p) of (3.1): q inputs, q outputs, D = 0.
    pub plant: StateSpace,
    /// Desired dynamics M(s).
    pub desired: Desired,
    /// Low-pass filter C(s): q×q, strictly proper, stable, C(0) = I.
    pub filter: TransferMatrix,
    /// F (q×n) with A_p − B_p F Hurwitz (3.15); zero by default.
    pub f: Mat,
    /// Q > 0 (n_m×n_m) of the Lyapunov equation A_mᵀP + PA_m = −Q; identity by default.
    pub q: Option<Mat>,
    /// Square-root convention for (3.10).
    pub sqrt_p: SqrtChoice,
    /// Bounds of Assumption 3.1 and design constants.
    pub bounds: Bounds,
}

impl SdL1Problem {
    /// Validates the plant shape: square (q inputs = q outputs), continuous, D = 0.
    pub fn validate_plant(&self) -> Result<(usize, usize), DesignError> {
        let p = &self.plant;
        p.require_continuous("[plant]").step("[plant]")?;
        let (n, q) = (p.order(), p.inputs());
        if p.outputs() != q {
            return Err(DesignError::invalid(
                "[plant]",
                format!(
                    "the plant must be square (as many outputs as inputs, (3.1)); got {} outputs and {q} inputs",
                    p.outputs()
                ),
            ));
        }
        if n == 0 {
            return Err(DesignError::invalid("[plant]", "the plant has no states"));
        }
        if p.d().iter().any(|&x| x != 0.0) {
            return Err(DesignError::invalid("[plant]", "D must be zero in (3.1)"));
        }
        if self.f.nrows() != q || self.f.ncols() != n {
            return Err(DesignError::invalid(
                "controller.f",
                format!(
                    "F must be {q}x{n} (inputs x states), got {}x{}",
                    self.f.nrows(),
                    self.f.ncols()
                ),
            ));
        }
        if self.f.iter().any(|x| !x.is_finite()) {
            return Err(DesignError::invalid(
                "controller.f",
                "entries must be finite",
            ));
        }
        Ok((n, q))
    }
}
