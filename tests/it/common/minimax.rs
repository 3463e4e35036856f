//! An independent minimax tuning search (SPEC §2 `tune`), for checking `rheodyn::frequency::tuning`:
//! levels from the coordinate solve (`solve_response`, itself checked against the numpy model
//! in `tests/it/frequency_reference.rs` to 1e−10) with the point kinematics `d = u + rot × r` and
//! the level formula written out here; the band maximum from a 0.001 Hz grid refined by
//! golden-section around its largest sample; the outer minimum from a scan of the search range
//! refined by golden-section on its bracket. None of `tuning.rs`, `objective.rs` or the
//! response table is used.

use num_complex::Complex64;
use rheodyn::frequency::solve_response;
use rheodyn::model::{Case, Model};

const GOLDEN: f64 = 0.618_033_988_749_894_8;

/// Golden-section search for the minimum of `g` on `[a, b]` to `tol` in the argument.
pub fn golden_min(mut a: f64, mut b: f64, tol: f64, g: &mut dyn FnMut(f64) -> f64) -> (f64, f64) {
    let mut c = b - GOLDEN * (b - a);
    let mut d = a + GOLDEN * (b - a);
    let (mut gc, mut gd) = (g(c), g(d));
    while b - a > tol {
        if gc < gd {
            b = d;
            d = c;
            gd = gc;
            c = b - GOLDEN * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + GOLDEN * (b - a);
            gd = g(d);
        }
    }
    let x = 0.5 * (a + b);
    (x, g(x))
}

/// Largest acceleration level (dB, the case's reference) over every observed point and axis at
/// each excitation frequency, for the loads of order 1. Needs the full six body coordinates.
pub fn max_levels(case: &Case, freqs: &[f64]) -> Vec<f64> {
    let model = Model::build(case).expect("the model assembles");
    assert_eq!(&model.names()[..6], ["x", "y", "z", "rx", "ry", "rz"]);
    let q = solve_response(&model, freqs, 1);
    let lv = case.levels();
    freqs
        .iter()
        .zip(&q)
        .map(|(f, q)| {
            let w = 2.0 * std::f64::consts::PI * f;
            let (u, rot) = ([q[0], q[1], q[2]], [q[3], q[4], q[5]]);
            let mut top = f64::NEG_INFINITY;
            for o in case.observers() {
                let r = [o.at[0], o.at[1], o.at[2]];
                let d: [Complex64; 3] = [
                    u[0] + rot[1] * r[2] - rot[2] * r[1],
                    u[1] + rot[2] * r[0] - rot[0] * r[2],
                    u[2] + rot[0] * r[1] - rot[1] * r[0],
                ];
                for z in d {
                    let a = w * w * z.norm() / if lv.peak { 1.0 } else { 2f64.sqrt() };
                    top = top.max(20.0 * (a / lv.reference_accel).log10());
                }
            }
            top
        })
        .collect()
}

/// The largest level over the band `[lo, hi]` (dB) and where it is (Hz).
pub fn band_max(case: &Case, (lo, hi): (f64, f64)) -> (f64, f64) {
    let n = ((hi - lo) / 1e-3).round() as usize + 1;
    let freqs: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    let l = max_levels(case, &freqs);
    let i = (0..n).fold(0, |b, i| if l[i] > l[b] { i } else { b });
    if i == 0 || i == n - 1 {
        return (l[i], freqs[i]);
    }
    let (f, neg) = golden_min(freqs[i - 1], freqs[i + 1], 1e-9, &mut |f| {
        -max_levels(case, &[f])[0]
    });
    (-neg.min(-l[i]), f)
}

/// The tuning (Hz) in `search` that minimises [`band_max`] and that minimum (dB).
pub fn minimax(case: &Case, band: (f64, f64), (lo, hi): (f64, f64)) -> (f64, f64) {
    let mut g = |t: f64| band_max(&case.retuned(t), band).0;
    let n = 57;
    let ts: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    let gs: Vec<f64> = ts.iter().map(|&t| g(t)).collect();
    let i = (0..n).fold(0, |b, i| if gs[i] < gs[b] { i } else { b });
    let (a, b) = (ts[i.saturating_sub(1)], ts[(i + 1).min(n - 1)]);
    golden_min(a, b, 1e-8, &mut g)
}
