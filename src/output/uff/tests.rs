//! The UFF writer against the record layout of datasets 58 and 55 (field widths, record
//! counts, the digits a field holds), and the response spectra against the response table.

use super::*;
use crate::model::Case;

/// The fixed-width fields of `line` (widths in columns), trimmed.
fn fields<'a>(line: &'a str, widths: &[usize]) -> Vec<&'a str> {
    let mut at = 0;
    widths
        .iter()
        .map(|w| {
            let s = line.get(at..(at + w).min(line.len())).unwrap_or("").trim();
            at += w;
            s
        })
        .collect()
}

fn function(abscissa: Vec<f64>, ordinate: Ordinate) -> Function58 {
    Function58 {
        id: [
            "paw1 acceleration x".into(),
            "".into(),
            "".into(),
            "".into(),
            "".into(),
        ],
        function_type: FunctionType::Spectrum,
        function_id: 7,
        load_case: 1,
        response: (3, -2),
        reference: (0, 0),
        abscissa,
        ordinate,
        z_value: 0.0,
        abscissa_axis: Axis::frequency(),
        ordinate_axis: Axis::new(12, "acceleration", "m/s^2"),
        denominator_axis: Axis::unused(),
        z_axis: Axis::unused(),
    }
}

#[test]
fn dataset_58_complex_even_has_the_11_records_and_4e20_12_data() {
    let z: Vec<Complex64> = (0..5)
        .map(|i| Complex64::new(1.0 / (i as f64 + 3.0), -std::f64::consts::PI * i as f64))
        .collect();
    let x: Vec<f64> = (0..5).map(|i| 2.0 + 0.5 * i as f64).collect();
    let mut s = String::new();
    write_58(&mut s, &function(x, Ordinate::Complex(z.clone()))).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    // -1, 58, 11 records, ceil(10 values / 4) data lines, -1
    assert_eq!(lines.len(), 2 + 11 + 3 + 1);
    assert_eq!(lines[0], "    -1");
    assert_eq!(lines[1], "    58");
    assert_eq!(*lines.last().unwrap(), "    -1");
    for l in &lines {
        assert!(l.len() <= 80, "record longer than 80 columns: {l:?}");
    }
    assert_eq!(lines[2].trim_end(), "paw1 acceleration x");
    assert_eq!(lines[3].trim_end(), "NONE");
    // record 6: 2(I5,I10),2(1X,10A1,I10,I4)
    let r6 = fields(lines[7], &[5, 10, 5, 10, 11, 10, 4, 11, 10, 4]);
    assert_eq!(
        r6,
        ["12", "7", "1", "1", "NONE", "3", "-2", "NONE", "0", "0"]
    );
    // record 7: 3I10,3E13.5
    let r7 = fields(lines[8], &[10, 10, 10, 13, 13, 13]);
    assert_eq!(&r7[..3], ["6", "5", "1"]);
    assert_eq!(r7[3].parse::<f64>().unwrap(), 2.0);
    assert_eq!(r7[4].parse::<f64>().unwrap(), 0.5);
    // records 8-11: I10,3I5,2(1X,20A1)
    let r8 = fields(lines[9], &[10, 5, 5, 5, 21, 21]);
    assert_eq!(r8, ["18", "0", "0", "0", "frequency", "Hz"]);
    let r9 = fields(lines[10], &[10, 5, 5, 5, 21, 21]);
    assert_eq!(r9, ["12", "0", "0", "0", "acceleration", "m/s^2"]);
    assert_eq!(fields(lines[11], &[10])[0], "0");
    assert_eq!(fields(lines[12], &[10])[0], "0");
    // data: 4E20.12 (re, im, ...), 10 values on lines of 4, 4, 2
    let mut values = Vec::new();
    for l in &lines[13..16] {
        assert_eq!(l.len() % 20, 0, "{l:?}");
        for f in fields(l, &vec![20; l.len() / 20]) {
            values.push(f.parse::<f64>().unwrap());
        }
    }
    assert_eq!(values.len(), 10);
    for (i, w) in z.iter().enumerate() {
        for (got, want) in [(values[2 * i], w.re), (values[2 * i + 1], w.im)] {
            assert!((got - want).abs() <= 5e-13 * want.abs(), "{got} vs {want}");
        }
    }
}

#[test]
fn dataset_58_uneven_abscissa_is_written_per_value() {
    let x = vec![600.0, 610.0, 625.5, 700.125];
    let z: Vec<Complex64> = (0..4).map(|i| Complex64::new(i as f64, 1.0)).collect();
    let mut s = String::new();
    write_58(&mut s, &function(x.clone(), Ordinate::Complex(z))).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 2 + 11 + 4 + 1);
    let r7 = fields(lines[8], &[10, 10, 10, 13, 13, 13]);
    assert_eq!(r7, ["6", "4", "0", "0", "0", "0"]);
    // E13.5,2E20.12 per line
    for (l, xi) in lines[13..17].iter().zip(&x) {
        assert_eq!(l.len(), 53);
        let f = fields(l, &[13, 20, 20]);
        let got: f64 = f[0].parse().unwrap();
        assert!((got - xi).abs() <= 1e-12 * xi, "{got} vs {xi}");
    }
    // real, uneven: 2(E13.5,E20.12), two pairs a line
    let mut s = String::new();
    write_58(
        &mut s,
        &function(x, Ordinate::Real(vec![1.0, 2.0, 3.0, 4.0])),
    )
    .unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 2 + 11 + 2 + 1);
    assert_eq!(fields(lines[8], &[10])[0], "4");
    assert_eq!(lines[13].len(), 66);
}

#[test]
fn a_decimal_grid_is_even_and_a_grid_of_thirds_is_not() {
    let grid: Vec<f64> = (0..551).map(|i| 5.0 + i as f64 * (55.0 / 550.0)).collect();
    assert_eq!(even_spacing(&grid), Some((5.0, 0.1)));
    let thirds: Vec<f64> = (0..10).map(|i| i as f64 / 3.0).collect();
    assert_eq!(even_spacing(&thirds), None);
    assert_eq!(even_spacing(&[1.0]), None);
}

#[test]
fn a_13_column_field_keeps_the_most_digits_that_fit() {
    let mut worst_rel: f64 = 0.0;
    let mut worst_abs: f64 = 0.0;
    let mut v = 1.234_567_890_123_456_7e-3;
    for _ in 0..40 {
        for x in [v, -v] {
            let s = narrow(x);
            assert_eq!(s.len(), 13, "{s:?}");
            assert!(s.starts_with(' '), "{s:?}");
            let back: f64 = s.trim().parse().unwrap();
            if x.abs() >= 1.0 {
                worst_rel = worst_rel.max((back - x).abs() / x.abs());
            } else {
                worst_abs = worst_abs.max((back - x).abs());
            }
        }
        v *= 1.777_777_777_777_7;
    }
    // 1e-3..1e7 (forty steps of 1.78): at least 10 significant digits from 1 up; at most
    // 5e-10 off below 1
    assert!(worst_rel <= 5e-10, "{worst_rel}");
    assert!(worst_abs <= 5e-10, "{worst_abs}");
    // short decimals exactly, with a blank before them
    for (x, text) in [
        (0.0, "0"),
        (0.1, "0.1"),
        (-1250.5, "-1250.5"),
        (1e-7, "0.0000001"),
        (-0.0, "0"),
    ] {
        assert_eq!(narrow(x).trim(), text);
        assert!(narrow(x).starts_with(' '));
    }
}

#[test]
fn a_20_column_field_holds_13_digits_even_with_a_3_digit_exponent() {
    for x in [
        1.0,
        -0.0,
        9.999_999_999_999_5,
        -1.234_567_890_123_456e-7,
        6.02e123,
        -1.5e-150,
    ] {
        let s = wide(x, 20);
        assert_eq!(s.len(), 20, "{s:?}");
        assert!(s.starts_with(' '), "{s:?}");
        let back: f64 = s.trim().parse().unwrap();
        let tol = if x.abs() < 1e-99 || x.abs() >= 1e100 {
            5e-12
        } else {
            5e-13
        };
        assert!((back - x).abs() <= tol * x.abs(), "{s} vs {x}");
    }
    assert_eq!(wide(-1.5, 20), " -1.500000000000E+00");
}

#[test]
fn non_finite_values_and_unequal_lengths_are_refused() {
    let mut s = String::new();
    let f = function(vec![1.0, 2.0], Ordinate::Real(vec![1.0, f64::NAN]));
    assert!(matches!(
        write_58(&mut s, &f),
        Err(UffError::NotFinite { index: 1, .. })
    ));
    let f = function(vec![1.0, 2.0], Ordinate::Real(vec![1.0]));
    assert!(matches!(write_58(&mut s, &f), Err(UffError::Length { .. })));
    assert!(s.is_empty(), "nothing written on an error");
}

#[test]
fn dataset_58b_is_the_ascii_header_then_the_values_as_doubles() {
    // a real ordinate on an abscissa of thirds: pairs (x, y) of little-endian doubles
    let x: Vec<f64> = (0..5).map(|i| 10.0 + i as f64 / 3.0).collect();
    let y: Vec<f64> = x.iter().map(|v| (v * 0.7).sin() * 1e-3).collect();
    let f = function(x.clone(), Ordinate::Real(y.clone()));
    let mut b = Vec::new();
    write_58b(&mut b, &f).unwrap();
    let head = 7 + 80 + 11;
    let lines: Vec<&[u8]> = b.splitn(head, |c| *c == b'\n').collect();
    assert_eq!(lines[0], b"    -1");
    assert_eq!(
        std::str::from_utf8(lines[1]).unwrap(),
        "    58b     1     2          11          80     0     0           0           0"
    );
    // record 7: real double (4), 5 values, uneven, no minimum or increment
    let r7 = std::str::from_utf8(lines[8]).unwrap();
    assert_eq!(fields(r7, &[10, 10, 10]), ["4", "5", "0"]);
    let start = lines[..13].iter().map(|l| l.len() + 1).sum::<usize>();
    let payload = &b[start..start + 80];
    for i in 0..5 {
        let at = |k: usize| f64::from_le_bytes(payload[8 * k..8 * k + 8].try_into().unwrap());
        assert_eq!((at(2 * i), at(2 * i + 1)), (x[i], y[i]));
    }
    assert_eq!(&b[start + 80..], b"    -1\n");
    // records 1-6 and 8-11 are the ASCII dataset's
    let mut a = String::new();
    write_58(&mut a, &f).unwrap();
    let ascii: Vec<&str> = a.lines().collect();
    for r in (2..13).filter(|r| *r != 8) {
        assert_eq!(std::str::from_utf8(lines[r]).unwrap(), ascii[r], "line {r}");
    }
    assert_eq!(
        functions_58(std::slice::from_ref(&f), Encoding::Binary).unwrap(),
        b
    );
    assert_eq!(functions_58(&[f], Encoding::Ascii).unwrap(), a.into_bytes());
}

#[test]
fn a_binary_payload_holding_the_delimiter_is_refused() {
    // a finite double whose bytes contain "    -1": a reader scanning for it would cut there
    let tag = f64::from_le_bytes(*b"    -1  ");
    assert!(tag.is_finite());
    let f = function(vec![1.0, 2.0], Ordinate::Real(vec![0.5, tag]));
    let mut b = Vec::new();
    assert!(matches!(
        write_58b(&mut b, &f),
        Err(UffError::DelimiterInBinary { .. })
    ));
    assert!(b.is_empty(), "nothing written on an error");
    // one unit in the last place more: its lowest byte is no blank any more
    let next = f64::from_bits(tag.to_bits() + 1);
    let f = function(vec![1.0, 2.0], Ordinate::Real(vec![0.5, next]));
    write_58b(&mut b, &f).expect("the neighbouring double has other bytes");
}

#[test]
fn dataset_55_has_a_node_line_and_six_13_column_values_per_node() {
    let m = ModeShape55 {
        id: ["mode 1".into(), "t".into(), "".into(), "".into(), "".into()],
        load_case: 1,
        mode: 2,
        eigenvalue: Complex64::new(-0.5, 2.0 * PI * 18.79),
        nodes: vec![
            (
                1,
                [
                    Complex64::new(1.0, 0.0),
                    Complex64::new(-0.25, 0.125),
                    Complex64::new(0.0, -1e-3),
                ],
            ),
            (BODY_NODE, [Complex64::new(0.5, 0.5); 3]),
        ],
    };
    let mut s = String::new();
    write_55(&mut s, &m).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 2 + 5 + 3 + 2 * 2 + 1);
    assert_eq!(lines[1], "    55");
    let r6 = fields(lines[7], &[10; 6]);
    assert_eq!(r6, ["1", "3", "2", "8", "5", "3"]);
    assert_eq!(fields(lines[8], &[10; 4]), ["2", "6", "1", "2"]);
    let r8 = fields(lines[9], &[13; 6]);
    assert_eq!(r8[0].parse::<f64>().unwrap(), -0.5);
    let im: f64 = r8[1].parse().unwrap();
    assert!((im - 2.0 * PI * 18.79).abs() <= 1e-10 * im);
    assert_eq!(fields(lines[10], &[10]), ["1"]);
    assert_eq!(fields(lines[12], &[10]), ["1000"]);
    assert_eq!(lines[11].len(), 78);
    let v: Vec<f64> = fields(lines[11], &[13; 6])
        .iter()
        .map(|f| f.parse().unwrap())
        .collect();
    assert_eq!(v, [1.0, 0.0, -0.25, 0.125, 0.0, -1e-3]);
}

#[test]
fn response_spectra_are_minus_omega_squared_times_the_table_amplitude_and_phase() {
    let text = std::fs::read_to_string("cases/paper_machine.toml").expect("the shipped case");
    let case = Case::parse(std::path::Path::new("cases/paper_machine.toml"), &text).unwrap();
    let model = Model::build(&case).unwrap();
    let freqs: Vec<f64> = (0..40).map(|i| 5.0 + 1.5 * i as f64).collect();
    let q = crate::frequency::solve_response(&model, &freqs, 1);
    let table = crate::frequency::ResponseTable::new(&model, &freqs, &q, 1);
    let functions = response_spectra(&model, "t", &freqs, &q, 1).unwrap();
    let points = model.observers.len();
    assert!(points > 0);
    let body = (0..6).filter(|&d| model.body_index(d).is_some()).count();
    assert_eq!(functions.len(), 3 * points + body);
    let by_id = table.columns_by_id();
    for (p, _) in model.observers.iter().enumerate() {
        for axis in Dof::TRANSLATIONS {
            let f = &functions[3 * p + axis.index()];
            assert_eq!(f.response, (p as u32 + 1, direction(axis)));
            let id =
                crate::channel::ChannelId::point(p, crate::channel::Quantity::Displacement, axis);
            let amp = by_id[&id.amplitude()];
            let phase = by_id[&id.phase()];
            let Ordinate::Complex(a) = &f.ordinate else {
                panic!("complex")
            };
            for i in 0..freqs.len() {
                let w = 2.0 * PI * freqs[i];
                let want = -w * w * Complex64::from_polar(amp[i], phase[i].to_radians());
                assert!(
                    (a[i] - want).norm() <= 1e-12 * want.norm().max(1e-300),
                    "{} vs {want}",
                    a[i]
                );
            }
        }
    }
    let g = &functions[3 * points];
    assert_eq!(g.response.0, BODY_NODE);
}
