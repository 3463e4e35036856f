//! Rules of what engineers have on a datasheet (SPEC §5): a material's `fit = { hz,
//! loss_factor, dynamic_to_static }` (distinct frequencies, one value per frequency in each
//! list, a loss factor when there is one frequency) and its `max_instant_to_static` (the bound
//! on `c0/static` a fit keeps and a given kernel must meet; finite and > 1), and a spring's
//! `static_stiffness` or `dynamic_stiffness = { hz, value }` instead of the instantaneous
//! `stiffness`.

use toml::Spanned;

use super::{Res, Validator};
use crate::kernel::fit::{fit_datasheet, Datasheet, Fit, FitError, DEFAULT_MAX_INSTANT_TO_STATIC};
use crate::kernel::RelaxationKernel;
use crate::model::schema::{RawDynamicStiffness, RawFit};
use crate::model::StiffnessForm;
use crate::output::number::sig;

/// The three written forms of a stiffness, as parsed (any may be absent).
pub(super) struct StiffnessKeys<'a, T> {
    pub(super) stiffness: Option<&'a Spanned<T>>,
    pub(super) static_stiffness: Option<&'a Spanned<T>>,
    pub(super) dynamic_stiffness: Option<&'a Spanned<RawDynamicStiffness<T>>>,
}

impl Validator<'_> {
    /// `max_instant_to_static` of a material: finite and > 1, default
    /// [`DEFAULT_MAX_INSTANT_TO_STATIC`].
    pub(super) fn instant_to_static_bound(&self, key: &str, b: Option<&Spanned<f64>>) -> Res<f64> {
        let Some(b) = b else {
            return Ok(DEFAULT_MAX_INSTANT_TO_STATIC);
        };
        let v = *b.get_ref();
        if !(v.is_finite() && v > 1.0) {
            return self.err(
                Some(b.span()),
                &format!("{key}.max_instant_to_static"),
                format!("the bound on c0/static = 1/(1 − ∫R) must be finite and > 1 (the instantaneous stiffness is never below the static one; default {DEFAULT_MAX_INSTANT_TO_STATIC}), got {v}"),
            );
        }
        Ok(v)
    }

    /// A given kernel against the material's `max_instant_to_static`, when the key is given.
    pub(super) fn check_instant_to_static(
        &self,
        key: &str,
        b: &Spanned<f64>,
        kernel: &RelaxationKernel,
    ) -> Res<()> {
        let bound = self.instant_to_static_bound(key, Some(b))?;
        let ratio = 1.0 / (1.0 - kernel.integral());
        if ratio > bound {
            return self.err(
                Some(b.span()),
                &format!("{key}.max_instant_to_static"),
                format!("the kernel's c0/static = 1/(1 − ∫R) = {} exceeds max_instant_to_static = {bound}: lower the kernel's ∫R or raise the bound", sig(ratio, 6)),
            );
        }
        Ok(())
    }

    /// Fit a material's kernel to its datasheet within `c0/static ≤ bound`; every rule is
    /// located at its list.
    pub(super) fn datasheet_fit(&self, key: &str, f: &Spanned<RawFit>, bound: f64) -> Res<Fit> {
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
        let mut sorted = hz.get_ref().clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return self.err(
                Some(hz.span()),
                &format!("{key}.fit.hz"),
                format!(
                    "datasheet frequencies must be distinct: {} Hz is given twice",
                    w[0]
                ),
            );
        }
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
        }
        if n == 0 {
            return self.err(
                Some(hz.span()),
                &format!("{key}.fit.hz"),
                "give at least one datasheet frequency",
            );
        }
        if n == 1 && r.loss_factor.is_none() {
            return self.err(
                Some(f.span()),
                &format!("{key}.fit.loss_factor"),
                FitError::SingleFrequencyNeedsLossFactor.to_string(),
            );
        }
        let sheet = Datasheet {
            hz: hz.get_ref().clone(),
            loss_factor: r.loss_factor.as_ref().map(|v| v.get_ref().clone()),
            dynamic_to_static: r.dynamic_to_static.as_ref().map(|v| v.get_ref().clone()),
        };
        fit_datasheet(&sheet, bound)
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
