//! The verdict knows its own accuracy (SPEC §7, issue 19 point 4): every judged figure of a
//! run-up summary — each axis's judged (band) maximum, the verdict's loudest level and its
//! margin to `limit_db` — carries an estimated error in dB, the sum of a time-step part and a
//! tracking part; a margin smaller than that error is **UNDECIDED**, with the remedy named.
//!
//! # Time step
//!
//! The step-error prediction `validate` uses (`crate::steady::step`, "Prediction"): Newmark's
//! average-acceleration rule and the product-trapezoidal memory integral put the discrete steady
//! state at order k, rotor speed f, `ω = 2πkf`, off the frequency domain's by `S δ` (relative),
//! `δ = (ωh)²/12`, with the channel's sensitivity `S` from
//! [`crate::steady::step::sensitivities`] (here relative to the channel's own amplitude, no
//! floor: the figure is that channel's level). The tracked level is an acceleration, and the
//! discrete acceleration of a sampled harmonic is `−ω̂² q` with `ω̂ = ω(1 + δ)`, so its
//! sensitivity is that of the point's displacement plus 2 (plus 1 for a velocity). With
//! `x = S δ` the level is off by at most `−20 log10(1 − x)` dB (`x` capped at 0.9: beyond, the
//! first-order prediction itself is not to be trusted and the error bar, 20 dB, says so). It is
//! evaluated at the figure's speed and order. The remedy `--dt X` brings `x` under the
//! margin's tenth: `X = √(12 x_t / S) / ω`, `x_t = 1 − 10^(−m/200)`, rounded down to 1, 2 or 5
//! times a power of ten. A run of the extrapolated scheme uses its own `x(h)`, order 4
//! ([`StepErrorModel`], `crate::steady::step`), for both the error and the remedy.
//!
//! # Tracking resolution
//!
//! A window of W revolutions on a ramp spans a speed change `Δf_s` (its steps' lowest to
//! highest speed), at order k an excitation span `Δf = k Δf_s` centred on `f_e = k f`. Near a
//! mode of natural frequency `f_m` and half-power bandwidth `B = 2·decay/2π = 2ζ f_m` (the
//! complex modes of [`crate::frequency::complex_modes`]) the quasi-steady response is one
//! pole, `H(f) ∝ 1/(f − f_m + iB/2) = (2/B) / (x + i)` with `x = (f − f_m)/(B/2)`. The
//! least-squares fit of `a cos kΦ + b sin kΦ` over whole revolutions returns the window
//! average of the complex amplitude, so the tracked amplitude is `|⟨H⟩|` over
//! `x ∈ [x_c − w, x_c + w]`, `x_c = (f_e − f_m)/(B/2)`, `w = Δf / B`:
//!
//! `⟨H⟩ / H(x_c) = ρ = (x_c + i)/(2w) · [ln(x_c + w + i) − ln(x_c − w + i)]`
//!
//! (both logarithms' arguments lie in the upper half-plane: no branch cut). At the resonance
//! (`x_c = 0`) `ρ = atan(w)/w`: the tracked peak is low by `−20 log10(atan r / r) ≈ 2.9 r²`
//! dB, `r = Δf/B` (0.18 dB at r = 1/4, 2.1 dB at r = 1). The tracking error of a figure is
//! `max_m |20 log10 |ρ_m||` over the modes ([`smear_db`], [`tracking_error_db`]) — the nearest
//! mode decides, a mode the channel does not see makes it conservative. At a hold `Δf = 0` and
//! the error is zero. The remedy names the window that brings it under the margin's tenth
//! (`window_rev N`, the span scaling with N on a ramp).
//!
//! # A passage
//!
//! The tracked maximum of a passage through a resonance is not at the resonance: the response
//! lags the sweep (its envelope builds up and decays over `1/decay`), so its maximum sits past
//! `f_m`, where the quasi-steady `ρ` of the figure's own centre would be small while the window
//! still smeared the resonance on the way. So a mode within the figure's excitation span plus
//! [`LAG_DECAYS`] decay times of sweep (`k · rate · 3/decay`, `rate` the speed change per
//! second over the window) counts at its resonance, `x_c = 0` ([`passage_error_db`]); others
//! at their distance. At a hold the span and the rate are zero: no tracking error.
//!
//! It bounds the tracker's smear of the response, not the physical difference between a fast
//! sweep and the steady state (the response of a fast passage is lower and later than the
//! steady-state peak: that is the response, tracked).
//!
//! # The verdict
//!
//! The figure's error is `e = e_step + e_tracking` (added: both can act the same way). With a
//! `limit_db` and margin `m = limit − L`: within if `m ≥ e`, over if `−m ≥ e`, else
//! **UNDECIDED** ([`VerdictState`]). The summary prints both parts; `/summary` carries
//! `verdict_state`, `verdict_error_db`, `verdict_step_error_db`, `verdict_tracking_error_db`,
//! `dt_s`, and per order, point and axis `<…>.error_db`.

use std::f64::consts::PI;

use num_complex::Complex64;

use super::summary::{Peak, RunUpSummary};
use super::tracking::{Adapted, WindowSpan};
use crate::channel::{ChannelId, Measure, Quantity};
use crate::frequency::{Channels, ComplexMode, FrequencyWorkspace};
use crate::model::Model;
use crate::output::AttrValue;
use crate::steady::step::sensitivities;
pub use crate::steady::step::StepErrorModel;

/// The largest predicted smear of an adapted window (dB; `r ≈ 0.19` at a resonance).
pub const MAX_SMEAR_DB: f64 = 0.1;

/// Fewest revolutions of an adapted window: the fit separates the order from its trend.
pub const MIN_WINDOW_REV: u32 = 2;

/// The largest `x = S δ` the step error is computed from (module docs).
const MAX_X: f64 = 0.9;

/// A mode as the tracker sees it: a pole at `f_hz` with a half-power bandwidth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModePole {
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Half-power bandwidth `2·decay/2π` (Hz).
    pub bandwidth_hz: f64,
}

impl ModePole {
    /// The poles of complex modes (those with a positive frequency and decay).
    pub fn from_modes(modes: &[ComplexMode]) -> Vec<ModePole> {
        modes
            .iter()
            .filter(|m| m.f_hz() > 0.0 && m.decay() > 0.0)
            .map(|m| ModePole {
                f_hz: m.f_hz(),
                bandwidth_hz: 2.0 * m.decay() / (2.0 * PI),
            })
            .collect()
    }
}

/// `|20 log10 |ρ||` (module docs): the smear (dB) of a window average over the excitation span
/// `span_hz` centred on `f_hz` through the single pole `pole`.
pub fn smear_db(f_hz: f64, span_hz: f64, pole: &ModePole) -> f64 {
    if !(span_hz > 0.0 && pole.bandwidth_hz > 0.0) {
        return 0.0;
    }
    let half = 0.5 * pole.bandwidth_hz;
    let xc = (f_hz - pole.f_hz) / half;
    let w = span_hz / pole.bandwidth_hz;
    let z = Complex64::new(xc, 1.0);
    let rho = if w < 1e-2 {
        // ⟨1/(x+i)⟩ = 1/z + w²/(3z³) + w⁴/(5z⁵) + w⁶/(7z⁷) + …: the logarithms cancel to ε/w² here
        let u = w * w / (z * z);
        1.0 + u / 3.0 + u * u / 5.0 + u * u * u / 7.0
    } else {
        z / (2.0 * w) * (Complex64::new(xc + w, 1.0).ln() - Complex64::new(xc - w, 1.0).ln())
    };
    (20.0 * rho.norm().log10()).abs()
}

/// The tracking error (dB) of a figure at excitation frequency `f_hz` over the excitation span
/// `span_hz`: the largest [`smear_db`] over `poles`, and the deciding mode's frequency.
pub fn tracking_error_db(f_hz: f64, span_hz: f64, poles: &[ModePole]) -> (f64, Option<f64>) {
    poles
        .iter()
        .map(|p| (smear_db(f_hz, span_hz, p), p.f_hz))
        .fold(
            (0.0, None),
            |best, (e, f)| {
                if e > best.0 {
                    (e, Some(f))
                } else {
                    best
                }
            },
        )
}

/// The tracking error (dB) of a tracked maximum at excitation frequency `f_hz` over the
/// excitation span `span_hz` on a sweep of `rate_hz_s` (module docs, "A passage"): a mode within
/// the span plus the response's lag (`LAG_DECAYS / decay` of sweep) of the figure counts at its
/// resonance (`x_c = 0`), any other as [`tracking_error_db`] does.
pub fn passage_error_db(
    f_hz: f64,
    span_hz: f64,
    rate_hz_s: f64,
    poles: &[ModePole],
) -> (f64, Option<f64>) {
    poles
        .iter()
        .map(|p| {
            let decay = PI * p.bandwidth_hz;
            let reach = span_hz + rate_hz_s.abs() * LAG_DECAYS / decay;
            let centre = if (f_hz - p.f_hz).abs() <= reach {
                p.f_hz
            } else {
                f_hz
            };
            (smear_db(centre, span_hz, p), p.f_hz)
        })
        .fold(
            (0.0, None),
            |best, (e, f)| {
                if e > best.0 {
                    (e, Some(f))
                } else {
                    best
                }
            },
        )
}

/// How many decay times (`1/decay`) a passage's tracked maximum may lag the resonance.
pub const LAG_DECAYS: f64 = 3.0;

/// The step error (dB) of a level with step sensitivity `s` at `omega` (rad/s), step `h` (s),
/// of Newmark's rule.
pub fn step_error_db(s: f64, omega: f64, h: f64) -> f64 {
    scheme_step_error_db(StepErrorModel::Newmark, s, omega, h)
}

/// [`step_error_db`] of a scheme (`model`, [`StepErrorModel`]).
pub fn scheme_step_error_db(model: StepErrorModel, s: f64, omega: f64, h: f64) -> f64 {
    let x = model.relative(s, omega, h).min(MAX_X);
    -20.0 * (1.0 - x).log10()
}

/// The step (s) that brings [`step_error_db`] to `target_db`, rounded down to 1, 2 or 5 times
/// a power of ten (Newmark's rule).
pub fn step_for(s: f64, omega: f64, target_db: f64) -> f64 {
    scheme_step_for(StepErrorModel::Newmark, s, omega, target_db)
}

/// [`step_for`] of a scheme.
pub fn scheme_step_for(model: StepErrorModel, s: f64, omega: f64, target_db: f64) -> f64 {
    let x = 1.0 - 10f64.powf(-target_db / 20.0);
    let h = model.step_for(s, omega, x);
    let p = 10f64.powf(h.log10().floor());
    let m = h / p;
    let lead = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    lead * p
}

/// The step sensitivity `S` of an observed point's tracked quantity `id` (acceleration or
/// velocity of a point along an axis) at order `order`, rotor speed `speed_hz` (module docs);
/// `None` when the channel is not one or the response is singular or zero.
pub fn step_sensitivity(model: &Model, id: ChannelId, order: u32, speed_hz: f64) -> Option<f64> {
    let derivative = match id.quantity {
        Quantity::Acceleration => 2.0,
        Quantity::Velocity => 1.0,
        Quantity::Displacement => 0.0,
        _ => return None,
    };
    let ch = Channels::new(model);
    let j = ch.position(ChannelId {
        quantity: Quantity::Displacement,
        measure: Measure::Harmonic,
        ..id
    })?;
    let f = f64::from(order) * speed_hz;
    let q = FrequencyWorkspace::new(model).solve(model, f, order)?;
    let y = ch.complex(model, 2.0 * PI * f, &q);
    if y[j].norm() == 0.0 || y[j].norm().is_nan() {
        return None;
    }
    let den: Vec<f64> = y.iter().map(|z| z.norm().max(f64::MIN_POSITIVE)).collect();
    let s = sensitivities(model, &ch, speed_hz, &[order], &[q], &[den]);
    let s = s[0][j];
    s.is_finite().then_some(s + derivative)
}

/// The estimated error of one judged figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureError {
    /// Load order.
    pub order: u32,
    /// Rotor speed of the figure (Hz).
    pub speed_hz: f64,
    /// The step sensitivity `S` (relative; module docs).
    pub sensitivity: f64,
    /// The time-step part (dB).
    pub step_db: f64,
    /// The tracking part (dB).
    pub tracking_db: f64,
    /// The window's rotor-speed span (Hz) and revolutions.
    pub span_hz: f64,
    /// Revolutions of the figure's window.
    pub revolutions: u32,
    /// The mode deciding the tracking part (Hz).
    pub mode_hz: Option<f64>,
}

impl FigureError {
    /// `step + tracking` (dB).
    pub fn total_db(&self) -> f64 {
        self.step_db + self.tracking_db
    }
}

/// Within, over, or undecided (module docs, "The verdict").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VerdictState {
    /// Under the limit by more than the error.
    Within,
    /// Over the limit by more than the error.
    Over,
    /// The margin is smaller than the error.
    Undecided,
}

impl VerdictState {
    /// `within`, `over`, `undecided`.
    pub fn name(self) -> &'static str {
        match self {
            VerdictState::Within => "within",
            VerdictState::Over => "over",
            VerdictState::Undecided => "undecided",
        }
    }
}

/// The accuracy of a run-up summary (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Accuracy {
    /// The run's time step (s).
    pub dt_s: f64,
    /// Per order, point and axis (the summary's order): the judged maximum's error.
    pub axes: Vec<(u32, ChannelId, Option<FigureError>)>,
    /// The verdict's loudest level's error.
    pub verdict: Option<FigureError>,
    /// Against `limit_db`.
    pub state: Option<VerdictState>,
    /// The step that would bring the step error under a tenth of the margin, when undecided
    /// and the step part matters.
    pub remedy_dt_s: Option<f64>,
    /// The window (revolutions) that would bring the tracking error under a tenth of the
    /// margin, when undecided and the tracking part matters (`Some(0)`: none does).
    pub remedy_window_rev: Option<u32>,
    /// The window rule's shortened windows, if any.
    pub adapted: Option<Adapted>,
    /// The longest window (revolutions).
    pub window_rev: u32,
    /// Whether windows adapt.
    pub adaptive: bool,
}

/// What [`Accuracy`] is assessed from: held by [`super::RunUp`] over the run.
#[derive(Debug, Clone)]
pub struct AccuracyContext {
    model: Model,
    dt_s: f64,
    poles: Vec<ModePole>,
    spans: Vec<WindowSpan>,
    /// How the step error scales with the step (the run's scheme).
    scheme: StepErrorModel,
}

impl AccuracyContext {
    /// The spans of the windows recorded so far (part of a run's saved state).
    pub fn spans(&self) -> &[WindowSpan] {
        &self.spans
    }

    /// Continue with the spans of a saved state.
    pub fn restore_spans(&mut self, spans: Vec<WindowSpan>) {
        self.spans = spans;
    }

    /// The context of a run of `model` at step `dt_s`, the modes' poles `poles` (Newmark's
    /// step error: [`Self::with_scheme`] for another).
    pub fn new(model: &Model, dt_s: f64, poles: Vec<ModePole>) -> AccuracyContext {
        AccuracyContext {
            model: model.clone(),
            dt_s,
            poles,
            spans: Vec::new(),
            scheme: StepErrorModel::Newmark,
        }
    }

    /// The same context with the step error of another scheme.
    pub fn with_scheme(self, scheme: StepErrorModel) -> AccuracyContext {
        AccuracyContext { scheme, ..self }
    }

    /// The modes' poles.
    pub fn poles(&self) -> &[ModePole] {
        &self.poles
    }

    /// A fitted window's span (in order).
    pub fn window(&mut self, span: WindowSpan) {
        if self.spans.last().is_none_or(|s| s.t != span.t) {
            self.spans.push(span);
        }
    }

    /// The span of the window centred nearest `t`.
    fn span_at(&self, t: f64) -> Option<WindowSpan> {
        let i = self.spans.partition_point(|s| s.t < t);
        [i.checked_sub(1), Some(i)]
            .into_iter()
            .flatten()
            .filter_map(|i| self.spans.get(i))
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .copied()
    }

    /// The error of a figure `p` of channel `id` at `order`.
    pub fn figure(&self, id: ChannelId, order: u32, p: Peak) -> Option<FigureError> {
        let sensitivity = step_sensitivity(&self.model, id, order, p.speed_hz)?;
        let omega = 2.0 * PI * f64::from(order) * p.speed_hz;
        let span = self.span_at(p.t);
        let (span_hz, revolutions) =
            span.map_or((0.0, 0), |s| (s.speed_hi_hz - s.speed_lo_hz, s.revolutions));
        let k = f64::from(order);
        let rate = if revolutions > 0 {
            span_hz * p.speed_hz / f64::from(revolutions)
        } else {
            0.0
        };
        let (tracking_db, mode_hz) =
            passage_error_db(k * p.speed_hz, k * span_hz, k * rate, &self.poles);
        Some(FigureError {
            order,
            speed_hz: p.speed_hz,
            sensitivity,
            step_db: scheme_step_error_db(self.scheme, sensitivity, omega, self.dt_s),
            tracking_db,
            span_hz,
            revolutions,
            mode_hz,
        })
    }

    /// The accuracy of `summary` (module docs).
    pub fn assess(
        &self,
        summary: &RunUpSummary,
        window_rev: u32,
        adaptive: bool,
        adapted: Option<Adapted>,
    ) -> Accuracy {
        let banded = summary.evaluation.band_hz.is_some();
        let axes = summary
            .orders
            .iter()
            .flat_map(|o| {
                o.axes.iter().map(move |a| {
                    let e = a
                        .judged_level(banded)
                        .and_then(|p| self.figure(a.id, o.order, p));
                    (o.order, a.id, e)
                })
            })
            .collect::<Vec<_>>();
        let verdict = summary.loudest().and_then(|(k, a, _)| {
            axes.iter()
                .find(|(o, id, _)| *o == k && *id == a.id)
                .and_then(|x| x.2)
        });
        let limit = summary.evaluation.limit_db;
        let loudest = summary.loudest().map(|x| x.2);
        let (mut state, mut remedy_dt_s, mut remedy_window_rev) = (None, None, None);
        if let (Some(limit), Some(p)) = (limit, loudest) {
            let m = limit - p.value;
            let e = verdict.map_or(0.0, |e| e.total_db());
            state = Some(if m >= e {
                VerdictState::Within
            } else if -m >= e {
                VerdictState::Over
            } else {
                VerdictState::Undecided
            });
            if state == Some(VerdictState::Undecided) {
                if let Some(fe) = verdict {
                    let target = (m.abs() / 10.0).max(0.005);
                    if fe.step_db > target {
                        let omega = 2.0 * PI * f64::from(fe.order) * fe.speed_hz;
                        remedy_dt_s =
                            Some(scheme_step_for(self.scheme, fe.sensitivity, omega, target));
                    }
                    if fe.tracking_db > target && fe.revolutions > 0 {
                        let k = f64::from(fe.order);
                        let n = (1..fe.revolutions).rev().find(|&n| {
                            let span = fe.span_hz * f64::from(n) / f64::from(fe.revolutions);
                            let rate = span * fe.speed_hz / f64::from(n);
                            passage_error_db(k * fe.speed_hz, k * span, k * rate, &self.poles).0
                                <= target
                        });
                        remedy_window_rev = Some(n.unwrap_or(0));
                    }
                }
            }
        }
        Accuracy {
            dt_s: self.dt_s,
            axes,
            verdict,
            state,
            remedy_dt_s,
            remedy_window_rev,
            adapted,
            window_rev,
            adaptive,
        }
    }
}

/// `5e-4` style.
fn short(x: f64) -> String {
    format!("{x:e}")
}

impl Accuracy {
    /// The verdict's error bar in words: `± 1.20 dB (time step 5e-4 s: ±1.10 dB; tracking
    /// ±0.10 dB)`.
    pub fn error_bar(&self) -> Option<String> {
        let e = self.verdict?;
        Some(format!(
            "± {:.2} dB (time step {} s: ±{:.2} dB; tracking{}: ±{:.2} dB)",
            e.total_db(),
            short(self.dt_s),
            e.step_db,
            if e.span_hz > 0.0 {
                format!(
                    " over {} revolutions spanning {:.3} Hz",
                    e.revolutions, e.span_hz
                )
            } else {
                String::new()
            },
            e.tracking_db
        ))
    }

    /// The remedy of an undecided verdict in words.
    pub fn remedy(&self) -> String {
        let mut r = Vec::new();
        if let Some(h) = self.remedy_dt_s {
            r.push(format!("rerun with --dt {}", short(h)));
        }
        match self.remedy_window_rev {
            Some(0) => r.push(
                "slow the speed programme there: even 1 revolution smears more than the margin"
                    .to_string(),
            ),
            Some(n) => r.push(format!("set [evaluation] window_rev = {n}")),
            None => {}
        }
        if r.is_empty() {
            "the margin is within the error bar".into()
        } else {
            r.join(" and ")
        }
    }

    /// The line on the windows: how the adaptive rule shortened them (or that `window_rev`
    /// smears, without the rule).
    pub fn windows_line(&self) -> Option<String> {
        let a = self.adapted?;
        Some(format!(
            "tracking windows: {} revolutions, shortened to {}-{} revolutions on {:.2}-{:.2} s ({} windows) where {} would span {:.3} Hz of speed near the {:.2} Hz mode (smear {:.2} dB > {} dB)",
            self.window_rev,
            a.min_rev,
            a.max_rev,
            a.t_first,
            a.t_last,
            a.windows,
            self.window_rev,
            a.full_span_hz,
            a.mode_hz,
            a.full_smear_db,
            MAX_SMEAR_DB
        ))
    }

    /// The `/summary` attributes (module docs).
    pub fn attrs(&self, summary: &RunUpSummary) -> Vec<(String, AttrValue)> {
        let mut v: Vec<(String, AttrValue)> = vec![("dt_s".into(), self.dt_s.into())];
        if let Some(s) = self.state {
            v.push(("verdict_state".into(), s.name().into()));
        }
        let e = self.verdict;
        for (key, x) in [
            ("verdict_error_db", e.map(|e| e.total_db())),
            ("verdict_step_error_db", e.map(|e| e.step_db)),
            ("verdict_tracking_error_db", e.map(|e| e.tracking_db)),
        ] {
            v.push((key.into(), x.unwrap_or(f64::NAN).into()));
        }
        if let Some(h) = self.remedy_dt_s {
            v.push(("remedy_dt_s".into(), h.into()));
        }
        if let Some(n) = self.remedy_window_rev {
            v.push(("remedy_window_rev".into(), AttrValue::U64(u64::from(n))));
        }
        v.push((
            "window_adaptive".into(),
            AttrValue::U64(u64::from(self.adaptive)),
        ));
        if let Some(a) = self.adapted {
            v.push(("windows_shortened".into(), AttrValue::U64(a.windows)));
            v.push((
                "windows_min_rev".into(),
                AttrValue::U64(u64::from(a.min_rev)),
            ));
            v.push(("windows_shortened_from_s".into(), a.t_first.into()));
            v.push(("windows_shortened_to_s".into(), a.t_last.into()));
            v.push(("windows_shortened_mode_hz".into(), a.mode_hz.into()));
        }
        for o in &summary.orders {
            for a in &o.axes {
                let e = self
                    .axes
                    .iter()
                    .find(|(k, id, _)| *k == o.order && *id == a.id)
                    .and_then(|x| x.2);
                if let Some(e) = e {
                    let k = format!("order{}.{}", o.order, a.name());
                    v.push((format!("{k}.error_db"), e.total_db().into()));
                    v.push((format!("{k}.step_error_db"), e.step_db.into()));
                    v.push((format!("{k}.tracking_error_db"), e.tracking_db.into()));
                }
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the resonance the smear is `−20 log10(atan r / r)` (module docs), checked against a
    /// direct numerical average of `1/(x + i)` (midpoint rule, 20 000 points: error ~1e−9);
    /// off resonance the same average.
    #[test]
    fn smear_is_the_window_average_of_one_pole() {
        let pole = ModePole {
            f_hz: 10.0,
            bandwidth_hz: 0.4,
        };
        for (fe, span) in [
            (10.0, 0.1),
            (10.0, 0.4),
            (10.0, 1.6),
            (10.3, 0.4),
            (9.0, 2.0),
        ] {
            let (xc, w) = ((fe - 10.0) / 0.2, span / 0.4);
            let n = 20000;
            let mut sum = Complex64::new(0.0, 0.0);
            for i in 0..n {
                let x = xc - w + (i as f64 + 0.5) * 2.0 * w / n as f64;
                sum += 1.0 / Complex64::new(x, 1.0);
            }
            let rho = sum / n as f64 * Complex64::new(xc, 1.0);
            let want = (20.0 * rho.norm().log10()).abs();
            let got = smear_db(fe, span, &pole);
            assert!((got - want).abs() < 1e-6, "{fe} {span}: {got} vs {want}");
            if fe == 10.0 {
                let r: f64 = span / 0.4;
                let closed = -20.0 * (r.atan() / r).log10();
                assert!((got - closed).abs() < 1e-9);
            }
        }
        assert_eq!(smear_db(10.0, 0.0, &pole), 0.0);
        // the series branch (w < 1e-2) and the logarithm agree with the closed form there
        for w in [0.99e-2, 1.01e-2, 1e-3] {
            let got = smear_db(10.0, 0.4 * w, &pole);
            let closed = -20.0 * (w.atan() / w).log10();
            assert!(
                (got - closed).abs() < 1e-9 * closed.max(1e-6),
                "{w}: {got} vs {closed}"
            );
        }
    }

    /// The remedy step brings the predicted error to the target (rounded down: at or under).
    #[test]
    fn step_for_inverts_the_step_error() {
        let (s, w) = (40.0, 2.0 * PI * 50.0);
        for target in [0.01, 0.1, 1.0] {
            let h = step_for(s, w, target);
            let e = step_error_db(s, w, h);
            assert!(e <= target && e > target / 7.0, "{target}: {h} gives {e}");
        }
    }
}
