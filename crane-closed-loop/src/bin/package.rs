//! Writes CraneClosedLoop.fmu: `package-crane-closed-loop --lib linux64=libcrane_closed_loop.so [--lib ...] --out target/fmu [--fmi3-out target/fmu/fmi3]`.

fn main() {
    fmu_tools::package::package_main::<crane_closed_loop::CraneClosedLoop>();
}
