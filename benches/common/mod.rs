//! What the benches share: the edited paper case and the medians criterion wrote.

/// The paper machine's case text edited: every material's `alpha` set to `alpha`, every
/// material `kernel = "elastic"` (its kernel parameters dropped) when `memoryless`, and the
/// run-up replaced by a constant `speed_hz`. The caller validates the result (a validated
/// case is not edited in place).
#[allow(dead_code)] // not every bench that shares this module edits the case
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
#[allow(dead_code)]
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

/// What a child process of a bench took: its wall time, CPU time (user + system) and peak
/// resident memory.
#[allow(dead_code)] // not every bench that shares this module runs children
pub struct ChildRun {
    pub wall: std::time::Duration,
    pub cpu: std::time::Duration,
    pub max_rss_kb: i64,
}

/// Run `binary args` in `dir` to the end (on one rayon thread when `one_thread`; output
/// discarded); panics unless it exits 0. The child is reaped by `wait4`, which gives its own rusage, not by
/// `Child::wait`.
#[allow(dead_code, clippy::zombie_processes)]
pub fn run_child(binary: &str, args: &[&str], dir: &std::path::Path, one_thread: bool) -> ChildRun {
    use std::process::{Command, Stdio};
    let t0 = std::time::Instant::now();
    let mut command = Command::new(binary);
    if one_thread {
        command.env("RAYON_NUM_THREADS", "1");
    }
    let child = command
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let mut status = 0;
    // SAFETY: an all-zero rusage is valid; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{args:?} failed"
    );
    let tv = |t: libc::timeval| std::time::Duration::new(t.tv_sec as u64, 1000 * t.tv_usec as u32);
    ChildRun {
        wall: t0.elapsed(),
        cpu: tv(usage.ru_utime) + tv(usage.ru_stime),
        max_rss_kb: usage.ru_maxrss,
    }
}
