//! The number fields of the ASCII records (module docs of [`super`], "Digits"): the
//! 20-column `E20.12` field, the 13-column field written with the most digits that fit, and
//! the test of an evenly spaced abscissa against what those fields reproduce.

/// The text of a number in at most `width` columns with at most `digits` decimals of the
/// mantissa (Fortran `E` form: `d.dddE+XX`, three exponent digits when needed).
fn e_form(v: f64, decimals: usize) -> String {
    let s = format!("{:.*E}", decimals, v);
    let (mant, exp) = s.split_once('E').expect("an E form");
    let e: i32 = exp.parse().expect("an exponent");
    let sign = if e < 0 { '-' } else { '+' };
    format!("{mant}E{sign}{:02}", e.abs())
}

/// `v` in a field of `width` columns (right-justified), with up to 12 decimals of the
/// mantissa and a blank before it (`E20.12` for width 20).
pub(super) fn wide(v: f64, width: usize) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    let mut d = 12;
    loop {
        let s = e_form(v, d);
        if s.len() < width || d == 0 {
            return format!("{s:>width$}");
        }
        d -= 1;
    }
}

/// `v` in 13 columns, rounded least (module docs): the shortest round-trip decimal if it fits
/// with a blank before it, else the `E` or plain form with the most digits that fits 12
/// columns (a blank before every field, as Fortran's `E13.5` writes it). `−0` is written `0`.
pub(super) fn narrow(v: f64) -> String {
    const W: usize = 13;
    let v = if v == 0.0 { 0.0 } else { v };
    let shortest = format!("{v}");
    if shortest.len() < W {
        return format!("{shortest:>W$}");
    }
    let lower_e = format!("{v:e}");
    if lower_e.len() < W {
        return format!("{lower_e:>W$}");
    }
    let mut best: Option<(f64, String)> = None;
    let mut consider = |s: String| {
        if let Ok(x) = s.parse::<f64>() {
            let err = (x - v).abs();
            if best.as_ref().is_none_or(|(e, _)| err < *e) {
                best = Some((err, s));
            }
        }
    };
    if let Some(s) = (0..W)
        .rev()
        .map(|d| format!("{v:.d$}"))
        .find(|s| s.len() < W)
    {
        consider(s);
    }
    if let Some(s) = (0..W).rev().map(|d| e_form(v, d)).find(|s| s.len() < W) {
        consider(s);
    }
    let (_, s) = best.expect("the E form with no decimals fits 12 columns");
    format!("{s:>W$}")
}

/// Minimum and increment of an evenly spaced abscissa, if the 13-column texts of the two
/// reproduce every value to 10⁻¹³ relative (module docs).
pub(super) fn even_spacing(x: &[f64]) -> Option<(f64, f64)> {
    if x.len() < 2 {
        return None;
    }
    let min: f64 = narrow(x[0]).trim().parse().ok()?;
    let inc: f64 = narrow((x[x.len() - 1] - x[0]) / (x.len() - 1) as f64)
        .trim()
        .parse()
        .ok()?;
    let ok = x
        .iter()
        .enumerate()
        .all(|(i, &xi)| (min + i as f64 * inc - xi).abs() <= 1e-13 * xi.abs());
    ok.then_some((min, inc))
}
