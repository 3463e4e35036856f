//! Rules of `[[absorber]]`: masses, tuning or stiffness, damping, clearance, one value per stage.

use toml::Spanned;

use super::datasheet::{instantaneous, StiffnessKeys};
use super::{Res, Validator};
use crate::kernel::RelaxationKernel;
use crate::model::absorber::tuned_stiffness;
use crate::model::schema::RawAbsorber;
use crate::model::{Absorber, AbsorberStage, Material, StageTuning, StiffnessForm};

impl Validator<'_> {
    pub(super) fn absorber(
        &self,
        i: usize,
        a: &Spanned<RawAbsorber>,
        materials: &[Material],
        mat_names: &[String],
    ) -> Res<Absorber> {
        let key = format!("absorber[{}]", i + 1);
        let r = a.get_ref();
        let name = self.name(
            r.name.as_ref(),
            &format!("{key}.name"),
            format!("absorber{}", i + 1),
        )?;
        let at = self.finite3(&r.at, &format!("{key}.at"))?;
        let axis = self.axis(&r.axis, &format!("{key}.axis"))?;
        let material = self.material(r.material.as_ref(), mat_names, &format!("{key}.material"))?;
        let kernel = material.map_or(RelaxationKernel::Elastic, |m| materials[m].kernel);
        let masses = r.mass.get_ref();
        if masses.is_empty() {
            return self.err(
                Some(r.mass.span()),
                &format!("{key}.mass"),
                "give one mass per stage, e.g. [9.0] or [4.5, 4.5] (kg)",
            );
        }
        if let Some(m) = masses.iter().find(|m| !(m.is_finite() && **m > 0.0)) {
            return self.err(
                Some(r.mass.span()),
                &format!("{key}.mass"),
                format!("every stage mass must be finite and > 0 kg, got {m}"),
            );
        }
        let n = masses.len();
        let check_len = |v: &Spanned<Vec<f64>>, k: &str| -> Res<()> {
            if v.get_ref().len() != n {
                return self.err(
                    Some(v.span()),
                    &format!("{key}.{k}"),
                    format!(
                        "`{k}` has {} values but `mass` has {n} stages: give one value per stage",
                        v.get_ref().len()
                    ),
                );
            }
            Ok(())
        };
        let any_stiffness = r
            .stiffness
            .as_ref()
            .map(Spanned::span)
            .or(r.static_stiffness.as_ref().map(Spanned::span))
            .or(r.dynamic_stiffness.as_ref().map(Spanned::span));
        let tunings: Vec<(f64, StageTuning, StiffnessForm)> = match (&r.tuned_hz, any_stiffness) {
            (Some(_), Some(s)) => return self.err(Some(s), &format!("{key}.{}", if r.stiffness.is_some() { "stiffness" } else if r.static_stiffness.is_some() { "static_stiffness" } else { "dynamic_stiffness" }), "give either `tuned_hz` or `stiffness`, not both (nor `static_stiffness` or `dynamic_stiffness` with `tuned_hz`)"),
            (None, None) => return self.err(Some(a.span()), &format!("{key}.tuned_hz"), "missing: give `tuned_hz = [..]` (Hz) or `stiffness = [..]` (N/m), or `static_stiffness = [..]` or `dynamic_stiffness = { hz, value = [..] }`, one value per stage"),
            (Some(t), None) => {
                check_len(t, "tuned_hz")?;
                let mut v = Vec::new();
                for (f, m) in t.get_ref().iter().zip(masses) {
                    if !(f.is_finite() && *f > 0.0) {
                        return self.err(Some(t.span()), &format!("{key}.tuned_hz"), format!("tuning frequencies must be finite and > 0 Hz, got {f}"));
                    }
                    v.push((tuned_stiffness(&kernel, *m, *f), StageTuning::TunedHz(*f), StiffnessForm::Instantaneous));
                }
                v
            }
            (None, Some(_)) => {
                let (s, form) = self.stiffness_form(
                    &key,
                    a.span(),
                    StiffnessKeys {
                        stiffness: r.stiffness.as_ref(),
                        static_stiffness: r.static_stiffness.as_ref(),
                        dynamic_stiffness: r.dynamic_stiffness.as_ref(),
                    },
                    "`stiffness = [..]` (N/m)",
                )?;
                let k = match form {
                    StiffnessForm::Dynamic { .. } => "dynamic_stiffness.value".to_string(),
                    f => f.key().to_string(),
                };
                check_len(s, &k)?;
                if let Some(x) = s.get_ref().iter().find(|k| !(k.is_finite() && **k > 0.0)) {
                    return self.err(Some(s.span()), &format!("{key}.{k}"), format!("stage stiffness must be finite and > 0 N/m, got {x}"));
                }
                instantaneous(form, &kernel, s.get_ref().iter().copied())
                    .into_iter()
                    .map(|c0| (c0, StageTuning::Stiffness, form))
                    .collect()
            }
        };
        let damping = match &r.damping {
            Some(d) => {
                check_len(d, "damping")?;
                if let Some(x) = d.get_ref().iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                    return self.err(
                        Some(d.span()),
                        &format!("{key}.damping"),
                        format!("stage damping must be finite and >= 0 N·s/m, got {x}"),
                    );
                }
                d.get_ref().clone()
            }
            None => vec![0.0; n],
        };
        let stages = masses
            .iter()
            .zip(tunings)
            .zip(damping)
            .map(|((m, (k, t, form)), d)| AbsorberStage {
                mass: *m,
                stiffness: k,
                damping: d,
                tuning: t,
                stiffness_form: form,
            })
            .collect();
        let clearance_m = match &r.clearance_m {
            Some(c) if !(c.get_ref().is_finite() && *c.get_ref() > 0.0) => {
                return self.err(
                    Some(c.span()),
                    &format!("{key}.clearance_m"),
                    format!(
                        "the end-stop clearance must be a finite number > 0 m (the stroke every stage may make), got {}",
                        c.get_ref()
                    ),
                )
            }
            Some(c) => Some(*c.get_ref()),
            None => None,
        };
        Ok(Absorber {
            name,
            at,
            axis,
            stages,
            material,
            clearance_m,
        })
    }
}
