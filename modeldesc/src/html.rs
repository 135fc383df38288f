//! `documentation/index.html`: what the model is, its variables with units
//! (from the variable table) and the equations (the model's own fragment).

use crate::description::ModelDescription;
use crate::package::Platform;
use crate::variable::{Causality, Kind};
use crate::xml::xs_double;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The whole documentation page, for an FMI 2.0 `.fmu` with binaries for `platforms`.
pub fn documentation(md: &ModelDescription, platforms: &[Platform]) -> String {
    let folders: Vec<&str> = platforms.iter().map(|p| p.folder()).collect();
    documentation_for(md, "FMI 2.0", &folders)
}

/// The whole documentation page, for an `.fmu` with binaries in the
/// folders `platforms` (FMI 2.0 names or FMI 3.0 platform tuples).
pub fn documentation_for(md: &ModelDescription, version: &str, platforms: &[&str]) -> String {
    let mut rows = String::new();
    for v in &md.variables {
        let kind = match v.kind {
            Kind::Real { .. } => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::Enumeration { type_name, .. } => type_name,
        };
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculated parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        };
        let start = v.start.map(xs_double).unwrap_or_default();
        let range = if v.min.is_some() || v.max.is_some() {
            v.range_text()
        } else {
            String::new()
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality} ({:?})</td><td>{kind}</td>\
             <td>{}</td><td>{start}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.value_reference,
            v.variability,
            v.unit().unwrap_or("1"),
            escape(&range),
            escape(&v.description),
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{id}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:auto}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left}}\
         pre{{background:#f4f4f4;padding:6px}}</style></head>\n<body>\n\
         <h1>{id}</h1>\n<p>{desc}</p>\n{doc}\n<h2>Variables</h2>\n\
         <table>\n<tr><th>name</th><th>value reference</th><th>causality</th><th>type</th>\
         <th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n\
         <p>GUID <code>{guid}</code>. {version} co-simulation, binaries for {platforms}.</p>\n</body>\n</html>\n",
        id = md.model_identifier,
        desc = escape(md.description),
        doc = md.documentation,
        platforms = platforms.join(", "),
        guid = md.guid(),
    )
}
