//! The tools a model crate builds with, outside its FMI library: its
//! packager binary (`package`: `--out`, `--fmi3-out`, the printed FMI 3.0
//! description and header block) and the value-reference block of its C
//! headers (`header`, also checked by the model's header test).

pub mod header;
pub mod package;
