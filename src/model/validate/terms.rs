//! Kernels of several terms and Prony series of a material (SPEC §1 "several terms", §5):
//!
//! * `terms = [{ A = …, alpha = …, beta = … }, …]`: `R(t) = Σᵢ Aᵢ e^{−βᵢt} t^{αᵢ−1}`, each
//!   term with `A > 0`, `0 < α ≤ 1`, `β > 0`, and `∫R = Σ Aᵢ Γ(αᵢ) βᵢ^{−αᵢ} < 1` (the
//!   single-term keys `A`, `alpha`, `beta` stay the one-term case);
//! * `prony = { g = [..], tau_s = [..] }`: `G(t)/G₀ = 1 − Σ gᵢ (1 − e^{−t/τᵢ})`, exactly the
//!   terms `αᵢ = 1`, `Aᵢ = gᵢ/τᵢ`, `βᵢ = 1/τᵢ` ([`crate::kernel::prony`]); `g > 0`, `τ > 0`,
//!   equal lengths, `Σ g < 1`.
//!
//! Each form excludes the others (and `fit`); every refusal names the key of the offending
//! value (`materials.<m>.terms[i].alpha`, `materials.<m>.prony.tau_s`) at its line and column.

use toml::Spanned;

use super::{Res, Validator};
use crate::kernel::prony::{PronyError, PronySeries};
use crate::kernel::{KernelError, KernelTerm, RelaxationKernel};
use crate::model::schema::RawMaterial;
use crate::model::{CaseError, Material};

/// A material's kernel from `terms` or `prony`.
pub(super) struct TermsKernel {
    kernel: RelaxationKernel,
    prony: Option<PronySeries>,
}

impl TermsKernel {
    pub(super) fn into_material(self, name: &str) -> Material {
        Material {
            name: name.to_string(),
            kernel: self.kernel,
            fit: None,
            prony: self.prony,
        }
    }
}

impl Validator<'_> {
    /// An elastic material has neither `terms` nor `prony`.
    pub(super) fn refuse_terms_of_elastic(&self, key: &str, r: &RawMaterial) -> Res<()> {
        if let Some(t) = &r.terms {
            return self.err(Some(t.span()), &format!("{key}.terms"), "an elastic material has no kernel terms: remove `terms` or use kernel = \"rzhanitsyn-koltunov\"");
        }
        if let Some(p) = &r.prony {
            return self.err(Some(p.span()), &format!("{key}.prony"), "an elastic material has no Prony series: remove `prony` or use kernel = \"rzhanitsyn-koltunov\"");
        }
        Ok(())
    }

    /// The kernel of `terms` or `prony` if the material gives one (`None`: neither is given).
    pub(super) fn terms_kernel(
        &self,
        key: &str,
        m: &Spanned<RawMaterial>,
    ) -> Res<Option<TermsKernel>> {
        let r = m.get_ref();
        let (form, form_key) = match (&r.terms, &r.prony) {
            (None, None) => return Ok(None),
            (Some(_), Some(p)) => return self.err(
                Some(p.span()),
                &format!("{key}.prony"),
                "give either `terms` or `prony`, not both (a Prony series is a set of α = 1 terms)",
            ),
            (Some(_), None) => ("terms", "terms = [{ A, alpha, beta }, …]"),
            (None, Some(_)) => ("prony", "prony = { g, tau_s }"),
        };
        for (v, k) in [(&r.a, "A"), (&r.alpha, "alpha"), (&r.beta, "beta")] {
            if let Some(v) = v {
                return self.err(
                    Some(v.span()),
                    &format!("{key}.{k}"),
                    format!(
                        "give either `A`, `alpha`, `beta` (one term) or `{form_key}`, not both"
                    ),
                );
            }
        }
        if let Some(f) = &r.fit {
            return self.err(
                Some(f.span()),
                &format!("{key}.fit"),
                format!("give either `fit` or `{form_key}`, not both: the fit sets the kernel"),
            );
        }
        match form {
            "terms" => self.kernel_terms(key, r.terms.as_ref().expect("terms given")),
            _ => self.prony_series(key, r.prony.as_ref().expect("prony given")),
        }
        .map(Some)
    }

    fn kernel_terms(
        &self,
        key: &str,
        terms: &Spanned<Vec<Spanned<crate::model::schema::RawTerm>>>,
    ) -> Res<TermsKernel> {
        let tkey = format!("{key}.terms");
        if terms.get_ref().is_empty() {
            return self.err(Some(terms.span()), &tkey, "needs at least one term { A, alpha, beta } (an elastic material is kernel = \"elastic\")");
        }
        let mut out = Vec::with_capacity(terms.get_ref().len());
        for (i, t) in terms.get_ref().iter().enumerate() {
            let raw = t.get_ref();
            let get = |v: &Option<Spanned<f64>>, k: &str| -> Res<Spanned<f64>> {
                v.clone().ok_or_else(|| {
                    CaseError::invalid(
                        self.path,
                        self.text,
                        Some(t.span()),
                        format!("{tkey}[{i}].{k}"),
                        "missing: every term needs `A`, `alpha` and `beta` (Aᵢ e^(−βᵢt) t^(αᵢ−1))",
                    )
                })
            };
            let (a, alpha, beta) = (
                get(&raw.a, "A")?,
                get(&raw.alpha, "alpha")?,
                get(&raw.beta, "beta")?,
            );
            let term = KernelTerm {
                a: *a.get_ref(),
                alpha: *alpha.get_ref(),
                beta: *beta.get_ref(),
            };
            if let Err(e) = term.check(i) {
                let (span, k) = match e {
                    KernelError::Amplitude { .. } => (a.span(), "A"),
                    KernelError::Exponent { .. } => (alpha.span(), "alpha"),
                    _ => (beta.span(), "beta"),
                };
                return self.err(Some(span), &format!("{tkey}[{i}].{k}"), e.to_string());
            }
            out.push(term);
        }
        match RelaxationKernel::from_terms(out) {
            Ok(kernel) => Ok(TermsKernel {
                kernel,
                prony: None,
            }),
            Err(e) => self.err(Some(terms.span()), &tkey, e.to_string()),
        }
    }

    fn prony_series(
        &self,
        key: &str,
        p: &Spanned<crate::model::schema::RawProny>,
    ) -> Res<TermsKernel> {
        let pkey = format!("{key}.prony");
        let raw = p.get_ref();
        let get = |v: &Option<Spanned<Vec<Spanned<f64>>>>, k: &str| {
            v.clone().ok_or_else(|| {
                CaseError::invalid(
                    self.path,
                    self.text,
                    Some(p.span()),
                    format!("{pkey}.{k}"),
                    "missing: a Prony series needs `g` (relative moduli) and `tau_s` (relaxation times, s), G(t)/G₀ = 1 − Σ gᵢ (1 − e^(−t/τᵢ))",
                )
            })
        };
        let (g, tau) = (get(&raw.g, "g")?, get(&raw.tau_s, "tau_s")?);
        let values = |v: &Spanned<Vec<Spanned<f64>>>| -> Vec<f64> {
            v.get_ref().iter().map(|x| *x.get_ref()).collect()
        };
        let series = PronySeries::new(values(&g), values(&tau)).map_err(|e| {
            let (span, k) = match &e {
                PronyError::Lengths { .. } => (tau.span(), "tau_s"),
                PronyError::Modulus { index, .. } => (g.get_ref()[*index].span(), "g"),
                PronyError::Time { index, .. } => (tau.get_ref()[*index].span(), "tau_s"),
                _ => (g.span(), "g"),
            };
            CaseError::invalid(
                self.path,
                self.text,
                Some(span),
                format!("{pkey}.{k}"),
                e.to_string(),
            )
        })?;
        let kernel = series.kernel().map_err(|e| {
            CaseError::invalid(
                self.path,
                self.text,
                Some(p.span()),
                pkey.clone(),
                e.to_string(),
            )
        })?;
        Ok(TermsKernel {
            kernel,
            prony: Some(series),
        })
    }
}
