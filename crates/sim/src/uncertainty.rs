//! Matched uncertainty `f(t, x)` of (3.1), one parsed expression per input channel.

use exmex::prelude::*;

use crate::error::{Result, SimError};

/// Where a variable of an expression takes its value from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Time,
    State(usize),
}

#[derive(Debug, Clone)]
struct Channel {
    expr: FlatEx<f64>,
    /// `slots[k]` feeds `expr.var_names()[k]`.
    slots: Vec<Slot>,
}

/// The matched uncertainty `f(t, x) ∈ R^m` of (3.1): one expression per input channel, in
/// the variables `t` and `x1` … `xn` (1-based state indices), e.g.
/// `"0.01*(abs(x1)+abs(x2)+x3*cos(4*t)) + 0.02*x4*sin(t) + 0.25*cos(0.8*t)"`.
///
/// Expressions are parsed once with [`exmex`] (functions such as `abs`, `sin`, `cos`, `exp`,
/// `sqrt`, `tanh`, `signum`; constants `PI`, `E`; operators `+ - * / ^`). Evaluation fills a
/// reused buffer ordered as the parser's `var_names()`.
#[derive(Debug, Clone)]
pub struct Uncertainty {
    n_states: usize,
    channels: Vec<Channel>,
}

fn parse_var(name: &str, n_states: usize) -> Option<Slot> {
    if name == "t" {
        return Some(Slot::Time);
    }
    let digits = name.strip_prefix('x')?;
    if digits.is_empty() || digits.starts_with('0') || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let k: usize = digits.parse().ok()?;
    (1..=n_states).contains(&k).then(|| Slot::State(k - 1))
}

impl Uncertainty {
    /// Parses one expression per input channel for a plant of order `n_states`.
    ///
    /// # Errors
    /// [`SimError::Parse`] (with channel and text) if an expression does not parse;
    /// [`SimError::UnknownVariable`] (naming channel and variable) if it uses anything but
    /// `t`, `x1` … `x{n_states}`.
    pub fn parse<S: AsRef<str>>(exprs: &[S], n_states: usize) -> Result<Self> {
        let mut channels = Vec::with_capacity(exprs.len());
        for (channel, e) in exprs.iter().enumerate() {
            let text = e.as_ref();
            let expr = FlatEx::<f64>::parse(text).map_err(|err| SimError::Parse {
                channel,
                expr: text.to_string(),
                message: err.to_string(),
            })?;
            let slots = expr
                .var_names()
                .iter()
                .map(|name| {
                    parse_var(name, n_states).ok_or_else(|| SimError::UnknownVariable {
                        channel,
                        name: name.clone(),
                        n_states,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            channels.push(Channel { expr, slots });
        }
        Ok(Self { n_states, channels })
    }

    /// Number of input channels (expressions).
    pub fn channels(&self) -> usize {
        self.channels.len()
    }

    /// Plant order the expressions were checked against.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// The expression texts.
    pub fn expressions(&self) -> Vec<String> {
        self.channels
            .iter()
            .map(|c| c.expr.unparse().to_string())
            .collect()
    }

    /// Evaluates `f(t, x)` into `out` (length = channels), reusing `buf` for the variable
    /// values (no allocation once `buf` has grown to the largest variable count).
    ///
    /// # Errors
    /// [`SimError::Dimension`] for wrong `x`/`out` lengths, [`SimError::Eval`] if exmex fails.
    pub fn eval_into(&self, t: f64, x: &[f64], out: &mut [f64], buf: &mut Vec<f64>) -> Result<()> {
        if x.len() != self.n_states {
            return Err(SimError::Dimension {
                what: "uncertainty state x".into(),
                expected: self.n_states,
                got: x.len(),
            });
        }
        if out.len() != self.channels.len() {
            return Err(SimError::Dimension {
                what: "uncertainty output".into(),
                expected: self.channels.len(),
                got: out.len(),
            });
        }
        for (channel, (c, o)) in self.channels.iter().zip(out.iter_mut()).enumerate() {
            buf.clear();
            buf.extend(c.slots.iter().map(|s| match *s {
                Slot::Time => t,
                Slot::State(k) => x[k],
            }));
            *o = c.expr.eval(buf).map_err(|e| SimError::Eval {
                channel,
                message: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// Convenience: evaluates `f(t, x)` into a new vector.
    ///
    /// # Errors
    /// As [`Uncertainty::eval_into`].
    pub fn eval(&self, t: f64, x: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.channels.len()];
        let mut buf = Vec::new();
        self.eval_into(t, x, &mut out, &mut buf)?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn var_parsing() {
        assert_eq!(parse_var("t", 4), Some(Slot::Time));
        assert_eq!(parse_var("x1", 4), Some(Slot::State(0)));
        assert_eq!(parse_var("x4", 4), Some(Slot::State(3)));
        assert_eq!(parse_var("x5", 4), None);
        assert_eq!(parse_var("x0", 4), None);
        assert_eq!(parse_var("x01", 4), None);
        assert_eq!(parse_var("x", 4), None);
        assert_eq!(parse_var("y1", 4), None);
    }
}
