//! `rheodyn._rheodyn`: the Python extension module of rheodyn (pyo3 + numpy).
//!
//! A `PyCase` (`rheodyn.Case`) is a validated case and its assembled model; each of its
//! computing methods is one call of `calls` with the Python keyword arguments as the
//! options of the command's plan (`rheodyn::plan`: the command line's guards), run with the
//! GIL released, its result converted to Python values (numpy arrays for
//! columns). Errors: `rheodyn.CaseError` (a `ValueError`) for a case that does not validate,
//! with attributes `file`, `line`, `column`, `key`; `ValueError` naming the keyword for a bad
//! option (attribute `option`); `RuntimeError` for a computation that fails;
//! `KeyboardInterrupt` when Ctrl-C stops a run.
//!
//! The Python package (`python/rheodyn/__init__.py`) re-exports these and wraps the result
//! of `simulate` in a small class.

mod calls;

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::time::Duration;

use numpy::PyArray1;
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyTypeError,
    PyUserWarning, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use calls::{Failure, Pace};
use rheodyn::model::{Case, CaseError, Diagnostic, Model};
use rheodyn::output::AttrValue;
use rheodyn::plan::{PlanError, ResponseOptions, SimulateOptions, TuneOptions, ValidateOptions};
use rheodyn::study::KeyPath;
use rheodyn::study::{parse_with, LoadError, Override};

pyo3::create_exception!(
    rheodyn,
    PyCaseErrorType,
    PyValueError,
    "A case that does not validate: the message names the file, line:column where there is one, and the key; attributes `file`, `line`, `column` (None when the problem is not at a place in the text, e.g. an overridden value) and `key` (the dotted key, '' when none)."
);

/// How often (wall time) a run checks for Ctrl-C and calls the progress callback.
const PACE: Duration = Duration::from_millis(100);

/// A `rheodyn.CaseError` with its attributes.
fn case_error(
    py: Python<'_>,
    message: String,
    file: &Path,
    location: Option<(usize, usize)>,
    key: &str,
) -> PyErr {
    let err = PyCaseErrorType::new_err(message);
    let v = err.value(py);
    let set = || -> PyResult<()> {
        v.setattr("file", file.display().to_string())?;
        v.setattr("line", location.map(|l| l.0))?;
        v.setattr("column", location.map(|l| l.1))?;
        v.setattr("key", key)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn diagnostic_error(py: Python<'_>, message: String, d: &Diagnostic) -> PyErr {
    case_error(
        py,
        message,
        &d.file,
        d.location.as_ref().map(|l| (l.line, l.column)),
        &d.key,
    )
}

/// A case that could not be loaded: `CaseError` (or `FileNotFoundError` / `OSError` for a
/// file that cannot be read).
fn load_error(py: Python<'_>, e: LoadError) -> PyErr {
    let message = e.to_string();
    match e {
        LoadError::Case(CaseError::Read { path, source }) => {
            if source.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err((2, message, path.display().to_string()))
            } else {
                PyOSError::new_err(message)
            }
        }
        LoadError::Case(CaseError::Invalid(d)) => diagnostic_error(py, message, &d),
        LoadError::Override { file, error } => {
            let key = error.given.split_once('=').map_or("", |(k, _)| k.trim());
            case_error(py, message, &file, None, key)
        }
        LoadError::Invalid { diagnostic, .. } | LoadError::InvalidWith { diagnostic, .. } => {
            diagnostic_error(py, message, &diagnostic)
        }
    }
}

/// A failed call: `ValueError` naming the option (a `CaseError` when the case itself does
/// not assemble), `RuntimeError`, or the exception that stopped a run.
fn failure(py: Python<'_>, f: Failure, stopped: Option<PyErr>) -> PyErr {
    let value_error = |message: String, option: Option<&str>| {
        let err = PyValueError::new_err(message);
        match err.value(py).setattr("option", option) {
            Ok(()) => err,
            Err(e) => e,
        }
    };
    match f {
        Failure::Plan(PlanError::Case(e)) => match e.diagnostic() {
            Some(d) => diagnostic_error(py, e.to_string(), d),
            None => PyOSError::new_err(e.to_string()),
        },
        Failure::Plan(e) => value_error(
            e.describe(|o| calls::keyword(o).to_string()),
            e.option().map(calls::keyword),
        ),
        Failure::Option { option, message } => value_error(message, Some(option)),
        Failure::Run(m) => PyRuntimeError::new_err(m),
        Failure::Stopped => {
            stopped.unwrap_or_else(|| PyKeyboardInterrupt::new_err("the run was stopped"))
        }
    }
}

/// Issue each warning as a `UserWarning`.
fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    for w in warnings {
        let msg = CString::new(w.replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &msg, 1)?;
    }
    Ok(())
}

/// A Python value as a TOML value: bool, int, float, str, a list/tuple of values, a dict
/// (an inline table), or anything with `tolist()` (numpy arrays and scalars).
fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<toml_edit::Value> {
    use toml_edit::{Array, InlineTable, Value};
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Value::from(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract()?;
        return Ok(Value::from(i));
    }
    if v.is_instance_of::<PyFloat>() {
        let f: f64 = v.extract()?;
        return Ok(Value::from(f));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::from(s.extract::<String>()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Array::new();
        for item in v.try_iter()? {
            a.push_formatted(toml_value(&item?)?);
        }
        return Ok(Value::Array(a));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = InlineTable::new();
        for (k, item) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("a table key must be a str, not {k:?}"))
            })?;
            t.insert(&k, toml_value(&item)?);
        }
        return Ok(Value::InlineTable(t));
    }
    if v.hasattr("tolist")? {
        let plain = v.call_method0("tolist")?;
        if !plain.is(v) {
            return toml_value(&plain);
        }
    }
    Err(PyTypeError::new_err(format!(
        "cannot set a case value from {}: give a bool, int, float, str, list or dict",
        v.get_type().name()?
    )))
}

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// Column `c` of `rows` (row-major, `width` values a row).
fn column(rows: &[f64], width: usize, c: usize) -> Vec<f64> {
    rows.iter().skip(c).step_by(width.max(1)).copied().collect()
}

fn attrs_dict<'py>(py: Python<'py>, attrs: &[(String, AttrValue)]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in attrs {
        match v {
            AttrValue::Str(s) => d.set_item(k, s)?,
            AttrValue::F64(x) => d.set_item(k, x)?,
            AttrValue::U64(n) => d.set_item(k, n)?,
            AttrValue::Bool(b) => d.set_item(k, b)?,
        }
    }
    Ok(d)
}

/// A validated case and its assembled model.
///
/// `Case.load(path)` or `Case.from_toml(text, name="case.toml")`; `case.set(key, value)`
/// returns a new case with one more override, validated again exactly like the file.
#[pyclass(frozen, module = "rheodyn", name = "Case")]
struct PyCase {
    /// The file's text, before any override.
    source: String,
    /// The overrides applied, in order.
    overrides: Vec<Override>,
    case: Case,
    model: Model,
}

impl PyCase {
    fn build(
        py: Python<'_>,
        path: &Path,
        source: String,
        overrides: Vec<Override>,
    ) -> PyResult<PyCase> {
        let (case, model) = py
            .detach(|| parse_with(path, &source, &overrides))
            .map_err(|e| load_error(py, e))?;
        Ok(PyCase {
            source,
            overrides,
            case,
            model,
        })
    }
}

#[pymethods]
impl PyCase {
    /// Read and validate a case file (`CaseError` when it does not validate,
    /// `FileNotFoundError` when it does not exist).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyCase> {
        let source = std::fs::read_to_string(&path).map_err(|source| {
            load_error(
                py,
                LoadError::Case(CaseError::Read {
                    path: path.clone(),
                    source,
                }),
            )
        })?;
        PyCase::build(py, &path, source, Vec::new())
    }

    /// Validate case TOML given as text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "case.toml"))]
    fn from_toml(py: Python<'_>, text: String, name: &str) -> PyResult<PyCase> {
        PyCase::build(py, Path::new(name), text, Vec::new())
    }

    /// A new case with `key` set to `value`: the command line's `--set KEY=VALUE`. `key` is
    /// a dotted path with 1-based indices or `*` (`absorber[*].tuned_hz`,
    /// `materials.mount.A`, `time.duration`); `value` is a Python value (float, int, bool,
    /// str, list, dict, numpy array), stored as the TOML value it maps to. The case is then
    /// validated again exactly like a file with that `--set` (`CaseError` naming the key).
    fn set(&self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<PyCase> {
        let path = KeyPath::parse(key).map_err(|e| {
            case_error(
                py,
                format!("{}: {}", self.case.path().display(), e),
                self.case.path(),
                None,
                key,
            )
        })?;
        let mut overrides = self.overrides.clone();
        overrides.push(Override::new(path, toml_value(value)?));
        PyCase::build(py, self.case.path(), self.source.clone(), overrides)
    }

    /// The case's title.
    #[getter]
    fn title(&self) -> &str {
        self.case.title()
    }

    /// The case file's path (or the name given to `from_toml`), as a str.
    #[getter]
    fn path(&self) -> String {
        self.case.path().display().to_string()
    }

    /// The case TOML with every override applied (what the runs use).
    #[getter]
    fn text(&self) -> &str {
        self.case.text()
    }

    /// The overrides applied, as `KEY=VALUE` (TOML values).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.iter().map(Override::given).collect()
    }

    fn __repr__(&self) -> String {
        let mut s = format!("Case({:?}, title={:?}", self.path(), self.case.title());
        if !self.overrides.is_empty() {
            s.push_str(&format!(", overrides={:?}", self.overrides()));
        }
        s + ")"
    }

    /// The steady-state response over a frequency grid (`rheodyn response`): a dict of
    /// numpy arrays keyed by the CSV column names (`f_hz`, `paw1.x.level_db`, …), in the
    /// CSV's order.
    #[pyo3(signature = (from_hz = None, to_hz = None, points = None, order = 1))]
    fn response<'py>(
        &self,
        py: Python<'py>,
        from_hz: Option<f64>,
        to_hz: Option<f64>,
        points: Option<usize>,
        order: u32,
    ) -> PyResult<Bound<'py, PyDict>> {
        let o = ResponseOptions {
            from_hz,
            to_hz,
            points,
            order,
        };
        let table = py
            .detach(|| calls::response(&self.case, &self.model, o))
            .map_err(|f| failure(py, f, None))?;
        let d = PyDict::new(py);
        for c in table.columns {
            d.set_item(c.channel.name(), array(py, c.values))?;
        }
        Ok(d)
    }

    /// The complex natural frequencies (`rheodyn modes`): the columns of the modes CSV,
    /// numpy arrays `mode` (int), `f_hz`, `decay_1_per_s`, `damping_ratio` and `dominant`
    /// (str).
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = py
            .detach(|| calls::modes(&self.model))
            .map_err(|f| failure(py, f, None))?;
        let d = PyDict::new(py);
        d.set_item(
            "mode",
            PyArray1::from_vec(py, rows.iter().map(|r| r.mode as i64).collect()),
        )?;
        d.set_item("f_hz", array(py, rows.iter().map(|r| r.f_hz).collect()))?;
        d.set_item(
            "decay_1_per_s",
            array(py, rows.iter().map(|r| r.decay_1_per_s).collect()),
        )?;
        d.set_item(
            "damping_ratio",
            array(py, rows.iter().map(|r| r.damping_ratio).collect()),
        )?;
        let dominant = rows.iter().map(|r| r.dominant.clone()).collect::<Vec<_>>();
        d.set_item(
            "dominant",
            py.import("numpy")?.call_method1("array", (dominant,))?,
        )?;
        Ok(d)
    }

    /// Minimax tuning of every absorber over a rotor speed band (`rheodyn tune`): `band`
    /// and `search` are `(LO, HI)` in Hz, `channels` as `--channel` (`"paw1.x,paw3"`,
    /// `"*.x"`), `mistune` a relative common detuning (the robust optimum), `vary_damping`
    /// also optimises a common damping ratio.
    #[pyo3(signature = (band, search = None, order = 1, quantity = "acceleration", channels = None, mistune = None, vary_damping = false))]
    #[allow(clippy::too_many_arguments)]
    fn tune<'py>(
        &self,
        py: Python<'py>,
        band: (f64, f64),
        search: Option<(f64, f64)>,
        order: u32,
        quantity: &str,
        channels: Option<String>,
        mistune: Option<f64>,
        vary_damping: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let o = TuneOptions {
            band_hz: band,
            search_hz: search,
            order,
            quantity: quantity.to_string(),
            channels,
            mistune,
            vary_damping,
        };
        let t = py
            .detach(|| calls::tune(&self.case, &self.model, o))
            .map_err(|f| failure(py, f, None))?;
        let name = |&(p, ax): &(usize, usize)| {
            format!("{}.{}", self.case.observers()[p].name, ["x", "y", "z"][ax])
        };
        let r = &t.outcome.result;
        let d = PyDict::new(py);
        d.set_item("has_optimum", t.outcome.has_optimum)?;
        if t.outcome.has_optimum {
            d.set_item("optimum_hz", r.optimum_hz)?;
            d.set_item("max_level_db", r.optimum.level_db)?;
            d.set_item("worst_channel", name(&(r.optimum.point, r.optimum.axis)))?;
            d.set_item("worst_f_hz", r.optimum.f_hz)?;
        } else {
            for k in ["optimum_hz", "max_level_db", "worst_channel", "worst_f_hz"] {
                d.set_item(k, py.None())?;
            }
        }
        d.set_item("spread_db", r.spread_db)?;
        d.set_item("tuned_hz", array(py, r.curve.iter().map(|c| c.0).collect()))?;
        d.set_item(
            "max_level_db_curve",
            array(py, r.curve.iter().map(|c| c.1).collect()),
        )?;
        d.set_item("band", t.band)?;
        d.set_item("search", t.search)?;
        d.set_item("channels", t.channels.iter().map(name).collect::<Vec<_>>())?;
        d.set_item(
            "unreachable",
            t.outcome
                .judged
                .unreachable
                .iter()
                .map(name)
                .collect::<Vec<_>>(),
        )?;
        match &t.robust {
            Some(rb) => {
                let rd = PyDict::new(py);
                rd.set_item("mistune", rb.mistune)?;
                rd.set_item("robust_hz", rb.robust_hz)?;
                rd.set_item("robust_level_db", rb.robust_level_db)?;
                rd.set_item("robust_worst_db", rb.robust_worst_db)?;
                rd.set_item("nominal_hz", rb.nominal_hz)?;
                rd.set_item("nominal_worst_db", rb.nominal_worst_db)?;
                d.set_item("robust", rd)?;
            }
            None => d.set_item("robust", py.None())?,
        }
        match &t.damping {
            Some(dm) => {
                let dd = PyDict::new(py);
                dd.set_item("tuned_hz", dm.tuned_hz)?;
                dd.set_item("damping_ratio", dm.damping_ratio)?;
                dd.set_item("level_db", dm.level_db)?;
                d.set_item("damping", dd)?;
            }
            None => d.set_item("damping", py.None())?,
        }
        Ok(d)
    }

    /// A time-domain run kept in memory (`rheodyn simulate`), as a `rheodyn.Simulation`
    /// made from the dict: `channels` (numpy arrays keyed by the CSV trace names, `time`
    /// first), `paths` and `units` (of each channel), `tracking` (keyed by the HDF5 paths
    /// `tracking/order1/…`), `summary` (the `/summary` attributes), `stop_reason`,
    /// `complete`, `steps`, `dt_s`, `every`, `history`, `warnings`. `progress(t, duration)`
    /// is called about every 0.1 s of wall time and once at the end; Ctrl-C stops the run
    /// with `KeyboardInterrupt`, an exception of `progress` stops it with that exception.
    #[pyo3(signature = (dt = None, duration = None, every = None, speed_hz = None, history = None, tolerance = None, progress = None, scheme = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        dt: Option<f64>,
        duration: Option<f64>,
        every: Option<u64>,
        speed_hz: Option<f64>,
        history: Option<String>,
        tolerance: Option<f64>,
        progress: Option<Bound<'py, PyAny>>,
        scheme: Option<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = SimulateOptions {
            dt,
            duration_s: duration,
            history: calls::history(history.as_deref()).map_err(|f| failure(py, f, None))?,
            tolerance,
            every,
            speed_hz,
            checkpoint_every_s: None,
            scheme: scheme.as_deref().map(scheme_of).transpose()?,
        };
        if let Some(p) = &progress {
            if !p.is_callable() {
                return Err(PyTypeError::new_err(
                    "progress must be callable: progress(t, duration)",
                ));
            }
        }
        let callback: Option<Py<PyAny>> = progress.map(Bound::unbind);
        let mut stopped: Option<PyErr> = None;
        let mut pace = Pace::new(PACE);
        let outcome = py.detach(|| {
            let mut hook = |p: &rheodyn::time::Progress| -> bool {
                if !pace.due() {
                    return true;
                }
                Python::attach(|py| {
                    let r = py.check_signals().and_then(|()| match &callback {
                        Some(cb) => cb.call1(py, (p.t, p.duration)).map(drop),
                        None => Ok(()),
                    });
                    match r {
                        Ok(()) => true,
                        Err(e) => {
                            stopped = Some(e);
                            false
                        }
                    }
                })
            };
            calls::simulate(&self.case, &self.model, o, &mut hook)
        });
        let out = outcome.map_err(|f| failure(py, f, stopped))?;
        warn_all(py, &out.warnings)?;
        if let Some(cb) = &callback {
            cb.call1(py, (out.t, out.settings.duration()))?;
        }
        let width = out.channels.len();
        let channels = PyDict::new(py);
        let paths = PyDict::new(py);
        let units = PyDict::new(py);
        for (i, c) in out.channels.iter().enumerate() {
            channels.set_item(c.name(), array(py, column(&out.rows, width, i)))?;
            paths.set_item(c.name(), &c.path)?;
            units.set_item(c.name(), &c.units)?;
        }
        let tw = out.tracking_channels.len();
        let tracking = PyDict::new(py);
        for (i, c) in out.tracking_channels.iter().enumerate() {
            tracking.set_item(&c.path, array(py, column(&out.tracking, tw, i)))?;
        }
        let d = PyDict::new(py);
        d.set_item("channels", channels)?;
        d.set_item("paths", paths)?;
        d.set_item("units", units)?;
        d.set_item("tracking", tracking)?;
        d.set_item("summary", attrs_dict(py, &out.summary.attrs())?)?;
        d.set_item("stop_reason", out.stop.describe())?;
        d.set_item("complete", out.stop == rheodyn::time::StopReason::Completed)?;
        d.set_item("steps", out.steps)?;
        d.set_item("dt_s", out.settings.dt().get())?;
        d.set_item("every", out.settings.every())?;
        d.set_item("history", out.settings.history().name())?;
        d.set_item("warnings", out.warnings)?;
        py.import("rheodyn")?.getattr("Simulation")?.call1((d,))
    }

    /// Time domain against frequency domain at constant speeds (`rheodyn validate`): a
    /// dict with `max_error`, `settled`, `agrees` (every error within `tolerance` and every
    /// transient settled) and `reports`, one dict per speed. The library's validation has no
    /// stop hook: Ctrl-C (seen at a progress report) raises `KeyboardInterrupt` when it returns.
    #[pyo3(signature = (at = None, tolerance = 1e-3, dt = None, max_duration = 300.0, progress = None, scheme = "extrapolated", start = "steady"))]
    #[allow(clippy::too_many_arguments)]
    fn validate<'py>(
        &self,
        py: Python<'py>,
        at: Option<Vec<f64>>,
        tolerance: f64,
        dt: Option<f64>,
        max_duration: f64,
        progress: Option<Bound<'py, PyAny>>,
        scheme: &str,
        start: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let start = rheodyn::steady::ValidateStart::from_name(start).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown start {start:?}: expected one of steady, rest"
            ))
        })?;
        let o = ValidateOptions {
            at_hz: at,
            tolerance,
            dt,
            max_duration_s: max_duration,
            scheme: scheme_of(scheme)?,
            start,
        };
        let callback: Option<Py<PyAny>> = progress.map(Bound::unbind);
        let mut stopped: Option<PyErr> = None;
        let mut pace = Pace::new(PACE);
        let outcome = py.detach(|| {
            let mut hook = |i: usize, t: f64, t_end: f64| {
                if stopped.is_some() || !pace.due() {
                    return;
                }
                Python::attach(|py| {
                    let r = py.check_signals().and_then(|()| match &callback {
                        Some(cb) => cb.call1(py, (i, t, t_end)).map(drop),
                        None => Ok(()),
                    });
                    if let Err(e) = r {
                        stopped = Some(e);
                    }
                });
            };
            calls::validate(&self.case, &self.model, o, &mut hook)
        });
        if let Some(e) = stopped {
            return Err(e);
        }
        let out = outcome.map_err(|f| failure(py, f, None))?;
        warn_all(py, &out.warnings)?;
        let reports = PyList::empty(py);
        for r in &out.reports {
            let d = PyDict::new(py);
            d.set_item("speed_hz", r.speed_hz)?;
            d.set_item("dt", r.dt)?;
            d.set_item("dt_chosen", r.dt_chosen)?;
            d.set_item("max_error", r.max_error)?;
            d.set_item("settled", r.settled)?;
            d.set_item("residual_transient", r.residual_transient)?;
            d.set_item("fit_residual", r.fit_residual)?;
            d.set_item("steps", r.steps)?;
            d.set_item("duration_s", r.duration_s)?;
            d.set_item("start", r.start.name())?;
            d.set_item("worst", r.worst().map(|w| w.name().to_string()))?;
            let channels = PyList::empty(py);
            for c in &r.channels {
                let cd = PyDict::new(py);
                cd.set_item("channel", c.name())?;
                cd.set_item("order", c.order)?;
                cd.set_item("amp_time", c.time_amplitude())?;
                cd.set_item("amp_freq", c.frequency_amplitude())?;
                cd.set_item("phase_time_deg", c.time_phase_deg())?;
                cd.set_item("phase_freq_deg", c.frequency_phase_deg())?;
                cd.set_item("error", c.error)?;
                channels.append(cd)?;
            }
            d.set_item("channels", channels)?;
            reports.append(d)?;
        }
        let d = PyDict::new(py);
        d.set_item("max_error", out.summary.max_error)?;
        d.set_item("settled", out.summary.settled)?;
        d.set_item("agrees", out.summary.agrees(tolerance))?;
        d.set_item("speeds", out.speeds)?;
        d.set_item("reports", reports)?;
        Ok(d)
    }
}

/// The extension module.
#[pymodule]
fn _rheodyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCase>()?;
    m.add("CaseError", m.py().get_type::<PyCaseErrorType>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// A step scheme by name (`newmark` or `extrapolated`), else `ValueError`.
fn scheme_of(name: &str) -> PyResult<rheodyn::settings::Scheme> {
    rheodyn::settings::Scheme::from_name(name).ok_or_else(|| {
        pyo3::exceptions::PyValueError::new_err(format!(
            "unknown scheme {name:?}: expected one of {}",
            rheodyn::settings::Scheme::NAMES.join(", ")
        ))
    })
}
