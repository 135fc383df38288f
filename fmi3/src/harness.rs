//! A safe Rust face of the exported FMI 3.0 functions, for the tests of
//! this crate and of the model crates: one method per C call, the messages
//! the FMU logs kept (`fmi3LogMessageCallback` is not variadic, so Rust can
//! receive it), the instance freed on drop. All `unsafe` of the tests is here.

use std::ffi::{CStr, CString, c_void};
use std::ptr;
use std::sync::Mutex;

use fmu_core::Model;

use crate::ffi::*;
use crate::types::*;

pub const OK: fmi3Status = 0;
pub const WARNING: fmi3Status = 1;
pub const DISCARD: fmi3Status = 2;
pub const ERROR: fmi3Status = 3;
pub const FATAL: fmi3Status = 4;

/// The messages one instance logged: (status, category, text).
pub type Messages = Mutex<Vec<(fmi3Status, String, String)>>;

unsafe extern "C" fn keep(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |s: fmi3String| {
        // SAFETY: the FMU passes NUL-terminated strings.
        (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    };
    // SAFETY: `env` is the `Messages` of the `Fmu3` that made the instance, alive as long as it.
    let log = unsafe { &*env.cast::<Messages>() };
    let entry = (
        status,
        text(category).unwrap_or_default(),
        text(message).unwrap_or_default(),
    );
    log.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
}

/// An instance, freed on drop; each method is one C call.
pub struct Fmu3 {
    c: fmi3Instance,
    log: Box<Messages>,
}

// SAFETY: FMI 3.0 lets an instance move between threads as long as one thread
// at a time uses it; `Fmu3` is not `Sync`, so that holds.
unsafe impl Send for Fmu3 {}

/// A new log and its environment pointer.
fn new_log() -> (Box<Messages>, fmi3InstanceEnvironment) {
    let log = Box::new(Messages::default());
    let env = (&*log as *const Messages).cast_mut().cast::<c_void>();
    (log, env)
}

/// `fmi3InstantiateCoSimulation` with the given token and flags; on NULL, what was logged.
pub fn instantiate_with(
    token: &CStr,
    event_mode_used: bool,
    required: &[u32],
) -> Result<Fmu3, Vec<String>> {
    let (log, env) = new_log();
    // SAFETY: the strings are NUL-terminated, `required` has its true length,
    // and `env` is the log, which lives as long as the instance.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"test".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            event_mode_used,
            false,
            required.as_ptr(),
            required.len(),
            env,
            Some(keep),
            None,
        )
    };
    if c.is_null() {
        let log = log.lock().unwrap_or_else(|e| e.into_inner());
        return Err(log.iter().map(|m| m.2.clone()).collect());
    }
    Ok(Fmu3 { c, log })
}

// The FMU-state methods take raw state pointers on purpose: the tests hand
// them NULL, foreign and freed pointers to check that the library refuses them.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl Fmu3 {
    /// An instance of the library's model `M`, instantiated.
    pub fn of<M: Model>() -> Fmu3 {
        let token = CString::new(M::description().guid()).expect("no NUL in a GUID");
        instantiate_with(&token, false, &[]).expect("instantiated")
    }

    /// An instance of `M` in Step Mode at t = 0, no stop time.
    pub fn running<M: Model>() -> Fmu3 {
        let fmu = Fmu3::of::<M>();
        assert_eq!(fmu.enter(None, 0.0, None), OK);
        assert_eq!(fmu.exit(), OK);
        fmu
    }

    /// The texts logged since the `n`-th message.
    pub fn since(&self, n: usize) -> Vec<String> {
        let log = self.log.lock().unwrap_or_else(|e| e.into_inner());
        log[n.min(log.len())..]
            .iter()
            .map(|m| m.2.clone())
            .collect()
    }

    /// Every message so far: (status, category, text).
    pub fn messages(&self) -> Vec<(fmi3Status, String, String)> {
        self.log.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Run `f` with the raw handle. Every method below calls one function of
    /// the C API with `self.c`, a live instance, and pointers from Rust
    /// references or slices with their true lengths unless told otherwise.
    pub fn with<R>(&self, f: impl FnOnce(fmi3Instance) -> R) -> R {
        f(self.c)
    }

    pub fn enter(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        let (tol, stp) = (tolerance.unwrap_or(0.0), stop.unwrap_or(0.0));
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi3EnterInitializationMode(c, tolerance.is_some(), tol, start, stop.is_some(), stp)
        })
    }

    pub fn exit(&self) -> fmi3Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi3ExitInitializationMode(c) })
    }

    pub fn terminate(&self) -> fmi3Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi3Terminate(c) })
    }

    pub fn reset(&self) -> fmi3Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi3Reset(c) })
    }

    /// fmi3GetFloat64 with an `nValues` of choice.
    pub fn get_n(&self, vrs: &[u32], out: &mut [f64], n_values: usize) -> fmi3Status {
        assert!(n_values <= out.len());
        // SAFETY: see `with`; `out` holds at least `n_values`.
        self.with(|c| unsafe {
            fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values)
        })
    }

    pub fn get(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        match self.get_n(vrs, &mut out, vrs.len()) {
            OK => Ok(out),
            s => Err(s),
        }
    }

    pub fn get1(&self, vr: u32) -> f64 {
        self.get(&[vr]).expect("fmi3GetFloat64")[0]
    }

    /// fmi3SetFloat64 with an `nValues` of choice.
    pub fn set_n(&self, vrs: &[u32], values: &[f64], n_values: usize) -> fmi3Status {
        assert!(n_values <= values.len());
        // SAFETY: see `with`; `values` holds at least `n_values`.
        self.with(|c| unsafe {
            fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), n_values)
        })
    }

    pub fn set(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        self.set_n(vrs, values, values.len())
    }

    pub fn set_int32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi3SetInt32(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        })
    }

    pub fn get_int64(&self, vrs: &[u32]) -> Result<Vec<i64>, fmi3Status> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: see `with`.
        match self.with(|c| unsafe {
            fmi3GetInt64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        }) {
            OK => Ok(out),
            s => Err(s),
        }
    }

    pub fn set_int64(&self, vrs: &[u32], values: &[i64]) -> fmi3Status {
        // SAFETY: see `with`.
        self.with(|c| unsafe {
            fmi3SetInt64(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        })
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi3Status> {
        let mut out = vec![false; vrs.len()];
        // SAFETY: see `with`.
        match self.with(|c| unsafe {
            fmi3GetBoolean(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        }) {
            OK => Ok(out),
            s => Err(s),
        }
    }

    /// fmi3SetBoolean from raw bytes (C `bool`s, of any bit pattern).
    pub fn set_boolean_bytes(&self, vrs: &[u32], bytes: &[u8]) -> fmi3Status {
        // SAFETY: see `with`; the FMU reads the values as bytes.
        self.with(|c| unsafe {
            fmi3SetBoolean(
                c,
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_ptr().cast(),
                bytes.len(),
            )
        })
    }

    /// fmi3DoStep: (status, lastSuccessfulTime).
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: see `with`.
        let s = self.with(|c| unsafe {
            fmi3DoStep(
                c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        });
        if s <= DISCARD {
            assert!(
                !(event || terminate || early),
                "the FMU has no events and never returns early"
            );
        }
        (s, last)
    }

    /// `n` steps of `h` from `t`; returns the time reached.
    pub fn steps(&self, mut t: f64, n: usize, h: f64) -> f64 {
        for _ in 0..n {
            let (s, last) = self.step(t, h);
            assert_eq!(s, OK, "step from {t}");
            t += h;
            assert_eq!(last, t);
        }
        t
    }

    pub fn debug_logging(&self, on: bool, categories: &[&CStr]) -> fmi3Status {
        let names: Vec<_> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: see `with`.
        self.with(|c| unsafe { fmi3SetDebugLogging(c, on, names.len(), names.as_ptr()) })
    }

    /// `fmi3GetFMUState` into `slot` (NULL: a new state object).
    pub fn get_state(&self, slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: see `with`; `*slot` is checked by the FMU.
        self.with(|c| unsafe { fmi3GetFMUState(c, slot) })
    }

    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: see `with`; `s` is checked by the FMU.
        self.with(|c| unsafe { fmi3SetFMUState(c, s) })
    }

    pub fn free_state(&self, slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: see `with`; `*slot` is checked by the FMU.
        self.with(|c| unsafe { fmi3FreeFMUState(c, slot) })
    }

    pub fn serialize(&self, s: fmi3FMUState) -> Result<Vec<u8>, fmi3Status> {
        let mut n = 0;
        // SAFETY: see `with`; `s` is checked by the FMU.
        let status = self.with(|c| unsafe { fmi3SerializedFMUStateSize(c, s, &mut n) });
        if status != OK {
            return Err(status);
        }
        let mut bytes = vec![0u8; n];
        // SAFETY: see `with`; the buffer holds `n` bytes.
        match self.with(|c| unsafe { fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), n) }) {
            OK => Ok(bytes),
            s => Err(s),
        }
    }

    /// `fmi3DeserializeFMUState` of `bytes` into `slot`.
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: see `with`; `*slot` is checked by the FMU.
        self.with(|c| unsafe { fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), slot) })
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: `self.c` is live and freed exactly once, here.
        unsafe { fmi3FreeInstance(self.c) }
    }
}
