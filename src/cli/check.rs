//! `rheodyn check CASE`: validate and print the model.

use std::path::PathBuf;

use super::{load, Failure, SetArgs, EXIT_OK};
use rheodyn::kernel::RelaxationKernel;
use rheodyn::model::{Coordinate, ForceKind, Rotor, StageTuning};
use rheodyn::settings::Tolerance;
use rheodyn::time::history::FastHistory;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The case file.
    pub case: PathBuf,
    #[command(flatten)]
    pub set: SetArgs,
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let path = &a.case;
    let (case, model) = load(path, &a.set)?;
    outln!("case: {} ({})", case.title, path.display());
    outln!("coordinates ({}): {}", model.dim(), model.names.join(", "));
    let abs_mass: f64 = case
        .absorbers
        .iter()
        .flat_map(|a| a.stages.iter().map(|s| s.mass))
        .sum();
    outln!(
        "body: mass {} kg, inertia about the centre of mass [{:.6} {:.6} {:.6}; {:.6} {:.6} {:.6}; {:.6} {:.6} {:.6}] kg·m², centre of mass [{}, {}, {}] m",
        case.body.mass,
        case.body.inertia[(0, 0)], case.body.inertia[(0, 1)], case.body.inertia[(0, 2)],
        case.body.inertia[(1, 0)], case.body.inertia[(1, 1)], case.body.inertia[(1, 2)],
        case.body.inertia[(2, 0)], case.body.inertia[(2, 1)], case.body.inertia[(2, 2)],
        case.body.centre_of_mass.x, case.body.centre_of_mass.y, case.body.centre_of_mass.z
    );
    outln!(
        "absorber masses: {abs_mass} kg in {} absorbers; total moving mass {} kg",
        case.absorbers.len(),
        case.body.mass + abs_mass
    );
    outln!("materials:");
    if case.materials.is_empty() {
        outln!("  (none: all elements elastic)");
    }
    for m in &case.materials {
        match m.kernel {
            RelaxationKernel::Elastic => outln!("  {}: elastic", m.name),
            RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta } => outln!(
                "  {}: rzhanitsyn-koltunov A = {a}, alpha = {alpha}, beta = {beta}; ∫R = A·Γ(α)·β^(−α) = {:.6}",
                m.name,
                m.kernel.integral()
            ),
        }
    }
    outln!(
        "elements: {} ({} supports, {} torsion sets, {} absorber stages)",
        model.elements.len(),
        case.supports.len(),
        case.torsions.len(),
        case.absorbers.iter().map(|a| a.stages.len()).sum::<usize>()
    );
    for a in &case.absorbers {
        let mat = a
            .material
            .map_or("elastic".to_string(), |m| case.materials[m].name.clone());
        outln!(
            "absorber {} at [{}, {}, {}] axis [{:.4}, {:.4}, {:.4}], material {mat}:",
            a.name,
            a.at.x,
            a.at.y,
            a.at.z,
            a.axis.x,
            a.axis.y,
            a.axis.z
        );
        for (k, s) in a.stages.iter().enumerate() {
            let how = match s.tuning {
                StageTuning::TunedHz(f) => format!("from tuned_hz = {f} Hz"),
                StageTuning::Stiffness => {
                    format!("given; tuned to {:.4} Hz", case.stage_tuned_hz(a, s))
                }
            };
            outln!(
                "  stage {}: mass {} kg, stiffness {:.6e} N/m ({how}), damping {} N·s/m",
                k + 1,
                s.mass,
                s.stiffness,
                s.damping
            );
        }
    }
    outln!("loads:");
    for f in &case.forces {
        let what = match &f.kind {
            ForceKind::Harmonic {
                direction,
                amplitude,
            } => format!(
                "harmonic {amplitude} N along [{:.4}, {:.4}, {:.4}]",
                direction.x, direction.y, direction.z
            ),
            ForceKind::Unbalance {
                axis, mass_radius, ..
            } => format!(
                "unbalance {mass_radius} kg·m about [{:.4}, {:.4}, {:.4}]",
                axis.x, axis.y, axis.z
            ),
        };
        outln!(
            "  {}: {what} at [{}, {}, {}], order {}, phase {}°",
            f.name,
            f.at.x,
            f.at.y,
            f.at.z,
            f.order,
            f.phase_rad.to_degrees()
        );
    }
    let orders = case.orders();
    if orders.len() > 1 {
        outln!("  orders present: {orders:?}; `response --order K` shows one order and leaves the others out");
    }
    match case.rotor {
        Rotor::Constant { speed_hz } => outln!("rotor: constant {speed_hz} Hz"),
        Rotor::RunUp {
            from_hz,
            to_hz,
            duration_s,
        } => outln!("rotor: run-up {from_hz} → {to_hz} Hz in {duration_s} s, then held"),
    }
    outln!("levels: {}", case.levels.describe());
    outln!(
        "observed points: {}",
        case.observers
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let (inst, shapes) = model.elastic_modes();
    let (relaxed, _) = model.elastic_modes_with(&model.relaxed_stiffness());
    outln!("elastic natural frequencies (kernels off, F = 0; and fully relaxed, K − Σ ∫R·K_m):");
    outln!(
        "  {:>4} {:>12} {:>12}  dominant",
        "mode",
        "f_hz",
        "relaxed_hz"
    );
    for (i, f) in inst.iter().enumerate() {
        let col: Vec<f64> = shapes.column(i).iter().copied().collect();
        let d = model.dominant_coordinate(&col);
        let tag = match model.coordinates[d] {
            Coordinate::Body(_) => "body",
            Coordinate::AbsorberMass { .. } => "absorber",
        };
        outln!(
            "  {:>4} {:>12.4} {:>12.4}  {} ({tag})",
            i + 1,
            f,
            relaxed[i],
            model.names[d]
        );
    }
    let time = &case.time;
    // a direct case still reports the tolerance a fast run of it would use
    let tolerance = match time.history() {
        rheodyn::HistoryMethod::Fast(t) => t,
        rheodyn::HistoryMethod::Direct => Tolerance::DEFAULT,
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
    for h in &model.hereditary {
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
