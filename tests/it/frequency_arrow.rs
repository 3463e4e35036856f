//! The frequency response through the arrow elimination of the absorber chains (issue 23,
//! item 4: `FrequencyWorkspace::solve`, `src/frequency/arrow.rs`) against the dense LU of the
//! full `D(ω)` (`dynamic_stiffness`, partial pivoting): the paper machine with many one- and
//! two-stage absorbers on oblique axes (the generator of `arrow_solve`), and with 200 small
//! absorbers at the paws (`benches/cases/abs200.toml`, many of one tuning: absorbers at their
//! own fixed-base resonance stay in the hub of the elimination).

use crate::arrow_solve::many_absorbers;
use crate::common::catalogue::case_from;

use num_complex::Complex64;
use rheodyn::frequency::{dynamic_stiffness, load_amplitudes, FrequencyWorkspace};
use rheodyn::model::{Case, Model};

fn agrees_with_the_dense_lu(model: &Model, freqs: &[f64]) {
    let mut ws = FrequencyWorkspace::new(model);
    for &f in freqs {
        let w = 2.0 * std::f64::consts::PI * f;
        let dense = dynamic_stiffness(model, Complex64::new(w, 0.0))
            .lu()
            .solve(&load_amplitudes(model, w, 1))
            .expect("D regular");
        let q = ws.solve(model, f, 1).expect("D regular");
        let e = (&q - &dense).norm() / dense.norm();
        assert!(e <= 1e-10, "{} coordinates at {f} Hz: {e:e}", model.dim());
    }
}

#[test]
fn the_response_with_many_absorbers_is_the_dense_solve() {
    let freqs = [5.0, 18.79, 31.4, 45.0, 48.0, 49.5, 50.0, 51.25, 57.3, 60.0];
    for extra in [10, 40, 120] {
        let case = case_from("many_absorbers.toml", &many_absorbers(extra));
        let model = Model::build(&case).expect("model");
        agrees_with_the_dense_lu(&model, &freqs);
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/cases/abs200.toml");
    let model = Model::build(&Case::load(&path).expect("case")).expect("model");
    agrees_with_the_dense_lu(&model, &freqs);
}
