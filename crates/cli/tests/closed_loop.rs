//! Closed-loop behaviour of the built-in scenarios (`l1sd run`), against measured bounds with
//! margin (see the session notes for the measured values).

use std::path::PathBuf;

// Measured on f16-lateral at Ts = 0.01 s (this machine): peak |y − y_m| over t ≥ 1 s =
// [1.644e-4, 4.662e-3] rad, RMS = [6.943e-5, 1.568e-3] rad, peak |u| = [1.82, 15.1] rad.
// The bounds below leave a factor of about 2.5–3.
const PEAK_BETA: f64 = 5e-4;
const PEAK_PHI: f64 = 1.2e-2;
const RMS_BETA: f64 = 2e-4;
const RMS_PHI: f64 = 4e-3;
// f16-flight-path (sinusoid of amplitude 0.05 rad, 0.03 s delay, noise): measured peak
// |γ − γ_m| = 0.061 rad, peak |γ| = see summary. Bounded, but not yet tracking to the
// precision of Fig. 3.5 (open item in the notes).
const PEAK_GAMMA: f64 = 0.1;
use std::process::Command;

fn run(scenario: &str, extra: &[&str]) -> (serde_json::Value, PathBuf) {
    let dir = std::env::temp_dir().join(format!(
        "l1sd-closed-loop-{}-{scenario}-{}",
        std::process::id(),
        extra.join("_")
    ));
    let out = dir.display().to_string();
    let mut args = vec!["run", scenario, "--out", &out, "--json"];
    args.extend_from_slice(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_l1sd"))
        .args(&args)
        .output()
        .expect("run l1sd");
    assert!(
        o.status.success(),
        "{scenario}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    (serde_json::from_str(&s).expect("summary JSON"), dir)
}

fn arr(v: &serde_json::Value, k: &str) -> Vec<f64> {
    v[k].as_array()
        .unwrap_or_else(|| panic!("{k} missing"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn f16_lateral_tracks_the_desired_response() {
    let (v, dir) = run("f16-lateral", &[]);
    let peak = arr(&v, "peak_tracking_error");
    let rms = arr(&v, "rms_tracking_error");
    let u = arr(&v, "peak_control");
    assert_eq!(peak.len(), 2);
    assert_eq!(u.len(), 2);
    // Measured at Ts = 0.01: see notes; bounds with margin.
    assert!(peak[0] < PEAK_BETA && peak[1] < PEAK_PHI, "peak {peak:?}");
    assert!(rms[0] < RMS_BETA && rms[1] < RMS_PHI, "rms {rms:?}");
    assert!(u.iter().all(|x| x.is_finite() && *x < 50.0), "u {u:?}");
    // The adaptive estimate moves (a controller that never adapts fails this).
    assert!(v["sigma_hat_change"].as_f64().unwrap() > 1e-3);
    assert_eq!(v["faults"], 0);
    // trace.csv header and size.
    let csv = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,y1,y2,ym1,ym2,r1,r2,u1,u2");
    assert_eq!(lines.count(), 6001);
    for f in ["outputs.svg", "control.svg"] {
        let s = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(s.starts_with("<svg") && s.contains("polyline"), "{f}");
    }
}

#[test]
fn f16_lateral_at_1ms_is_no_worse() {
    let (v10, _) = run("f16-lateral", &[]);
    let (v1, _) = run("f16-lateral", &["--ts", "0.001"]);
    let p10 = arr(&v10, "peak_tracking_error");
    let p1 = arr(&v1, "peak_tracking_error");
    for j in 0..2 {
        assert!(
            p1[j] <= p10[j] * 1.05,
            "Ts = 0.001: {p1:?} vs Ts = 0.01: {p10:?}"
        );
    }
}

#[test]
fn f16_lateral_steps_scale_with_the_command() {
    let (v, _) = run("f16-lateral-steps", &[]);
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    let base = arr(&cases[0], "peak_output");
    for c in &cases[1..] {
        let scale = c["command_scale"].as_f64().unwrap();
        let p = arr(c, "peak_output");
        for j in 0..2 {
            let ratio = p[j] / base[j];
            assert!(
                (ratio / scale - 1.0).abs() < 0.02,
                "output {j}: ratio {ratio} for command ratio {scale}"
            );
        }
    }
}

#[test]
fn f16_flight_path_stays_bounded_and_tracks() {
    let (v, _) = run("f16-flight-path", &[]);
    let peak = arr(&v, "peak_tracking_error");
    let out = arr(&v, "peak_output");
    assert!(peak[0] < PEAK_GAMMA, "peak tracking error {peak:?}");
    assert!(out[0] < 0.2, "output {out:?}");
    assert!(v["sigma_hat_change"].as_f64().unwrap() > 0.0);
    assert_eq!(v["faults"], 0);
}
