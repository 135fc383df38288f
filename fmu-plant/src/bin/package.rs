//! Writes CranePlant.fmu: `package-crane-plant --lib target/release/libfmu_plant.so --out target/fmu`.

fn main() {
    fmi2::package::package_main::<fmu_plant::CranePlant>();
}
