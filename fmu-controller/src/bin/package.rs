//! Writes CraneController.fmu: `package-crane-controller --lib linux64=libfmu_controller.so [--lib win64=fmu_controller.dll] --out target/fmu`.

fn main() {
    fmu_tools::package::package_main::<fmu_controller::CraneController>();
}
