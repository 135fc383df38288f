//! The `.fmu` packager: a zip with `modelDescription.xml`, one binary per
//! platform under `binaries/<platform>/<modelIdentifier>.<ext>` and
//! `documentation/index.html`, for FMI 2.0 (`linux64`, `win64`) or FMI 3.0
//! (the platform tuples `x86_64-linux`, `x86_64-windows`). The same shared
//! library goes into both: it exports the fmi2* and the fmi3* functions.
//! Entries have fixed times and permissions, so the same input gives the same bytes.

use std::io::{Cursor, Write};
use std::str::FromStr;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::description::ModelDescription;
use crate::html;

/// The platforms a binary can be packaged for (FMI 2.0 §2.1.9, FMI 3.0 §2.5.1.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    /// x86-64 Linux: `binaries/linux64/<id>.so`, FMI 3.0 `x86_64-linux`.
    Linux64,
    /// x86-64 Windows: `binaries/win64/<id>.dll`, FMI 3.0 `x86_64-windows`.
    Win64,
    /// 64-bit Arm Linux: FMI 3.0 `binaries/aarch64-linux/<id>.so`; FMI 2.0
    /// names no folder for it, so FMI 2.0 FMUs leave it out.
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux];

    /// The folder name under `binaries/` in an FMI 2.0 FMU (and the name on
    /// the packager's command line).
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The folder name under `binaries/` in an FMI 3.0 FMU (its platform tuple, FMI 3.0 §2.5.1.1).
    pub fn tuple(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// Whether an FMU of `version` has a folder for this platform.
    pub fn in_version(self, version: FmiVersion) -> bool {
        !(version == FmiVersion::Fmi2 && self == Platform::Aarch64Linux)
    }

    /// The folder name under `binaries/` for `version`.
    pub fn folder_of(self, version: FmiVersion) -> &'static str {
        match version {
            FmiVersion::Fmi2 => self.folder(),
            FmiVersion::Fmi3 => self.tuple(),
        }
    }

    /// The shared library's file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
        }
    }

    /// The path of `model_identifier`'s binary inside the FMI 2.0 `.fmu`.
    pub fn binary_path(self, model_identifier: &str) -> String {
        self.binary_path_of(FmiVersion::Fmi2, model_identifier)
    }

    /// The path of `model_identifier`'s binary inside the `.fmu` of `version`.
    pub fn binary_path_of(self, version: FmiVersion, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder_of(version),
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
            .ok_or_else(|| format!("unknown platform {s:?} (known: linux64, win64, aarch64-linux)"))
    }
}

/// The FMI version of an `.fmu`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    pub fn label(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "FMI 2.0",
            FmiVersion::Fmi3 => "FMI 3.0",
        }
    }
}

/// The bytes of the FMI 2.0 `.fmu` for `md` with one shared library per platform.
pub fn fmu_bytes(
    md: &ModelDescription,
    binaries: &[(Platform, &[u8])],
) -> zip::result::ZipResult<Vec<u8>> {
    fmu_bytes_of(FmiVersion::Fmi2, md, binaries)
}

/// The bytes of the `.fmu` of `version` for `md` with one shared library
/// per platform (those the version has no folder for are left out).
pub fn fmu_bytes_of(
    version: FmiVersion,
    md: &ModelDescription,
    binaries: &[(Platform, &[u8])],
) -> zip::result::ZipResult<Vec<u8>> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let binaries: Vec<(Platform, &[u8])> = (binaries.iter().copied())
        .filter(|(p, _)| p.in_version(version))
        .collect();
    let mut platforms: Vec<Platform> = binaries.iter().map(|b| b.0).collect();
    platforms.sort();
    let folders: Vec<&str> = platforms.iter().map(|p| p.folder_of(version)).collect();
    let xml = match version {
        FmiVersion::Fmi2 => md.to_xml(),
        FmiVersion::Fmi3 => md.to_xml3(),
    };
    let doc = html::documentation_for(md, version.label(), &folders);
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    let mut sorted = binaries.to_vec();
    sorted.sort_by_key(|b| b.0);
    for (platform, bytes) in sorted {
        zip.start_file(
            platform.binary_path_of(version, md.model_identifier),
            options.unix_permissions(0o755),
        )?;
        zip.write_all(bytes)?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(doc.as_bytes())?;
    Ok(zip.finish()?.into_inner())
}
