//! What one controller step costs: `cargo bench -p fmu-controller`.
//!
//! - `fmi2DoStep` of 1 ms (adaptive mode; the identification runs every
//!   20th step, T = 0.02 s, so this is the average over both kinds of step);
//! - `fmi2SetReal(xr, xp, pLe, aL)` + `fmi2DoStep` + `fmi2GetReal(u)`, the cycle of a master;
//! - one identification sample (`Identification::update`, both RLS and four filters);
//! - `Rls<4>::update` alone;
//! - `fmi2DoStep` of 1 ms in LQG mode (observer, integrator, impact detector);
//! - one LQG design (two Riccati equations (37)(40) and the gains), the
//!   cost of redoing it on-line when identified parameters change.
//!
//! Each figure is the median of 11 repetitions of a timed loop, in ns per operation.

use std::ffi::CString;
use std::hint::black_box;
use std::ptr;
use std::time::Instant;

use fmi2::Model;
use fmi2::ffi::*;
use fmi2::types::*;
use fmu_controller::identification::{CraneModel, FilterCorners, Identification};
use fmu_controller::lqg::{Design, PlantParameters, Structure, Weights};
use fmu_controller::rls::{Rls, RlsSettings};
use fmu_controller::{CraneController, vr};
use nalgebra::SVector;

const REPETITIONS: usize = 11;

fn median_ns(n: usize, mut op: impl FnMut()) -> (f64, f64, f64) {
    let mut ns: Vec<f64> = (0..=REPETITIONS)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..n {
                op();
            }
            start.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .skip(1) // warm-up
        .collect();
    ns.sort_by(f64::total_cmp);
    (ns[0], ns[REPETITIONS / 2], ns[REPETITIONS - 1])
}

struct Instance {
    c: fmi2Component,
    _functions: Box<fmi2CallbackFunctions>,
    t: f64,
}

impl Instance {
    fn new() -> Instance {
        Self::with_mode(3)
    }

    fn with_mode(mode: i32) -> Instance {
        let guid = CString::new(CraneController::description().guid()).unwrap();
        let functions = Box::new(fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        // SAFETY: valid NUL-terminated strings and callbacks that outlive the
        // instance; the returned handle is checked and used only by `Instance`.
        let c = unsafe {
            let c = fmi2Instantiate(
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                ptr::null(),
                &*functions,
                0,
                0,
            );
            assert!(!c.is_null());
            // Adaptive from the start, so the PID type with F2, F3 runs.
            assert_eq!(fmi2SetReal(c, &vr::t_adapt, 1, &0.0), 0);
            assert_eq!(fmi2SetInteger(c, &vr::mode, 1, &mode), 0);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(c), 0);
            assert_eq!(fmi2ExitInitializationMode(c), 0);
            c
        };
        Instance {
            c,
            _functions: functions,
            t: 0.0,
        }
    }

    fn cycle(&mut self, k: usize, h: f64, set_get: bool) -> f64 {
        let t = k as f64 * h;
        let inputs = [vr::xr, vr::xp, vr::pLe, vr::aL];
        let values = [
            0.4,
            0.4 + 0.01 * (3.0 * t).sin(),
            1e5 * (20.0 * t).sin(),
            0.1 * (20.0 * t).cos(),
        ];
        let mut u = 0.0;
        // SAFETY: `self.c` is a live, initialized instance; arrays have the lengths passed.
        unsafe {
            if set_get {
                fmi2SetReal(self.c, inputs.as_ptr(), 4, values.as_ptr());
            }
            let s = fmi2DoStep(self.c, self.t, h, 1);
            debug_assert_eq!(s, 0);
            if set_get {
                fmi2GetReal(self.c, &vr::u, 1, &mut u);
            }
        }
        self.t += h;
        u
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: live, freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn main() {
    let h = 1e-3;
    let mut rows = Vec::new();
    let mut a = Instance::new();
    let mut k = 0;
    rows.push((
        "fmi2DoStep (adaptive, h = 1 ms, T = 20 ms)",
        median_ns(200_000, || {
            k += 1;
            black_box(a.cycle(k, h, false));
        }),
    ));
    let mut b = Instance::new();
    let mut k = 0;
    rows.push((
        "fmi2SetReal(4) + fmi2DoStep + fmi2GetReal(u)",
        median_ns(200_000, || {
            k += 1;
            black_box(b.cycle(k, h, true));
        }),
    ));
    let settings = RlsSettings {
        sampling_interval: 0.02,
        tau_id0: 1.0,
        x_min: 0.03,
    };
    let corners = FilterCorners {
        w_hp: 3.0,
        w_lp: 20.0,
        w_hx: 3.0,
        w_lx: 3.0,
    };
    let model = CraneModel {
        kx: 0.15,
        w0: 20.0,
        z0: 0.1,
        kp1: 7.5e5,
        kp2: 0.0,
    };
    let mut id = Identification::new(settings, corners, model);
    let mut k = 0;
    rows.push((
        "Identification::update (one sample, T = 20 ms)",
        median_ns(100_000, || {
            k += 1;
            let t = k as f64 * 0.02;
            id.update(
                0.1 * (2.0 * t).sin(),
                0.4 + 0.01 * t.sin(),
                1e5 * (20.0 * t).sin(),
                false,
            );
            black_box(&id.model);
        }),
    ));
    let mut rls = Rls::<4>::new(&settings, SVector::zeros());
    let mut k = 0;
    rows.push((
        "Rls<4>::update",
        median_ns(200_000, || {
            k += 1;
            let x = k as f64;
            let phi = SVector::<f64, 4>::new(x.sin(), (1.3 * x).cos(), (0.7 * x).sin(), 1.0);
            black_box(rls.update(&phi, x.cos(), false));
        }),
    ));
    let mut q = Instance::with_mode(4);
    let mut k = 0;
    rows.push((
        "fmi2SetReal(4) + fmi2DoStep (LQG) + fmi2GetReal(u)",
        median_ns(200_000, || {
            k += 1;
            black_box(q.cycle(k, h, true));
        }),
    ));
    let plant = PlantParameters {
        a1: 1.2272e-2,
        a2: 8.4234e-3,
        l: 0.8,
        beta: 1e9,
        m1: 100.0,
        m2: 6e4,
        k: 5e7,
        b: 1e5,
        bp: 5e3,
        kq: 1.667e-3,
        kc: 2e-11,
        wv: 100.0,
        zv: 0.7,
    };
    let structure = Structure {
        use_al: false,
        disturbance: false,
    };
    rows.push((
        "LQG design (CARE (37) + (40), gains)",
        median_ns(200, || {
            black_box(Design::new(&plant, &Weights::REPORT, structure).unwrap());
        }),
    ));
    println!(
        "{:<50} {:>10} {:>10} {:>10}",
        "ns per operation", "min", "median", "max"
    );
    for (name, (lo, mid, hi)) in rows {
        println!("{name:<50} {lo:>10.1} {mid:>10.1} {hi:>10.1}");
    }
}
