//! How the bodies of the `extern "C"` functions reach the core: the call
//! wrapper under the FMI 3.0 state table, the macros that write the bodies
//! of the refused functions, and the refusal of an interface at
//! instantiation.
#![allow(non_snake_case)]

use std::panic::catch_unwind;
use std::ptr;

pub use fmu_core::boundary::not_supported;
use fmu_core::boundary::{self, Api};
use fmu_core::pointers::text;
pub use fmu_core::values::ScalarType;
use fmu_core::{CallResult, Component, Status};

use crate::logger::logger;
use crate::state_machine::Call;
use crate::types::*;

pub const FMI3: Api = Api {
    prefix: "fmi3",
    token: "instantiationToken",
};

/// The name of the enclosing function (`fmi3SetTime`), also from inside a
/// closure, for its messages.
macro_rules! here {
    () => {{
        fn f() {}
        // `<crate>::<module>::<function>[::{{closure}}...]::f`
        let path = std::any::type_name_of_val(&f);
        let mut names = path.rsplit("::").filter(|n| *n != "{{closure}}");
        names.nth(1).unwrap_or(path)
    }};
}

/// The body of a function of an interface or capability this FMU does not
/// offer: an error naming why, in the states of `call`; the other
/// arguments are not used.
macro_rules! refuse {
    ($instance:ident, $call:expr, $why:expr $(; $($unused:ident),*)?) => {{
        $(let _ = ($($unused),*);)?
        // SAFETY: `boundary` checks the instance against the live ones.
        unsafe { $crate::call::boundary($instance, here!(), $call, |_| $crate::call::not_supported($why)) }
    }};
}

/// The body of a get or set function of a type no variable has: every
/// value reference is refused, so the values are never read nor written
/// (taken as bytes, whatever their type).
macro_rules! no_variable {
    ($get_or_set:ident $instance:ident; $vrs:expr, ($values:ident, $n:ident)) => {{
        let ty = $crate::call::ScalarType::Other(&here!()["fmi3Get".len()..]);
        let values = ($values.cast::<u8>(), $n);
        // SAFETY: as for `access::get` and `set`; the values are never accessed.
        unsafe {
            $crate::access::$get_or_set($instance, here!(), ty, $vrs, values, |_| unreachable!())
        }
    }};
}

/// Run `f` on the instance `c` as `function` under the FMI 3.0 state table.
///
/// # Safety
/// `c` NULL or any pointer (checked against the live instances); no other
/// thread may use or free it during the call.
pub unsafe fn boundary(
    c: fmi3Instance,
    function: &str,
    call: Call,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> fmi3Status {
    // SAFETY: per this function's contract.
    unsafe { boundary::boundary(FMI3, c, function, call, f) }
}

pub const CO_SIMULATION_ONLY: &str =
    "this FMU is co-simulation only (hasEventMode=false, no Model Exchange or Scheduled Execution)";
pub const NO_CLOCKS: &str = "clocks: this FMU has none";

/// Log why an interface this FMU lacks cannot be instantiated; NULL.
pub fn no_instance(
    function: &str,
    instanceName: fmi3String,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        // SAFETY: the caller passes a NULL or NUL-terminated name.
        let name = unsafe { text(instanceName, "instanceName") };
        let logger = logger(&name, instanceEnvironment, logMessage, false);
        logger.log(Status::Error, &format!("{function}: {CO_SIMULATION_ONLY}"));
    });
    ptr::null_mut()
}
