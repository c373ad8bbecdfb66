//! Criterion bench of `SdL1Controller::step` for q = 2, n_m = 4, v = 6 with random finite
//! parameters (phi matrices scaled to be Schur-stable via ‖·‖_∞ < 1).

use criterion::{criterion_group, criterion_main, Criterion};
use l1sd_runtime::{SdL1Controller, SdL1Matrices, SdL1Params};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;

fn random(rng: &mut StdRng, rows: usize, cols: usize, scale: f64) -> Vec<f64> {
    (0..rows * cols)
        .map(|_| (rng.random::<f64>() * 2.0 - 1.0) * scale)
        .collect()
}

fn bench_step(c: &mut Criterion) {
    let (q, n_m, v) = (2, 4, 6);
    let mut rng = StdRng::seed_from_u64(7);
    let params = SdL1Params::new(
        q,
        n_m,
        v,
        SdL1Matrices {
            // Row sums of |entries| < 0.9 ⇒ ‖phi‖_∞ < 1 ⇒ spectral radius < 1.
            phi_o: random(&mut rng, v, v, 0.9 / v as f64),
            g_o: random(&mut rng, v, n_m, 0.5),
            c_o: random(&mut rng, q, v, 0.5),
            k_g: random(&mut rng, q, q, 1.0),
            phi_m: random(&mut rng, n_m, n_m, 0.9 / n_m as f64),
            gamma_m: random(&mut rng, n_m, n_m, 0.1),
            b_m: random(&mut rng, n_m, q, 0.5),
            c_m: random(&mut rng, q, n_m, 0.5),
            k_sigma: random(&mut rng, n_m, q, 1.0),
            x_hat0: random(&mut rng, n_m, 1, 0.1),
        },
    )
    .expect("valid params");
    let mut ctrl = SdL1Controller::new(params);
    let mut u = [0.0; 2];
    let r = [0.2, -0.1];
    let mut k = 0u32;
    c.bench_function("sdl1_step_q2_nm4_v6", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let y = [f64::from(k % 100) * 1e-3, 0.05];
            let res = ctrl.step(black_box(&y), black_box(&r), &mut u);
            black_box(u[0]);
            black_box(res)
        })
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
