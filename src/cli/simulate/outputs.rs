//! What `simulate` writes beside the trace once a run completes: the report's figures, the
//! shock response spectra (`--srs`) and the order tracks (`--orders`), each staged with the
//! trace so that all appear together or none.

use std::path::Path;

use super::super::claim::Staged;
use rheodyn::evaluation::shock::ShockSpectrum;
use rheodyn::evaluation::shock_summary::ShockSummary;
use rheodyn::evaluation::RunUpSummary;
use rheodyn::model::{Case, Model};
use rheodyn::output::campbell::CampbellPlot;
use rheodyn::output::html::Figure;
use rheodyn::output::orders::OrderTracks;
use rheodyn::output::{self, uff};
use rheodyn::plan::{ModesOptions, ModesPlan, SimulatePlan};

/// The figures of the HTML report: the run-up plot (when drawn), the Campbell diagram of the
/// programme (when there are rotor loads), the shock response spectra (when a pulse or record
/// ran) and the waterfall (when drawn).
pub(super) fn report_figures(
    case: &Case,
    model: &Model,
    plan: &SimulatePlan,
    summary: &RunUpSummary,
    run_up_svg: Option<&str>,
    waterfall_svg: Option<&str>,
) -> Vec<Figure> {
    let mut figures: Vec<Figure> = run_up_svg
        .iter()
        .map(|s| Figure {
            id: "runup".into(),
            caption: "Run-up: tracked levels against rotor speed with the steady state, the band, the limit and the peaks; absorber strokes.".into(),
            svg: s.to_string(),
        })
        .collect();
    // the Campbell diagram of the programme that ran (the modes do not depend on it)
    match ModesPlan::with_model(model, ModesOptions::default())
        .solve()
        .map(|m| (m, !case.orders().is_empty()))
    {
        // no rotor loads: no order line to cross the modes, no Campbell diagram
        Ok((_, false)) => {}
        Ok((modes, true)) => figures.push(Figure {
            id: "campbell".into(),
            caption: "Campbell diagram: hereditary natural frequencies (line width by damping) against rotor speed, the order lines of the loads with their ±10 % margin, interference points (circles) and passages (diamonds), the band.".into(),
            svg: CampbellPlot::new(
                case.title(),
                &modes,
                &case.orders(),
                Some(plan.rotor()),
                case.evaluation().band_hz,
            )
            .render(),
        }),
        Err(e) => errln!("warning: no Campbell diagram in the report: {e}"),
    }
    if let Some(sh) = summary.shock.as_ref().filter(|s| !s.spectra.is_empty()) {
        let spectra: Vec<(String, &rheodyn::evaluation::shock::ShockSpectrum)> =
            sh.spectra.iter().map(|(n, s)| (n.clone(), s)).collect();
        figures.push(Figure {
            id: "srs".into(),
            caption: format!("Shock response spectra of the observed points: the maximax absolute acceleration of single-degree-of-freedom oscillators ({} % damping) on each point's absolute acceleration.", 100.0 * case.evaluation().srs_damping),
            svg: rheodyn::output::srs_plot::ShockSpectrumPlot::new(case.title(), &spectra).render(),
        });
    }
    if let Some(w) = waterfall_svg {
        figures.push(Figure {
            id: "waterfall".into(),
            caption: "Waterfall: the spectrum of the channel per window against rotor speed, order lines overlaid; the tracked order cuts and the overall level below.".into(),
            svg: w.to_string(),
        });
    }
    figures
}

/// Stage the shock response spectra at `p`: the plot (`.svg`) or the table (`.csv`) of every
/// observed point and axis that moved.
pub(super) fn stage_srs(
    staged: &mut Staged,
    p: &Path,
    title: &str,
    shock: &ShockSummary,
) -> Result<(), String> {
    let spectra: Vec<(String, &ShockSpectrum)> = shock
        .spectra
        .iter()
        .filter(|(_, s)| s.maximax_m_s2.iter().any(|x| *x != 0.0))
        .map(|(n, s)| (n.clone(), s))
        .collect();
    if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
        let svg = rheodyn::output::srs_plot::ShockSpectrumPlot::new(title, &spectra).render();
        staged.stage_bytes(p, svg.as_bytes()).map_err(|f| f.message)
    } else {
        let tmp = output::incomplete_path(p);
        rheodyn::evaluation::shock::write_csv(&tmp, &spectra)
            .map(|()| staged.adopt(&tmp, p))
            .map_err(|e| e.to_string())
    }
}

/// Stage the order tracks at `p`: UFF58 (ASCII, or binary 58b with `binary`) for `.uff`,
/// else the CSV table.
pub(super) fn stage_orders(
    staged: &mut Staged,
    p: &Path,
    title: &str,
    tracks: &OrderTracks,
    binary: bool,
) -> Result<(), String> {
    let bytes = if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("uff")) {
        uff::functions_58(&tracks.uff(title), uff::Encoding::binary_if(binary))
            .map_err(|e| format!("{}: {e}", p.display()))?
    } else {
        tracks.csv().into_bytes()
    };
    staged.stage_bytes(p, &bytes).map_err(|f| f.message)
}
