//! `cargo run -p xtask -- headers`: regenerate `include/<Model>.h`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["headers"] => match xtask::write_headers() {
            Ok(changed) => {
                for (model, version) in
                    (xtask::MODELS.iter()).flat_map(|m| xtask::Version::ALL.map(|v| (m, v)))
                {
                    let path = xtask::header_path_of(model, version);
                    let what = if changed.contains(&path) {
                        "written"
                    } else {
                        "up to date"
                    };
                    println!("{}: {what}", path.display());
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask headers: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: cargo run -p xtask -- headers");
            ExitCode::from(2)
        }
    }
}
