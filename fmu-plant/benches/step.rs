//! What one plant step costs, through the C ABI and underneath it, in one
//! run so the ratios mean something: `cargo bench -p fmu-plant`.
//!
//! - `fmi2DoStep` of 1 ms (linear plant, cached discretization);
//! - `fmi2SetReal(u)` + `fmi2DoStep` + `fmi2GetReal(xp, pLe, aL)`, the cycle of a master;
//! - the same cycle with the nonlinear variant (`model = nonlinear`, adaptive RK);
//! - `LinearPlant::step` alone (Ad x + Bd (u, f));
//! - the discretization (the 10x10 matrix exponential, done when h or a parameter changes).
//!
//! Each figure is the median of several repetitions of a timed loop, in ns per operation.

use std::hint::black_box;

use fmi2::harness::{Bench, Fmu, run_benches};
use fmu_core::Model;
use fmu_plant::linear::{LinearPlant, StateSpace, discretization};
use fmu_plant::noise::NoiseParameters;
use fmu_plant::parameters::Parameters;
use fmu_plant::{CranePlant, vr};

const REPETITIONS: usize = 11;

/// What a master does each communication step: set u, step, get (xp, pLe, aL).
fn cycle(fmu: &Fmu, t: &mut f64, u: f64, h: f64) -> [f64; 3] {
    let mut y = [0.0; 3];
    fmu.set(&[vr::u], &[u]);
    assert_eq!(fmu.step(*t, h), 0, "step from {t}");
    *t += h;
    fmu.get_into(&[vr::xp, vr::pLe, vr::aL], &mut y);
    y
}

/// A valve command that keeps the plant moving back and forth.
fn u_at(k: usize) -> f64 {
    if (k / 500).is_multiple_of(2) {
        0.5
    } else {
        -0.5
    }
}

fn main() {
    let h = 1e-3;
    let values = fmu_core::values::Table::new(&CranePlant::description()).start_values();
    let params = Parameters::from_values(&values).unwrap();
    let noise = NoiseParameters::from_values(&values);
    let ss = StateSpace::new(&params);
    let linear = Fmu::running::<CranePlant>();
    let master = Fmu::running::<CranePlant>();
    let nonlinear = Fmu::of::<CranePlant>();
    assert_eq!(nonlinear.set_integer(&[vr::model], &[2]), 0);
    nonlinear.initialize();
    let (mut t1, mut t2, mut t3) = (0.0, 0.0, 0.0);
    let mut plant = LinearPlant::new(&params, &noise);
    let (mut k1, mut k2, mut k3) = (0, 0, 0);
    let mut benches = [
        Bench::new("fmi2DoStep (linear, h = 1 ms)", 100_000, || {
            linear.step(t1, h);
            t1 += h;
        }),
        Bench::new(
            "fmi2SetReal + fmi2DoStep + fmi2GetReal(3) (linear)",
            50_000,
            || {
                k1 += 1;
                black_box(cycle(&master, &mut t2, u_at(k1), h));
            },
        ),
        Bench::new("LinearPlant::step (Rust, no ABI)", 200_000, || {
            k2 += 1;
            plant.step(black_box(u_at(k2)), 0.0, h);
            black_box(&plant.x);
        }),
        Bench::new(
            "discretization (10x10 expm, on a change of h or a parameter)",
            2_000,
            || {
                black_box(discretization(black_box(&ss)).exponential(black_box(h)));
            },
        ),
        Bench::new(
            "fmi2SetReal + fmi2DoStep + fmi2GetReal(3) (nonlinear)",
            10_000,
            || {
                k3 += 1;
                black_box(cycle(&nonlinear, &mut t3, u_at(k3), h));
            },
        ),
    ];
    run_benches("CranePlant step costs", &mut benches, REPETITIONS, 2);
}
