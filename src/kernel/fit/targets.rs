//! The targets of a datasheet fit (module docs of [`super`], "The datasheet's range"): the
//! data, three points per interval between neighbouring data of a quantity (met anywhere within
//! the two data's range), and a single-frequency datasheet's assumed points.

use super::*;

/// A value the fit aims at.
#[derive(Debug, Clone, Copy)]
pub(super) struct Target {
    pub(super) hz: f64,
    pub(super) omega: f64,
    pub(super) quantity: Quantity,
    pub(super) value: f64,
    /// A datum (not interpolated between data).
    pub(super) datum: bool,
    /// Assumed (a single-frequency datasheet's extension).
    pub(super) assumed: bool,
    /// Between two data: any value within `[value, upper]` (the two data's range) is met.
    pub(super) upper: f64,
}

impl Target {
    /// Whether a family's fit is held to this target: a Maxwell sum to every one (its loss
    /// factor has a peak per term and can ripple between the data), a single fractional term
    /// to the data and assumed points (its loss factor and ratio are smooth with at most one
    /// maximum: between two data they do what a smooth curve through them does).
    pub(super) fn applies(&self, family: Family) -> bool {
        self.datum || self.assumed || family != Family::Fractional
    }

    /// The relative residual of a model value: against the value, or for a point between two
    /// data, by how much it leaves their range.
    pub(super) fn residual(&self, model: f64) -> f64 {
        if model > self.upper {
            model / self.upper - 1.0
        } else if model < self.value {
            model / self.value - 1.0
        } else {
            0.0
        }
    }
}

pub(super) fn target(
    hz: f64,
    quantity: Quantity,
    value: f64,
    datum: bool,
    assumed: bool,
) -> Target {
    Target {
        hz,
        omega: 2.0 * std::f64::consts::PI * hz,
        quantity,
        value,
        datum,
        assumed,
        upper: value,
    }
}

/// The targets of a datasheet and the assumption made, if any.
pub(super) fn targets(sheet: &Datasheet) -> Result<(Vec<Target>, Option<Assumption>), FitError> {
    let mut distinct = sheet.hz.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let mut out = Vec::new();
    let single = distinct.len() == 1;
    if single && sheet.loss_factor.is_none() {
        return Err(FitError::SingleFrequencyNeedsLossFactor);
    }
    for (list, q) in [
        (&sheet.loss_factor, Quantity::LossFactor),
        (&sheet.dynamic_to_static, Quantity::DynamicToStatic),
    ] {
        let Some(v) = list else { continue };
        let mut data: Vec<(f64, f64)> = sheet.hz.iter().copied().zip(v.iter().copied()).collect();
        data.sort_by(|a, b| a.0.total_cmp(&b.0));
        out.extend(data.iter().map(|&(h, d)| target(h, q, d, true, false)));
        for w in data.windows(2) {
            let ((h0, d0), (h1, d1)) = (w[0], w[1]);
            if h1 <= h0 {
                continue;
            }
            for s in [0.25, 0.5, 0.75] {
                let h = h0 * (h1 / h0).powf(s);
                out.push(Target {
                    upper: d0.max(d1),
                    ..target(h, q, d0.min(d1), false, false)
                });
            }
        }
    }
    let mut assumption = None;
    if single {
        let (hz, eta) = (
            distinct[0],
            sheet.loss_factor.as_ref().expect("checked above")[0],
        );
        let steps = 4;
        for k in -steps..=steps {
            if k != 0 {
                let h = hz * 10f64.powf(SINGLE_FREQUENCY_DECADES * f64::from(k) / f64::from(steps));
                out.push(target(h, Quantity::LossFactor, eta, false, true));
            }
        }
        assumption = Some(Assumption::ConstantLossFactor {
            hz,
            decades: SINGLE_FREQUENCY_DECADES,
        });
    }
    Ok((out, assumption))
}
