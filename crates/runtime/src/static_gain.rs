//! Baseline static output-feedback controller `u = K_r r − K_y y`.

use alloc::vec;
use alloc::vec::Vec;

use crate::{all_finite, copy, matvec_add, Controller, Fault, ParamError, Signal};

/// Static (memoryless) controller `u_d[i] = K_r r_d[i] − K_y y_d[i]`, a baseline and a test
/// fixture for the simulator. Row-major gains: `K_y` is `m × p`, `K_r` is `m × n_r`.
/// `step` allocates nothing and cannot panic.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticGain {
    m: usize,
    p: usize,
    n_r: usize,
    k_y: Vec<f64>,
    k_r: Vec<f64>,
    u: Vec<f64>,
}

impl StaticGain {
    /// `m` control outputs, `p` measurements, `n_r` references; gains row-major.
    ///
    /// # Errors
    /// [`ParamError`] on size mismatch or non-finite gains (`m ≥ 1` required).
    pub fn new(
        m: usize,
        p: usize,
        n_r: usize,
        k_y: Vec<f64>,
        k_r: Vec<f64>,
    ) -> Result<Self, ParamError> {
        if m == 0 {
            return Err(ParamError::ZeroDimension { name: "m" });
        }
        for (name, mat, cols) in [("k_y", &k_y, p), ("k_r", &k_r, n_r)] {
            let expected = m.checked_mul(cols).ok_or(ParamError::Overflow)?;
            if mat.len() != expected {
                return Err(ParamError::Size {
                    name,
                    expected,
                    got: mat.len(),
                });
            }
            if let Some(index) = mat.iter().position(|x| !x.is_finite()) {
                return Err(ParamError::NonFinite { name, index });
            }
        }
        Ok(Self {
            m,
            p,
            n_r,
            k_y,
            k_r,
            u: vec![0.0; m],
        })
    }

    /// Last good control.
    pub fn last_u(&self) -> &[f64] {
        &self.u
    }
}

impl Controller for StaticGain {
    fn step(&mut self, y: &[f64], r: &[f64], u_out: &mut [f64]) -> Result<(), Fault> {
        for (signal, expected, got) in [
            (Signal::Measurement, self.p, y.len()),
            (Signal::Reference, self.n_r, r.len()),
            (Signal::Control, self.m, u_out.len()),
        ] {
            if expected != got {
                return Err(Fault::Dimension {
                    signal,
                    expected,
                    got,
                });
            }
        }
        if !all_finite(y) || !all_finite(r) {
            copy(u_out, &self.u);
            return Err(Fault::NonFiniteInput);
        }
        u_out.iter_mut().for_each(|x| *x = 0.0);
        matvec_add(&self.k_r, self.m, self.n_r, r, 1.0, u_out);
        matvec_add(&self.k_y, self.m, self.p, y, -1.0, u_out);
        if !all_finite(u_out) {
            copy(u_out, &self.u);
            return Err(Fault::NonFiniteState);
        }
        copy(&mut self.u, u_out);
        Ok(())
    }
    fn reset(&mut self) {
        self.u.iter_mut().for_each(|x| *x = 0.0);
    }
    fn inputs(&self) -> usize {
        self.p
    }
    fn outputs(&self) -> usize {
        self.m
    }
    fn reference_len(&self) -> usize {
        self.n_r
    }
}
