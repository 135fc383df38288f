//! The closed loop through rust-fmi's importer (the `fmi` crate), for
//! tests/test_rust_fmi.py to compare with fmpy bit for bit:
//!
//!     rust_fmi PLANT.fmu CONTROLLER.fmu CLOSED_LOOP.fmu SECONDS [NAME=VALUE ...]
//!
//! runs the report's experiment (reference steps of crane.cosim.master) twice:
//! the two FMI 2.0 FMUs in Jacobi order at 1 ms, and the closed-loop FMU
//! at 10 ms; NAME=VALUE are start values as `plant.M2=1.2e5` (Reals; an
//! integer value is set as an Integer). Prints, per 10 ms point, xp and u
//! of each run as the 16 hex digits of their bits.
//!
//!     rust_fmi --fmi3 FMU.fmu
//!
//! only loads an FMI 3.0 FMU (exits 1 with the importer's error if it cannot).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::import;
use fmi::traits::FmiImport;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The report's reference: 0.5, 0.3, ... every 10 s (crane.cosim.master.reference_steps).
fn xr(t: f64) -> f64 {
    const LEVELS: [f64; 6] = [0.5, 0.3, 0.5, 0.3, 0.5, 0.3];
    LEVELS[(((t + 1e-9) / 10.0).floor() as usize).min(LEVELS.len() - 1)]
}

struct Fmu {
    import: Fmi2Import,
}

impl Fmu {
    fn load(path: &str) -> Result<Self> {
        Ok(Fmu {
            import: import::from_path(path)?,
        })
    }

    fn vr(&self, name: &str) -> Result<u32> {
        Ok(self
            .import
            .model_description()
            .model_variable_by_name(name)?
            .value_reference)
    }

    /// An instance in initialization mode with `starts` set.
    fn start(&self, name: &str, starts: &[(String, f64)]) -> Result<InstanceCS> {
        let mut i = self.import.instantiate_cs(name, false, true)?;
        i.setup_experiment(None, 0.0, None)?;
        i.enter_initialization_mode()?;
        for (k, v) in starts {
            let vr = self.vr(k)?;
            if v.fract() == 0.0 && self.integer(k)? {
                i.set_integer(&[vr], &[*v as i32])?;
            } else {
                i.set_real(&[vr], &[*v])?;
            }
        }
        i.exit_initialization_mode()?;
        Ok(i)
    }

    fn integer(&self, name: &str) -> Result<bool> {
        use fmi::fmi2::schema::ScalarVariableElement as E;
        let v = self
            .import
            .model_description()
            .model_variable_by_name(name)?;
        Ok(matches!(v.elem, E::Integer(_) | E::Enumeration))
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--fmi3") {
        let loaded: std::result::Result<fmi::fmi3::import::Fmi3Import, _> =
            import::from_path(&args[1]);
        return match loaded {
            Ok(_) => Ok(()),
            Err(e) => {
                eprintln!("rust-fmi cannot load {}: {e}", args[1]);
                std::process::exit(1)
            }
        };
    }
    let [plant, controller, closed, seconds, starts @ ..] = &args[..] else {
        return Err(
            "usage: rust_fmi PLANT.fmu CONTROLLER.fmu CLOSED_LOOP.fmu SECONDS [NAME=VALUE ...]"
                .into(),
        );
    };
    let starts: Vec<(String, f64)> = starts
        .iter()
        .map(|s| {
            let (k, v) = s.split_once('=').expect("NAME=VALUE");
            (k.to_string(), v.parse().expect("a number"))
        })
        .collect();
    let of = |side: &str| -> Vec<(String, f64)> {
        (starts.iter())
            .filter_map(|(k, v)| Some((k.strip_prefix(&format!("{side}."))?.to_string(), *v)))
            .collect()
    };
    let n = (seconds.parse::<f64>()? / 1e-3).round() as usize;
    let (p, c, l) = (
        Fmu::load(plant)?,
        Fmu::load(controller)?,
        Fmu::load(closed)?,
    );

    // The two FMUs, Jacobi at 1 ms: read all, set all, step all.
    let (mut pi, mut ci) = (
        p.start("plant", &of("plant"))?,
        c.start("controller", &of("controller"))?,
    );
    let p_out = [p.vr("xp")?, p.vr("pLe")?, p.vr("aL")?];
    let c_in = [c.vr("xr")?, c.vr("xp")?, c.vr("pLe")?, c.vr("aL")?];
    let (c_u, p_u) = (c.vr("u")?, p.vr("u")?);
    let mut two = Vec::new();
    for k in 0..=n {
        let t = k as f64 * 1e-3;
        let (mut y, mut u) = ([0.0; 3], [0.0]);
        pi.get_real(&p_out, &mut y)?;
        ci.get_real(&[c_u], &mut u)?;
        if k % 10 == 0 {
            two.push((y[0], u[0]));
        }
        if k == n {
            break;
        }
        ci.set_real(&c_in, &[xr(t), y[0], y[1], y[2]])?;
        pi.set_real(&[p_u], &u)?;
        pi.do_step(t, 1e-3, true)?;
        ci.do_step(t, 1e-3, true)?;
    }

    // The closed-loop FMU at 10 ms, its start values as given.
    let mut li = l.start("closed_loop", &starts)?;
    let (l_xp, l_u, l_xr) = (l.vr("xp")?, l.vr("u")?, l.vr("xr")?);
    for (j, (xp2, u2)) in two.iter().enumerate() {
        let t = j as f64 * 0.01;
        let mut y = [0.0; 2];
        li.get_real(&[l_xp, l_u], &mut y)?;
        let hex = |x: f64| format!("{:016x}", x.to_bits());
        println!("{} {} {} {}", hex(*xp2), hex(*u2), hex(y[0]), hex(y[1]));
        if j + 1 < two.len() {
            li.set_real(&[l_xr], &[xr(t)])?;
            li.do_step(t, 0.01, true)?;
        }
    }
    Ok(())
}
