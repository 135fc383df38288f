//! The check that ties a model's generated C header to its model
//! description: the header names every variable as
//! `<modelIdentifier>_vr_<name>` with its value reference, and names nothing
//! else with that prefix. (`xtask`'s tests check that the header is what
//! cbindgen makes from the sources.) Each model crate calls it from its own
//! test, so no crate has to link two models, whose libraries both define the
//! `fmi2*` hook symbol.

use std::collections::BTreeMap;

use modeldesc::ModelDescription;

/// `Ok` if `header` (the text of `include/<modelIdentifier>.h`) defines
/// exactly one `<modelIdentifier>_vr_<name>` constant per variable of `md`,
/// with its value reference; otherwise what disagrees.
pub fn check(md: &ModelDescription, header: &str) -> Result<(), String> {
    let prefix = format!("{}_vr_", md.model_identifier);
    let mut found = BTreeMap::<String, u32>::new();
    for l in header.lines() {
        let Some(rest) = l.trim().strip_prefix("#define ") else {
            continue;
        };
        let Some(rest) = rest.strip_prefix(&prefix) else {
            continue;
        };
        let (name, value) = rest
            .split_once(char::is_whitespace)
            .ok_or_else(|| format!("{prefix}{rest}: not #define NAME VALUE"))?;
        let value: u32 = value
            .trim()
            .parse()
            .map_err(|_| format!("{prefix}{name} is not a plain integer: {value}"))?;
        if found.insert(name.to_string(), value).is_some() {
            return Err(format!("{prefix}{name} is defined twice"));
        }
    }
    let mut want = BTreeMap::<String, u32>::new();
    for v in &md.variables {
        if want.insert(v.name.to_string(), v.value_reference).is_some() {
            return Err(format!("variable {} is described twice", v.name));
        }
    }
    let mut problems = Vec::new();
    for (name, vr) in &want {
        match found.get(name) {
            None => problems.push(format!("{prefix}{name} missing (value reference {vr})")),
            Some(h) if h != vr => {
                problems.push(format!("{prefix}{name} is {h}, the description says {vr}"))
            }
            _ => {}
        }
    }
    for name in found.keys().filter(|n| !want.contains_key(*n)) {
        problems.push(format!("{prefix}{name} names no variable"));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}
