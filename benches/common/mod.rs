//! What the benches share: the edited paper case and the medians criterion wrote.

/// The paper machine's case text edited: every material's `alpha` set to `alpha`, every
/// material `kernel = "elastic"` (its kernel parameters dropped) when `memoryless`, and the
/// run-up replaced by a constant `speed_hz`. The caller validates the result (a validated
/// case is not edited in place).
pub fn edit_paper_case(
    text: &str,
    alpha: Option<f64>,
    memoryless: bool,
    speed_hz: Option<f64>,
) -> String {
    let mut out = String::new();
    let mut in_material = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_material = line.starts_with("[materials.");
        }
        let t = line.trim_start();
        let kernel_key = ["A =", "alpha =", "beta ="]
            .iter()
            .any(|k| t.starts_with(k));
        let edited = match speed_hz {
            Some(s) if line.starts_with("run_up =") || line.starts_with("profile =") => {
                format!("speed_hz = {s:?}")
            }
            _ if in_material && memoryless && t.starts_with("kernel =") => {
                "kernel = \"elastic\"".to_string()
            }
            _ if in_material && memoryless && kernel_key => continue,
            _ => match alpha {
                Some(al) if in_material && t.starts_with("alpha =") => format!("alpha = {al:?}"),
                _ => line.to_string(),
            },
        };
        out.push_str(&edited);
        out.push('\n');
    }
    out
}

/// The median criterion measured for `group/name` in this workspace (seconds per iteration),
/// read back from `target/criterion/…/new/estimates.json`.
pub fn criterion_median(group: &str, name: &str) -> Option<f64> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/criterion")
        .join(group)
        .join(name)
        .join("new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let at = text.find("\"median\"")?;
    let rest = &text[at..];
    let p = rest.find("\"point_estimate\":")? + "\"point_estimate\":".len();
    let end = rest[p..].find([',', '}'])?;
    rest[p..p + end]
        .trim()
        .parse::<f64>()
        .ok()
        .map(|ns| ns * 1e-9)
}
