//! Writes CraneController.fmu: `package-crane-controller --lib target/release/libfmu_controller.so --out target/fmu`.

fn main() {
    fmi2::package::package_main::<fmu_controller::CraneController>();
}
