//! The controller's Riccati solver (`care.rs`) and LQG design (`lqg.rs`)
//! as a text filter, so that tests can compare them with an independent
//! solver (tests/test_riccati.py against scipy's solve_continuous_are).
//!
//! ```text
//! cargo run --release --example care            # problems on stdin
//! cargo run --release --example care -- design  # S, P of the LQG design
//! ```
//!
//! Problems: numbers separated by white space, per problem `n m`, then A
//! (n×n), B (n×m), Q (n×n), R (m×m), row by row; as many problems as
//! stdin holds. For each, the output is `n` and X (n×n, row by row), or
//! `error <message>`.
//!
//! `design`: stdin holds the 13 plant parameters (A1 A2 l beta M1 M2 K B
//! Bp Kq Kc wv zv, SI) followed by the weights Q1 (9), Q2, R1 (8), R2 (3),
//! R1_f and two flags use_al, disturbance (0/1); the output is S (9×9) and
//! P (8×8 or 9×9) of the design, in its design units (cm, MPa, kN), each
//! preceded by its dimension.

use std::io::Read;

use crane_model::{Physical, PhysicalVrs};
use fmu_controller::care::solve_care;
use fmu_controller::lqg::{Design, Structure, Weights};
use nalgebra::DMatrix;

fn print_matrix(x: &DMatrix<f64>) {
    println!("{}", x.nrows());
    for i in 0..x.nrows() {
        let row: Vec<String> = (0..x.ncols()).map(|j| format!("{:e}", x[(i, j)])).collect();
        println!("{}", row.join(" "));
    }
}

fn main() {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .expect("stdin is text");
    let numbers: Vec<f64> = text
        .split_whitespace()
        .map(|w| {
            w.parse::<f64>()
                .unwrap_or_else(|e| panic!("not a number: {w:?} ({e})"))
        })
        .collect();
    let mut at = 0;
    let mut next = || {
        at += 1;
        numbers.get(at - 1).copied()
    };
    let matrix = |next: &mut dyn FnMut() -> Option<f64>, r: usize, c: usize| {
        let v: Vec<f64> = (0..r * c)
            .map(|_| next().expect("matrix entries"))
            .collect();
        DMatrix::from_row_slice(r, c, &v)
    };
    if std::env::args().nth(1).as_deref() == Some("design") {
        let v: Vec<f64> = (0..13 + 9 + 1 + 8 + 3 + 1 + 2)
            .map(|_| next().expect("design input"))
            .collect();
        let p = Physical::from_values(|i| v[i as usize], &PhysicalVrs::consecutive(0));
        let w = Weights {
            q1: std::array::from_fn(|i| v[13 + i]),
            q2: v[22],
            r1: std::array::from_fn(|i| v[23 + i]),
            r2: std::array::from_fn(|i| v[31 + i]),
            r1_f: v[34],
        };
        let structure = Structure {
            use_al: v[35] != 0.0,
            disturbance: v[36] != 0.0,
        };
        match Design::new(&p, &w, structure) {
            Ok(d) => {
                print_matrix(&d.s);
                print_matrix(&d.p);
            }
            Err(e) => println!("error {e}"),
        }
        return;
    }
    while let Some(n) = next() {
        let n = n as usize;
        let m = next().expect("m") as usize;
        let a = matrix(&mut next, n, n);
        let b = matrix(&mut next, n, m);
        let q = matrix(&mut next, n, n);
        let r = matrix(&mut next, m, m);
        match solve_care(&a, &b, &q, &r) {
            Ok(s) => print_matrix(&s.x),
            Err(e) => println!("error {e}"),
        }
    }
}
