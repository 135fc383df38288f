//! The command line of a model's packager binary: writes `<id>.fmu` from the
//! model's description and its built shared libraries, one per platform.

use std::path::PathBuf;

use modeldesc::package::{FmiVersion, Platform, fmu_bytes_of};

use fmu_core::Model;

const USAGE: &str = "--lib PLATFORM=LIBRARY [--lib PLATFORM=LIBRARY ...] --out DIRECTORY \
                     [--fmi3-out DIRECTORY] (PLATFORM: linux64, win64 or aarch64-linux; \
                     FMI 2.0 FMUs leave aarch64-linux out)";

/// What to package: the libraries, the FMI 2.0 output folder and, if asked,
/// the FMI 3.0 one (the same libraries export both APIs).
struct Args {
    libs: Vec<(Platform, PathBuf)>,
    out: PathBuf,
    fmi3_out: Option<PathBuf>,
}

/// The `--lib`, `--out` and `--fmi3-out` arguments.
fn parse(args: &[String]) -> Result<Args, String> {
    let (mut libs, mut out, mut fmi3_out) = (Vec::new(), None, None);
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--lib" => {
                let (platform, path) = value
                    .split_once('=')
                    .ok_or_else(|| format!("--lib {value}: expected PLATFORM=LIBRARY"))?;
                let platform: Platform = platform.parse()?;
                if libs.iter().any(|(p, _)| *p == platform) {
                    return Err(format!("two libraries for {}", platform.folder()));
                }
                libs.push((platform, PathBuf::from(path)));
            }
            "--out" => out = Some(PathBuf::from(value)),
            "--fmi3-out" => fmi3_out = Some(PathBuf::from(value)),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    match (libs.is_empty(), out) {
        (false, Some(out)) => Ok(Args {
            libs,
            out,
            fmi3_out,
        }),
        _ => Err("needs at least one --lib and an --out".into()),
    }
}

/// `PROGRAM --lib linux64=libfmu_x.so [--lib win64=fmu_x.dll] --out dir
/// [--fmi3-out dir3]`: writes `dir/<modelIdentifier>.fmu` (FMI 2.0) and, if
/// asked, `dir3/<modelIdentifier>.fmu` (FMI 3.0) with the same libraries.
/// `PROGRAM --print-fmi3-description` prints the FMI 3.0 model description
/// of the same model, `--print-c-value-references [fmi3]` the
/// value-reference block of its FMI 2.0 (or FMI 3.0) C header.
pub fn package_main<M: Model>() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("--print-fmi3-description") => return print!("{}", M::description().to_xml3()),
        Some("--print-c-value-references") => {
            let version = match args.get(2).map(String::as_str) {
                Some("fmi3") => FmiVersion::Fmi3,
                _ => FmiVersion::Fmi2,
            };
            return println!(
                "{}",
                crate::header::value_references(&M::description(), version)
            );
        }
        _ => {}
    }
    let args = parse(&args[1..]).unwrap_or_else(|e| {
        eprintln!("{e}\nusage: {} {USAGE}", args[0]);
        std::process::exit(2)
    });
    let md = M::description();
    let problems = md.problems();
    if !problems.is_empty() {
        eprintln!(
            "the model description of {} is not sound:\n  {}",
            md.model_identifier,
            problems.join("\n  ")
        );
        std::process::exit(1);
    }
    let mut binaries = Vec::new();
    for (platform, lib) in &args.libs {
        let bytes = std::fs::read(lib).unwrap_or_else(|e| {
            eprintln!(
                "packaging {} failed: {}: {e}",
                md.model_identifier,
                lib.display()
            );
            std::process::exit(1)
        });
        binaries.push((*platform, bytes));
    }
    let binaries: Vec<(Platform, &[u8])> =
        binaries.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    let mut outputs = vec![(FmiVersion::Fmi2, &args.out)];
    outputs.extend(args.fmi3_out.iter().map(|dir| (FmiVersion::Fmi3, dir)));
    for (version, out) in outputs {
        let write = || -> Result<PathBuf, Box<dyn std::error::Error>> {
            std::fs::create_dir_all(out)?;
            let path = out.join(format!("{}.fmu", md.model_identifier));
            std::fs::write(&path, fmu_bytes_of(version, &md, &binaries)?)?;
            Ok(path)
        };
        match write() {
            Ok(path) => {
                let platforms: Vec<&str> = (args.libs.iter())
                    .filter(|(p, _)| p.in_version(version))
                    .map(|(p, _)| p.folder_of(version))
                    .collect();
                println!(
                    "wrote {} ({}, {}; GUID {})",
                    path.display(),
                    version.label(),
                    platforms.join(", "),
                    md.guid()
                )
            }
            Err(e) => {
                eprintln!("packaging {} failed: {e}", md.model_identifier);
                std::process::exit(1);
            }
        }
    }
}
