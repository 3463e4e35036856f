//! Rules of `[levels]`, `[body]` and `[materials.*]`.

use nalgebra::{Matrix3, Vector3};
use toml::Spanned;

use super::{Res, Validator};
use crate::kernel::{KernelTerm, RelaxationKernel};
use crate::model::diagnostics::one_of;
use crate::model::schema::{RawBody, RawInertia, RawLevels, RawMaterial};
use crate::model::{Axis, Body, CaseError, LevelReference, Material, BODY_DOFS};

impl Validator<'_> {
    pub(super) fn levels(&self, raw: Option<RawLevels>) -> Res<LevelReference> {
        let mut l = LevelReference::default();
        let Some(raw) = raw else { return Ok(l) };
        if let Some(r) = &raw.reference_accel {
            l.reference_accel = self.positive(
                r,
                "levels.reference_accel",
                "the reference acceleration (m/s²)",
            )?;
        }
        if let Some(a) = &raw.amplitude {
            l.peak = match a.get_ref().as_str() {
                "peak" => true,
                "rms" => false,
                other => {
                    return self.err(
                        Some(a.span()),
                        "levels.amplitude",
                        format!(
                            "unknown amplitude \"{other}\": {}",
                            one_of(other, &["rms", "peak"])
                        ),
                    )
                }
            };
        }
        Ok(l)
    }

    pub(super) fn body(&self, b: Spanned<RawBody>) -> Res<Body> {
        let span = b.span();
        let b = b.into_inner();
        let Some(mass) = &b.mass else {
            return self.err(
                Some(span),
                "body.mass",
                "missing: the body mass in kg (finite, > 0)",
            );
        };
        let mass = self.positive(mass, "body.mass", "the body mass (kg)")?;
        let Some(inertia) = &b.inertia else {
            return self.err(
                Some(span),
                "body.inertia",
                "missing: principal moments [Jx, Jy, Jz] or a full 3×3 matrix (kg·m²)",
            );
        };
        let key = "body.inertia";
        let j = match inertia.get_ref() {
            RawInertia::Principal(p) => {
                let p: [f64; 3] = self.fixed_at(
                    p,
                    Some(inertia.span()),
                    key,
                    "[Jx, Jy, Jz] (principal moments, kg·m²) or a full 3×3 matrix [[..], [..], [..]]",
                )?;
                Matrix3::from_diagonal(&Vector3::from(p))
            }
            RawInertia::Full(m) => {
                if m.len() != 3 {
                    return self.err(
                        Some(inertia.span()),
                        key,
                        format!(
                            "expected exactly 3 rows of a 3×3 matrix [[..], [..], [..]] (kg·m²), got {} rows",
                            m.len()
                        ),
                    );
                }
                let mut rows = [[0.0; 3]; 3];
                for (i, (row, r)) in rows.iter_mut().zip(m).enumerate() {
                    *row = self.fixed_at(
                        r,
                        Some(inertia.span()),
                        key,
                        &format!("in row {} of the 3×3 matrix (kg·m²)", i + 1),
                    )?;
                }
                Matrix3::from_fn(|r, c| rows[r][c])
            }
        };
        if j.iter().any(|x| !x.is_finite()) {
            return self.err(
                Some(inertia.span()),
                key,
                "all inertia entries must be finite",
            );
        }
        let scale = j.abs().max();
        if (j - j.transpose()).abs().max() > 8.0 * f64::EPSILON * scale {
            return self.err(
                Some(inertia.span()),
                key,
                format!(
                    "the inertia matrix must be symmetric, got {:?}",
                    j.as_slice()
                ),
            );
        }
        let eig = j.symmetric_eigen().eigenvalues;
        let min = eig.min();
        if min.is_nan() || min <= 8.0 * f64::EPSILON * scale {
            return self.err(
                Some(inertia.span()),
                key,
                format!("the inertia must be positive definite (all principal moments > 0); its eigenvalues are {:.6e}, {:.6e}, {:.6e}", eig[0], eig[1], eig[2]),
            );
        }
        if let Some(msg) = inertia_violation([eig[0], eig[1], eig[2]]) {
            return self.err(Some(inertia.span()), key, msg);
        }
        let centre_of_mass = match &b.centre_of_mass {
            Some(c) => self.finite3(c, "body.centre_of_mass")?,
            None => Vector3::zeros(),
        };
        let dofs = match &b.dofs {
            None => (0..6).collect(),
            Some(list) => {
                let mut v = Vec::new();
                for d in list.get_ref() {
                    match BODY_DOFS.iter().position(|n| n == d.get_ref()) {
                        Some(i) if v.contains(&i) => {
                            return self.err(
                                Some(d.span()),
                                "body.dofs",
                                format!("coordinate \"{}\" is listed twice", d.get_ref()),
                            )
                        }
                        Some(i) => v.push(i),
                        None => {
                            return self.err(
                                Some(d.span()),
                                "body.dofs",
                                format!(
                                    "unknown coordinate \"{}\": {}",
                                    d.get_ref(),
                                    one_of(d.get_ref(), &BODY_DOFS)
                                ),
                            )
                        }
                    }
                }
                if v.is_empty() {
                    return self.err(
                        Some(list.span()),
                        "body.dofs",
                        "at least one body coordinate must be kept",
                    );
                }
                v.sort_unstable();
                v
            }
        };
        let vertical = match &b.vertical {
            None => Axis::default(),
            Some(v) => match Axis::from_name(v.get_ref()) {
                Some(a) => a,
                None => {
                    return self.err(
                        Some(v.span()),
                        "body.vertical",
                        format!(
                            "unknown vertical axis \"{}\": {} (default \"z\")",
                            v.get_ref(),
                            one_of(v.get_ref(), &["x", "y", "z"])
                        ),
                    )
                }
            },
        };
        Ok(Body {
            mass,
            inertia: j,
            centre_of_mass,
            dofs,
            vertical,
        })
    }

    pub(super) fn material_def(&self, name: &str, m: &Spanned<RawMaterial>) -> Res<Material> {
        let key = format!("materials.{name}");
        let r = m.get_ref();
        let kernel = match r.kernel.get_ref().as_str() {
            "elastic" => {
                for (v, k) in [(&r.a, "A"), (&r.alpha, "alpha"), (&r.beta, "beta")] {
                    if let Some(v) = v {
                        return self.err(Some(v.span()), &format!("{key}.{k}"), "an elastic material has no kernel parameters: remove the key or use kernel = \"rzhanitsyn-koltunov\"");
                    }
                }
                if let Some(f) = &r.fit {
                    return self.err(Some(f.span()), &format!("{key}.fit"), "an elastic material has nothing to fit: remove `fit` or use kernel = \"rzhanitsyn-koltunov\"");
                }
                if let Some(b) = &r.max_instant_to_static {
                    return self.err(Some(b.span()), &format!("{key}.max_instant_to_static"), "an elastic material has c0/static = 1: remove `max_instant_to_static` or use kernel = \"rzhanitsyn-koltunov\"");
                }
                self.refuse_terms_of_elastic(&key, r)?;
                RelaxationKernel::Elastic
            }
            "rzhanitsyn-koltunov" => {
                if let Some(kernel) = self.terms_kernel(&key, m)? {
                    let material = kernel.into_material(name);
                    if let Some(b) = &r.max_instant_to_static {
                        self.check_instant_to_static(&key, b, &material.kernel)?;
                    }
                    return Ok(material);
                }
                if let Some(f) = &r.fit {
                    for (v, k) in [(&r.a, "A"), (&r.alpha, "alpha"), (&r.beta, "beta")] {
                        if let Some(v) = v {
                            return self.err(Some(v.span()), &format!("{key}.{k}"), "give either `A`, `alpha`, `beta` or `fit = { hz, loss_factor, dynamic_to_static }`, not both: the fit sets the kernel parameters");
                        }
                    }
                    let bound =
                        self.instant_to_static_bound(&key, r.max_instant_to_static.as_ref())?;
                    let fit = self.datasheet_fit(&key, f, bound)?;
                    return Ok(Material {
                        name: name.to_string(),
                        kernel: fit.kernel,
                        fit: Some(fit),
                        prony: None,
                    });
                }
                let get = |v: &Option<Spanned<f64>>, k: &str| -> Res<Spanned<f64>> {
                    v.clone().ok_or_else(|| CaseError::invalid(self.path, self.text, Some(m.span()), format!("{key}.{k}"), "missing: the Rzhanitsyn–Koltunov kernel needs `A`, `alpha` and `beta` (R = A e^(−βt) t^(α−1)), or several `terms = [{ A, alpha, beta }, …]`, or a Prony series `prony = { g = [..], tau_s = [..] }`, or a datasheet `fit = { hz = [..], loss_factor = [..], dynamic_to_static = [..] }`".to_string()))
                };
                let (a, alpha, beta) = (
                    get(&r.a, "A")?,
                    get(&r.alpha, "alpha")?,
                    get(&r.beta, "beta")?,
                );
                let av = *a.get_ref();
                if !(av.is_finite() && av > 0.0) {
                    return self.err(
                        Some(a.span()),
                        &format!("{key}.A"),
                        format!("A must be finite and > 0, got {av}"),
                    );
                }
                let al = *alpha.get_ref();
                if !(al > 0.0 && al <= 1.0) {
                    return self.err(
                        Some(alpha.span()),
                        &format!("{key}.alpha"),
                        format!("alpha must satisfy 0 < alpha <= 1, got {al}"),
                    );
                }
                let be = *beta.get_ref();
                if !(be.is_finite() && be > 0.0) {
                    return self.err(Some(beta.span()), &format!("{key}.beta"), format!("beta must be finite and > 0 (the kernel must be integrable: ∫R = A·Γ(α)·β^(−α)), got {be}"));
                }
                let int = KernelTerm {
                    a: av,
                    alpha: al,
                    beta: be,
                }
                .integral();
                match RelaxationKernel::single(av, al, be) {
                    Ok(k) => k,
                    Err(_) => {
                        return self.err(
                            Some(m.span()),
                            &key,
                            format!("∫R = A·Γ(alpha)·beta^(−alpha) = {av}·{:.6}·{be}^(−{al}) = {int:.6} must be < 1 (the long-term stiffness would not be positive): lower A or raise beta", crate::kernel::gamma(al)),
                        );
                    }
                }
            }
            other => {
                return self.err(
                    Some(r.kernel.span()),
                    &format!("{key}.kernel"),
                    format!(
                        "unknown kernel \"{other}\": {}",
                        one_of(other, &["rzhanitsyn-koltunov", "elastic"])
                    ),
                );
            }
        };
        if let Some(b) = &r.max_instant_to_static {
            self.check_instant_to_static(&key, b, &kernel)?;
        }
        Ok(Material {
            name: name.to_string(),
            kernel,
            fit: None,
            prony: None,
        })
    }
}

/// The triangle inequality of principal moments `eig` (any order), or `None` when it holds:
/// the principal moments `J1 ≤ J2 ≤ J3` of the inertia about the centre of mass of any rigid
/// body satisfy `J3 ≤ J1 + J2` (`J1 + J2 − J3 = 2 ∫ ρ r3² dV ≥ 0`); equality is a flat body.
fn inertia_violation(eig: [f64; 3]) -> Option<String> {
    let mut j = eig;
    j.sort_by(f64::total_cmp);
    let slack = 1e-9 * j[2];
    (j[2] > j[0] + j[1] + slack).then(|| {
        format!(
            "the principal moments of inertia {:.6e}, {:.6e}, {:.6e} kg·m² are impossible for a rigid body: the largest must not exceed the sum of the other two ({:.6e} > {:.6e} + {:.6e} = {:.6e}); a flat body has equality",
            j[0], j[1], j[2], j[2], j[0], j[1], j[0] + j[1]
        )
    })
}
