//! Dataset 58b: dataset 58 with its values as IEEE 754 doubles (the hybrid binary form the
//! UC-SDRL descriptions add to 58, read by pyuff and the common modal and test-rig packages).
//!
//! The identifier line is `    58b     1     2          11        NNNN     0     0           0
//!           0` (Fortran `I6,A1,I6,I6,I12,I12,I6,I6,I12,I12`): byte ordering 1 (little
//! endian), floating-point format 2 (IEEE 754), 11 ASCII lines follow (records 1–11, exactly
//! as in the ASCII dataset), then NNNN bytes of values and at once the closing `    -1`
//! line. The values are written in the order of the ASCII record 12, every one as an 8-byte
//! double: the abscissa is always written per value (uneven spacing, record 7 field 3 = 0),
//! so that no abscissa value passes through a 13-column text field; real ordinates as pairs
//! `(x, y)`, complex ones as triples `(x, re, im)`. Every value is read back exactly (pyuff
//! takes the abscissa as a double too, as it writes it).
//!
//! A reader finds datasets by the tag `    -1` at the start of a line; a payload containing
//! those six bytes could be cut there, so such a payload is refused
//! ([`UffError::DelimiterInBinary`]; the ASCII form holds the same values).

use super::{check_58, header_58, Function58, Ordinate, UffError};

/// The delimiter a reader scans for.
const TAG: &[u8] = b"    -1";

/// Append dataset 58 `f` to `out` in the binary form 58b (module docs).
pub fn write_58b(out: &mut Vec<u8>, f: &Function58) -> Result<(), UffError> {
    check_58(f)?;
    let mut payload = Vec::with_capacity(24 * f.abscissa.len());
    let mut put = |v: f64| payload.extend_from_slice(&v.to_le_bytes());
    match &f.ordinate {
        Ordinate::Real(v) => {
            for (x, y) in f.abscissa.iter().zip(v) {
                put(*x);
                put(*y);
            }
        }
        Ordinate::Complex(v) => {
            for (x, z) in f.abscissa.iter().zip(v) {
                put(*x);
                put(z.re);
                put(z.im);
            }
        }
    }
    if payload.windows(TAG.len()).any(|w| w == TAG) {
        return Err(UffError::DelimiterInBinary {
            what: f.id[0].trim().to_string(),
        });
    }
    let id = format!(
        "{:>6}b{:>6}{:>6}{:>12}{:>12}{:>6}{:>6}{:>12}{:>12}",
        58,
        1,
        2,
        11,
        payload.len(),
        0,
        0,
        0,
        0
    );
    let mut header = String::new();
    header_58(&mut header, f, &id, None);
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&payload);
    out.extend_from_slice(b"    -1\n");
    Ok(())
}
