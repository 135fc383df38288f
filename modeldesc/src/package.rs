//! The `.fmu` packager: a zip with `modelDescription.xml`, one binary per
//! platform under `binaries/<platform>/<modelIdentifier>.<ext>` and
//! `documentation/index.html`.
//! Entries have fixed times and permissions, so the same input gives the same bytes.

use std::io::{Cursor, Write};
use std::str::FromStr;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::description::ModelDescription;
use crate::html;

/// The FMI 2.0 platforms a binary can be packaged for (FMI 2.0 §2.1.9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    /// x86-64 Linux: `binaries/linux64/<id>.so`.
    Linux64,
    /// x86-64 Windows: `binaries/win64/<id>.dll`.
    Win64,
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// The shared library's file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
        }
    }

    /// The path of `model_identifier`'s binary inside the `.fmu`.
    pub fn binary_path(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder(),
            self.extension()
        )
    }
}

impl FromStr for Platform {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Platform::ALL
            .into_iter()
            .find(|p| p.folder() == s)
            .ok_or_else(|| format!("unknown platform {s:?} (known: linux64, win64)"))
    }
}

/// The bytes of the `.fmu` for `md` with one shared library per platform.
pub fn fmu_bytes(
    md: &ModelDescription,
    binaries: &[(Platform, &[u8])],
) -> zip::result::ZipResult<Vec<u8>> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let mut platforms: Vec<Platform> = binaries.iter().map(|b| b.0).collect();
    platforms.sort();
    let (xml, doc) = (md.to_xml(), html::documentation(md, &platforms));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    let mut sorted = binaries.to_vec();
    sorted.sort_by_key(|b| b.0);
    for (platform, bytes) in sorted {
        zip.start_file(
            platform.binary_path(md.model_identifier),
            options.unix_permissions(0o755),
        )?;
        zip.write_all(bytes)?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(doc.as_bytes())?;
    Ok(zip.finish()?.into_inner())
}
