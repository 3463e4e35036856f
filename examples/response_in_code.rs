//! Build a model in code (no case file) and compute its frequency response.
//!
//! A 350 kg machine on four hereditary paws with one tuned absorber, written as the TOML text a
//! program would generate; the response of one paw's vertical acceleration level is printed
//! around the absorber's tuning.
//!
//! Run: `cargo run --example response_in_code`

use std::path::Path;

use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::{Case, Model};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // a case assembled by a program: four paws at the corners, one absorber tuned to 50 Hz
    let mut text = String::from(
        r#"
title = "machine on four paws, built in code"
[levels]
reference_accel = 2.8e-4
amplitude = "peak"
[body]
mass = 350.0
inertia = [26.0, 26.0, 14.6]
vertical = "x"
[materials.mount]
kernel = "rzhanitsyn-koltunov"
A = 0.01
alpha = 0.1
beta = 0.05
"#,
    );
    for (i, (y, z)) in [(0.2, 0.35), (-0.2, 0.35), (0.2, -0.35), (-0.2, -0.35)]
        .iter()
        .enumerate()
    {
        text += &format!(
            "[[support]]\nname = \"paw{}\"\nat = [-0.25, {y}, {z}]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = \"mount\"\n",
            i + 1
        );
    }
    text += r#"
[[absorber]]
name = "A1"
at = [-0.25, 0.2, 0.35]
axis = "x"
mass = [9.0]
tuned_hz = [50.0]
[[force]]
kind = "unbalance"
at = [0.0, 0.0, 0.3]
axis = "z"
mass_radius = 3.0e-5
[rotor]
speed_hz = 50.0
[[observe]]
name = "paw1"
at = [-0.25, 0.2, 0.35]
"#;
    let case = Case::parse(Path::new("built-in-code.toml"), &text)?;
    let model = Model::build(&case)?;
    println!(
        "{}: {} coordinates ({})",
        case.title(),
        model.dim(),
        model.names().join(", ")
    );

    let freqs: Vec<f64> = (0..=20).map(|i| 45.0 + 0.5 * i as f64).collect();
    let q = solve_response(&model, &freqs, 1);
    let table = ResponseTable::new(&model, &freqs, &q, 1);
    let vertical = model.vertical().name();
    let level = table
        .column(&format!("paw1.{vertical}.level_db"))
        .expect("paw1 is observed");
    println!(
        "f_hz   paw1.{vertical} level ({})",
        model.levels().describe()
    );
    for (f, l) in freqs.iter().zip(level) {
        println!("{f:5.1}  {l:7.2}");
    }
    let (i, l) = level
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("frequencies");
    println!("largest level {l:.2} dB at {} Hz", freqs[i]);
    Ok(())
}
