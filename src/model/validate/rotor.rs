//! Rules of `[rotor]`, the speed programme (SPEC §1, §5): exactly one of `speed_hz` (> 0),
//! `run_up = { from_hz, to_hz, duration_s }` (speeds ≥ 0, not both 0 — `from_hz = 0` starts
//! from rest, `to_hz < from_hz` is a run-down; duration > 0) or `profile = [[t_s, hz], …]`
//! (the rules of [`crate::model::SpeedProfile`], each error at its point `rotor.profile[i]`,
//! counted from 1).

use std::ops::Range;

use toml::Spanned;

use super::{Res, Validator};
use crate::model::schema::RawRotor;
use crate::model::{ProfileError, Rotor, SpeedProfile};

/// What a valid `[rotor]` table holds.
const PROGRAMMES: &str = "`speed_hz = 50.0`, `run_up = { from_hz = 0.0, to_hz = 50.0, duration_s = 30.0 }` or `profile = [[0.0, 0.0], [20.0, 50.0], [40.0, 50.0], [60.0, 0.0]]`";

/// What a valid profile is.
const PROFILE_RULES: &str = "a profile is [[t_s, hz], …]: at least two points, the first at t_s = 0, times strictly increasing, speeds >= 0 Hz (held after the last point)";

impl Validator<'_> {
    fn non_negative(&self, v: &Spanned<f64>, key: &str, what: &str) -> Res<f64> {
        let x = *v.get_ref();
        if !(x.is_finite() && x >= 0.0) {
            return self.err(
                Some(v.span()),
                key,
                format!("{what} must be a finite number >= 0 (0 = at rest), got {x}"),
            );
        }
        Ok(x)
    }

    pub(super) fn rotor(&self, r: &Spanned<RawRotor>) -> Res<Rotor> {
        let raw = r.get_ref();
        let given: Vec<(&str, Range<usize>)> = [
            ("speed_hz", raw.speed_hz.as_ref().map(Spanned::span)),
            ("run_up", raw.run_up.as_ref().map(Spanned::span)),
            ("profile", raw.profile.as_ref().map(Spanned::span)),
        ]
        .into_iter()
        .filter_map(|(k, s)| s.map(|s| (k, s)))
        .collect();
        match given.as_slice() {
            [] => {
                return self.err(
                    Some(r.span()),
                    "rotor",
                    format!("[rotor] gives no speed programme: give one of {PROGRAMMES}"),
                )
            }
            [_] => {}
            [(first, _), (second, span), ..] => {
                return self.err(
                    Some(span.clone()),
                    &format!("rotor.{second}"),
                    format!("give exactly one speed programme, not both `{first}` and `{second}`: one of {PROGRAMMES}"),
                )
            }
        }
        if let Some(s) = &raw.speed_hz {
            return Ok(Rotor::Constant {
                speed_hz: self.positive(s, "rotor.speed_hz", "the rotor speed (Hz)")?,
            });
        }
        if let Some(u) = &raw.run_up {
            let v = u.get_ref();
            let from_hz =
                self.non_negative(&v.from_hz, "rotor.run_up.from_hz", "the start speed (Hz)")?;
            let to_hz =
                self.non_negative(&v.to_hz, "rotor.run_up.to_hz", "the final speed (Hz)")?;
            let duration_s = self.positive(
                &v.duration_s,
                "rotor.run_up.duration_s",
                "the run-up duration (s)",
            )?;
            if from_hz == 0.0 && to_hz == 0.0 {
                return self.err(
                    Some(v.to_hz.span()),
                    "rotor.run_up.to_hz",
                    "from_hz and to_hz are both 0 Hz: the rotor never turns; give a speed > 0 at one end (from_hz = 0 starts from rest, to_hz < from_hz is a run-down)",
                );
            }
            return Ok(Rotor::RunUp {
                from_hz,
                to_hz,
                duration_s,
            });
        }
        let p = raw
            .profile
            .as_ref()
            .expect("exactly one programme is given");
        let mut points = Vec::with_capacity(p.get_ref().len());
        for (i, pt) in p.get_ref().iter().enumerate() {
            match pt.get_ref().as_slice() {
                [t, f] => points.push((*t.get_ref(), *f.get_ref())),
                other => {
                    return self.err(
                        Some(pt.span()),
                        &format!("rotor.profile[{}]", i + 1),
                        format!(
                            "a point is two numbers [t_s, hz], got {} number{}: {PROFILE_RULES}",
                            other.len(),
                            if other.len() == 1 { "" } else { "s" }
                        ),
                    )
                }
            }
        }
        SpeedProfile::new(&points).map(Rotor::Profile).or_else(|e| {
            let point = match e {
                ProfileError::NotAPoint { point, .. }
                | ProfileError::NotIncreasing { point, .. }
                | ProfileError::NegativeSpeed { point, .. } => Some(point),
                ProfileError::FirstNotAtZero { .. } => Some(1),
                ProfileError::TooFewPoints { .. } | ProfileError::NeverTurns => None,
            };
            let (span, key) = match point {
                Some(k) => (p.get_ref()[k - 1].span(), format!("rotor.profile[{k}]")),
                None => (p.span(), "rotor.profile".to_string()),
            };
            self.err(Some(span), &key, format!("{e}: {PROFILE_RULES}"))
        })
    }
}
