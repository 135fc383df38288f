//! The `.fmu` packager: a zip with `modelDescription.xml`, the binary under
//! `binaries/linux64/<modelIdentifier>.so` and `documentation/index.html`.
//! Entries have fixed times and permissions, so the same input gives the same bytes.

use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::description::ModelDescription;
use crate::html;

/// The bytes of the `.fmu` for `md` with the shared library `binary`.
pub fn fmu_bytes(md: &ModelDescription, binary: &[u8]) -> zip::result::ZipResult<Vec<u8>> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let (xml, doc) = (md.to_xml(), html::documentation(md));
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (
            format!("binaries/linux64/{}.so", md.model_identifier),
            binary,
        ),
        ("documentation/index.html".into(), doc.as_bytes()),
    ];
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, bytes) in entries {
        let options = if name.ends_with(".so") {
            options.unix_permissions(0o755)
        } else {
            options
        };
        zip.start_file(name, options)?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}
