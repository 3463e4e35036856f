//! `rheodyn check CASE`: validate and print the model.

mod describe;

use std::io::IsTerminal;
use std::path::PathBuf;

use describe::{describe_base, describe_form, describe_rotor, row3};

use super::{load, Failure, SetArgs, EXIT_OK};
use rheodyn::frequency::interference::{campbell, SegmentKind, MARGIN};
use rheodyn::frequency::participation::{mode_label, shape_label};
use rheodyn::frequency::{complex_modes_observed, ModeSettings};
use rheodyn::kernel::fit::{MAX_MISFIT, MAX_TERMS as MAX_FIT_TERMS, TARGET_MISFIT};
use rheodyn::kernel::prony::fit_prony;
use rheodyn::kernel::MAX_TERMS;
use rheodyn::model::{Case, ForceKind, Model, StageTuning, StiffnessForm};
use rheodyn::output::number::{sig, sig3};
use rheodyn::plan::{modes_work, WorkEstimate};
use rheodyn::settings::Tolerance;
use rheodyn::time::history::FastHistory;
use rheodyn::time::step_check::MIN_STEPS_PER_PERIOD;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The case file.
    pub case: PathBuf,
    #[command(flatten)]
    pub set: SetArgs,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Also print every hereditary material as a Prony series fitted over this band,
    /// `F_LO,F_HI` in Hz (for export to FE: `g` and `tau_s` of
    /// G(t)/G₀ = 1 − Σ gᵢ (1 − e^(−t/τᵢ))), with its misfit in F over the band.
    #[arg(long, value_name = "F_LO,F_HI")]
    pub prony: Option<String>,
    /// Number of Prony terms of `--prony`.
    #[arg(long, value_name = "N", default_value_t = 6, requires = "prony")]
    pub prony_terms: usize,
}

/// `F_LO,F_HI` of `--prony`, or a bad-input failure naming the flag.
fn prony_band(s: &str) -> Result<(f64, f64), Failure> {
    let bad = |why: &str| {
        Failure::bad_input(format!("--prony {s}: {why}; expected F_LO,F_HI in Hz with 0 < F_LO < F_HI, e.g. --prony 1,1000"))
    };
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [lo, hi] = parts[..] else {
        return Err(bad("needs exactly two numbers"));
    };
    let (Ok(lo), Ok(hi)) = (lo.parse::<f64>(), hi.parse::<f64>()) else {
        return Err(bad("not numbers"));
    };
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(bad("not a band"));
    }
    Ok((lo, hi))
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let path = &a.case;
    let band = a.prony.as_deref().map(prony_band).transpose()?;
    if band.is_some() && !(1..=MAX_TERMS).contains(&a.prony_terms) {
        return Err(Failure::bad_input(format!(
            "--prony-terms {}: must be 1 to {MAX_TERMS}",
            a.prony_terms
        )));
    }
    let (case, model) = load_for_modes(path, &a.set)?;
    let spanning = spanning_frequencies(&case);
    outln!("case: {} ({})", case.title(), path.display());
    outln!(
        "coordinates ({}): {}",
        model.dim(),
        model.names().join(", ")
    );
    let abs_mass: f64 = case
        .absorbers()
        .iter()
        .flat_map(|a| a.stages.iter().map(|s| s.mass))
        .sum();
    outln!(
        "body: mass {} kg, inertia about the centre of mass [{}; {}; {}] kg·m², centre of mass {} m",
        sig(case.body().mass, 6),
        row3(case.body().inertia.row(0).iter()),
        row3(case.body().inertia.row(1).iter()),
        row3(case.body().inertia.row(2).iter()),
        sig3(case.body().centre_of_mass.into(), 6)
    );
    outln!(
        "absorber masses: {} kg in {} absorbers; total moving mass {} kg",
        sig(abs_mass, 6),
        case.absorbers().len(),
        sig(case.body().mass + abs_mass, 6)
    );
    outln!("materials:");
    if case.materials().is_empty() {
        outln!("  (none: all elements elastic)");
    }
    for m in case.materials() {
        // a fitted kernel prints to 6 significant digits (the fit is not more exact)
        let num = |v: f64| match m.fit {
            Some(_) => sig(v, 6),
            None => v.to_string(),
        };
        match m.kernel.terms() {
            [] => outln!("  {}: elastic", m.name),
            [t] => outln!(
                "  {}: rzhanitsyn-koltunov A = {}, alpha = {}, beta = {}; ∫R = A·Γ(α)·β^(−α) = {:.6}",
                m.name,
                num(t.a),
                num(t.alpha),
                num(t.beta),
                m.kernel.integral()
            ),
            terms => {
                outln!(
                    "  {}: {} terms R = Σ Aᵢ e^(−βᵢt) t^(αᵢ−1); ∫R = Σ Aᵢ·Γ(αᵢ)·βᵢ^(−αᵢ) = {:.6}",
                    m.name,
                    terms.len(),
                    m.kernel.integral()
                );
                for (i, t) in terms.iter().enumerate() {
                    outln!(
                        "    term {}: A = {}, alpha = {}, beta = {} (∫ = {:.6})",
                        i + 1,
                        num(t.a),
                        num(t.alpha),
                        num(t.beta),
                        t.integral()
                    );
                }
            }
        }
        if m.kernel.is_hereditary() {
            // the instantaneous stiffness against the static one, and the bound a fit keeps
            let bound = match &m.fit {
                Some(f) => format!(
                    " (fitted within max_instant_to_static = {})",
                    sig(f.max_instant_to_static, 4)
                ),
                None => String::new(),
            };
            outln!(
                "    c0/static = 1/(1 − ∫R) = {}{bound}",
                sig(1.0 / (1.0 - m.kernel.integral()), 5)
            );
        }
        if let Some(p) = &m.prony {
            outln!(
                "    from the Prony series g = [{}], tau_s = [{}] s: Aᵢ = gᵢ/τᵢ, αᵢ = 1, βᵢ = 1/τᵢ (Σ g = {:.6})",
                p.g().iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
                p.tau_s().iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
                p.g().iter().sum::<f64>()
            );
        }
        if let Some(fit) = &m.fit {
            outln!(
                "    fitted to the datasheet ({} values): worst relative misfit {} % (limit {} %); over its range {} % (terms are added up to {} % or {MAX_FIT_TERMS} Maxwell terms)",
                fit.points.len(),
                sig(100.0 * fit.worst_misfit, 3),
                sig(100.0 * MAX_MISFIT, 3),
                sig(100.0 * fit.range_misfit, 3),
                sig(100.0 * TARGET_MISFIT, 3)
            );
            if let Some(a) = &fit.assumption {
                outln!("    assumed: {a}");
            }
            for p in &fit.points {
                outln!(
                    "      {} at {} Hz: datasheet {}, kernel {} ({} %)",
                    p.quantity.key(),
                    sig(p.hz, 6),
                    sig(p.data, 6),
                    sig(p.fitted, 6),
                    sig(100.0 * (p.fitted / p.data - 1.0), 2)
                );
            }
        }
        if m.kernel.is_hereditary() {
            for hz in &spanning {
                let w = 2.0 * std::f64::consts::PI * hz;
                outln!(
                    "    at {} Hz: loss factor {}, dynamic-to-static ratio {}",
                    sig(*hz, 4),
                    sig(m.kernel.loss_factor(w), 4),
                    sig(m.kernel.dynamic_to_static(w), 6)
                );
            }
        }
    }
    if let Some((lo, hi)) = band {
        print_prony(&case, lo, hi, a.prony_terms)?;
    }
    for s in case.supports() {
        if s.stiffness_form != StiffnessForm::Instantaneous {
            outln!(
                "support {}: {} given; instantaneous stiffness c0 = {} N/m",
                s.name,
                describe_form(s.stiffness_form),
                sig3(s.stiffness, 7)
            );
        }
    }
    outln!(
        "elements: {} ({} supports, {} torsion sets, {} absorber stages)",
        model.elements().len(),
        case.supports().len(),
        case.torsions().len(),
        case.absorbers()
            .iter()
            .map(|a| a.stages.len())
            .sum::<usize>()
    );
    for a in case.absorbers() {
        let mat = a
            .material
            .map_or("elastic".to_string(), |m| case.materials()[m].name.clone());
        outln!(
            "absorber {} at {} axis {}, material {mat}:",
            a.name,
            sig3(a.at.into(), 6),
            sig3(a.axis.into(), 4)
        );
        for (k, s) in a.stages.iter().enumerate() {
            let how = match s.tuning {
                StageTuning::TunedHz(f) => format!("from tuned_hz = {f} Hz"),
                StageTuning::Stiffness => format!(
                    "{} given; tuned to {:.4} Hz",
                    describe_form(s.stiffness_form),
                    case.stage_tuned_hz(a, s)
                ),
            };
            outln!(
                "  stage {}: mass {} kg, stiffness {:.6e} N/m ({how}), damping {} N·s/m",
                k + 1,
                sig(s.mass, 6),
                s.stiffness,
                sig(s.damping, 6)
            );
        }
    }
    outln!("loads:");
    for f in case.forces() {
        let what = match &f.kind {
            ForceKind::Harmonic {
                direction,
                amplitude,
            } => format!(
                "harmonic {} N along {}",
                sig(*amplitude, 6),
                sig3((*direction).into(), 4)
            ),
            ForceKind::Unbalance {
                axis, mass_radius, ..
            } => format!(
                "unbalance {} kg·m about {}",
                sig(*mass_radius, 6),
                sig3((*axis).into(), 4)
            ),
        };
        outln!(
            "  {}: {what} at {}, order {}, phase {}°",
            f.name,
            sig3(f.at.into(), 6),
            f.order,
            sig(f.phase_rad.to_degrees(), 6)
        );
    }
    for b in case.bases() {
        outln!("  foundation motion {}", describe_base(&case, b));
    }
    let orders = case.orders();
    if orders.len() > 1 {
        outln!("  orders present: {orders:?}; `response --order K` shows one order and leaves the others out");
    }
    let standstill = case.rotor().is_none()
        && case.forces().is_empty()
        && !case.bases().is_empty()
        && !case.bases().iter().any(|b| b.follows_rotor());
    if standstill {
        outln!("rotor: no [rotor]: none needed (the only loads are foundation motions that do not follow the rotor; simulate runs with the rotor at rest)");
    } else {
        outln!("rotor: {}", describe_rotor(case.rotor()));
    }
    outln!("levels: {}", case.levels().describe());
    outln!(
        "observed points: {}",
        case.observers()
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let (inst, shapes) = model.elastic_modes();
    let (relaxed, _) = model.elastic_modes_with(&model.relaxed_stiffness());
    outln!("elastic natural frequencies (kernels off, F = 0; and fully relaxed, K − Σ ∫R·K_m):");
    outln!(
        "  {:>4} {:>12} {:>12}  participation (kinetic energy)",
        "mode",
        "f_hz",
        "relaxed_hz"
    );
    for (i, f) in inst.iter().enumerate() {
        let col = nalgebra::DVector::from_iterator(
            model.dim(),
            shapes
                .column(i)
                .iter()
                .map(|x| num_complex::Complex64::new(*x, 0.0)),
        );
        outln!(
            "  {:>4} {:>12.4} {:>12.4}  {}",
            i + 1,
            f,
            relaxed[i],
            shape_label(&model, &col)
        );
    }
    dynamics(
        &case,
        &model,
        &spanning,
        !a.quiet && std::io::stdout().is_terminal(),
    )?;
    let time = &case.time();
    // a direct case still reports the tolerance a fast run of it would use
    let tolerance = match time.history() {
        rheodyn::settings::HistoryMethod::Fast(t) => t,
        rheodyn::settings::HistoryMethod::Direct => Tolerance::DEFAULT,
    };
    outln!(
        "time defaults: dt {} s, duration {} s, history {}, tolerance {:e}, every {}",
        time.dt(),
        time.duration(),
        time.history().name(),
        tolerance.get(),
        time.every()
    );
    let steps = time.steps().min(10_000_000_000);
    for h in model.hereditary() {
        match FastHistory::new(&h.kernel, time.dt(), 1, tolerance, steps.saturating_add(1)) {
            Ok(f) => outln!(
                "fast history of {}: window {} steps, {} exponentials over {} s, achieved kernel error {:.2e} (tolerance {:e})",
                h.material,
                f.window(),
                f.terms(),
                time.duration(),
                f.kernel_error(),
                tolerance.get()
            ),
            Err(e) => outln!("fast history of {}: cannot be built: {e}", h.material),
        }
    }
    Ok(EXIT_OK)
}

/// The coordinates of a case's model: the body's kept coordinates and one per absorber
/// stage.
fn case_coordinates(case: &Case) -> usize {
    case.body().dofs.len()
        + case
            .absorbers()
            .iter()
            .map(|a| a.stages.len())
            .sum::<usize>()
}

/// [`load`] for a command that follows the hereditary modes (`check`, `modes`): their work
/// grows as coordinates³ (`rheodyn::plan::modes_work`), so it is refused when hours before
/// the model of tens of thousands of coordinates is even assembled (the count is the
/// validated case's), and warned about on stderr when above a minute.
pub(super) fn load_for_modes(
    path: &std::path::Path,
    set: &SetArgs,
) -> Result<(Case, Model), Failure> {
    // without overrides the case is parsed once: counted, refused or built from that parse
    // (a case that does not parse goes through `load` for its message)
    let parsed = if set.set.is_empty() {
        Case::load(path).ok()
    } else {
        None
    };
    let (case, model) = match parsed {
        Some(case) => {
            refuse_long(path, case_coordinates(&case))?;
            let model = Model::build(&case)
                .map_err(|e| Failure::from(rheodyn::study::LoadError::from(e)))?;
            (case, model)
        }
        None => load(path, set)?,
    };
    let work = refuse_long(path, model.dim())?;
    if work.is_long() {
        errln!("warning: {work}");
    }
    Ok((case, model))
}

/// The estimate of the hereditary modes of `n` coordinates; exit 2 when it is refused.
fn refuse_long(path: &std::path::Path, n: usize) -> Result<WorkEstimate, Failure> {
    let work = modes_work(n);
    if work.is_refused() {
        return Err(Failure::bad_input(format!(
            "{}: {}",
            path.display(),
            work.refusal()
        )));
    }
    Ok(work)
}

/// The rotor's whole speed range (when there are loads) and the operating band, as rotor
/// speeds (Hz).
fn speed_ranges(case: &Case) -> Vec<(f64, f64)> {
    let mut r = Vec::new();
    if !case.forces().is_empty() {
        if let Some(rotor) = &case.rotor() {
            r.push(rotor.speed_range());
        }
    }
    r.extend(case.evaluation().band_hz);
    r
}

/// A few excitation frequencies (order × speed) spanning the loads' speeds: lowest, geometric
/// middle, highest (the response grid when there are no loads).
fn spanning_frequencies(case: &Case) -> Vec<f64> {
    let orders = case.orders();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (a, b) in speed_ranges(case) {
        for &k in &orders {
            lo = lo.min(a * f64::from(k));
            hi = hi.max(b * f64::from(k));
        }
    }
    if hi <= 0.0 {
        (lo, hi) = (case.response().from_hz, case.response().to_hz);
    }
    // a start from rest: the speeds that matter begin where the loads do
    let lo = lo.max(hi / 10.0).max(f64::MIN_POSITIVE);
    if hi <= lo * (1.0 + 1e-9) {
        return vec![hi];
    }
    vec![lo, (lo * hi).sqrt(), hi]
}

/// The hereditary natural frequencies with damping ratios and names, and the warnings: no
/// loads, no observed points, coordinates not restrained; the modes the programme's ramps
/// pass (one line per order and direction) and the interference of order × speed at its holds
/// and in the band (warnings).
fn dynamics(
    case: &Case,
    model: &Model,
    spanning: &[f64],
    show_progress: bool,
) -> Result<(), Failure> {
    // a progress bar on stderr while the modes are followed (on a terminal, not --quiet)
    let bar = show_progress.then(|| {
        let b = indicatif::ProgressBar::new(model.dim() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} hereditary modes, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let modes = complex_modes_observed(model, &ModeSettings::default(), &mut |done, total| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let modes = modes.map_err(|e| Failure::run(e.to_string()))?;
    outln!("hereditary natural frequencies (the roots of det D(ω) = 0 that `modes` finds):");
    outln!(
        "  {:>4} {:>12} {:>14} {:>14}  participation (kinetic energy)",
        "mode",
        "f_hz",
        "decay_1_per_s",
        "damping_ratio"
    );
    for (i, m) in modes.iter().enumerate() {
        outln!(
            "  {:>4} {:>12.4} {:>14.4} {:>14.3e}  {}",
            i + 1,
            m.f_hz(),
            m.decay(),
            m.damping_ratio(),
            mode_label(model, m)
        );
    }
    if let Some((i, m)) = modes
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.f_hz().total_cmp(&b.1.f_hz()))
    {
        outln!(
            "highest hereditary mode: mode {} at {} Hz (elastic {} Hz, {}); resolving it takes dt <= {:.3e} s ({MIN_STEPS_PER_PERIOD} steps per period)",
            i + 1,
            sig(m.f_hz(), 5),
            sig(m.elastic_hz, 5),
            mode_label(model, m),
            1.0 / (MIN_STEPS_PER_PERIOD * m.f_hz().max(m.elastic_hz))
        );
    }
    let mut warnings = fitted_mode_warnings(case, model, &modes, spanning);
    if case.forces().is_empty() && case.bases().is_empty() {
        warnings.push("no loads ([[force]] or [[base]]): nothing excites the machine; `response` and `tune` have nothing to show".to_string());
    }
    if case.observers().is_empty() {
        warnings.push("no observed points ([[observe]]): `response` shows body coordinates only and `tune` has no levels to minimise".to_string());
    }
    for (i, m) in modes.iter().enumerate() {
        if m.omega.norm() == 0.0 {
            warnings.push(format!(
                "mode {} has zero frequency: the body is not restrained in {} (a rigid-body motion no support or torsion spring resists)",
                i + 1,
                mode_label(model, m)
            ));
        }
    }
    // with loads only: without them no speed excites anything
    let orders = if case.forces().is_empty() {
        Vec::new()
    } else {
        case.orders()
    };
    let c = campbell(&modes, &orders, case.rotor(), case.evaluation().band_hz);
    // passing through modes on a ramp is expected: one line per order and direction
    for &k in &orders {
        for kind in [SegmentKind::RunUp, SegmentKind::CoastDown] {
            let items: Vec<String> = c
                .passages
                .iter()
                .filter(|p| p.order == k && p.kind == kind)
                .map(|p| format!("{} Hz at t = {:.3} s", sig(p.f_hz, 5), p.t_s))
                .collect();
            if !items.is_empty() {
                outln!(
                    "passed on the {}, order {k} (expected, not warned): {}",
                    kind.name(),
                    items.join(", ")
                );
            }
        }
    }
    // one warning per mode and order, naming every operating range it lies in
    let found = &c.interferences;
    let mut seen: Vec<(usize, u32)> = Vec::new();
    for x in found {
        if seen.contains(&(x.mode, x.order)) {
            continue;
        }
        seen.push((x.mode, x.order));
        let ranges: Vec<String> = found
            .iter()
            .filter(|y| (y.mode, y.order) == (x.mode, x.order))
            .map(|y| {
                let (lo, hi) = y.speeds;
                let at = if y.detuning == 0.0 {
                    format!("coincides at {} Hz", sig(y.speed_hz, 5))
                } else {
                    format!(
                        "{} % from order × {} Hz",
                        sig(100.0 * y.detuning, 2),
                        sig(y.speed_hz, 5)
                    )
                };
                if lo == hi {
                    format!("{} at {} Hz ({at})", y.range, sig(lo, 6))
                } else {
                    format!("{} {}–{} Hz ({at})", y.range, sig(lo, 6), sig(hi, 6))
                }
            })
            .collect();
        warnings.push(format!(
            "interference: mode {} at {} Hz ({}) is within ±{} % of order {} × speed in {}",
            x.mode + 1,
            sig(x.f_hz, 5),
            mode_label(model, &modes[x.mode]),
            sig(100.0 * MARGIN, 2),
            x.order,
            ranges.join("; ")
        ));
    }
    if warnings.is_empty() {
        outln!("warnings: none");
    } else {
        outln!("warnings ({}):", warnings.len());
        for w in warnings {
            outln!("  warning: {w}");
        }
    }
    Ok(())
}

/// A mode this many times above the highest forcing frequency is "far above" it.
const FAR_ABOVE: f64 = 10.0;

/// The warnings of a case with a fitted material in use: a mode (hereditary, or the elastic
/// one the time step must resolve) more than [`FAR_ABOVE`]× above every forcing frequency —
/// with the step it costs — and a mode the kernels move by more than a factor 2 from its
/// elastic value.
fn fitted_mode_warnings(
    case: &Case,
    model: &Model,
    modes: &[rheodyn::frequency::ComplexMode],
    spanning: &[f64],
) -> Vec<String> {
    let fitted: Vec<String> = case
        .materials()
        .iter()
        .filter(|m| m.fit.is_some() && model.hereditary().iter().any(|h| h.material == m.name))
        .map(|m| {
            format!(
                "{} (c0/static {})",
                m.name,
                sig(1.0 / (1.0 - m.kernel.integral()), 4)
            )
        })
        .collect();
    let mut out = Vec::new();
    if fitted.is_empty() {
        return out;
    }
    let fitted = fitted.join(", ");
    let forcing = spanning.iter().copied().fold(0.0, f64::max);
    for (i, m) in modes.iter().enumerate() {
        let f = m.f_hz().max(m.elastic_hz);
        if forcing > 0.0 && f > FAR_ABOVE * forcing {
            out.push(format!(
                "mode {} at {} Hz (elastic {} Hz, {}) is {}× the highest forcing frequency {} Hz, with the fitted material {fitted}: a time step resolving it costs dt <= {:.3e} s ({MIN_STEPS_PER_PERIOD} steps per period); a lower max_instant_to_static or a datasheet reaching higher frequencies keeps the stiffness there physical",
                i + 1,
                sig(m.f_hz(), 5),
                sig(m.elastic_hz, 5),
                mode_label(model, m),
                sig(f / forcing, 3),
                sig(forcing, 5),
                1.0 / (MIN_STEPS_PER_PERIOD * f)
            ));
        }
        if m.elastic_hz > 0.0 && m.omega.norm() > 0.0 {
            let shift = m.f_hz() / m.elastic_hz;
            if !(0.5..=2.0).contains(&shift) {
                out.push(format!(
                    "mode {} at {} Hz ({}) is {}× its elastic value {} Hz (more than a factor 2), with the fitted material {fitted}: the fit relaxes the stiffness far from its instantaneous value; check the stiffness form (c0, static_stiffness or dynamic_stiffness) and the datasheet",
                    i + 1,
                    sig(m.f_hz(), 5),
                    mode_label(model, m),
                    sig(shift, 3),
                    sig(m.elastic_hz, 5)
                ));
            }
        }
    }
    out
}

/// `--prony`: every hereditary material as a Prony series over `[lo, hi]` Hz.
fn print_prony(case: &Case, lo: f64, hi: f64, terms: usize) -> Result<(), Failure> {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    outln!(
        "Prony series over {} to {} Hz ({terms} relaxation times asked; G(t)/G₀ = 1 − Σ gᵢ (1 − e^(−t/τᵢ)), for FE):",
        sig(lo, 6),
        sig(hi, 6)
    );
    for m in case.materials().iter().filter(|m| m.kernel.is_hereditary()) {
        let fit = fit_prony(&m.kernel, lo, hi, terms)
            .map_err(|e| Failure::bad_input(format!("--prony: material {}: {e}", m.name)))?;
        outln!(
            "  {}: {} terms, worst misfit |F_prony − F|/|F| in the band {} %",
            m.name,
            fit.series.g().len(),
            sig(100.0 * fit.misfit, 3)
        );
        outln!("    g = [{}]", list(fit.series.g()));
        outln!("    tau_s = [{}]", list(fit.series.tau_s()));
    }
    Ok(())
}
