//! Project chores. `headers`: the C headers of each model, checked in
//! under `include/` (FMI 2.0) and `include/fmi3/` (FMI 3.0): the 34 `fmi2*`
//! functions of the `fmi2` crate or the 75 `fmi3*` functions of the `fmi3`
//! crate by cbindgen, and the model's value references from its variable
//! table (printed by the model's packager, `--print-c-value-references`;
//! `fmi2::header`). This crate's tests check the cbindgen part, each model
//! crate's header test the value references.

use std::path::{Path, PathBuf};

use cbindgen::{Builder, Config, ItemType, Language, Style};

/// A model of the project: its name (the `modelIdentifier`, which names the
/// header and prefixes the value-reference constants), its crate and the
/// crate's packager binary.
pub struct ModelCrate {
    pub name: &'static str,
    /// The crate's directory, relative to the workspace root.
    pub dir: &'static str,
    pub packager: &'static str,
}

/// Every model that gets a header. A new model is one more line.
pub const MODELS: &[ModelCrate] = &[
    ModelCrate {
        name: "CranePlant",
        dir: "fmu-plant",
        packager: "package-crane-plant",
    },
    ModelCrate {
        name: "CraneController",
        dir: "fmu-controller",
        packager: "package-crane-controller",
    },
];

/// Items of the `fmi2` crate that must not appear in a header: the official
/// `fmi2Functions.h` defines the types, and the model hook is a Rust-ABI
/// symbol, not part of the C API.
const NOT_EXPORTED: &[&str] = &[
    "crane_fmu_model_type",
    "fmi2CallbackFunctions",
    "fmi2CallbackLogger",
    "fmi2CallbackAllocateMemory",
    "fmi2CallbackFreeMemory",
    "fmi2StepFinished",
];

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace root")
        .to_path_buf()
}

/// The FMI version of a header: which crate's functions it declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// The crate that writes the functions, and the official header declaring them.
    fn crate_and_header(self) -> (&'static str, &'static str) {
        match self {
            Version::Fmi2 => ("fmi2", "fmi2Functions.h"),
            Version::Fmi3 => ("fmi3", "fmi3Functions.h"),
        }
    }

    /// The official header the generated one includes.
    pub fn official_header(self) -> &'static str {
        self.crate_and_header().1
    }
}

/// Where the checked-in FMI 2.0 header of `model` lives.
pub fn header_path(model: &ModelCrate) -> PathBuf {
    header_path_of(model, Version::Fmi2)
}

/// Where the checked-in header of `model` for `version` lives.
pub fn header_path_of(model: &ModelCrate, version: Version) -> PathBuf {
    let dir = workspace_root().join("include");
    let dir = match version {
        Version::Fmi2 => dir,
        Version::Fmi3 => dir.join("fmi3"),
    };
    dir.join(format!("{}.h", model.name))
}

fn base_config() -> Config {
    let mut config = Config {
        language: Language::C,
        style: Style::Type,
        // FMI uses size_t for array lengths.
        usize_is_size_t: true,
        no_includes: true,
        documentation: true,
        ..Config::default()
    };
    config.export.exclude = NOT_EXPORTED.iter().map(|s| s.to_string()).collect();
    config
}

fn text(builder: Builder) -> Result<String, String> {
    let bindings = builder.generate().map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).map_err(|e| e.to_string())
}

/// The value-reference block of `model` for `version`, from its variable
/// table: what its packager prints with `--print-c-value-references`.
pub fn value_references(
    root: &Path,
    model: &ModelCrate,
    version: Version,
) -> Result<String, String> {
    let out = std::process::Command::new(std::env::var("CARGO").unwrap_or("cargo".into()))
        .current_dir(root)
        .args([
            "run",
            "--quiet",
            "-p",
            model.dir,
            "--bin",
            model.packager,
            "--",
        ])
        .arg("--print-c-value-references")
        .args(matches!(version, Version::Fmi3).then_some("fmi3"))
        .output()
        .map_err(|e| format!("cargo run {}: {e}", model.packager))?;
    if !out.status.success() {
        return Err(format!(
            "{} --print-c-value-references failed: {}",
            model.packager,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| e.to_string())
}

/// The FMI 2.0 header of `model`: the functions as cbindgen makes them
/// from the sources under `root`, and the value-reference block `vrs`.
pub fn generate(root: &Path, model: &ModelCrate, vrs: &str) -> Result<String, String> {
    generate_of(root, model, Version::Fmi2, vrs)
}

/// The header of `model` for `version`: the functions as cbindgen makes
/// them from the sources under `root`, and the value-reference block `vrs`.
pub fn generate_of(
    root: &Path,
    model: &ModelCrate,
    version: Version,
    vrs: &str,
) -> Result<String, String> {
    let (binding_crate, official) = version.crate_and_header();
    let mut config = base_config();
    // Functions only: the types are the official ones of the standard's header.
    config.export.item_types = vec![ItemType::Functions];
    config.includes = vec![official.into()];
    config.cpp_compat = true;
    let lib = model.dir.replace('-', "_");
    config.header = Some(match version {
        Version::Fmi2 => format!(
            "/* {name}: the FMI 2.0 co-simulation functions of lib{lib}.so (binaries/linux64/{name}.so\n \
             * in {name}.fmu) and the value references of its variables.\n \
             * Include after or instead of fmi2Functions.h (it includes it); the types are the\n \
             * standard's. Generated by `cargo run -p xtask -- headers`; do not edit. */",
            name = model.name,
        ),
        Version::Fmi3 => format!(
            "/* {name}: the FMI 3.0 functions of lib{lib}.so (binaries/x86_64-linux/{name}.so in\n \
             * fmi3/{name}.fmu; the same library as the FMI 2.0 FMU's) and the value references of\n \
             * its variables. Co-simulation only: the other interfaces' functions return fmi3Error.\n \
             * Include after or instead of fmi3Functions.h (it includes it); the types are the\n \
             * standard's. Generated by `cargo run -p xtask -- headers`; do not edit. */",
            name = model.name,
        ),
    });
    config.include_guard = Some(match version {
        Version::Fmi2 => format!("{}_H", model.name.to_uppercase()),
        Version::Fmi3 => format!("{}_FMI3_H", model.name.to_uppercase()),
    });
    config.after_includes = Some(format!("\n{}", vrs.trim_end()));
    // cbindgen exports only the functions of the binding crate, so the
    // binding crate is `fmi2` or `fmi3` (where the functions are written
    // once), loaded from the model crate's workspace.
    text(
        Builder::new()
            .with_config(config)
            .with_crate_and_name(root.join(model.dir), binding_crate)
            .with_lockfile(root.join("Cargo.lock")),
    )
}

/// The value-reference block of a header text (from `fmi2::header::begin`
/// to its `end`), as the header holds it.
pub fn value_reference_block(header: &str) -> Option<&str> {
    let start = header.find("/* Value references of ")?;
    let end_line = "/* End of the value references of ";
    let stop = start + header[start..].find(end_line)?;
    let stop = stop + header[stop..].find("*/")? + 2;
    Some(&header[start..stop])
}

/// Write every model's headers; returns the paths that changed.
pub fn write_headers() -> Result<Vec<PathBuf>, String> {
    let root = workspace_root();
    let mut changed = Vec::new();
    for model in MODELS {
        for version in Version::ALL {
            let vrs = value_references(&root, model, version)?;
            let path = header_path_of(model, version);
            let new = generate_of(&root, model, version, &vrs)?;
            if std::fs::read_to_string(&path).ok().as_deref() != Some(new.as_str()) {
                std::fs::create_dir_all(path.parent().expect("include/"))
                    .map_err(|e| e.to_string())?;
                std::fs::write(&path, new).map_err(|e| format!("{}: {e}", path.display()))?;
                changed.push(path);
            }
        }
    }
    Ok(changed)
}
