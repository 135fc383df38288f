//! What the model crates' tests share beyond the ABI crates' harnesses:
//! forging FMU-state bytes (`forge`), the seeded mutation test of restored
//! states under both APIs (`fuzz`), and a per-thread counting allocator
//! (`counting`). This crate's own tests put the two APIs side by side.

pub mod counting;
pub mod forge;
pub mod fuzz;
