//! The command line of a model's packager binary: writes `<id>.fmu` from the
//! model's description and its built shared libraries, one per platform.

use std::path::PathBuf;

use modeldesc::package::Platform;

use crate::model::Model;

const USAGE: &str = "--lib PLATFORM=LIBRARY [--lib PLATFORM=LIBRARY ...] --out DIRECTORY \
                     (PLATFORM: linux64 or win64)";

/// The `--lib` and `--out` arguments.
fn parse(args: &[String]) -> Result<(Vec<(Platform, PathBuf)>, PathBuf), String> {
    let (mut libs, mut out) = (Vec::new(), None);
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
            other => return Err(format!("unknown argument {other}")),
        }
    }
    match (libs.is_empty(), out) {
        (false, Some(out)) => Ok((libs, out)),
        _ => Err("needs at least one --lib and an --out".into()),
    }
}

/// `PROGRAM --lib linux64=libfmu_x.so [--lib win64=fmu_x.dll] --out dir`:
/// writes `dir/<modelIdentifier>.fmu`. `PROGRAM --print-fmi3-description`
/// prints the FMI 3.0 model description of the same model,
/// `--print-c-value-references` the value-reference block of its C header.
pub fn package_main<M: Model>() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("--print-fmi3-description") => return print!("{}", M::description().to_xml3()),
        Some("--print-c-value-references") => {
            return println!("{}", crate::header::value_references(&M::description()));
        }
        _ => {}
    }
    let (libs, out) = parse(&args[1..]).unwrap_or_else(|e| {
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
    let run = || -> Result<PathBuf, Box<dyn std::error::Error>> {
        let mut binaries = Vec::new();
        for (platform, lib) in &libs {
            let bytes = std::fs::read(lib).map_err(|e| format!("{}: {e}", lib.display()))?;
            binaries.push((*platform, bytes));
        }
        let binaries: Vec<(Platform, &[u8])> =
            binaries.iter().map(|(p, b)| (*p, b.as_slice())).collect();
        std::fs::create_dir_all(&out)?;
        let path = out.join(format!("{}.fmu", md.model_identifier));
        std::fs::write(&path, modeldesc::package::fmu_bytes(&md, &binaries)?)?;
        Ok(path)
    };
    match run() {
        Ok(path) => {
            let platforms: Vec<&str> = libs.iter().map(|(p, _)| p.folder()).collect();
            println!(
                "wrote {} ({}; GUID {})",
                path.display(),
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
