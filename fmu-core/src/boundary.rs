//! The call wrapper of both FMI versions' functions: the registry of live
//! instances (a pointer is dereferenced only after it was found there),
//! each instance marked with the version whose functions made it, the
//! version's state table enforced, failures logged and panics stopped;
//! instantiation and freeing. Only the function names and the state tables
//! differ between the versions.

use std::ffi::{c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use crate::component::{CallResult, Component, Failure};
use crate::export::ModelType;
use crate::fmu_state;
use crate::logger::{Logger, echo};
use crate::registry::Registry;
use crate::state::{Rule, State};
use crate::status::Status;

/// The FMI version whose functions made (and may use) an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Api {
    /// The prefix of the version's function names.
    pub prefix: &'static str,
    /// What the version calls the model's identity (GUID, instantiationToken).
    pub token: &'static str,
}

/// The live instances (from fmi2Instantiate or fmi3InstantiateCoSimulation, not yet freed).
static INSTANCES: Registry = Registry::new();

struct Handle {
    api: Api,
    inner: Box<dyn Component>,
}

/// The instance behind `c`, if `c` is a live one.
///
/// # Safety
/// No other thread may free `c` or use it during the call (one thread at a
/// time per instance). NULL, foreign and freed pointers are refused without
/// being read.
unsafe fn handle<'a>(c: *mut c_void) -> Option<&'a mut Handle> {
    let h = c.cast::<Handle>();
    // SAFETY: registered pointers come from Box::into_raw in `instantiate`
    // and are unregistered before they are freed.
    INSTANCES.contains(h).then(|| unsafe { &mut *h })
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    (payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the instance `c` as the API function `function` of `api`:
/// NULL and foreign pointers are refused, the state table is enforced,
/// failures are logged and panics become Fatal. Returns the status code.
///
/// # Safety
/// As for `handle`.
pub unsafe fn boundary(
    api: Api,
    c: *mut c_void,
    function: &str,
    call: impl Rule,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> c_int {
    // SAFETY: per this function's contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return Status::Error.code(); // No instance, so no logger to tell.
    };
    let inner = &mut *h.inner;
    if h.api != api {
        inner.logger().log(
            Status::Error,
            &format!(
                "{function}: this instance was made by the {} functions; only they can use it",
                h.api.prefix
            ),
        );
        return Status::Error.code();
    }
    let state = inner.state();
    if state == State::Fatal {
        inner.logger().log(
            Status::Fatal,
            &format!(
                "{function}: the instance had a fatal error; only {}FreeInstance is possible",
                api.prefix
            ),
        );
        return Status::Fatal.code();
    }
    if !call.allowed_in(state) {
        inner.logger().log(
            Status::Error,
            &format!("{function}: illegal call sequence: not allowed in state {state:?}"),
        );
        return Status::Error.code();
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inner))) {
        Ok(Ok(status)) => {
            if inner.logger().wants(Status::Ok) {
                inner
                    .logger()
                    .log(Status::Ok, &format!("{function}: {status:?}"));
            }
            status.code()
        }
        Ok(Err(Failure { status, message })) => {
            inner
                .logger()
                .log(status, &format!("{function}: {message}"));
            status.code()
        }
        Err(payload) => {
            inner.set_fatal();
            inner.logger().log(
                Status::Fatal,
                &format!("{function}: internal error: {}", panic_text(&*payload)),
            );
            Status::Fatal.code()
        }
    }
}

/// A new instance of `model` for `api`, or NULL after logging
/// why not: `checked` holds the instantiation token (GUID) the importer
/// passed, or what is wrong with the arguments.
pub fn instantiate(
    api: Api,
    model: &ModelType,
    function: &str,
    logger: Logger,
    checked: Result<&str, String>,
) -> *mut c_void {
    let checked = checked.and_then(|token| {
        let guid = model.guid();
        if token == guid {
            Ok(())
        } else {
            Err(format!(
                "wrong {} {}: this binary is {guid}",
                api.token,
                echo(token)
            ))
        }
    });
    if let Err(message) = checked {
        logger.log(Status::Error, &format!("{function}: {message}"));
        return ptr::null_mut();
    }
    let inner = (model.instantiate)(logger);
    let h = Box::into_raw(Box::new(Handle { api, inner }));
    INSTANCES.insert(h, 0);
    h.cast()
}

/// Free the instance `c` and the FMU states it wrote, if it is a live one;
/// anything else is ignored.
///
/// # Safety
/// No other thread may use `c` or its FMU states during the call.
pub unsafe fn free_instance(c: *mut c_void) {
    let h = c.cast::<Handle>();
    if INSTANCES.remove(h) {
        // SAFETY: per this function's contract.
        unsafe { fmu_state::free_owned_by(c) };
        // SAFETY: the pointer was live: it came from Box::into_raw in
        // `instantiate`, and it is no longer registered, so never freed twice.
        let owned = unsafe { Box::from_raw(h) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(owned)));
    }
}

pub fn not_supported(what: &str) -> CallResult {
    Err(Failure::usage(format!("not supported: {what}")))
}
