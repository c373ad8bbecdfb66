//! Scenario files: TOML with the sections `[plant]`, `[desired]`, `[filter]` (model tables in the
//! format of [`l1sd_design::model`]), `[controller]`, `[bounds]`, `[uncertainty]`, `[simulation]`.
//! The scenarios of `scenarios/` are also built into the binary; a SCENARIO argument is either a
//! built-in name or a path to a TOML file. See `docs/scenarios.md` for every field.

use crate::analyze::one_line;
use crate::error::CliError;
use l1sd_design::model::ModelSpec;
use l1sd_design::sd_l1::{Bounds, Desired, SdL1Problem, SqrtChoice};
use l1sd_lti::ss::mat_from_rows;
use l1sd_lti::Mat;
use serde::Deserialize;

/// Built-in scenarios: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "f16-lateral",
        include_str!("../../../scenarios/f16-lateral.toml"),
    ),
    (
        "f16-lateral-steps",
        include_str!("../../../scenarios/f16-lateral-steps.toml"),
    ),
    (
        "f16-flight-path",
        include_str!("../../../scenarios/f16-flight-path.toml"),
    ),
];

/// The default scenario of `l1sd run` and `l1sd check`.
pub const DEFAULT: &str = "f16-lateral";

/// `[controller]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Sampling time Ts of the controller (s).
    pub ts: f64,
    /// Q of the Lyapunov equation (default identity).
    #[serde(default)]
    pub q: Option<Vec<Vec<f64>>>,
    /// F (q×n) of (3.5)/(3.15) (default zero).
    #[serde(default)]
    pub f: Option<Vec<Vec<f64>>>,
    /// `"symmetric"` (default) or `"cholesky"`: the square root of P in (3.10).
    #[serde(default)]
    pub sqrt_p: Option<String>,
}

/// `[bounds]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// ρ0.
    pub rho_0: f64,
    /// M_r.
    pub m_r: f64,
    /// L0.
    pub l_0: f64,
    /// K_δ.
    pub k_delta: f64,
    /// γ̄0.
    pub gamma0_bar: f64,
    /// γ̄1.
    pub gamma1_bar: f64,
    /// ρ_r.
    pub rho_r: f64,
    /// Sampling time at which `check` evaluates (3.37) (default: `controller.ts`).
    #[serde(default)]
    pub check_ts: Option<f64>,
}

/// `[uncertainty]`: f(t, x) of (3.1), one expression per input channel in t and x1…xn.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Expressions, one per input.
    pub f: Vec<String>,
}

/// `[simulation.reference]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "lowercase")]
pub enum ReferenceSpec {
    /// The sigmoid command (3.99): r_i = gain (−0.5/(1 + e^{t − t1}) + 1/(1 + e^{t − t2}) − offset_i).
    Sigmoid {
        /// Gain (0.2 in (3.99)).
        #[serde(default = "default_gain")]
        gain: f64,
        /// First switching time (8 s).
        #[serde(default = "default_t1")]
        t1: f64,
        /// Second switching time (30 s).
        #[serde(default = "default_t2")]
        t2: f64,
        /// Offsets per channel ([0.5, 0.2]).
        offsets: Vec<f64>,
    },
    /// A constant (step at t = 0) command.
    Constant {
        /// Values per channel.
        value: Vec<f64>,
    },
    /// Piecewise-constant steps: `values[k]` from `times[k]` on (0 before `times[0]`).
    Step {
        /// Switching times.
        times: Vec<f64>,
        /// Values per switching time, per channel.
        values: Vec<Vec<f64>>,
    },
    /// Sinusoids per channel: offset + amplitude sin(frequency t + phase).
    Sinusoid {
        /// Amplitudes.
        amplitude: Vec<f64>,
        /// Angular frequencies (rad/s).
        frequency: Vec<f64>,
        /// Phases (rad).
        #[serde(default)]
        phase: Option<Vec<f64>>,
        /// Offsets.
        #[serde(default)]
        offset: Option<Vec<f64>>,
    },
}

fn default_gain() -> f64 {
    0.2
}
fn default_t1() -> f64 {
    8.0
}
fn default_t2() -> f64 {
    30.0
}

/// `[simulation.noise]`: band-limited white measurement noise.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Power spectral density (per output).
    pub psd: f64,
    /// Noise sample time (s).
    pub sample_time: f64,
    /// Seed.
    #[serde(default)]
    pub seed: u64,
}

/// `[simulation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Duration (s).
    pub duration: f64,
    /// Initial plant state x0.
    pub x0: Vec<f64>,
    /// Input time delay (s).
    #[serde(default)]
    pub delay: f64,
    /// RK4 sub-steps per sampling interval.
    #[serde(default)]
    pub substeps: Option<usize>,
    /// Reference command.
    pub reference: ReferenceSpec,
    /// Measurement noise.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// Run once per scale factor of the reference (e.g. `[1.0, 1.5, 2.0]`, Figs. 3.3-3.4).
    #[serde(default)]
    pub command_scales: Option<Vec<f64>>,
}

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name.
    #[serde(default)]
    pub name: Option<String>,
    /// One-paragraph description.
    #[serde(default)]
    pub description: Option<String>,
    /// Plant (A_p, B_p, C_p) of (3.1).
    pub plant: ModelSpec,
    /// Desired dynamics M(s).
    pub desired: ModelSpec,
    /// Filter C(s).
    pub filter: ModelSpec,
    /// Controller parameters.
    pub controller: ControllerSpec,
    /// Bounds.
    pub bounds: BoundsSpec,
    /// Uncertainty f(t, x).
    #[serde(default)]
    pub uncertainty: Option<UncertaintySpec>,
    /// Simulation set-up.
    #[serde(default)]
    pub simulation: Option<SimulationSpec>,
}

/// Loads a built-in scenario by name or a scenario file by path. Returns (name, text, scenario).
pub fn load(arg: Option<&str>) -> Result<(String, Scenario), CliError> {
    let arg = arg.unwrap_or(DEFAULT);
    let (name, text) = if let Some((n, t)) = BUILTIN.iter().find(|(n, _)| *n == arg) {
        (n.to_string(), t.to_string())
    } else if std::path::Path::new(arg).exists() {
        let text = std::fs::read_to_string(arg)
            .map_err(|e| CliError::Input(format!("cannot read {arg}: {e}")))?;
        let stem = std::path::Path::new(arg)
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "scenario".into());
        (stem, text)
    } else {
        let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
        return Err(CliError::Input(format!(
            "no scenario file or built-in scenario named '{arg}' (built-in: {})",
            names.join(", ")
        )));
    };
    let sc: Scenario = toml::from_str(&text)
        .map_err(|e| CliError::Input(format!("{arg}: {}", one_line(&e.to_string()))))?;
    Ok((sc.name.clone().unwrap_or(name), sc))
}

fn mat(field: &str, rows: &[Vec<f64>]) -> Result<Mat, CliError> {
    mat_from_rows(field, rows, None).map_err(|e| CliError::Input(e.to_string()))
}

impl Scenario {
    /// The design problem of Chapter 3 described by the scenario.
    pub fn problem(&self) -> Result<SdL1Problem, CliError> {
        let plant = self.plant.to_state_space("plant")?;
        if self.plant.a.is_none() {
            return Err(CliError::Input(
                "[plant]: give the plant as state-space matrices a, b, c (its states are simulated)"
                    .into(),
            ));
        }
        let desired = if self.desired.from_plant == Some(true) {
            Desired::Plant
        } else if self.desired.a.is_some() {
            Desired::StateSpace(self.desired.to_state_space("desired")?)
        } else {
            Desired::Transfer(self.desired.to_transfer("desired")?)
        };
        let filter = self.filter.to_transfer("filter")?;
        let (n, q) = (plant.order(), plant.inputs());
        let f = match &self.controller.f {
            Some(rows) => mat("controller.f", rows)?,
            None => Mat::zeros(q, n),
        };
        let qm = match &self.controller.q {
            Some(rows) => Some(mat("controller.q", rows)?),
            None => None,
        };
        let sqrt_p = match self.controller.sqrt_p.as_deref() {
            None | Some("symmetric") => SqrtChoice::Symmetric,
            Some("cholesky") => SqrtChoice::Cholesky,
            Some(other) => {
                return Err(CliError::Input(format!(
                    "controller.sqrt_p: expected \"symmetric\" or \"cholesky\", got \"{other}\""
                )))
            }
        };
        let ts = self.controller.ts;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(CliError::Input(format!(
                "controller.ts: the sampling time must be positive, got {ts}"
            )));
        }
        if let Some(t) = self.bounds.check_ts {
            if !(t.is_finite() && t > 0.0) {
                return Err(CliError::Input(format!(
                    "bounds.check_ts: must be positive, got {t}"
                )));
            }
        }
        let b = &self.bounds;
        Ok(SdL1Problem {
            plant,
            desired,
            filter,
            f,
            q: qm,
            sqrt_p,
            bounds: Bounds {
                rho_0: b.rho_0,
                m_r: b.m_r,
                l_0: b.l_0,
                k_delta: b.k_delta,
                gamma0_bar: b.gamma0_bar,
                gamma1_bar: b.gamma1_bar,
                rho_r: b.rho_r,
            },
        })
    }

    /// The sampling time at which `check` evaluates (3.37).
    pub fn check_ts(&self) -> f64 {
        self.bounds.check_ts.unwrap_or(self.controller.ts)
    }
}
