//! What one plant step costs, through the C ABI and underneath it, in one
//! run so the ratios mean something: `cargo bench -p fmu-plant`.
//!
//! - `fmi2DoStep` of 1 ms (linear plant, cached discretization);
//! - `fmi2SetReal(u)` + `fmi2DoStep` + `fmi2GetReal(xp, pLe, aL)`, the cycle of a master;
//! - the same cycle with the nonlinear variant (`model = nonlinear`, adaptive RK);
//! - `LinearPlant::step` alone (Ad x + Bd (u, f));
//! - `Zoh::new` (the 10x10 matrix exponential, done when h or a parameter changes).
//!
//! Each figure is the median of several repetitions of a timed loop, in ns per operation.

use std::ffi::CString;
use std::hint::black_box;
use std::ptr;
use std::time::Instant;

use fmi2::Model;
use fmi2::ffi::*;
use fmi2::types::*;
use fmu_plant::linear::{LinearPlant, StateSpace, Zoh};
use fmu_plant::parameters::Parameters;
use fmu_plant::{CranePlant, vr};

const REPETITIONS: usize = 11;

/// A timed loop: `n` calls of `op` per repetition.
struct Bench<'a> {
    name: &'static str,
    n: usize,
    op: Box<dyn FnMut() + 'a>,
    ns: Vec<f64>,
}

impl<'a> Bench<'a> {
    fn new(name: &'static str, n: usize, op: impl FnMut() + 'a) -> Self {
        Bench {
            name,
            n,
            op: Box::new(op),
            ns: Vec::new(),
        }
    }

    fn once(&mut self) -> f64 {
        let start = Instant::now();
        for _ in 0..self.n {
            (self.op)();
        }
        start.elapsed().as_secs_f64() * 1e9 / self.n as f64
    }
}

/// Run the benches round robin (one repetition of each in turn, so a burst
/// of load elsewhere hits them alike), after a warm-up round; return
/// (min, median, max) ns/op of each.
fn run_all(benches: &mut [Bench]) -> Vec<(f64, f64, f64)> {
    for b in benches.iter_mut() {
        b.once();
    }
    for _ in 0..REPETITIONS {
        for b in benches.iter_mut() {
            let t = b.once();
            b.ns.push(t);
        }
    }
    (benches.iter_mut())
        .map(|b| {
            b.ns.sort_by(f64::total_cmp);
            (b.ns[0], b.ns[REPETITIONS / 2], b.ns[REPETITIONS - 1])
        })
        .collect()
}

/// A running instance through the C API (freed on drop).
struct Instance {
    c: fmi2Component,
    _functions: Box<fmi2CallbackFunctions>,
    t: f64,
}

impl Instance {
    fn new(nonlinear: bool) -> Instance {
        let guid = CString::new(CranePlant::description().guid()).unwrap();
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
            if nonlinear {
                assert_eq!(fmi2SetInteger(c, &vr::model, 1, &2), 0);
            }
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

    fn step(&mut self, h: f64) {
        // SAFETY: `self.c` is a live, initialized instance.
        let s = unsafe { fmi2DoStep(self.c, self.t, h, 1) };
        debug_assert_eq!(s, 0);
        self.t += h;
    }

    /// What a master does each communication step.
    fn cycle(&mut self, u: f64, h: f64) -> [f64; 3] {
        let (inputs, outputs) = ([vr::u], [vr::xp, vr::pLe, vr::aL]);
        let mut y = [0.0; 3];
        // SAFETY: `self.c` is live; the arrays have the lengths passed.
        unsafe {
            fmi2SetReal(self.c, inputs.as_ptr(), 1, &u);
        }
        self.step(h);
        // SAFETY: as above.
        unsafe {
            fmi2GetReal(self.c, outputs.as_ptr(), 3, y.as_mut_ptr());
        }
        y
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: live, freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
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
    let params = {
        let values = fmi2::values::Table::new(&CranePlant::description()).start_values();
        Parameters::from_values(&values).unwrap()
    };
    let ss = StateSpace::new(&params);
    let mut linear = Instance::new(false);
    let mut master = Instance::new(false);
    let mut nonlinear = Instance::new(true);
    let mut plant = LinearPlant::new(&params);
    let (mut k1, mut k2, mut k3) = (0, 0, 0);
    let mut benches = [
        Bench::new("fmi2DoStep (linear, h = 1 ms)", 100_000, || linear.step(h)),
        Bench::new(
            "fmi2SetReal + fmi2DoStep + fmi2GetReal(3) (linear)",
            50_000,
            || {
                k1 += 1;
                black_box(master.cycle(u_at(k1), h));
            },
        ),
        Bench::new("LinearPlant::step (Rust, no ABI)", 200_000, || {
            k2 += 1;
            plant.step(black_box(u_at(k2)), 0.0, h);
            black_box(&plant.x);
        }),
        Bench::new(
            "Zoh::new (10x10 expm, on a change of h or a parameter)",
            2_000,
            || {
                black_box(Zoh::new(black_box(&ss), black_box(h)));
            },
        ),
        Bench::new(
            "fmi2SetReal + fmi2DoStep + fmi2GetReal(3) (nonlinear)",
            10_000,
            || {
                k3 += 1;
                black_box(nonlinear.cycle(u_at(k3), h));
            },
        ),
    ];
    let figures = run_all(&mut benches);
    println!("CranePlant step costs, ns/op: median (min .. max) of {REPETITIONS} repetitions");
    let base = figures[2].1;
    for (b, (min, median, max)) in benches.iter().zip(&figures) {
        println!(
            "  {:<56} {median:>9.1}  ({min:.1} .. {max:.1})  {:>6.1}x LinearPlant::step",
            b.name,
            median / base
        );
    }
}
