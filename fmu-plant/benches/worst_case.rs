//! The worst case of one 1 ms CranePlant step, for a hard-real-time user:
//! `cargo bench -p fmu-plant --bench worst_case`. Each case runs its whole
//! profile 7 times, a fresh plant each time; the time of step k is the
//! minimum over the 7 runs (which removes preemption by other processes);
//! printed are the median and the largest of these per-step minima, where
//! the largest falls and how many internal steps (accepted + rejected) the
//! integrator made in that doStep. Through the `Model` API (`do_step` +
//! `outputs`, beneath the C boundary's checks).
//!
//! - the impact grid of `python/crane/cosim/impact_grid.py` (stiffness k, damping
//!   ratio ζ, approach speed v; load-holding valves): the load lowered from
//!   0.4 m onto the obstacle at 0.3 m by a proportional loop tracking a
//!   ramp at v, pressed on after contact (repeated impacts as it bounces);
//! - end stops: the piston driven into each stop at full opening, at the
//!   default stiffness and 1000 times stiffer.
//!
//! Then the bound `max_steps` guarantees: no doStep takes more than
//! `max_steps` internal steps, so no doStep takes longer than `max_steps`
//! times the largest measured cost of one internal step.

use std::hint::black_box;
use std::time::Instant;

use fmu_core::{Experiment, Model};
use fmu_plant::{CranePlant, vr};

const RUNS: usize = 7;
const H: f64 = 1e-3;
const M2: f64 = 6e4;

struct Case {
    name: String,
    set: Vec<(u32, f64)>,
    /// The command at t for the measured xp.
    command: Box<dyn Fn(f64, f64) -> f64>,
    steps: usize,
}

/// Per step: (ns, internal steps) of one run.
fn run(case: &Case) -> Vec<(f64, usize)> {
    let mut values = fmu_core::values::Table::new(&CranePlant::description()).start_values();
    for &(r, x) in &case.set {
        values.set(r, x);
    }
    let mut plant = CranePlant::new(&values, &Experiment::default()).expect("valid parameters");
    plant.outputs(&mut values);
    let mut out = Vec::with_capacity(case.steps);
    for k in 0..case.steps {
        let t = k as f64 * H;
        values.set(vr::u, (case.command)(t, values.real(vr::xp)));
        let start = Instant::now();
        plant.do_step(&values, t, H).expect("step");
        plant.outputs(&mut values);
        let ns = start.elapsed().as_secs_f64() * 1e9;
        black_box(values.real(vr::xp));
        let internal = match &plant {
            CranePlant::Nonlinear(p) => p.integrator.accepted + p.integrator.rejected,
            CranePlant::Linear(_) => 0,
        };
        out.push((ns, internal));
    }
    out
}

fn lowering(k: f64, zeta: f64, v: f64) -> Case {
    let d = 2.0 * zeta * (k * M2).sqrt();
    let contact = 0.2 + 0.1 / v;
    Case {
        name: format!("impact k = {k:.0e} N/m, zeta = {zeta}, v = {v} m/s"),
        set: vec![
            (vr::model, 2.0),
            (vr::obstacle, 1.0),
            (vr::load_holding, 1.0),
            (vr::x_obstacle, 0.3),
            (vr::k_obstacle, k),
            (vr::d_obstacle, d),
        ],
        command: Box::new(move |t, xp| {
            let xr = if t < 0.2 {
                0.4
            } else {
                (0.4 - v * (t - 0.2)).max(0.1)
            };
            (20.0 * (xr - xp)).clamp(-1.0, 1.0)
        }),
        steps: ((contact + 0.5) / H) as usize,
    }
}

fn end_stop(name: &str, xp0: f64, u: f64, k_stop: f64) -> Case {
    Case {
        name: name.to_string(),
        set: vec![(vr::model, 2.0), (vr::xp0, xp0), (vr::k_stop, k_stop)],
        command: Box::new(move |_, _| u),
        steps: 1500,
    }
}

fn main() {
    let mut cases = Vec::new();
    for k in [3e6, 1e9] {
        for zeta in [0.05, 0.5] {
            for v in [0.02, 0.15] {
                cases.push(lowering(k, zeta, v));
            }
        }
    }
    for (k, zeta, v) in [
        (1e7, 0.3, 0.10),
        (3e7, 0.2, 0.08),
        (3e7, 0.05, 0.15),
        (1e8, 0.1, 0.05),
    ] {
        cases.push(lowering(k, zeta, v));
    }
    cases.push(end_stop("end stop at l, u = 1 (k_stop 1e9)", 0.7, 1.0, 1e9));
    cases.push(end_stop(
        "end stop at 0, u = -1 (k_stop 1e9)",
        0.1,
        -1.0,
        1e9,
    ));
    cases.push(end_stop(
        "end stop at l, u = 1 (k_stop 1e12)",
        0.7,
        1.0,
        1e12,
    ));
    println!(
        "CranePlant, 1 ms steps: per-step minimum over {RUNS} runs; max/median; internal steps \
         (accepted + rejected) of the slowest step"
    );
    let mut worst_per_internal: f64 = 0.0;
    let mut worst = (0.0, String::new());
    for case in &cases {
        let runs: Vec<Vec<(f64, usize)>> = (0..RUNS).map(|_| run(case)).collect();
        let per_step: Vec<(f64, usize)> = (0..case.steps)
            .map(|k| {
                let ns = runs.iter().map(|r| r[k].0).fold(f64::INFINITY, f64::min);
                (ns, runs[0][k].1)
            })
            .collect();
        let mut sorted: Vec<f64> = per_step.iter().map(|s| s.0).collect();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let (k_max, &(max, internal)) = (per_step.iter().enumerate())
            .max_by(|a, b| a.1.0.total_cmp(&b.1.0))
            .expect("steps");
        let total_ns: f64 = per_step.iter().map(|s| s.0).sum();
        let total_internal: usize = per_step.iter().map(|s| s.1).sum();
        let most_internal = per_step.iter().map(|s| s.1).max().unwrap_or(0);
        worst_per_internal = worst_per_internal.max(max / internal.max(1) as f64);
        if max > worst.0 {
            worst = (max, case.name.clone());
        }
        println!(
            "  {:<48} median {median:7.0} ns  max {max:7.0} ns ({:5.1}x) at t = {:.3} s, {internal} \
             internal steps there (most in one doStep {most_internal}; {:.0} ns per internal step)",
            case.name,
            max / median,
            (k_max + 1) as f64 * H,
            total_ns / total_internal.max(1) as f64
        );
    }
    let max_steps = fmu_plant::integrator::DormandPrince::<8>::new(1e-6, [1.0; 8]).max_steps;
    println!(
        "largest measured doStep: {:.1} us ({}); bound: max_steps = {max_steps} internal steps x \
         {worst_per_internal:.0} ns (the slowest step's cost per internal step) = {:.1} ms",
        worst.0 / 1e3,
        worst.1,
        max_steps as f64 * worst_per_internal / 1e6
    );
}
