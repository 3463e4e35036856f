//! Universal file format (UFF) exports that measurement and modal software reads: dataset 58
//! (function at nodal DOF: response spectra, FRFs, order tracks; ASCII, or binary 58b with
//! every value an IEEE double: [`write_58b`], [`Encoding`]) and dataset 55 (data at nodes:
//! complex mode shapes; ASCII only, the dataset has no binary form).
//!
//! # Files
//!
//! A UFF file is a sequence of datasets, each framed by `    -1` lines (Fortran `I6`) with
//! the dataset number (`    58`, `    55`) on the line after the opening one. Records are
//! written exactly as the SDRC / UC-SDRL dataset descriptions give them (the layout `pyuff`
//! reads column by column):
//!
//! - **58**, 11 header records then the data: records 1–5 ID lines (`80A1`, `NONE` when
//!   empty); record 6 `2(I5,I10),2(1X,10A1,I10,I4)`: function type, function id, version,
//!   load case, response entity, node, direction, reference entity, node, direction; record 7
//!   `3I10,3E13.5`: ordinate data type (4 real double, 6 complex double), number of values,
//!   abscissa spacing (1 even, 0 uneven), abscissa minimum and increment (0 if uneven),
//!   z-axis value; records 8–11 `I10,3I5,2(1X,20A1)`: specific data type, length, force and
//!   temperature unit exponents, axis label and units label of the abscissa, ordinate
//!   (numerator), ordinate denominator and z axis. Data (record 12): complex double even
//!   `4E20.12` (re, im, re, im), complex double uneven `E13.5,2E20.12` (x, re, im), real
//!   double even `4E20.12`, real double uneven `2(E13.5,E20.12)`.
//! - **55**, records 1–5 ID lines; record 6 `6I10`: model type 1 (structural), analysis
//!   type 3 (complex eigenvalue, first order), data characteristic 2 (3 DOF translation),
//!   specific data type 8 (displacement), data type 5 (complex), 3 values per node; record 7
//!   `8I10`: 2, 6, load case, mode number; record 8 `6E13.5`: eigenvalue (re, im), modal A
//!   (re, im) and modal B (re, im), both written 0 (not computed); then per node record 9
//!   `I10` (node number) and record 10 `6E13.5` (x, y, z, each re, im).
//!
//! # Digits
//!
//! A 20-column field (`E20.12`: the ordinates of 58) holds 13 significant digits, a relative
//! rounding of at most 5·10⁻¹³. A 13-column field (`E13.5`: the abscissa of 58, every value
//! of 55) is read by Fortran's `E` editing and by `pyuff` as any number text in those 13
//! columns, so it is written in the form that fits and rounds least, with a blank before it
//! (as `E13.5` writes, so that readers splitting at blanks read it too): the shortest
//! round-trip decimal when it fits (exact), else the `E` or plain form with the most digits —
//! at least 10 significant digits from magnitude 1 up, at least 9 decimals below (a rounding
//! of at most 5·10⁻¹⁰ relative, or absolute below 1). An evenly spaced abscissa is written as minimum and increment only when those two
//! reproduce every abscissa value to 10⁻¹³ relative; otherwise every value is written
//! (uneven spacing). Non-finite values cannot be written (an error).
//!
//! So ASCII 58 reads back to 5·10⁻¹³ in its ordinates and to 5·10⁻¹⁰ in an abscissa that is
//! no short decimal (the rpm of a run-up's order tracks), and 55 to 5·10⁻¹⁰ in everything:
//! 13 columns hold no more digits, and dataset 55 has no wider or binary form. Dataset 58b
//! ([`write_58b`], `--uff-binary`) carries every value as an IEEE double and reads back
//! exactly.
//!
//! # Conventions
//!
//! Complex amplitudes are written in the time factor of measurement software, `e^{+iωt}`
//! (a signal `Re(X e^{iωt})`; the FFT's): rheodyn's `e^{−iωt}` amplitude `z` (SPEC §2) is
//! written as `conj(z)`, so the phase written is the phase column of `response` (`y ≈ |z|
//! cos(ωt + phase)`). A complex mode is written with the eigenvalue `λ = −decay + iω_R` (rad/s,
//! motion `Re(ψ e^{λt})`) and shape `ψ = conj(φ)` of rheodyn's `ω = ω_R − i·decay`, `Re(φ
//! e^{−iωt})`. Nodes: the observed points are nodes `1..P` in case order, the body's
//! reference point G is node [`BODY_NODE`] (1000); directions 1, 2, 3 are +X, +Y, +Z
//! translations and 4, 5, 6 rotations about them (body coordinates).

use std::f64::consts::PI;
use std::fmt::Write as _;

use nalgebra::DVector;
use num_complex::Complex64;

use crate::channel::Dof;
use crate::frequency::participation::normalised_shape;
use crate::frequency::ComplexMode;
use crate::model::Model;

mod binary;
mod fields;
pub use binary::write_58b;
use fields::{even_spacing, narrow, wide};

/// Node number of the body's reference point G (observed points are `1..P`).
pub const BODY_NODE: u32 = 1000;

/// Why a UFF dataset cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UffError {
    /// A value is NaN or infinite (UFF has no text for it).
    #[error("{what}: value {index} is {value}, which UFF cannot hold")]
    NotFinite {
        /// The function or dataset.
        what: String,
        /// Index of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Abscissa and ordinate lengths differ, or there are no values.
    #[error("{what}: {abscissa} abscissa values for {ordinate} ordinate values (need equal, at least 1)")]
    Length {
        /// The function.
        what: String,
        /// Abscissa values.
        abscissa: usize,
        /// Ordinate values.
        ordinate: usize,
    },
    /// More observed points than node numbers below [`BODY_NODE`].
    #[error("{points} observed points: UFF node numbers 1..{} are the observed points and {BODY_NODE} is G, so at most {} points", BODY_NODE - 1, BODY_NODE - 1)]
    TooManyPoints {
        /// Observed points of the model.
        points: usize,
    },
    /// The binary values of a dataset 58b contain the bytes of the delimiter `    -1`.
    #[error("{what}: its binary values contain the bytes of the dataset delimiter `    -1`, where a reader would cut the dataset; write it as ASCII UFF (without --uff-binary)")]
    DelimiterInBinary {
        /// The function.
        what: String,
    },
}

/// How datasets 58 carry their values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// The ASCII records (module docs, "Digits": the abscissa in 13-column fields).
    #[default]
    Ascii,
    /// The binary form 58b ([`write_58b`]): every value an IEEE double, read back exactly.
    Binary,
}

impl Encoding {
    /// [`Encoding::Binary`] when `binary` (the `--uff-binary` flag), else ASCII.
    pub fn binary_if(binary: bool) -> Encoding {
        if binary {
            Encoding::Binary
        } else {
            Encoding::Ascii
        }
    }
}

/// The bytes of the datasets 58 `functions`, one after another, in `encoding`.
pub fn functions_58(functions: &[Function58], encoding: Encoding) -> Result<Vec<u8>, UffError> {
    let mut out = Vec::new();
    for f in functions {
        match encoding {
            Encoding::Ascii => {
                let mut text = String::new();
                write_58(&mut text, f)?;
                out.extend_from_slice(text.as_bytes());
            }
            Encoding::Binary => write_58b(&mut out, f)?,
        }
    }
    Ok(out)
}

/// Record 6, field 1 of dataset 58: the kind of function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FunctionType {
    /// 0: general or unknown (order tracks: ordinate against rpm, the order as z value).
    General,
    /// 4: frequency response function (response over excitation).
    FrequencyResponse,
    /// 12: spectrum (a linear spectrum of one response: response spectra of a load case).
    Spectrum,
}

impl FunctionType {
    /// The code of record 6.
    pub fn code(self) -> i32 {
        match self {
            FunctionType::General => 0,
            FunctionType::FrequencyResponse => 4,
            FunctionType::Spectrum => 12,
        }
    }
}

/// Records 8–11 of dataset 58: an axis's specific data type and labels (unit exponents 0: the
/// types used here imply them).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// Specific data type: 0 unknown, 8 displacement, 11 velocity, 12 acceleration, 13
    /// excitation force, 18 frequency, 19 rpm, 20 order, …
    pub data_type: i32,
    /// Axis label (at most 20 characters are kept).
    pub label: String,
    /// Units label (at most 20 characters are kept).
    pub units: String,
}

impl Axis {
    /// An axis of `data_type` with its labels.
    pub fn new(data_type: i32, label: &str, units: &str) -> Axis {
        Axis {
            data_type,
            label: label.into(),
            units: units.into(),
        }
    }
    /// An unused axis (records 10 and 11 when there is no denominator or z axis).
    pub fn unused() -> Axis {
        Axis::new(0, "NONE", "NONE")
    }
    /// Excitation frequency, Hz.
    pub fn frequency() -> Axis {
        Axis::new(18, "frequency", "Hz")
    }
    /// Rotor speed, rpm.
    pub fn rpm() -> Axis {
        Axis::new(19, "rotor speed", "rpm")
    }
}

/// The ordinate of a dataset 58.
#[derive(Debug, Clone, PartialEq)]
pub enum Ordinate {
    /// Real values (ordinate data type 4).
    Real(Vec<f64>),
    /// Complex values (ordinate data type 6).
    Complex(Vec<Complex64>),
}

impl Ordinate {
    fn len(&self) -> usize {
        match self {
            Ordinate::Real(v) => v.len(),
            Ordinate::Complex(v) => v.len(),
        }
    }
}

/// One dataset 58: a function at a nodal DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct Function58 {
    /// ID lines 1–5 (record 1–5; an empty line is written `NONE`; 80 characters kept).
    pub id: [String; 5],
    /// Record 6, field 1.
    pub function_type: FunctionType,
    /// Record 6, field 2: function identification number.
    pub function_id: i64,
    /// Record 6, field 4: load case (the load order here; 0 is single-point excitation, the
    /// only case in which the reference node and direction count).
    pub load_case: i64,
    /// Record 6, fields 6–7: response node and direction (±1..±6, 0 scalar).
    pub response: (u32, i32),
    /// Record 6, fields 9–10: reference node and direction (0, 0 when there is none).
    pub reference: (u32, i32),
    /// Abscissa values (one per ordinate value).
    pub abscissa: Vec<f64>,
    /// Ordinate values.
    pub ordinate: Ordinate,
    /// Record 7, field 6: the z-axis value (the order of an order track; 0 unused).
    pub z_value: f64,
    /// Record 8.
    pub abscissa_axis: Axis,
    /// Record 9.
    pub ordinate_axis: Axis,
    /// Record 10.
    pub denominator_axis: Axis,
    /// Record 11.
    pub z_axis: Axis,
}

/// One dataset 55: a complex mode shape (3 translations per node).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape55 {
    /// ID lines 1–5.
    pub id: [String; 5],
    /// Record 7: load case.
    pub load_case: i64,
    /// Record 7: mode number.
    pub mode: i64,
    /// Record 8: eigenvalue `λ` (rad/s; motion `Re(ψ e^{λt})`).
    pub eigenvalue: Complex64,
    /// Records 9–10: node number and the shape `ψ` along x, y, z.
    pub nodes: Vec<(u32, [Complex64; 3])>,
}

fn id_line(out: &mut String, s: &str) {
    let s: String = s.chars().take(80).collect();
    let s = if s.trim().is_empty() {
        "NONE".into()
    } else {
        s
    };
    let _ = writeln!(out, "{s:<80}");
}

fn label(s: &str, width: usize) -> String {
    let s: String = s.chars().take(width).collect();
    if s.trim().is_empty() {
        "NONE".into()
    } else {
        s
    }
}

fn axis_record(out: &mut String, a: &Axis) {
    let _ = writeln!(
        out,
        "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}",
        a.data_type,
        0,
        0,
        0,
        label(&a.label, 20),
        label(&a.units, 20)
    );
}

fn finite(what: &str, values: impl Iterator<Item = f64>) -> Result<(), UffError> {
    for (index, value) in values.enumerate() {
        if !value.is_finite() {
            return Err(UffError::NotFinite {
                what: what.into(),
                index,
                value,
            });
        }
    }
    Ok(())
}

/// The values of `f` are writable: as many abscissa as ordinate values (at least one), all
/// finite.
fn check_58(f: &Function58) -> Result<(), UffError> {
    let what = f.id[0].trim().to_string();
    let n = f.ordinate.len();
    if f.abscissa.len() != n || n == 0 {
        return Err(UffError::Length {
            what,
            abscissa: f.abscissa.len(),
            ordinate: n,
        });
    }
    finite(&what, f.abscissa.iter().copied())?;
    match &f.ordinate {
        Ordinate::Real(v) => finite(&what, v.iter().copied())?,
        Ordinate::Complex(v) => finite(&what, v.iter().flat_map(|z| [z.re, z.im]))?,
    }
    finite(&what, std::iter::once(f.z_value))
}

/// The opening tag, the identifier line `id` and records 1–11 of dataset 58 `f`, with the
/// abscissa evenly spaced (`Some((minimum, increment))`) or not.
fn header_58(out: &mut String, f: &Function58, id: &str, spacing: Option<(f64, f64)>) {
    out.push_str("    -1\n");
    out.push_str(id);
    out.push('\n');
    for line in &f.id {
        id_line(out, line);
    }
    let _ = writeln!(
        out,
        "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}",
        f.function_type.code(),
        f.function_id,
        1,
        f.load_case,
        "NONE",
        f.response.0,
        f.response.1,
        "NONE",
        f.reference.0,
        f.reference.1
    );
    let complex = matches!(f.ordinate, Ordinate::Complex(_));
    let (even, min, inc) = match spacing {
        Some((min, inc)) => (1, min, inc),
        None => (0, 0.0, 0.0),
    };
    let _ = writeln!(
        out,
        "{:>10}{:>10}{:>10}{}{}{}",
        if complex { 6 } else { 4 },
        f.ordinate.len(),
        even,
        narrow(min),
        narrow(inc),
        narrow(f.z_value)
    );
    axis_record(out, &f.abscissa_axis);
    axis_record(out, &f.ordinate_axis);
    axis_record(out, &f.denominator_axis);
    axis_record(out, &f.z_axis);
}

/// Append dataset 58 `f` to `out` as ASCII (module docs: the records).
pub fn write_58(out: &mut String, f: &Function58) -> Result<(), UffError> {
    check_58(f)?;
    let spacing = even_spacing(&f.abscissa);
    header_58(out, f, "    58", spacing);
    match (&f.ordinate, spacing.is_some()) {
        (Ordinate::Complex(v), true) => {
            let flat: Vec<f64> = v.iter().flat_map(|z| [z.re, z.im]).collect();
            for chunk in flat.chunks(4) {
                for &x in chunk {
                    out.push_str(&wide(x, 20));
                }
                out.push('\n');
            }
        }
        (Ordinate::Complex(v), false) => {
            for (x, z) in f.abscissa.iter().zip(v) {
                let _ = writeln!(out, "{}{}{}", narrow(*x), wide(z.re, 20), wide(z.im, 20));
            }
        }
        (Ordinate::Real(v), true) => {
            for chunk in v.chunks(4) {
                for &x in chunk {
                    out.push_str(&wide(x, 20));
                }
                out.push('\n');
            }
        }
        (Ordinate::Real(v), false) => {
            let pairs: Vec<(f64, f64)> =
                f.abscissa.iter().copied().zip(v.iter().copied()).collect();
            for chunk in pairs.chunks(2) {
                for (x, y) in chunk {
                    out.push_str(&narrow(*x));
                    out.push_str(&wide(*y, 20));
                }
                out.push('\n');
            }
        }
    }
    out.push_str("    -1\n");
    Ok(())
}

/// Append dataset 55 `m` to `out` (module docs: the records).
pub fn write_55(out: &mut String, m: &ModeShape55) -> Result<(), UffError> {
    let what = m.id[0].trim().to_string();
    finite(&what, [m.eigenvalue.re, m.eigenvalue.im].into_iter())?;
    finite(
        &what,
        m.nodes
            .iter()
            .flat_map(|(_, v)| v.iter().flat_map(|z| [z.re, z.im])),
    )?;
    out.push_str("    -1\n    55\n");
    for line in &m.id {
        id_line(out, line);
    }
    let _ = writeln!(
        out,
        "{:>10}{:>10}{:>10}{:>10}{:>10}{:>10}",
        1, 3, 2, 8, 5, 3
    );
    let _ = writeln!(out, "{:>10}{:>10}{:>10}{:>10}", 2, 6, m.load_case, m.mode);
    let _ = writeln!(
        out,
        "{}{}{}{}{}{}",
        narrow(m.eigenvalue.re),
        narrow(m.eigenvalue.im),
        narrow(0.0),
        narrow(0.0),
        narrow(0.0),
        narrow(0.0)
    );
    for (node, v) in &m.nodes {
        let _ = writeln!(out, "{node:>10}");
        for z in v {
            out.push_str(&narrow(z.re));
            out.push_str(&narrow(z.im));
        }
        out.push('\n');
    }
    out.push_str("    -1\n");
    Ok(())
}

fn check_points(model: &Model) -> Result<(), UffError> {
    let points = model.observers.len();
    if points >= BODY_NODE as usize {
        return Err(UffError::TooManyPoints { points });
    }
    Ok(())
}

/// UFF direction code of a body coordinate or point axis: x, y, z → 1, 2, 3; rx, ry, rz →
/// 4, 5, 6.
pub fn direction(dof: Dof) -> i32 {
    dof.index() as i32 + 1
}

/// The response spectra of a `response` (dataset 58, function type 12 "spectrum", load case
/// = the load order): per observed point (node `p + 1`) and axis x, y, z the complex
/// acceleration `A = −ω² conj(B(r) q)` (m/s², `e^{+iωt}`), then per body coordinate of G
/// (node [`BODY_NODE`], directions 1–6) `−ω² conj(q)` (m/s², rad/s²), over the excitation
/// frequency (Hz). `q[i]` are the coordinate amplitudes at `freqs[i]` (rheodyn's
/// `e^{−iωt}`).
pub fn response_spectra(
    model: &Model,
    title: &str,
    freqs: &[f64],
    q: &[DVector<Complex64>],
    order: u32,
) -> Result<Vec<Function58>, UffError> {
    check_points(model)?;
    let accel = |f: f64, z: Complex64| -(2.0 * PI * f).powi(2) * z.conj();
    let mut out = Vec::new();
    let mut push = |node: u32, dof: Dof, name: &str, values: Vec<Complex64>| {
        let rotation = dof.is_rotation();
        out.push(Function58 {
            id: [
                format!("{name} acceleration {}", dof.name()),
                title.into(),
                "rheodyn response".into(),
                format!("load order {order}"),
                "NONE".into(),
            ],
            function_type: FunctionType::Spectrum,
            function_id: out.len() as i64 + 1,
            load_case: order as i64,
            response: (node, direction(dof)),
            reference: (0, 0),
            abscissa: freqs.to_vec(),
            ordinate: Ordinate::Complex(values),
            z_value: 0.0,
            abscissa_axis: Axis::frequency(),
            ordinate_axis: Axis::new(
                12,
                "acceleration",
                if rotation { "rad/s^2" } else { "m/s^2" },
            ),
            denominator_axis: Axis::unused(),
            z_axis: Axis::unused(),
        });
    };
    for (p, o) in model.observers.iter().enumerate() {
        for axis in Dof::TRANSLATIONS {
            let row = o.map.row(axis.index());
            let values = freqs
                .iter()
                .zip(q)
                .map(|(&f, qi)| {
                    let d: Complex64 = row.iter().zip(qi.iter()).map(|(b, z)| z * *b).sum();
                    accel(f, d)
                })
                .collect();
            push(p as u32 + 1, axis, &o.name, values);
        }
    }
    for dof in Dof::ALL {
        if let Some(i) = model.body_index(dof.index()) {
            let values = freqs
                .iter()
                .zip(q)
                .map(|(&f, qi)| accel(f, qi[i]))
                .collect();
            push(BODY_NODE, dof, "G", values);
        }
    }
    Ok(out)
}

/// The FRFs of `response --input` (dataset 58, function type 4 "frequency response function",
/// load case 0: single-point excitation, so the reference node and direction are the input's:
/// node `p_in + 1`, its axis): per observed point (node `p + 1`) and axis x, y, z the
/// accelerance `conj(−ω² H)` ((m/s²)/N, `e^{+iωt}`; numerator data type 12 acceleration,
/// denominator 13 excitation force) over the excitation frequency (Hz)
/// ([`crate::frequency::frf`]).
pub fn frf_functions(
    model: &Model,
    title: &str,
    table: &crate::frequency::frf::FrfTable,
) -> Result<Vec<Function58>, UffError> {
    check_points(model)?;
    let input = table.input;
    let mut out = Vec::new();
    for (p, axis, _) in &table.receptance {
        let a = table
            .point(*p, *axis, crate::channel::Quantity::Acceleration)
            .expect("a point of the table");
        let name = &model.observers[*p].name;
        out.push(Function58 {
            id: [
                format!("{name} accelerance {}", axis.name()),
                title.into(),
                "rheodyn response --input".into(),
                format!("unit force at {}", input.name(model)),
                "NONE".into(),
            ],
            function_type: FunctionType::FrequencyResponse,
            function_id: out.len() as i64 + 1,
            load_case: 0,
            response: (*p as u32 + 1, direction(*axis)),
            reference: (input.point as u32 + 1, direction(input.axis)),
            abscissa: table.frequencies.clone(),
            ordinate: Ordinate::Complex(a.iter().map(|z| z.conj()).collect()),
            z_value: 0.0,
            abscissa_axis: Axis::frequency(),
            ordinate_axis: Axis::new(12, "acceleration", "m/s^2"),
            denominator_axis: Axis::new(13, "excitation force", "N"),
            z_axis: Axis::unused(),
        });
    }
    Ok(out)
}

/// The complex mode shapes of `modes` (dataset 55, one per mode): the normalised shape
/// ([`normalised_shape`]: largest coordinate 1) at every observed point (node `p + 1`, x, y,
/// z in m) and the translations of G (node [`BODY_NODE`]; 0 along an axis that is not a
/// coordinate), written as `ψ = conj(φ)` with `λ = −decay + iω_R` (module docs).
pub fn mode_shapes(
    model: &Model,
    title: &str,
    modes: &[ComplexMode],
) -> Result<Vec<ModeShape55>, UffError> {
    check_points(model)?;
    let dim = model.dim();
    let mut out = Vec::new();
    for (k, m) in modes.iter().enumerate() {
        let shape = normalised_shape(model, m);
        let mut nodes = Vec::new();
        for p in 0..model.observers.len() {
            let v: [Complex64; 3] = std::array::from_fn(|a| shape[dim + 3 * p + a].value.conj());
            nodes.push(((p + 1) as u32, v));
        }
        let g: [Complex64; 3] = std::array::from_fn(|a| {
            model
                .body_index(a)
                .map_or(Complex64::new(0.0, 0.0), |i| shape[i].value.conj())
        });
        nodes.push((BODY_NODE, g));
        out.push(ModeShape55 {
            id: [
                format!("mode {} {:.6} Hz", k + 1, m.f_hz()),
                title.into(),
                "rheodyn modes".into(),
                "complex mode shape, largest coordinate 1".into(),
                "NONE".into(),
            ],
            load_case: 1,
            mode: k as i64 + 1,
            eigenvalue: Complex64::new(-m.decay(), m.omega.re),
            nodes,
        });
    }
    Ok(out)
}

/// One order track (dataset 58, function type 0 "general", abscissa rpm, z axis = order `k`):
/// the complex amplitude `conj(Y)` of order `k` (`Y` the tracker's `a + ib`, so that the
/// phase written is the tracker's `phase_deg`) of a channel at `node`, `dir`, against the
/// rotor speed (rpm, usually uneven).
#[allow(clippy::too_many_arguments)]
pub fn order_track(
    name: &str,
    title: &str,
    function_id: i64,
    order: u32,
    node: u32,
    dir: i32,
    ordinate: Axis,
    rpm: Vec<f64>,
    amplitude: &[f64],
    phase_deg: &[f64],
) -> Function58 {
    let values = amplitude
        .iter()
        .zip(phase_deg)
        .map(|(&a, &ph)| Complex64::from_polar(a, ph.to_radians()))
        .collect();
    Function58 {
        id: [
            format!("{name} order {order}"),
            title.into(),
            "rheodyn simulate order track".into(),
            format!("order {order}"),
            "NONE".into(),
        ],
        function_type: FunctionType::General,
        function_id,
        load_case: order as i64,
        response: (node, dir),
        reference: (0, 0),
        abscissa: rpm,
        ordinate: Ordinate::Complex(values),
        z_value: order as f64,
        abscissa_axis: Axis::rpm(),
        ordinate_axis: ordinate,
        denominator_axis: Axis::unused(),
        z_axis: Axis::new(20, "order", "NONE"),
    }
}

#[cfg(test)]
mod tests;
