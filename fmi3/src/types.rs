//! The C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`, by their
//! official names. The generated header does not redefine them: it includes
//! `fmi3Functions.h` and declares our functions with these names, so a C
//! compiler checks our signatures against the standard's.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`. Arrays of it from the importer are read as bytes (`u8`): a
/// byte other than 0 or 1 in a Rust `bool` would be undefined behaviour.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;
/// `fmi3Status` is a C enum; as a return value it is passed as an int.
pub type fmi3Status = c_int;
/// Received as an int: a C enum from the caller may hold any value.
pub type fmi3DependencyKind = c_int;
pub type fmi3IntervalQualifier = c_int;

/// The logger an importer passes, as `fmi3LogMessageCallback` but not nullable.
pub type LogMessage =
    unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

// The callbacks are nullable function pointers: `Option` of a function.
pub type fmi3LogMessageCallback = Option<LogMessage>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
