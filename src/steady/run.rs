//! One time-domain run to the steady state at one step: from rest or from the scheme's own
//! steady state ([`super`], "Start"), fitted over consecutive windows until the transient is
//! confirmed to have died out ([`super`], "Settle time"), every channel judged against its own
//! error denominator; and the runs at `2h` and `h` of the step's verification from shared
//! levels ([`steady_runs`]).

use std::f64::consts::PI;

use super::channels::{Channels, Sampler};
use super::{FitResult, HarmonicFit, ValidateError};
use crate::model::{Model, Rotor};
use crate::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};
use crate::time::extrapolation::Extrapolation;
use crate::time::{Integrator, State};

/// What the run is asked to do.
pub(crate) struct RunPlan<'a> {
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Load orders fitted.
    pub orders: &'a [u32],
    /// Time step (s), `1/(f m)`.
    pub dt: f64,
    /// Start of the first window (s, whole periods) and window length (s, whole periods).
    pub t_start: f64,
    pub window_s: f64,
    /// Longest simulated time (s).
    pub max_t: f64,
    /// `1 − e^{−σ_min T_w}`: how much of a residual transient one window removes.
    pub decay_window: f64,
    /// Error denominators `den[order][channel]` of the confirmed channels (infinite for the
    /// channels more than 60 dB below the largest of their kind: their round-off does not
    /// decay and would hold the run up for ever; they are still compared).
    pub den: &'a [Vec<f64>],
    /// Residual-transient budget (relative to each channel's denominator).
    pub budget: f64,
    /// History evaluation of the time domain.
    pub history: HistoryMethod,
    /// Every level starts on its harmonic steady state (`true`) or from rest.
    pub steady_start: bool,
    /// Step scheme: Newmark, or the extrapolated one (every level fitted over the same
    /// windows, the fits combined with the extrapolation's weights: the fit is linear in the
    /// samples, so this is the fit of the extrapolated signal).
    pub scheme: Scheme,
}

/// One level of the run: Newmark at `h/2^i` (or at `2h` for the shared coarse level), its
/// own samples and fit.
struct Level<'m> {
    integ: Integrator<'m>,
    state: State,
    sampler: Sampler,
    fit: Option<HarmonicFit>,
    /// Steps of this level per step `h`, `2^i` (1 for the `2h` level, which steps on every
    /// other step `h`: `stride` 2).
    substeps: usize,
    stride: usize,
}

/// One combination of levels: the run at one step (`h`, or `2h` from the shared levels).
struct Track {
    /// Indices of its levels, coarsest first.
    levels: Vec<usize>,
    weights: Vec<f64>,
    /// Its step (s).
    h: f64,
    previous: Option<FitResult>,
    last: Option<(FitResult, f64)>,
    residual_transient: f64,
    /// Settled (then frozen: its fit, end and steps no longer change).
    settled: bool,
    /// Steps `h` of the finest track when this one stopped.
    steps_h: usize,
}

impl Track {
    fn new(levels: Vec<usize>, weights: Vec<f64>, h: f64) -> Track {
        Track {
            levels,
            weights,
            h,
            previous: None,
            last: None,
            residual_transient: f64::INFINITY,
            settled: false,
            steps_h: 0,
        }
    }

    /// The window just ended: combine its levels' fits, estimate the residual transient from
    /// the change since the previous window, settle when within the budget.
    fn window_ended(&mut self, fits: &[Option<FitResult>], t: f64, step: usize, plan: &RunPlan) {
        if self.settled {
            return;
        }
        let mine: Option<Vec<&FitResult>> = self.levels.iter().map(|&i| fits[i].as_ref()).collect();
        let r = mine.map(|f| combined(&f, &self.weights));
        if let (Some(prev), Some(cur)) = (&self.previous, &r) {
            self.residual_transient = window_change(prev, cur, plan.den) / plan.decay_window;
        }
        if let Some(cur) = r {
            self.last = Some((cur.clone(), t));
            self.previous = Some(cur);
        }
        self.steps_h = step;
        self.settled = self.residual_transient <= plan.budget;
    }

    fn result(self, steps_per_h: f64) -> Option<SteadyRun> {
        let (fit, t_end) = self.last?;
        Some(SteadyRun {
            fit,
            t_end,
            steps: (self.steps_h as f64 * steps_per_h).round() as usize,
            residual_transient: self.residual_transient,
            settled: self.settled,
        })
    }
}

/// The result of a run.
pub(crate) struct SteadyRun {
    pub fit: FitResult,
    pub t_end: f64,
    pub steps: usize,
    pub residual_transient: f64,
    pub settled: bool,
}

/// Largest change of a channel between two consecutive windows, relative to its denominator.
fn window_change(prev: &FitResult, cur: &FitResult, den: &[Vec<f64>]) -> f64 {
    let mut change = 0.0f64;
    for (j, (p, c)) in prev.amplitudes.iter().zip(&cur.amplitudes).enumerate() {
        for (k, (a, b)) in p.iter().zip(c).enumerate() {
            change = change.max((a - b).norm() / den[k][j]);
        }
    }
    change
}

/// The fits `fits` combined with `weights` (amplitudes, constants and drifts; the residual is
/// the last, finest, fit's).
fn combined(fits: &[&FitResult], weights: &[f64]) -> FitResult {
    let mut out = fits[0].clone();
    scale(&mut out, weights[0]);
    for (r, &w) in fits.iter().zip(weights).skip(1) {
        for (a, b) in out.amplitudes.iter_mut().zip(&r.amplitudes) {
            for (x, y) in a.iter_mut().zip(b) {
                *x += w * y;
            }
        }
        for (a, b) in out.constant.iter_mut().zip(&r.constant) {
            *a += w * b;
        }
        for (a, b) in out.drift.iter_mut().zip(&r.drift) {
            *a += w * b;
        }
        out.rms_residual.clone_from(&r.rms_residual);
    }
    out
}

/// A window ended at step `step` (time `t`): every level's fit solved, every track told.
fn window_ended(levels: &mut [Level], tracks: &mut [Track], t: f64, step: usize, plan: &RunPlan) {
    let fits: Vec<Option<FitResult>> = levels
        .iter_mut()
        .map(|l| l.fit.take().and_then(|f| f.solve()))
        .collect();
    for tr in tracks {
        tr.window_ended(&fits, t, step, plan);
    }
}

/// A fit's amplitudes, constants and drifts times `w`.
fn scale(r: &mut FitResult, w: f64) {
    r.amplitudes.iter_mut().flatten().for_each(|z| *z *= w);
    r.constant.iter_mut().for_each(|x| *x *= w);
    r.drift.iter_mut().for_each(|x| *x *= w);
}

/// Run from rest at `plan.dt`, fitting consecutive windows until the residual transient is
/// within the budget or the duration limit is reached.
pub(crate) fn steady_run(
    model: &Model,
    ch: &Channels,
    plan: &RunPlan,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SteadyRun, ValidateError> {
    let (mut runs, _) = run_tracks(model, ch, plan, false, progress)?;
    Ok(runs.pop().expect("one track"))
}

/// The runs at `2·plan.dt` and at `plan.dt` (in that order) and the Newmark steps they took,
/// as two separate runs would give
/// them, from shared levels where the step allows (module docs of [`super`], "Step"): the run
/// at `2h` of the extrapolated scheme has the levels `2h, h, …, h/2^{L−1}`, all but the first
/// of them levels of the run at `h` (`2h/2^{i+1}` is `h/2^i` exactly, and so is every time
/// `n·h`), so only the `2h` level is stepped on top — `1/2` instead of `(2^{L+1}−1)/2` steps
/// per step `h`. Each run stops on its own confirmation as if alone; the shared levels go on
/// while either needs them. Shared when the fit windows start and end on even steps `h`
/// (whole periods of `m` steps, `m` even, as the predicted step has); otherwise two runs.
pub(crate) fn steady_runs(
    model: &Model,
    ch: &Channels,
    plan: &RunPlan,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(SteadyRun, SteadyRun, usize), ValidateError> {
    let h = plan.dt;
    let even = |x: f64| {
        let n = (x / h).round() as usize;
        n.is_multiple_of(2) && n == 2 * (x / (2.0 * h)).round() as usize
    };
    if even(plan.t_start) && even(plan.window_s) {
        let (mut runs, newmark_steps) = run_tracks(model, ch, plan, true, progress)?;
        let fine = runs.pop().expect("two tracks");
        let coarse = runs.pop().expect("two tracks");
        return Ok((coarse, fine, newmark_steps));
    }
    let per_step = newmark_steps_per_step(model, plan.scheme);
    let coarse = steady_run(
        model,
        ch,
        &RunPlan {
            dt: 2.0 * h,
            ..*plan
        },
        progress,
    )?;
    let fine = steady_run(model, ch, plan, progress)?;
    let newmark_steps = (coarse.steps + fine.steps) * per_step;
    Ok((coarse, fine, newmark_steps))
}

/// Newmark steps per step of `scheme` on `model`: 1, or `Σ 2^i` over the extrapolation's
/// levels.
pub(crate) fn newmark_steps_per_step(model: &Model, scheme: Scheme) -> usize {
    match scheme {
        Scheme::Newmark => 1,
        Scheme::Extrapolated => Extrapolation::for_model(model).cost(),
    }
}

/// The engine of [`steady_run`] and [`steady_runs`]: the levels at `h/2^i` (and, `shared`, the
/// level at `2h`), stepped in lockstep; one track per run (`[2h run,] h run`), and the
/// Newmark steps of all levels.
fn run_tracks(
    model: &Model,
    ch: &Channels,
    plan: &RunPlan,
    shared: bool,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Vec<SteadyRun>, usize), ValidateError> {
    let h = plan.dt;
    let window_steps = ((plan.window_s / h).round() as usize).max(1);
    let first_boundary = (plan.t_start / h).round() as usize;
    // with the 2h run: its own limit, ceil(max_t/2h) steps 2h (the shared levels' horizon)
    let max_steps = if shared {
        2 * (plan.max_t / (2.0 * h)).ceil() as usize
    } else {
        (plan.max_t / h).ceil() as usize
    };
    if max_steps as f64 > 2e9 {
        return Err(ValidateError::Settings(format!(
            "{} s at dt {h} s is more than 2e9 steps",
            plan.max_t
        )));
    }
    let settings_error = |e: crate::settings::SettingsError| ValidateError::Settings(e.to_string());
    let dt = TimeStep::new(h).map_err(settings_error)?;
    let time =
        TimeSettings::new(dt, max_steps as f64 * h, plan.history, 1).map_err(settings_error)?;
    let speed_hz = plan.speed_hz;
    let weights = match plan.scheme {
        Scheme::Newmark => vec![1.0],
        Scheme::Extrapolated => Extrapolation::for_model(model).weights().to_vec(),
    };
    // (step, substeps per step h, stride in steps h)
    let mut specs: Vec<(f64, usize, usize)> = Vec::with_capacity(weights.len() + 1);
    if shared {
        specs.push((2.0 * h, 1, 2));
    }
    specs.extend((0..weights.len()).map(|i| (h / (1usize << i) as f64, 1usize << i, 1)));
    let mut levels = Vec::with_capacity(specs.len());
    for &(dt, substeps, stride) in &specs {
        let dt = TimeStep::new(dt).map_err(settings_error)?;
        let mut integ = Integrator::new(model, Rotor::Constant { speed_hz }, time.with_dt(dt))?;
        let sampler = ch.sampler(model, &integ);
        let state = if plan.steady_start {
            integ.steady_state()?
        } else {
            integ.initial_state()
        };
        levels.push(Level {
            integ,
            state,
            sampler,
            fit: None,
            substeps,
            stride,
        });
    }
    let l = weights.len();
    let mut tracks = Vec::with_capacity(2);
    if shared {
        tracks.push(Track::new((0..l).collect(), weights.clone(), 2.0 * h));
    }
    let o = usize::from(shared);
    tracks.push(Track::new((o..o + l).collect(), weights, h));
    let omegas: Vec<f64> = plan
        .orders
        .iter()
        .map(|&k| 2.0 * PI * k as f64 * plan.speed_hz)
        .collect();
    let m = ch.len();
    let mut y = vec![0.0; m];
    let mut fitting = false;
    let mut planned_end = (first_boundary + 2 * window_steps) as f64 * h;
    let mut step = 0usize;
    let mut t = 0.0;
    // the levels some unsettled track still needs
    let needed = |tracks: &[Track], i: usize| {
        tracks
            .iter()
            .any(|tr| !tr.settled && tr.levels.contains(&i))
    };
    while step < max_steps {
        if step == first_boundary
            || (step > first_boundary && (step - first_boundary).is_multiple_of(window_steps))
        {
            if fitting {
                fitting = false;
                window_ended(&mut levels, &mut tracks, t, step, plan);
                if tracks.iter().all(|tr| tr.settled) {
                    break;
                }
                planned_end = (t + plan.window_s).min(max_steps as f64 * h);
            }
            if step + window_steps <= max_steps {
                fitting = true;
                for (i, l) in levels.iter_mut().enumerate() {
                    if needed(&tracks, i) {
                        l.fit = Some(HarmonicFit::new(&omegas, m, t, plan.window_s));
                    }
                }
            }
        }
        for (i, l) in levels.iter_mut().enumerate() {
            if !step.is_multiple_of(l.stride) || !needed(&tracks, i) {
                continue;
            }
            for _ in 0..l.substeps {
                if !l.integ.step(&mut l.state) {
                    return Err(ValidateError::BlowUp { t: l.state.t });
                }
                if let Some(f) = &mut l.fit {
                    l.sampler.sample(&l.integ, &l.state, &mut y);
                    f.add(l.state.t, &y);
                }
            }
        }
        step += 1;
        t = levels[o].state.t;
        if step.is_multiple_of(4096) {
            progress(t, planned_end);
        }
    }
    if fitting {
        // the last window may have ended exactly at the limit
        window_ended(&mut levels, &mut tracks, t, step, plan);
    }
    for tr in tracks.iter_mut().filter(|tr| !tr.settled) {
        tr.steps_h = step;
    }
    progress(t, t);
    let newmark_steps = levels.iter().map(|l| l.state.step).sum();
    let runs = tracks
        .into_iter()
        .map(|tr| {
            let per_h = h / tr.h;
            tr.result(per_h).ok_or_else(|| {
                ValidateError::Settings(format!(
                    "no fit window fits in {} s (window {} s)",
                    plan.max_t, plan.window_s
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    Ok((runs, newmark_steps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;

    /// The runs at `2h` and `h` from shared levels are the two separate runs, bit for bit
    /// (the same levels at the same steps and times, the same windows), at less work: the
    /// extrapolated scheme of the three-term spring (two fractional exponents: four levels,
    /// 15 Newmark steps per step) takes 15 + 1/2 instead of 15 + 15/2 per step `h`; Newmark
    /// the same 3/2.
    #[test]
    fn the_runs_at_2h_and_h_from_shared_levels_are_the_separate_runs_bit_for_bit() {
        let case = Case::load(std::path::Path::new("cases/sdof_multi_term.toml")).unwrap();
        let model = Model::build(&case).unwrap();
        let ch = Channels::new(&model);
        let speed_hz = 3.0;
        let period = 1.0 / speed_hz;
        let h = period / 32.0;
        // decays that no window confirms, so both runs go to the limit, and one that settles
        // at once, so each stops on its own confirmation
        let den: Vec<Vec<f64>> = vec![vec![1e-9; ch.len()]];
        for (scheme, budget, per_h) in [
            (Scheme::Extrapolated, 1e-30, 15.5),
            (Scheme::Newmark, 1e-30, 1.5),
            (Scheme::Extrapolated, 1e30, 15.5),
        ] {
            let plan = RunPlan {
                speed_hz,
                orders: &[1],
                dt: h,
                t_start: 3.0 * period,
                window_s: 2.0 * period,
                max_t: 12.0 * period,
                decay_window: 0.5,
                den: &den,
                budget,
                history: HistoryMethod::default(),
                steady_start: false,
                scheme,
            };
            let (coarse, fine, newmark) = steady_runs(&model, &ch, &plan, &mut |_, _| {}).unwrap();
            let alone_2h = steady_run(
                &model,
                &ch,
                &RunPlan {
                    dt: 2.0 * h,
                    ..plan
                },
                &mut |_, _| {},
            )
            .unwrap();
            let alone_h = steady_run(&model, &ch, &plan, &mut |_, _| {}).unwrap();
            for (shared, alone) in [(&coarse, &alone_2h), (&fine, &alone_h)] {
                assert_eq!(shared.fit.amplitudes, alone.fit.amplitudes, "{scheme:?}");
                assert_eq!(shared.fit.constant, alone.fit.constant);
                assert_eq!(shared.fit.drift, alone.fit.drift);
                assert_eq!(shared.fit.rms_residual, alone.fit.rms_residual);
                assert_eq!(
                    (shared.t_end, shared.steps, shared.settled),
                    (alone.t_end, alone.steps, alone.settled)
                );
                assert_eq!(
                    shared.residual_transient.to_bits(),
                    alone.residual_transient.to_bits()
                );
            }
            assert_eq!(fine.settled, budget > 1.0, "{scheme:?}");
            // the levels went on to the last step h the h run took
            let expected = (fine.steps as f64 * per_h).round() as usize;
            assert_eq!(newmark, expected, "{scheme:?}: Newmark steps");
            assert!(fine.fit.amplitudes[0][0].norm() > 0.0);
        }
    }

    /// Fit windows that do not start on an even step `h` (a step given, not predicted) make
    /// two separate runs.
    #[test]
    fn windows_on_odd_steps_make_two_runs() {
        let case = Case::load(std::path::Path::new("cases/sdof.toml")).unwrap();
        let model = Model::build(&case).unwrap();
        let ch = Channels::new(&model);
        let period = 1.0 / 3.0;
        let h = period / 31.0;
        let den: Vec<Vec<f64>> = vec![vec![1e-9; ch.len()]];
        let plan = RunPlan {
            speed_hz: 3.0,
            orders: &[1],
            dt: h,
            t_start: period,
            window_s: period,
            max_t: 4.0 * period,
            decay_window: 0.5,
            den: &den,
            budget: 1e-30,
            history: HistoryMethod::default(),
            steady_start: false,
            scheme: Scheme::Newmark,
        };
        let (coarse, fine, newmark) = steady_runs(&model, &ch, &plan, &mut |_, _| {}).unwrap();
        assert_eq!(newmark, coarse.steps + fine.steps);
        assert_eq!(fine.steps, 124);
        assert_eq!(coarse.steps, 62);
    }
}
