//! The cost of one 1 ms step of the nonlinear CranePlant beside the linear
//! one, in the same run: `cargo bench -p fmu-plant --bench nonlinear`.
//! Called through the `Model` API (`CranePlant::do_step` + `outputs`, what
//! `fmi2DoStep` + `fmi2GetReal` run underneath the C boundary's checks).
//!
//! - linear, at rest;
//! - nonlinear at rest (u = 0);
//! - nonlinear in motion (u = 0.6 sin(pi t), the piston moving);
//! - nonlinear in end-stop contact (xp0 = l, u = 1: pressed into the stop).
//!
//! Each figure: median over 11 repetitions of 20000 consecutive steps, ns per step,
//! with the mean number of integrator steps per doStep.

use std::hint::black_box;
use std::time::Instant;

use fmu_core::{Experiment, Model, Values};
use fmu_plant::{CranePlant, vr};

const REPETITIONS: usize = 11;
const STEPS: usize = 20_000;
const H: f64 = 1e-3;

struct Case {
    name: &'static str,
    plant: CranePlant,
    values: Values,
    t: f64,
    command: fn(f64) -> f64,
}

impl Case {
    fn new(name: &'static str, set: &[(u32, f64)], command: fn(f64) -> f64) -> Self {
        let mut values = fmu_core::values::Table::new(&CranePlant::description()).start_values();
        for &(r, x) in set {
            values.set(r, x);
        }
        let plant = CranePlant::new(&values, &Experiment::default()).expect("valid parameters");
        Case {
            name,
            plant,
            values,
            t: 0.0,
            command,
        }
    }

    /// One repetition: (ns per step, integrator steps per doStep).
    fn once(&mut self) -> (f64, f64) {
        let mut internal = 0.0;
        let start = Instant::now();
        for _ in 0..STEPS {
            self.values.set(vr::u, (self.command)(self.t));
            self.plant.do_step(&self.values, self.t, H).expect("step");
            self.t += H;
            self.plant.outputs(&mut self.values);
            internal += self.values.real(vr::n_steps);
            black_box(self.values.real(vr::xp));
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / STEPS as f64;
        (ns, internal / STEPS as f64)
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let nonlinear = (vr::model, 2.0);
    let mut cases = [
        Case::new("linear, at rest", &[], |_| 0.0),
        Case::new("nonlinear, at rest", &[nonlinear], |_| 0.0),
        Case::new("nonlinear, in motion", &[nonlinear], |t| {
            0.6 * (std::f64::consts::PI * t).sin()
        }),
        Case::new(
            "nonlinear, end-stop contact",
            &[nonlinear, (vr::xp0, 0.8)],
            |_| 1.0,
        ),
    ];
    // Warm up (and let the end-stop case settle into the stop).
    for c in cases.iter_mut() {
        c.once();
    }
    let mut ns = vec![Vec::new(); cases.len()];
    let mut internal = vec![0.0; cases.len()];
    for _ in 0..REPETITIONS {
        for (i, c) in cases.iter_mut().enumerate() {
            let (t, n) = c.once();
            ns[i].push(t);
            internal[i] += n / REPETITIONS as f64;
        }
    }
    println!(
        "one 1 ms CranePlant step (Model::do_step + outputs), median of {REPETITIONS} x {STEPS}"
    );
    for (i, c) in cases.iter().enumerate() {
        println!(
            "{:32} {:9.0} ns/step   {:5.2} integrator steps/doStep",
            c.name,
            median(ns[i].clone()),
            internal[i]
        );
    }
}
