//! Writes CranePlant.fmu: `package-crane-plant --lib linux64=libfmu_plant.so [--lib win64=fmu_plant.dll] --out target/fmu`.

fn main() {
    fmu_tools::package::package_main::<fmu_plant::CranePlant>();
}
