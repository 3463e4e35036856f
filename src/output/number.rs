//! Numbers as an engineer writes them: a given number of significant digits, no trailing
//! zeros, no `-0`, exponent notation only for very small or very large magnitudes
//! (`28.600000000000005` → `28.6`, `-0.0` → `0`, `0.4743416490252569` → `0.4743`).

/// `x` to `digits` significant digits (≥ 1), trailing zeros dropped; exponent notation when
/// `|x| < 1e−4` or `|x| ≥ 1e7`.
///
/// ```
/// use rheodyn::output::number::sig;
/// assert_eq!(sig(28.600000000000005, 6), "28.6");
/// assert_eq!(sig(-0.0, 4), "0");
/// assert_eq!(sig(0.4743416490252569, 4), "0.4743");
/// assert_eq!(sig(1.2951e6, 6), "1295100");
/// assert_eq!(sig(2.5e-9, 3), "2.5e-9");
/// ```
pub fn sig(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let e = x.abs().log10().floor() as i32;
    let s = if !(-4..7).contains(&e) {
        let s = format!("{:.*e}", digits - 1, x);
        let (m, ex) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{ex}", trim(m))
    } else {
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        trim(&format!("{x:.decimals$}")).to_string()
    };
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

fn trim(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A vector `[a, b, c]` of [`sig`] numbers.
pub fn sig3(v: [f64; 3], digits: usize) -> String {
    format!(
        "[{}, {}, {}]",
        sig(v[0], digits),
        sig(v[1], digits),
        sig(v[2], digits)
    )
}
