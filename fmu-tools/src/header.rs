//! The value-reference part of a model's C header, made from its variable
//! table: one `#define <modelIdentifier>_vr_<name> <vr>` per variable, under
//! the variable's description, the same text the model description and the
//! HTML documentation carry. `xtask headers` puts it into
//! `include/<modelIdentifier>.h` and `include/fmi3/<modelIdentifier>.h` (the
//! packager prints them with `--print-c-value-references [fmi3]`) and each model crate's header test checks
//! the checked-in header against it, so no crate has to link two models,
//! whose libraries both define the model hook symbol. (`xtask`'s tests
//! check the rest of the header against cbindgen.)

use std::collections::BTreeSet;

use modeldesc::ModelDescription;
use modeldesc::package::FmiVersion;

/// The first line of the block.
pub fn begin(model_identifier: &str) -> String {
    format!(
        "/* Value references of {model_identifier}, one per variable, named as the variable is. */"
    )
}

/// The last line of the block.
pub fn end(model_identifier: &str) -> String {
    format!("/* End of the value references of {model_identifier}. */")
}

/// The block of `#define`s of `md` for `version`, from `begin` to `end`,
/// each under its variable's description as a doc comment. FMI 3.0 names a
/// family once, as its array variable (`nValues` its element count).
pub fn value_references(md: &ModelDescription, version: FmiVersion) -> String {
    let id = md.model_identifier;
    let mut out = begin(id) + "\n";
    for v in &md.variables {
        let (name, text) = match (&v.array, version) {
            (Some(a), FmiVersion::Fmi3) if a.index > 0 => continue,
            (Some(a), FmiVersion::Fmi3) => {
                let dims: Vec<String> = a.dims.iter().map(usize::to_string).collect();
                let text = format!("{} [array {}]", a.description, dims.join(" x "));
                (a.name.to_string(), text)
            }
            _ => (v.name.to_string(), v.description.to_string()),
        };
        // A description cannot end the comment early.
        let text = text.replace("*/", "* /");
        out += &format!(
            "/**\n * {text}\n */\n#define {id}_vr_{name} {}\n\n",
            v.value_reference
        );
    }
    out + &end(id)
}

/// The value-reference block of a header text, `begin` to `end` inclusive.
pub fn block<'a>(model_identifier: &str, header: &'a str) -> Option<&'a str> {
    let (b, e) = (begin(model_identifier), end(model_identifier));
    let start = header.find(&b)?;
    let stop = start + header[start..].find(&e)? + e.len();
    Some(&header[start..stop])
}

/// `Ok` if `header` (the text of `include/<modelIdentifier>.h` or
/// `include/fmi3/<modelIdentifier>.h`) holds exactly the block
/// `value_references(md, version)` and names no other
/// `<modelIdentifier>_vr_` constant; otherwise what disagrees.
pub fn check(md: &ModelDescription, version: FmiVersion, header: &str) -> Result<(), String> {
    let id = md.model_identifier;
    let want = value_references(md, version);
    let got =
        block(id, header).ok_or_else(|| format!("no value-reference block: {}", begin(id)))?;
    if got != want {
        let (line, (a, b)) = (got.lines().zip(want.lines()).enumerate())
            .find(|(_, (a, b))| a != b)
            .unwrap_or((
                got.lines().count().min(want.lines().count()),
                ("<end>", "<end>"),
            ));
        return Err(format!(
            "the value-reference block differs from the variable table at its line {}: \
             header {a:?}, table {b:?}",
            line + 1
        ));
    }
    let prefix = format!("#define {id}_vr_");
    let defined = |text: &str| -> BTreeSet<String> {
        (text.lines())
            .filter_map(|l| l.trim().strip_prefix(&prefix))
            .map(|l| l.split_whitespace().next().unwrap_or("").to_string())
            .collect()
    };
    let outside = header.replacen(got, "", 1);
    match defined(&outside).into_iter().next() {
        Some(extra) => Err(format!("{id}_vr_{extra} is defined outside the block")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use modeldesc::{DefaultExperiment, Variable as V};

    fn md() -> ModelDescription {
        ModelDescription {
            model_identifier: "M",
            description: "",
            version: "1",
            variables: vec![
                V::input(0.0, "m", "a position */ closed").at(3, "x"),
                V::output("1", "a gain").at(7, "k"),
            ],
            log_categories: &[],
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                tolerance: 1e-6,
                step_size: 1e-3,
            },
            documentation: "",
        }
    }

    #[test]
    fn the_block_is_checked_line_by_line_and_nothing_else_may_define() {
        let md = md();
        let block = value_references(&md, FmiVersion::Fmi2);
        assert!(block.contains("/**\n * a position * / closed\n */\n#define M_vr_x 3\n"));
        let header = format!("#include \"fmi2Functions.h\"\n{block}\nvoid f(void);\n");
        assert_eq!(check(&md, FmiVersion::Fmi2, &header), Ok(()));
        let stale = header.replace("a gain", "a stale gain");
        assert!(
            check(&md, FmiVersion::Fmi2, &stale)
                .unwrap_err()
                .contains("line")
        );
        let extra = format!("{header}#define M_vr_y 9\n");
        assert!(
            check(&md, FmiVersion::Fmi2, &extra)
                .unwrap_err()
                .contains("M_vr_y")
        );
        assert!(check(&md, FmiVersion::Fmi2, "").is_err());
    }
}
