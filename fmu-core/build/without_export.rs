//! The build script of a model crate (fmu-plant, fmu-controller): without
//! its `export` feature the crate's FMI functions serve no model of its own
//! (crane-closed-loop embeds it and exports the closed loop), yet Cargo
//! still links the crate's own shared library, which then lacks the model
//! hook of `fmu_core::export_model!`. That library is never used (it stays among
//! the dependencies' artifacts, never packaged). A Linux shared library may
//! leave it undefined; for Windows, whose linker resolves every symbol,
//! the hook's name is given to another function of the library.
fn main() {
    let windows = std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "windows");
    if windows && std::env::var_os("CARGO_FEATURE_EXPORT").is_none() {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--defsym,crane_fmu_model_type=fmi2GetVersion");
    }
}
