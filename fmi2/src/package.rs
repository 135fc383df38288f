//! The command line of a model's packager binary: writes `<id>.fmu` from the
//! model's description and its built shared library.

use std::path::PathBuf;

use crate::model::Model;

/// `PROGRAM --lib path/to/libfmu_x.so --out dir`: writes `dir/<modelIdentifier>.fmu`.
pub fn package_main<M: Model>() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |flag: &str| {
        let i = args.iter().position(|a| a == flag);
        i.and_then(|i| args.get(i + 1))
            .map(PathBuf::from)
            .unwrap_or_else(|| {
                eprintln!("usage: {} --lib LIBRARY.so --out DIRECTORY", args[0]);
                std::process::exit(2)
            })
    };
    let (lib, out) = (arg("--lib"), arg("--out"));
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
        let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        std::fs::create_dir_all(&out)?;
        let path = out.join(format!("{}.fmu", md.model_identifier));
        std::fs::write(&path, modeldesc::package::fmu_bytes(&md, &binary)?)?;
        Ok(path)
    };
    match run() {
        Ok(path) => println!("wrote {} (GUID {})", path.display(), md.guid()),
        Err(e) => {
            eprintln!("packaging {} failed: {e}", md.model_identifier);
            std::process::exit(1);
        }
    }
}
