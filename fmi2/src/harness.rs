//! A safe Rust face of the exported C functions, for the tests and
//! benchmarks of a model crate (which links exactly one model through
//! `export_model!`): one method per C call, the instance freed on drop.
//! No logger is passed: a variadic `fmi2CallbackLogger` cannot be defined
//! in stable Rust; the messages are checked from C and Python.
//!
//! All `unsafe` of the tests is here.

use std::ffi::{CStr, CString};
use std::ptr;

use crate::ffi::*;
use crate::types::*;
use fmu_core::Model;

const OK: fmi2Status = 0;

/// Callbacks without a logger (a variadic logger cannot be written in stable Rust).
pub fn callbacks() -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    })
}

/// An instance, freed on drop; each method is one C call.
pub struct Fmu {
    c: fmi2Component,
    /// The standard asks the callbacks to outlive the instance.
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: FMI 2.0 lets an instance move between threads as long as one thread
// at a time uses it; `Fmu` is not `Sync`, so that holds.
unsafe impl Send for Fmu {}

// The FMU-state methods take raw state pointers on purpose: the tests hand
// them NULL, foreign and freed pointers to check that the library refuses
// them: it dereferences only pointers in its registry of live state objects.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl Fmu {
    pub fn instantiate(name: &CStr, ty: fmi2Type, guid: &CStr) -> Option<Fmu> {
        let callbacks = callbacks();
        // SAFETY: the strings are NUL-terminated and the callbacks valid; they
        // live as long as the instance (the Box moves into it).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                ty,
                guid.as_ptr(),
                ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        (!c.is_null()).then_some(Fmu {
            c,
            _callbacks: callbacks,
        })
    }

    /// An instance of the library's model `M`, instantiated.
    pub fn of<M: Model>() -> Fmu {
        let guid = CString::new(M::description().guid()).expect("no NUL in a GUID");
        Fmu::instantiate(c"test", FMI2_CO_SIMULATION, &guid).expect("instantiated")
    }

    /// Leave initialization mode (setup at t = 0 without stop time first).
    pub fn initialize(&self) {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK);
    }

    /// An instance of `M`, initialized, at t = 0, no stop time.
    pub fn running<M: Model>() -> Fmu {
        let fmu = Fmu::of::<M>();
        fmu.initialize();
        fmu
    }

    /// Run `f` with the raw handle. Every method below calls one function of
    /// the C API with `self.c`, a live instance from `fmi2Instantiate`, and
    /// pointers from Rust references or slices with their true lengths.
    pub fn with<R>(&self, f: impl FnOnce(fmi2Component) -> R) -> R {
        f(self.c)
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi2SetupExperiment(c, 0, 0.0, start, stop.is_some() as _, stop.unwrap_or(0.0))
        })
    }

    pub fn enter(&self) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2EnterInitializationMode(c) })
    }

    pub fn exit(&self) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2ExitInitializationMode(c) })
    }

    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2Terminate(c) })
    }

    pub fn reset(&self) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2Reset(c) })
    }

    pub fn get_into(&self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn get(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        match self.get_into(vrs, &mut out) {
            OK => Ok(out),
            s => Err(s),
        }
    }

    pub fn get1(&self, vr: u32) -> f64 {
        self.get(&[vr]).expect("fmi2GetReal")[0]
    }

    pub fn set(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn get_integer(&self, vrs: &[u32]) -> fmi2Status {
        let mut out = vec![0; vrs.len()];
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetInteger(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> fmi2Status {
        let mut out = vec![0; vrs.len()];
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetBoolean(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn set_string(&self, vrs: &[u32]) -> fmi2Status {
        let values = vec![c"x".as_ptr(); vrs.len()];
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2SetString(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn get_string(&self, vrs: &[u32]) -> fmi2Status {
        let mut out = vec![ptr::null(); vrs.len()];
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetString(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2DoStep(c, t, h, 0) })
    }

    /// `n` steps of `h` from `t`; returns the time reached.
    pub fn steps(&self, mut t: f64, n: usize, h: f64) -> f64 {
        for _ in 0..n {
            assert_eq!(self.step(t, h), OK, "step from {t}");
            t += h;
        }
        t
    }

    pub fn debug_logging(&self, on: bool, categories: &[&CStr]) -> fmi2Status {
        let names: Vec<_> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2SetDebugLogging(c, on as _, names.len(), names.as_ptr()) })
    }

    pub fn last_time(&self) -> Result<f64, fmi2Status> {
        let mut t = f64::NAN;
        // SAFETY: see `with`.
        match self.with(|c| unsafe { fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }) {
            OK => Ok(t),
            s => Err(s),
        }
    }

    pub fn status(&self) -> fmi2Status {
        let mut s = -1;
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut s) })
    }

    pub fn boolean_status(&self) -> fmi2Status {
        let mut b = -1;
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut b) })
    }

    pub fn cancel(&self) -> fmi2Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi2CancelStep(c) })
    }

    /// d`unknown`/d`known` (not offered by this project's FMUs).
    pub fn directional_derivative(&self, unknown: u32, known: u32) -> fmi2Status {
        let (known, unknown, dv) = ([known], [unknown], [1.0]);
        let mut out = [0.0];
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi2GetDirectionalDerivative(
                c,
                unknown.as_ptr(),
                1,
                known.as_ptr(),
                1,
                dv.as_ptr(),
                out.as_mut_ptr(),
            )
        })
    }

    pub fn input_derivatives(&self, input: u32) -> fmi2Status {
        let (vrs, order, value) = ([input], [1], [0.0]);
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi2SetRealInputDerivatives(c, vrs.as_ptr(), 1, order.as_ptr(), value.as_ptr())
        })
    }

    pub fn output_derivatives(&self, output: u32) -> fmi2Status {
        let (vrs, order) = ([output], [1]);
        let mut value = [0.0];
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), 1, order.as_ptr(), value.as_mut_ptr())
        })
    }

    /// `fmi2GetFMUstate` into `slot` (NULL: a new state object).
    pub fn get_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: see `with`; `*slot` is NULL or a live state of this library.
        self.with(|c| unsafe { fmi2GetFMUstate(c, slot) })
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: see `with`; `s` is NULL or a live state of this library.
        self.with(|c| unsafe { fmi2SetFMUstate(c, s) })
    }

    pub fn free_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: see `with`; `*slot` is NULL or a live state of this library.
        self.with(|c| unsafe { fmi2FreeFMUstate(c, slot) })
    }

    pub fn serialize(&self, s: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0;
        // SAFETY: see `with`; `s` is NULL or a live state of this library.
        let status = self.with(|c| unsafe { fmi2SerializedFMUstateSize(c, s, &mut n) });
        if status != OK {
            return Err(status);
        }
        let mut bytes = vec![0u8; n];
        // SAFETY: see `with`; the buffer holds `n` bytes.
        match self.with(|c| unsafe { fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr().cast(), n) }) {
            OK => Ok(bytes),
            s => Err(s),
        }
    }

    /// `fmi2DeSerializeFMUstate` of `bytes` into `slot`.
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: see `with`; `*slot` is NULL or a live state of this library.
        self.with(|c| unsafe {
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), slot)
        })
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `self.c` is live and freed exactly once, here.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// A timed loop for the model crates' benchmarks: `n` calls of `op` per repetition.
pub struct Bench<'a> {
    pub name: &'static str,
    n: usize,
    op: Box<dyn FnMut() + 'a>,
    ns: Vec<f64>,
}

impl<'a> Bench<'a> {
    pub fn new(name: &'static str, n: usize, op: impl FnMut() + 'a) -> Self {
        Bench {
            name,
            n,
            op: Box::new(op),
            ns: Vec::new(),
        }
    }

    fn once(&mut self) -> f64 {
        let start = std::time::Instant::now();
        for _ in 0..self.n {
            (self.op)();
        }
        start.elapsed().as_secs_f64() * 1e9 / self.n as f64
    }
}

/// Run `benches` round robin (one repetition of each in turn, so a burst of
/// load elsewhere hits them alike) after a warm-up round, and print each
/// one's median (min .. max) ns/op and its ratio to `benches[base]`.
pub fn run_benches(title: &str, benches: &mut [Bench], repetitions: usize, base: usize) {
    for b in benches.iter_mut() {
        b.once();
    }
    for _ in 0..repetitions {
        for b in benches.iter_mut() {
            let t = b.once();
            b.ns.push(t);
        }
    }
    let figures: Vec<_> = (benches.iter_mut())
        .map(|b| {
            b.ns.sort_by(f64::total_cmp);
            (b.ns[0], b.ns[repetitions / 2], b.ns[repetitions - 1])
        })
        .collect();
    println!("{title}, ns/op: median (min .. max) of {repetitions} repetitions");
    let reference = figures[base].1;
    for (b, (min, median, max)) in benches.iter().zip(&figures) {
        println!(
            "  {:<58} {median:>9.1}  ({min:.1} .. {max:.1})  {:>7.2}x {}",
            b.name,
            median / reference,
            benches[base].name
        );
    }
}
