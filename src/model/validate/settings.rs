//! Rules of `[response]`, `[time]` and `[evaluation]`.

use toml::Spanned;

use super::{Res, Validator};
use crate::model::diagnostics::one_of;
use crate::model::schema::{RawEvaluation, RawResponse, RawTime};
use crate::model::{Evaluation, ResponseGrid, Rotor};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep, Tolerance};

impl Validator<'_> {
    pub(super) fn response(&self, r: Option<&Spanned<RawResponse>>) -> Res<ResponseGrid> {
        let mut g = ResponseGrid {
            from_hz: 1.0,
            to_hz: 100.0,
            points: 991,
        };
        let Some(r) = r else { return Ok(g) };
        let raw = r.get_ref();
        if let Some(f) = &raw.from_hz {
            g.from_hz = self.positive(f, "response.from_hz", "the lowest frequency (Hz)")?;
        }
        if let Some(f) = &raw.to_hz {
            g.to_hz = self.positive(f, "response.to_hz", "the highest frequency (Hz)")?;
        }
        if let Some(p) = &raw.points {
            if !(1..=10_000_000).contains(p.get_ref()) {
                return self.err(
                    Some(p.span()),
                    "response.points",
                    format!(
                        "points must be a whole number from 1 to 10000000, got {}",
                        p.get_ref()
                    ),
                );
            }
            g.points = *p.get_ref() as usize;
        }
        if g.to_hz < g.from_hz {
            // point at the value given in the file (to_hz, else from_hz)
            let at = raw
                .to_hz
                .as_ref()
                .or(raw.from_hz.as_ref())
                .map(Spanned::span);
            return self.err(
                at,
                "response.to_hz",
                format!("to_hz = {} must be >= from_hz = {}", g.to_hz, g.from_hz),
            );
        }
        Ok(g)
    }

    /// `[time]`; the default duration is the programme's last change of speed (the end of a
    /// run-up, the last point of a profile) plus a 10 s hold; 10 s at a constant speed or
    /// without a programme.
    pub(super) fn time(
        &self,
        t: Option<&Spanned<RawTime>>,
        rotor: Option<&Rotor>,
    ) -> Res<TimeSettings> {
        let mut dt = TimeSettings::default().dt();
        let mut duration = rotor.map_or(0.0, Rotor::settled_from_s) + 10.0;
        let mut fast = true;
        let mut tolerance = Tolerance::DEFAULT;
        let mut every = 10;
        if let Some(t) = t {
            let raw = t.get_ref();
            if let Some(v) = &raw.dt {
                dt = match TimeStep::new(*v.get_ref()) {
                    Ok(h) => h,
                    Err(_) => {
                        return self.err(
                            Some(v.span()),
                            "time.dt",
                            format!(
                                "the time step (s) must be a finite number > 0, got {}",
                                v.get_ref()
                            ),
                        )
                    }
                };
            }
            if let Some(v) = &raw.duration {
                duration = self.positive(v, "time.duration", "the simulated duration (s)")?;
            }
            if let Some(h) = &raw.history {
                fast = match h.get_ref().as_str() {
                    "fast" => true,
                    "direct" => false,
                    other => {
                        return self.err(
                            Some(h.span()),
                            "time.history",
                            format!(
                                "unknown history \"{other}\": {}",
                                one_of(other, &["fast", "direct"])
                            ),
                        )
                    }
                };
            }
            if let Some(v) = &raw.tolerance {
                let x = *v.get_ref();
                tolerance = match Tolerance::new(x) {
                    Ok(t) => t,
                    Err(_) => return self.err(Some(v.span()), "time.tolerance", format!("tolerance must satisfy 1e-15 < tolerance < 0.1 (relative kernel error of the fast history, default 1e-10), got {x}")),
                };
            }
            if let Some(v) = &raw.every {
                if !(1..=1_000_000_000).contains(v.get_ref()) {
                    return self.err(
                        Some(v.span()),
                        "time.every",
                        format!("every must be a whole number >= 1, got {}", v.get_ref()),
                    );
                }
                every = *v.get_ref() as usize;
            }
        }
        let history = if fast {
            HistoryMethod::Fast(tolerance)
        } else {
            HistoryMethod::Direct
        };
        TimeSettings::new(dt, duration, history, every).map_err(|e| {
            crate::model::CaseError::invalid(
                self.path,
                self.text,
                t.map(Spanned::span),
                "time",
                e.to_string(),
            )
        })
    }

    pub(super) fn evaluation(&self, e: Option<&Spanned<RawEvaluation>>) -> Res<Evaluation> {
        let mut ev = Evaluation::default();
        let Some(e) = e else { return Ok(ev) };
        let raw = e.get_ref();
        if let Some(b) = &raw.band_hz {
            match b.get_ref().as_slice() {
                [lo, hi] if lo.is_finite() && hi.is_finite() && *lo >= 0.0 && lo < hi => {
                    ev.band_hz = Some((*lo, *hi));
                }
                v => {
                    return self.err(
                        Some(b.span()),
                        "evaluation.band_hz",
                        format!("the operating speed band must be [lo, hi] in Hz with 0 <= lo < hi, got {v:?}"),
                    )
                }
            }
        }
        if let Some(l) = &raw.limit_db {
            let x = *l.get_ref();
            if !x.is_finite() {
                return self.err(
                    Some(l.span()),
                    "evaluation.limit_db",
                    format!("the allowed level must be a finite number of dB, got {x}"),
                );
            }
            ev.limit_db = Some(x);
        }
        if let Some(z) = &raw.zones_mm_s {
            match z.get_ref().as_slice() {
                [a, b, c]
                    if [a, b, c].iter().all(|x| x.is_finite() && **x > 0.0) && a < b && b < c =>
                {
                    ev.zones_mm_s = [*a, *b, *c];
                }
                v => {
                    return self.err(
                        Some(z.span()),
                        "evaluation.zones_mm_s",
                        format!("the velocity zone boundaries A/B, B/C, C/D must be three positive, strictly increasing numbers in mm/s RMS (default [1.4, 2.8, 4.5], ISO 10816-1), got {v:?}"),
                    )
                }
            }
        }
        if let Some(w) = &raw.window_rev {
            if !(1..=1_000_000).contains(w.get_ref()) {
                return self.err(
                    Some(w.span()),
                    "evaluation.window_rev",
                    format!(
                        "the order-tracking window must be a whole number of revolutions from 1 to 1000000 (default 8), got {}",
                        w.get_ref()
                    ),
                );
            }
            ev.window_rev = *w.get_ref() as u32;
        }
        Ok(ev)
    }
}
