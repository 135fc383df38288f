//! The worst case of one 1 ms CraneController step, for a hard-real-time
//! user: `cargo bench -p fmu-controller --bench worst_case`. In each mode a
//! 3 s profile (reference steps, a lagging piston, a ringing load pressure,
//! an impact-like acceleration spike at 2 s that starts the hold) runs 7
//! times, a fresh instance each time, through `fmi2DoStep`; the time of step
//! k is the minimum over the 7 runs (which removes preemption). Printed:
//! the first step, the median and the largest of the others, and where.

use std::time::Instant;

use fmi2::harness::Fmu;
use fmu_controller::{CraneController, vr};

const RUNS: usize = 7;
const STEPS: usize = 3000;
const H: f64 = 1e-3;

fn inputs(k: usize) -> [f64; 4] {
    let t = k as f64 * H;
    let xr = if t < 1.0 { 0.4 } else { 0.5 };
    let xp = 0.4 + 0.1 * (1.0 - (-(t - 1.0).max(0.0) * 3.0).exp());
    let ple = 4e6 + 2e5 * (40.0 * t).sin() * (-((t % 1.0) * 2.0)).exp();
    let al = if (2000..2010).contains(&k) {
        -40.0
    } else {
        0.1 * (50.0 * t).sin()
    };
    [xr, xp, ple, al]
}

fn run(mode: i32) -> Vec<f64> {
    let fmu = Fmu::of::<CraneController>();
    assert_eq!(fmu.set_integer(&[vr::mode], &[mode]), 0);
    assert_eq!(fmu.set(&[vr::t_adapt], &[0.5]), 0);
    fmu.initialize();
    let vrs = [vr::xr, vr::xp, vr::pLe, vr::aL];
    (0..STEPS)
        .map(|k| {
            assert_eq!(fmu.set(&vrs, &inputs(k)), 0);
            let start = Instant::now();
            assert_eq!(fmu.step(k as f64 * H, H), 0);
            start.elapsed().as_secs_f64() * 1e9
        })
        .collect()
}

fn main() {
    println!("CraneController, 1 ms fmi2DoStep: per-step minimum over {RUNS} runs");
    for (mode, name) in [
        (1, "proportional"),
        (2, "fixed"),
        (3, "adaptive"),
        (4, "lqg"),
    ] {
        let runs: Vec<Vec<f64>> = (0..RUNS).map(|_| run(mode)).collect();
        let per_step: Vec<f64> = (0..STEPS)
            .map(|k| runs.iter().map(|r| r[k]).fold(f64::INFINITY, f64::min))
            .collect();
        let mut rest = per_step[1..].to_vec();
        rest.sort_by(f64::total_cmp);
        let median = rest[rest.len() / 2];
        let (k_max, max) = (per_step.iter().enumerate().skip(1))
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, &x)| (k, x))
            .expect("steps");
        println!(
            "  {name:<12} first {:7.0} ns ({:4.1}x)  median {median:5.0} ns  max {max:6.0} ns \
             ({:4.1}x) at t = {:.3} s",
            per_step[0],
            per_step[0] / median,
            max / median,
            (k_max + 1) as f64 * H
        );
    }
}
