//! The output flags of `simulate`, checked before any work (exit 2): each file's extension,
//! and the combinations refused — `--uff-binary` without `--orders FILE.uff`; `--orders`,
//! `--srs` and `--waterfall` on a continued run (they are collected over the whole run); `--srs`
//! without a `[[base]]` pulse or record and an observed point.

use std::path::Path;

use super::super::export::check_extension;
use super::super::Failure;
use super::Args;
use rheodyn::model::Case;

/// Check the output flags of `a` for `case` writing the trace `out`: the trace's extension
/// (`h5` or `csv`).
pub(super) fn check(a: &Args, case: &Case, out: &Path) -> Result<String, Failure> {
    let ext = check_extension(out, &["h5", "csv"], "-o")?;
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    if let Some(p) = &a.report {
        check_extension(p, &["html"], "--report")?;
    }
    let orders_ext = a
        .orders
        .as_ref()
        .map(|p| check_extension(p, &["csv", "uff"], "--orders"))
        .transpose()?;
    if a.uff_binary && orders_ext.as_deref() != Some("uff") {
        return Err(Failure::bad_input(
            "--uff-binary: it encodes the order tracks of --orders FILE.uff; give --orders FILE.uff",
        ));
    }
    if let Some(p) = &a.orders {
        if a.resume {
            return Err(Failure::bad_input(format!(
                "--orders {}: the order tracks are collected over the whole run; run again without --continue",
                p.display()
            )));
        }
    }
    if let Some(p) = &a.srs {
        check_extension(p, &["csv", "svg"], "--srs")?;
        if a.resume {
            return Err(Failure::bad_input(format!(
                "--srs {}: the shock response spectra are collected over the whole run; run again without --continue",
                p.display()
            )));
        }
        let shock = case.bases().iter().any(|b| {
            matches!(
                b.signal,
                rheodyn::model::BaseSignal::Pulse(_) | rheodyn::model::BaseSignal::Record(_)
            )
        });
        if !shock || case.observers().is_empty() {
            return Err(Failure::bad_input(format!(
                "--srs {}: {}: the shock response spectra are those of the observed points under a [[base]] pulse or record; the case has {}",
                p.display(),
                a.case.display(),
                if shock { "no [[observe]] point" } else { "no [[base]] pulse or record" }
            )));
        }
    }
    if let Some(p) = &a.waterfall {
        check_extension(p, &["svg"], "--waterfall")?;
        if a.resume {
            return Err(Failure::bad_input(
                "--waterfall cannot be combined with --continue: the spectra of the run before the checkpoint are not kept in it (run again without --continue)",
            ));
        }
    }
    Ok(ext)
}
