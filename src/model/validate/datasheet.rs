//! Rules of what engineers have on a datasheet (SPEC §5): a material's `fit = { hz,
//! loss_factor, dynamic_to_static }`, and a spring's `static_stiffness` or
//! `dynamic_stiffness = { hz, value }` instead of the instantaneous `stiffness`.

use toml::Spanned;

use super::{Res, Validator};
use crate::kernel::fit::{fit_datasheet, Datasheet, Fit};
use crate::kernel::RelaxationKernel;
use crate::model::schema::{RawDynamicStiffness, RawFit};
use crate::model::StiffnessForm;

/// The three written forms of a stiffness, as parsed (any may be absent).
pub(super) struct StiffnessKeys<'a, T> {
    pub(super) stiffness: Option<&'a Spanned<T>>,
    pub(super) static_stiffness: Option<&'a Spanned<T>>,
    pub(super) dynamic_stiffness: Option<&'a Spanned<RawDynamicStiffness<T>>>,
}

impl Validator<'_> {
    /// Fit a material's kernel to its datasheet; every rule is located at its list.
    pub(super) fn datasheet_fit(&self, key: &str, f: &Spanned<RawFit>) -> Res<Fit> {
        let r = f.get_ref();
        let Some(hz) = &r.hz else {
            return self.err(Some(f.span()), &format!("{key}.fit.hz"), "missing: give the datasheet frequencies `hz = [..]` (Hz), with `loss_factor` and/or `dynamic_to_static` at each");
        };
        if let Some(h) = hz.get_ref().iter().find(|h| !(h.is_finite() && **h > 0.0)) {
            return self.err(
                Some(hz.span()),
                &format!("{key}.fit.hz"),
                format!("datasheet frequencies must be finite and > 0 Hz, got {h}"),
            );
        }
        if r.loss_factor.is_none() && r.dynamic_to_static.is_none() {
            return self.err(Some(f.span()), &format!("{key}.fit"), "give `loss_factor = [..]` and/or `dynamic_to_static = [..]`, one value per frequency of `hz`");
        }
        let n = hz.get_ref().len();
        let mut total = 0;
        for (list, k) in [
            (&r.loss_factor, "loss_factor"),
            (&r.dynamic_to_static, "dynamic_to_static"),
        ] {
            let Some(v) = list else { continue };
            if v.get_ref().len() != n {
                return self.err(
                    Some(v.span()),
                    &format!("{key}.fit.{k}"),
                    format!(
                        "`{k}` has {} values but `hz` has {n}: give one value per frequency",
                        v.get_ref().len()
                    ),
                );
            }
            if let Some(x) = v.get_ref().iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return self.err(
                    Some(v.span()),
                    &format!("{key}.fit.{k}"),
                    format!("every `{k}` value must be finite and > 0, got {x}"),
                );
            }
            total += n;
        }
        if total < 3 {
            return self.err(Some(f.span()), &format!("{key}.fit"), format!("a fit of A, alpha and beta needs at least three numbers in all (loss factors and dynamic-to-static ratios), got {total}"));
        }
        let sheet = Datasheet {
            hz: hz.get_ref().clone(),
            loss_factor: r.loss_factor.as_ref().map(|v| v.get_ref().clone()),
            dynamic_to_static: r.dynamic_to_static.as_ref().map(|v| v.get_ref().clone()),
        };
        fit_datasheet(&sheet)
            .or_else(|e| self.err(Some(f.span()), &format!("{key}.fit"), e.to_string()))
    }

    /// Exactly one of `stiffness`, `static_stiffness`, `dynamic_stiffness`; returns the written
    /// value (checked by `check`, which locates its own errors), its span and its form.
    /// `dynamic_stiffness.hz` must be finite and > 0.
    pub(super) fn stiffness_form<'a, T>(
        &self,
        key: &str,
        table: std::ops::Range<usize>,
        given: StiffnessKeys<'a, T>,
        what: &str,
    ) -> Res<(&'a Spanned<T>, StiffnessForm)> {
        let mut forms: Vec<(std::ops::Range<usize>, &'a Spanned<T>, StiffnessForm)> = Vec::new();
        if let Some(s) = given.stiffness {
            forms.push((s.span(), s, StiffnessForm::Instantaneous));
        }
        if let Some(s) = given.static_stiffness {
            forms.push((s.span(), s, StiffnessForm::Static));
        }
        if let Some(d) = given.dynamic_stiffness {
            let r = d.get_ref();
            let hz = *r.hz.get_ref();
            if !(hz.is_finite() && hz > 0.0) {
                return self.err(
                    Some(r.hz.span()),
                    &format!("{key}.dynamic_stiffness.hz"),
                    format!(
                        "the frequency of a dynamic stiffness must be finite and > 0 Hz, got {hz}"
                    ),
                );
            }
            forms.push((d.span(), &r.value, StiffnessForm::Dynamic { hz }));
        }
        forms.sort_by_key(|f| f.0.start);
        match forms.len() {
            0 => self.err(Some(table), &format!("{key}.stiffness"), format!("missing: give {what}")),
            1 => Ok((forms[0].1, forms[0].2)),
            _ => self.err(
                Some(forms[1].0.clone()),
                &format!("{key}.{}", forms[1].2.key()),
                format!(
                    "give exactly one of `stiffness` (instantaneous c0), `static_stiffness` (relaxed, c0 (1 − ∫R)) or `dynamic_stiffness = {{ hz, value }}` (|c0 [1 − F]|): `{}` is given too",
                    forms[0].2.key()
                ),
            ),
        }
    }
}

/// The instantaneous stiffnesses of written values (SPEC §1: `c0 = written / factor`).
pub(super) fn instantaneous(
    form: StiffnessForm,
    kernel: &RelaxationKernel,
    written: impl IntoIterator<Item = f64>,
) -> Vec<f64> {
    written
        .into_iter()
        .map(|v| form.instantaneous(kernel, v))
        .collect()
}
