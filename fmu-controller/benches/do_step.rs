//! What one controller step costs: `cargo bench -p fmu-controller`.
//!
//! - `fmi2DoStep` of 1 ms (adaptive mode; the identification runs every
//!   20th step, T = 0.02 s, so this is the average over both kinds of step),
//!   with the default `identification = iv` and with the report's RLS;
//! - `fmi2SetReal(xr, xp, pLe, aL)` + `fmi2DoStep` + `fmi2GetReal(u)`, the cycle of a master;
//! - one identification sample (`Identification::update`: the identifiers
//!   and four filters), with the IV (the IV, the RLS beside it, the
//!   auxiliary model) and with the report's RLS;
//! - one reading of `iv`'s mean over T (`Identification::read`, every step);
//! - `Rls<4>::update` alone;
//! - `fmi2DoStep` of 1 ms in LQG mode (observer, integrator, impact detector);
//! - one LQG design (two Riccati equations (37)(40) and the gains), the
//!   cost of redoing it on-line when identified parameters change.
//!
//! The benches run round robin; each figure is the median of 11 repetitions
//! of a timed loop, in ns per operation.

use std::hint::black_box;

use crane_model::Physical;
use fmi2::harness::{Bench, Fmu, run_benches};
use fmu_controller::control_model::ControlModel;
use fmu_controller::identification::{FilterCorners, Identification, Method};
use fmu_controller::lqg::{Design, Structure, Weights};
use fmu_controller::rls::{Rls, RlsSettings};
use fmu_controller::{CraneController, vr};
use nalgebra::SVector;

const REPETITIONS: usize = 11;

/// An initialized controller in `mode`, adaptive from the start so the PID
/// type with F2, F3 runs.
fn controller(mode: i32, identification: i32) -> Fmu {
    let fmu = Fmu::of::<CraneController>();
    assert_eq!(fmu.set(&[vr::t_adapt], &[0.0]), 0);
    assert_eq!(fmu.set_integer(&[vr::mode], &[mode]), 0);
    assert_eq!(fmu.set_integer(&[vr::identification], &[identification]), 0);
    fmu.initialize();
    fmu
}

/// Step k = 1, 2, ... of a master's cycle, from t = (k - 1) h: (set the
/// measurements,) step, (get u).
fn cycle(fmu: &Fmu, k: usize, h: f64, set_get: bool) -> f64 {
    let t = (k - 1) as f64 * h;
    let values = [
        0.4,
        0.4 + 0.01 * (3.0 * t).sin(),
        1e5 * (20.0 * t).sin(),
        0.1 * (20.0 * t).cos(),
    ];
    let mut u = [0.0];
    if set_get {
        fmu.set(&[vr::xr, vr::xp, vr::pLe, vr::aL], &values);
    }
    assert_eq!(fmu.step(t, h), 0, "step from {t}");
    if set_get {
        fmu.get_into(&[vr::u], &mut u);
    }
    u[0]
}

fn main() {
    let h = 1e-3;
    let adaptive = controller(3, 2);
    let adaptive_report = controller(3, 1);
    let master = controller(3, 2);
    let lqg = controller(4, 2);
    let settings = RlsSettings::REPORT;
    let corners = FilterCorners::REPORT;
    let model = ControlModel {
        kx: 0.15,
        w0: 20.0,
        z0: 0.1,
        kp1: 7.5e5,
        kp2: 0.0,
    };
    let mut id = Identification::new(settings, corners, model).with_method(Method::Iv);
    let mut id_report = Identification::new(settings, corners, model).with_method(Method::Report);
    let mut rls = Rls::<4>::new(&settings, SVector::zeros());
    let plant = Physical::DEFAULT;
    let structure = Structure {
        use_al: false,
        disturbance: false,
    };
    let (mut k1, mut k2, mut k3, mut k4, mut k5) = (0, 0, 0, 0, 0);
    let (mut k6, mut k7, mut k8) = (0, 0, 0);
    let mut id_read = Identification::new(settings, corners, model).with_method(Method::Iv);
    let sample = |id: &mut Identification, k: usize| {
        let t = k as f64 * 0.02;
        id.update(
            0.1 * (2.0 * t).sin(),
            0.4 + 0.01 * t.sin(),
            1e5 * (20.0 * t).sin(),
            false,
        );
    };
    let mut benches = [
        Bench::new(
            "fmi2DoStep (adaptive, h = 1 ms, T = 20 ms)",
            200_000,
            || {
                k1 += 1;
                black_box(cycle(&adaptive, k1, h, false));
            },
        ),
        Bench::new(
            "fmi2DoStep (adaptive, identification = report)",
            200_000,
            || {
                k6 += 1;
                black_box(cycle(&adaptive_report, k6, h, false));
            },
        ),
        Bench::new(
            "fmi2SetReal(4) + fmi2DoStep + fmi2GetReal(u)",
            200_000,
            || {
                k2 += 1;
                black_box(cycle(&master, k2, h, true));
            },
        ),
        Bench::new(
            "Identification::update (one sample, T = 20 ms, iv)",
            100_000,
            || {
                k3 += 1;
                sample(&mut id, k3);
                black_box(&id.model);
            },
        ),
        Bench::new(
            "Identification::update (one sample, report)",
            100_000,
            || {
                k7 += 1;
                sample(&mut id_report, k7);
                black_box(&id_report.model);
            },
        ),
        Bench::new(
            "Identification::read (one 1 ms reading into the mean over T, iv)",
            200_000,
            || {
                k8 += 1;
                let t = k8 as f64 * 1e-3;
                id_read.read(0.1 * (2.0 * t).sin(), 0.4, 1e5 * (20.0 * t).sin());
                black_box(&id_read);
            },
        ),
        Bench::new("Rls<4>::update", 200_000, || {
            k4 += 1;
            let x = k4 as f64;
            let phi = SVector::<f64, 4>::new(x.sin(), (1.3 * x).cos(), (0.7 * x).sin(), 1.0);
            black_box(rls.update(&phi, x.cos(), false));
        }),
        Bench::new(
            "fmi2SetReal(4) + fmi2DoStep (LQG) + fmi2GetReal(u)",
            200_000,
            || {
                k5 += 1;
                black_box(cycle(&lqg, k5, h, true));
            },
        ),
        Bench::new("LQG design (CARE (37) + (40), gains)", 200, || {
            black_box(Design::new(&plant, &Weights::REPORT, structure).unwrap());
        }),
    ];
    run_benches("CraneController step costs", &mut benches, REPETITIONS, 0);
}
