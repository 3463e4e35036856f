//! Independent references shared by the integration tests (not the library's code), and the
//! catalogue of reference problems ([`catalogue`]).

pub mod case_edits;
pub mod catalogue;
pub mod kernel_image;
pub mod minimax;
pub mod ode_reference;
pub mod reproducible;

/// Lower incomplete gamma γ(c, x) by its positive series `x^c e^{−x} Σ xⁿ/(c)_{n+1}`.
pub fn lower_gamma(c: f64, x: f64) -> f64 {
    let mut term = 1.0 / c;
    let mut sum = term;
    let mut n = 1.0;
    while term > 1e-18 * sum || n < x {
        term *= x / (c + n);
        sum += term;
        n += 1.0;
    }
    x.powf(c) * (-x).exp() * sum
}

/// `f_hz → channel → complex value` of a committed reference table
/// `tests/reference/<file>` (`f_hz,channel,re,im`, written by
/// `tests/reference/frequency_channels.py`), in its row order.
pub fn channel_table(
    file: &str,
) -> Vec<(
    f64,
    std::collections::HashMap<String, num_complex::Complex64>,
)> {
    let path = format!("{}/tests/reference/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("reference table");
    let mut out: Vec<(
        f64,
        std::collections::HashMap<String, num_complex::Complex64>,
    )> = Vec::new();
    for line in text.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        let f: f64 = v[0].parse().expect("f_hz");
        let z = num_complex::Complex64::new(v[2].parse().expect("re"), v[3].parse().expect("im"));
        if out.last().is_none_or(|(g, _)| *g != f) {
            out.push((f, std::collections::HashMap::new()));
        }
        out.last_mut().expect("row").1.insert(v[1].to_string(), z);
    }
    out
}
