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
