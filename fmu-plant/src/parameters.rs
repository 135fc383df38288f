//! The plant's parameters: the physical ones (docs/model.md §2, `crane_model`)
//! and the initial piston position, read from the values and checked
//! together.

use std::ops::Deref;

use crane_model::{Physical, PhysicalVrs};
use fmu_core::Values;
use modeldesc::Num;

use crate::vr;

/// The value references of the plant's physical parameters.
pub const PHYSICAL_VRS: PhysicalVrs = crane_model::physical_vrs!();

#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    pub physical: Physical,
    pub xp0: f64,
}

/// `p.a1`, `p.capacitances()`, … of the physical parameters.
impl Deref for Parameters {
    type Target = Physical;

    fn deref(&self) -> &Physical {
        &self.physical
    }
}

impl Parameters {
    /// The parameters in `v` (each already within its own range); the error
    /// names what is wrong across them.
    pub fn from_values(v: &Values) -> Result<Self, String> {
        let p = Parameters {
            physical: Physical::from_values(|r| v.real(r), &PHYSICAL_VRS),
            xp0: v.real(vr::xp0),
        };
        if p.xp0 > p.l {
            return Err(format!(
                "xp0 = {} is out of range: must be in [0, l] = [0, {}]",
                Num(p.xp0),
                Num(p.l)
            ));
        }
        // The annulus is the piston area less the rod's.
        if p.a2 > p.a1 {
            return Err(format!(
                "A2 = {} is out of range: the annulus area must be <= the piston area A1 = {}",
                Num(p.a2),
                Num(p.a1)
            ));
        }
        Ok(p)
    }
}
