//! Owned parameters and state of the SD L1 output-feedback controller (3.8), (3.9), (3.13).

use alloc::vec;
use alloc::vec::Vec;

use crate::{all_finite, copy, matvec, matvec_add, Controller, Fault, ParamError, Signal};

/// Design-time matrices of the SD L1 controller, all **row-major** (`m[i * cols + j]`).
///
/// Dimensions: `q` outputs = inputs, `n_m` predictor states, `v` filter states. Note that
/// nalgebra matrices are column-major: convert with e.g. `m.transpose().as_slice().to_vec()`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SdL1Matrices {
    /// `e^{A_o Ts}` (v × v), state transition of the control law (3.8).
    pub phi_o: Vec<f64>,
    /// `A_o⁻¹(e^{A_o Ts} − I_v) B_o e^{−A_m Ts}` (v × n_m), input matrix of (3.8). `B_o` is
    /// v × n_m because `O(s)` in (3.7) maps `R^{n_m} → R^q`.
    pub g_o: Vec<f64>,
    /// `C_o` (q × v), output matrix of the realization (3.7) of `O(s)`.
    pub c_o: Vec<f64>,
    /// `K_g = −(C_m A_m⁻¹ B_m)⁻¹` (q × q), feedforward gain in (3.8).
    pub k_g: Vec<f64>,
    /// `e^{A_m Ts}` (n_m × n_m), predictor transition (3.9).
    pub phi_m: Vec<f64>,
    /// `A_m⁻¹(e^{A_m Ts} − I_{n_m})` (n_m × n_m), predictor input integral (3.9).
    pub gamma_m: Vec<f64>,
    /// `B_m` (n_m × q) of the desired dynamics `M(s)` (3.4).
    pub b_m: Vec<f64>,
    /// `C_m` (q × n_m) of `M(s)` (3.4); predictor output `ŷ = C_m x̂` (3.9).
    pub c_m: Vec<f64>,
    /// `−Φ⁻¹(Ts) e^{Λ A_m Λ⁻¹ Ts} 1_{n_m q}` (n_m × q), adaptation gain of (3.13).
    pub k_sigma: Vec<f64>,
    /// Predictor initial state `x̂[0] = C_m† y0` (n_m), see (3.9).
    pub x_hat0: Vec<f64>,
}

/// Validated, owned parameters of [`SdL1Controller`]. Construct with [`SdL1Params::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct SdL1Params {
    q: usize,
    n_m: usize,
    v: usize,
    m: SdL1Matrices,
}

fn check(name: &'static str, m: &[f64], rows: usize, cols: usize) -> Result<(), ParamError> {
    let expected = rows.checked_mul(cols).ok_or(ParamError::Overflow)?;
    if m.len() != expected {
        return Err(ParamError::Size {
            name,
            expected,
            got: m.len(),
        });
    }
    if let Some(index) = m.iter().position(|x| !x.is_finite()) {
        return Err(ParamError::NonFinite { name, index });
    }
    Ok(())
}

impl SdL1Params {
    /// Validates sizes (`q ≥ 1`, `n_m ≥ 1`, `v ≥ 0`; each matrix as documented on
    /// [`SdL1Matrices`]) and finiteness of all entries, and takes ownership of the buffers.
    ///
    /// # Errors
    /// [`ParamError`] naming the first offending matrix.
    pub fn new(q: usize, n_m: usize, v: usize, m: SdL1Matrices) -> Result<Self, ParamError> {
        if q == 0 {
            return Err(ParamError::ZeroDimension { name: "q" });
        }
        if n_m == 0 {
            return Err(ParamError::ZeroDimension { name: "n_m" });
        }
        check("phi_o", &m.phi_o, v, v)?;
        check("g_o", &m.g_o, v, n_m)?;
        check("c_o", &m.c_o, q, v)?;
        check("k_g", &m.k_g, q, q)?;
        check("phi_m", &m.phi_m, n_m, n_m)?;
        check("gamma_m", &m.gamma_m, n_m, n_m)?;
        check("b_m", &m.b_m, n_m, q)?;
        check("c_m", &m.c_m, q, n_m)?;
        check("k_sigma", &m.k_sigma, n_m, q)?;
        check("x_hat0", &m.x_hat0, n_m, 1)?;
        Ok(Self { q, n_m, v, m })
    }

    /// Number of outputs = number of control inputs `q`.
    pub fn q(&self) -> usize {
        self.q
    }
    /// Number of predictor states `n_m` (order of `M(s)`).
    pub fn n_m(&self) -> usize {
        self.n_m
    }
    /// Number of control-law (filter) states `v` (order of `O(s)`, (3.7)).
    pub fn v(&self) -> usize {
        self.v
    }
    /// The validated matrices.
    pub fn matrices(&self) -> &SdL1Matrices {
        &self.m
    }
    /// Replaces the predictor initial state `x̂[0]` (used by [`SdL1Controller::reset`]).
    ///
    /// # Errors
    /// [`ParamError`] if `x_hat0` has the wrong length or is non-finite.
    pub fn set_x_hat0(&mut self, x_hat0: &[f64]) -> Result<(), ParamError> {
        check("x_hat0", x_hat0, self.n_m, 1)?;
        self.m.x_hat0.clear();
        self.m.x_hat0.extend_from_slice(x_hat0);
        Ok(())
    }
}

/// The SD L1 adaptive output-feedback controller (3.8), (3.9), (3.13).
///
/// All buffers are allocated in [`SdL1Controller::new`]; [`SdL1Controller::step`] performs
/// no allocation and cannot panic.
#[derive(Debug, Clone)]
pub struct SdL1Controller {
    p: SdL1Params,
    /// `x_u[i]` (v), state of the control law (3.8).
    x_u: Vec<f64>,
    /// `x̂[i]` (n_m), predictor state (3.9).
    x_hat: Vec<f64>,
    /// `σ̂[i−1]` (n_m), last adaptive estimate (3.13).
    sigma: Vec<f64>,
    /// `u_d[i−1]` (q), last good control (3.8).
    u: Vec<f64>,
    // Scratch buffers (candidate next values; committed only when all finite).
    y_tilde: Vec<f64>,
    sigma_new: Vec<f64>,
    u_new: Vec<f64>,
    x_u_next: Vec<f64>,
    x_hat_next: Vec<f64>,
    w: Vec<f64>,
    fault: Option<Fault>,
    steps: u64,
}

impl SdL1Controller {
    /// Allocates state and scratch buffers and resets (`x_u[0] = 0`, `x̂[0]` from the params).
    pub fn new(params: SdL1Params) -> Self {
        let (q, n_m, v) = (params.q, params.n_m, params.v);
        let mut c = Self {
            p: params,
            x_u: vec![0.0; v],
            x_hat: vec![0.0; n_m],
            sigma: vec![0.0; n_m],
            u: vec![0.0; q],
            y_tilde: vec![0.0; q],
            sigma_new: vec![0.0; n_m],
            u_new: vec![0.0; q],
            x_u_next: vec![0.0; v],
            x_hat_next: vec![0.0; n_m],
            w: vec![0.0; n_m],
            fault: None,
            steps: 0,
        };
        c.reset();
        c
    }

    /// Resets to sample 0: `x_u[0] = 0` (3.8), `x̂[0] = x_hat0` (3.9), `σ̂ = 0`, last `u = 0`,
    /// and clears a latched fault.
    pub fn reset(&mut self) {
        self.x_u.iter_mut().for_each(|x| *x = 0.0);
        for (x, x0) in self.x_hat.iter_mut().zip(self.p.m.x_hat0.iter()) {
            *x = *x0;
        }
        self.sigma.iter_mut().for_each(|x| *x = 0.0);
        self.u.iter_mut().for_each(|x| *x = 0.0);
        self.fault = None;
        self.steps = 0;
    }

    /// Resets as [`SdL1Controller::reset`] but with `x̂[0] = c_m_pinv · y0` (3.9), where
    /// `c_m_pinv` is the row-major `n_m × q` pseudo-inverse `C_m†` computed at design time.
    /// Does not allocate.
    ///
    /// # Errors
    /// [`Fault::Dimension`] for wrong lengths, [`Fault::NonFiniteInput`] for non-finite data
    /// (the controller is then left unchanged).
    pub fn reset_with_output(&mut self, c_m_pinv: &[f64], y0: &[f64]) -> Result<(), Fault> {
        let (q, n_m) = (self.p.q, self.p.n_m);
        if y0.len() != q {
            return Err(Fault::Dimension {
                signal: Signal::InitialOutput,
                expected: q,
                got: y0.len(),
            });
        }
        if c_m_pinv.len() != self.p.m.c_m.len() {
            return Err(Fault::Dimension {
                signal: Signal::InitialOutput,
                expected: self.p.m.c_m.len(),
                got: c_m_pinv.len(),
            });
        }
        if !all_finite(y0) || !all_finite(c_m_pinv) {
            return Err(Fault::NonFiniteInput);
        }
        self.w.iter_mut().for_each(|x| *x = 0.0);
        matvec_add(c_m_pinv, n_m, q, y0, 1.0, &mut self.w);
        if !all_finite(&self.w) {
            return Err(Fault::NonFiniteInput);
        }
        self.reset();
        copy(&mut self.x_hat, &self.w);
        Ok(())
    }

    /// One controller sample `i`: given `y = y_d[i]`, `r = r_d[i]`,
    ///
    /// 1. `ỹ[i] = C_m x̂[i] − y_d[i]` (3.9), (3.13);
    /// 2. `σ̂[i] = k_sigma ỹ[i]` (3.13);
    /// 3. `u_d[i] = K_g r_d[i] − C_o x_u[i]` (3.8) → written to `u_out`;
    /// 4. `x_u[i+1] = phi_o x_u[i] + g_o σ̂[i]` (3.8);
    /// 5. `x̂[i+1] = phi_m x̂[i] + gamma_m (B_m u_d[i] + σ̂[i])` (3.9).
    ///
    /// Allocates nothing, cannot panic.
    ///
    /// # Errors
    /// * [`Fault::Dimension`]: a slice length differs from `q`; nothing is written.
    /// * [`Fault::NonFiniteInput`]: NaN/Inf in `y` or `r`; state untouched, `u_out` = last
    ///   good `u`.
    /// * [`Fault::NonFiniteState`]: the update would be non-finite; previous state kept,
    ///   `u_out` = last good `u`, fault latched until [`SdL1Controller::reset`].
    /// * [`Fault::Latched`]: a fault is latched; `u_out` = last good `u`.
    pub fn step(&mut self, y: &[f64], r: &[f64], u_out: &mut [f64]) -> Result<(), Fault> {
        let (q, n_m, v) = (self.p.q, self.p.n_m, self.p.v);
        for (signal, len) in [
            (Signal::Measurement, y.len()),
            (Signal::Reference, r.len()),
            (Signal::Control, u_out.len()),
        ] {
            if len != q {
                return Err(Fault::Dimension {
                    signal,
                    expected: q,
                    got: len,
                });
            }
        }
        if self.fault.is_some() {
            copy(u_out, &self.u);
            return Err(Fault::Latched);
        }
        if !all_finite(y) || !all_finite(r) {
            copy(u_out, &self.u);
            return Err(Fault::NonFiniteInput);
        }
        let m = &self.p.m;

        // ỹ[i] = C_m x̂[i] − y_d[i]
        for (yt, yi) in self.y_tilde.iter_mut().zip(y.iter()) {
            *yt = -yi;
        }
        matvec_add(&m.c_m, q, n_m, &self.x_hat, 1.0, &mut self.y_tilde);

        // σ̂[i] = k_sigma ỹ[i]   (3.13)
        matvec(&m.k_sigma, n_m, q, &self.y_tilde, &mut self.sigma_new);

        // u_d[i] = K_g r_d[i] − C_o x_u[i]   (3.8)
        matvec(&m.k_g, q, q, r, &mut self.u_new);
        matvec_add(&m.c_o, q, v, &self.x_u, -1.0, &mut self.u_new);

        // x_u[i+1] = phi_o x_u[i] + g_o σ̂[i]   (3.8)
        matvec(&m.phi_o, v, v, &self.x_u, &mut self.x_u_next);
        matvec_add(&m.g_o, v, n_m, &self.sigma_new, 1.0, &mut self.x_u_next);

        // w = B_m u_d[i] + σ̂[i];  x̂[i+1] = phi_m x̂[i] + gamma_m w   (3.9)
        matvec(&m.b_m, n_m, q, &self.u_new, &mut self.w);
        for (wi, si) in self.w.iter_mut().zip(self.sigma_new.iter()) {
            *wi += si;
        }
        matvec(&m.phi_m, n_m, n_m, &self.x_hat, &mut self.x_hat_next);
        matvec_add(&m.gamma_m, n_m, n_m, &self.w, 1.0, &mut self.x_hat_next);

        if !(all_finite(&self.sigma_new)
            && all_finite(&self.u_new)
            && all_finite(&self.x_u_next)
            && all_finite(&self.x_hat_next))
        {
            self.fault = Some(Fault::NonFiniteState);
            copy(u_out, &self.u);
            return Err(Fault::NonFiniteState);
        }

        // Commit (buffer swaps: no allocation, no copy).
        core::mem::swap(&mut self.x_u, &mut self.x_u_next);
        core::mem::swap(&mut self.x_hat, &mut self.x_hat_next);
        core::mem::swap(&mut self.sigma, &mut self.sigma_new);
        core::mem::swap(&mut self.u, &mut self.u_new);
        copy(u_out, &self.u);
        self.steps = self.steps.wrapping_add(1);
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &SdL1Params {
        &self.p
    }
    /// `σ̂[i]` of the last successful step (3.13); zero after reset.
    pub fn sigma_hat(&self) -> &[f64] {
        &self.sigma
    }
    /// Current predictor state x̂ (= `x̂[i+1]` after step `i`; `x̂[0]` after reset) (3.9).
    pub fn x_hat(&self) -> &[f64] {
        &self.x_hat
    }
    /// Current control-law state x_u (= `x_u[i+1]` after step `i`; 0 after reset) (3.8).
    pub fn x_u(&self) -> &[f64] {
        &self.x_u
    }
    /// Last good control `u_d[i]` (3.8); zero after reset.
    pub fn last_u(&self) -> &[f64] {
        &self.u
    }
    /// Writes the predictor output `ŷ = C_m x̂` (3.9) of the current state into `out`
    /// (length `q`, otherwise nothing is written and `false` is returned).
    pub fn y_hat(&self, out: &mut [f64]) -> bool {
        if out.len() != self.p.q {
            return false;
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        matvec_add(&self.p.m.c_m, self.p.q, self.p.n_m, &self.x_hat, 1.0, out);
        true
    }
    /// The latched fault, if any ([`Fault::NonFiniteState`]); cleared by reset.
    pub fn fault(&self) -> Option<Fault> {
        self.fault
    }
    /// Number of successful steps since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

impl Controller for SdL1Controller {
    fn step(&mut self, y: &[f64], r: &[f64], u_out: &mut [f64]) -> Result<(), Fault> {
        SdL1Controller::step(self, y, r, u_out)
    }
    fn reset(&mut self) {
        SdL1Controller::reset(self);
    }
    fn inputs(&self) -> usize {
        self.p.q
    }
    fn outputs(&self) -> usize {
        self.p.q
    }
}
