//! The study file (SPEC §8): which case, which command with which options, the grid of
//! `[[vary]]` keys and the optional Monte Carlo `[random]` perturbations.
//!
//! ```toml
//! case = "../paper_machine.toml"      # relative to the study file
//! command = "tune"                    # check | response | modes | tune | simulate | validate
//! args = ["--band", "48:51.25"]       # the command's own options
//! [[vary]]
//! key = "absorber[*].mass"
//! values = [[6.0], [9.0], [12.0]]     # or range = { from = 6.0, to = 12.0, points = 4 }
//! [random]
//! samples = 200
//! seed = 7
//! [[random.perturb]]
//! key = "absorber[*].tuned_hz"
//! relative_sd = 0.01                  # value × (1 + sd·z), z standard normal
//! # or uniform = [-0.02, 0.02]        # value × (1 + u), u uniform in [low, high)
//! ```
//! A `range` gives `points` values `from + (to − from)·i/(points − 1)` (`points = 1`: `from`);
//! on a key whose value in the case is an array of numbers (`mass = [9.0]`) each range value
//! fills every element, so `range` works on per-stage keys too. Every error names the study
//! file, line and column, the key and what would be valid; every `[[vary]]` and perturbed key
//! must exist in the case.

use std::ops::Range as Span;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::overrides::{ConcretePath, KeyPath};
use crate::model::one_of;
use crate::model::{CaseError, Diagnostic};

/// The commands a study can run.
pub const COMMANDS: [&str; 6] = ["check", "response", "modes", "tune", "simulate", "validate"];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    case: Spanned<String>,
    command: Spanned<String>,
    #[serde(default)]
    args: Vec<String>,
    #[serde(default)]
    vary: Vec<Spanned<RawVary>>,
    random: Option<Spanned<RawRandom>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVary {
    key: Spanned<String>,
    values: Option<Spanned<Vec<toml::Value>>>,
    range: Option<Spanned<RawRange>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: f64,
    to: f64,
    points: i64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRandom {
    samples: Spanned<i64>,
    seed: Spanned<i64>,
    #[serde(default)]
    perturb: Vec<Spanned<RawPerturb>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPerturb {
    key: Spanned<String>,
    relative_sd: Option<Spanned<f64>>,
    uniform: Option<Spanned<[f64; 2]>>,
}

/// How a grid key takes its values.
#[derive(Debug, Clone)]
pub enum VaryValues {
    /// TOML values, each set as written.
    Values(Vec<toml_edit::Value>),
    /// Numbers; on an array-valued key each fills every element.
    Range(Vec<f64>),
}

/// One `[[vary]]`.
#[derive(Debug, Clone)]
pub struct Vary {
    /// The key varied, as written (`absorber[*].mass`).
    pub key: KeyPath,
    /// The values it takes.
    pub values: VaryValues,
}

impl Vary {
    /// Number of values.
    pub fn len(&self) -> usize {
        match &self.values {
            VaryValues::Values(v) => v.len(),
            VaryValues::Range(v) => v.len(),
        }
    }
    /// Whether there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The law of a perturbation, relative to the value it perturbs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Perturbation {
    /// `x (1 + sd z)`, z standard normal.
    Normal {
        /// Standard deviation relative to the value.
        relative_sd: f64,
    },
    /// `x (1 + u)`, u uniform in `[low, high)`.
    Uniform {
        /// Lowest relative change (included).
        low: f64,
        /// Highest relative change (excluded).
        high: f64,
    },
}

/// One `[[random.perturb]]`: a key and the law its every selected element is drawn by.
#[derive(Debug, Clone)]
pub struct Perturb {
    /// The key perturbed, as written.
    pub key: KeyPath,
    /// The law of the draw.
    pub law: Perturbation,
}

/// `[random]`.
#[derive(Debug, Clone)]
pub struct RandomDraws {
    /// Draws per grid point.
    pub samples: u64,
    /// Seed of the generator.
    pub seed: u64,
    /// The keys perturbed.
    pub perturb: Vec<Perturb>,
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The case file, resolved against the study's directory.
    pub case_path: PathBuf,
    /// The case file's text.
    pub case_text: String,
    /// The command every point runs (`response`, `tune`, …).
    pub command: String,
    /// The command's options.
    pub args: Vec<String>,
    /// The grid, in file order.
    pub vary: Vec<Vary>,
    /// The random draws, if any.
    pub random: Option<RandomDraws>,
}

/// Errors of loading a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file cannot be read.
    #[error("{}: cannot read the study file: {source}", path.display())]
    Read {
        /// The study file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The study (or its case) is invalid: file, line, column, key.
    #[error("{0}")]
    Invalid(Box<Diagnostic>),
}

impl From<CaseError> for StudyError {
    fn from(e: CaseError) -> Self {
        match e {
            CaseError::Read { path, source } => StudyError::Read { path, source },
            CaseError::Invalid(d) => StudyError::Invalid(d),
        }
    }
}

struct Checker<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Checker<'_> {
    fn err<T>(
        &self,
        span: Option<Span<usize>>,
        key: &str,
        msg: impl Into<String>,
    ) -> Result<T, StudyError> {
        Err(CaseError::invalid(self.path, self.text, span, key, msg).into())
    }
}

const MAX_POINTS: u64 = 100_000_000;

impl Study {
    /// Read and validate a study file (and read its case).
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Study::parse(path, &text)
    }

    /// Validate study text; the case is read relative to `path`'s directory.
    pub fn parse(path: &Path, text: &str) -> Result<Study, StudyError> {
        let c = Checker { path, text };
        let raw: RawStudy = toml::from_str(text).map_err(|e| {
            let msg = e.message().trim().to_string();
            let msg = match msg.strip_prefix("unknown field `") {
                Some(rest) => format!(
                    "unknown key `{}",
                    rest.replace("expected one of", "valid keys here:")
                ),
                None => msg,
            };
            StudyError::from(CaseError::invalid(path, text, e.span(), "", msg))
        })?;
        if !COMMANDS.contains(&raw.command.get_ref().as_str()) {
            return c.err(
                Some(raw.command.span()),
                "command",
                format!(
                    "`{}` is not a command a study runs: {}",
                    raw.command.get_ref(),
                    one_of(raw.command.get_ref(), &COMMANDS)
                ),
            );
        }
        let dir = path.parent().unwrap_or(Path::new(""));
        let case_path = dir.join(raw.case.get_ref());
        let case_text = match std::fs::read_to_string(&case_path) {
            Ok(t) => t,
            Err(e) => {
                return c.err(
                    Some(raw.case.span()),
                    "case",
                    format!(
                        "cannot read the case {} (paths are relative to the study file): {e}",
                        case_path.display()
                    ),
                )
            }
        };
        let case_doc: toml_edit::DocumentMut = match case_text.parse() {
            Ok(d) => d,
            Err(e) => {
                // where the case stops being TOML, without echoing its text: `case` may name
                // a file that is no case at all (`/etc/passwd`)
                let at = e
                    .span()
                    .map(|s| crate::model::error::Location::of_offset(&case_text, s.start));
                return c.err(
                    Some(raw.case.span()),
                    "case",
                    format!(
                        "{} is not a TOML case file: it is not valid TOML{} (a case is the TOML file of SPEC §5)",
                        case_path.display(),
                        at.map_or_else(String::new, |l| format!(
                            " from its line {}, column {}",
                            l.line, l.column
                        ))
                    ),
                );
            }
        };
        let key =
            |s: &Spanned<String>, name: &str| -> Result<(KeyPath, Vec<ConcretePath>), StudyError> {
                let k = KeyPath::parse(s.get_ref()).map_err(|e| {
                    StudyError::from(CaseError::invalid(
                        path,
                        text,
                        Some(s.span()),
                        name,
                        e.message.clone(),
                    ))
                })?;
                match k.expand(&case_doc) {
                    Ok(p) if !p.is_empty() => Ok((k, p)),
                    Ok(_) => c.err(
                        Some(s.span()),
                        name,
                        format!("`{k}` selects nothing in the case"),
                    ),
                    Err(m) => c.err(
                        Some(s.span()),
                        name,
                        format!("`{k}`: {m} (in {})", case_path.display()),
                    ),
                }
            };
        let mut vary = Vec::new();
        // the elements each earlier [[vary]] sets: a second key setting one of them (or a
        // table holding one, or an element of one) would make a column that is ignored
        let mut varied: Vec<(usize, Vec<ConcretePath>)> = Vec::new();
        let mut grid: u64 = 1;
        for (i, v) in raw.vary.iter().enumerate() {
            let name = format!("vary[{}]", i + 1);
            let r = v.get_ref();
            let (k, paths) = key(&r.key, &format!("{name}.key"))?;
            for (j, earlier) in &varied {
                let overlap = paths.iter().find_map(|p| {
                    earlier
                        .iter()
                        .find(|q| p.0.starts_with(&q.0) || q.0.starts_with(&p.0))
                        .map(|q| (p, q))
                });
                if let Some((p, q)) = overlap {
                    let first = &raw.vary[*j].get_ref().key;
                    let at = crate::model::error::Location::of_offset(text, first.span().start);
                    return c.err(
                        Some(r.key.span()),
                        &format!("{name}.key"),
                        format!(
                            "`{k}` sets `{p}`, which vary[{}] (`{}`, line {}) already sets as `{q}`: vary each key once (give all its values in one [[vary]])",
                            j + 1,
                            first.get_ref(),
                            at.line
                        ),
                    );
                }
            }
            varied.push((i, paths));
            let values = match (&r.values, &r.range) {
                (Some(vals), None) => {
                    if vals.get_ref().is_empty() {
                        return c.err(
                            Some(vals.span()),
                            &format!("{name}.values"),
                            "needs at least one value",
                        );
                    }
                    let mut out = Vec::new();
                    for val in vals.get_ref() {
                        let t = val.to_string();
                        let parsed: toml_edit::Value = t.parse().map_err(|_| {
                            StudyError::from(CaseError::invalid(
                                path,
                                text,
                                Some(vals.span()),
                                format!("{name}.values"),
                                format!("`{t}` is not a plain TOML value"),
                            ))
                        })?;
                        out.push(parsed);
                    }
                    VaryValues::Values(out)
                }
                (None, Some(range)) => {
                    let g = range.get_ref();
                    if !(g.from.is_finite() && g.to.is_finite())
                        || g.points < 1
                        || g.points as u64 > MAX_POINTS
                    {
                        return c.err(
                            Some(range.span()),
                            &format!("{name}.range"),
                            format!("need finite from and to and 1 <= points <= {MAX_POINTS}, got from = {}, to = {}, points = {}", g.from, g.to, g.points),
                        );
                    }
                    let n = g.points as usize;
                    VaryValues::Range(
                        (0..n)
                            .map(|i| {
                                if n == 1 {
                                    g.from
                                } else {
                                    g.from + (g.to - g.from) * i as f64 / (n - 1) as f64
                                }
                            })
                            .collect(),
                    )
                }
                _ => {
                    return c.err(
                        Some(v.span()),
                        &name,
                        "give exactly one of `values = [..]` or `range = { from, to, points }`",
                    )
                }
            };
            let vv = Vary { key: k, values };
            grid = grid.saturating_mul(vv.len() as u64);
            vary.push(vv);
        }
        let random = match &raw.random {
            None => None,
            Some(r) => {
                let rr = r.get_ref();
                let samples = *rr.samples.get_ref();
                if samples < 1 || samples as u64 > MAX_POINTS {
                    return c.err(
                        Some(rr.samples.span()),
                        "random.samples",
                        format!("need 1 <= samples <= {MAX_POINTS}, got {samples}"),
                    );
                }
                let seed = *rr.seed.get_ref();
                if seed < 0 {
                    return c.err(
                        Some(rr.seed.span()),
                        "random.seed",
                        format!("need a whole number >= 0, got {seed}"),
                    );
                }
                if rr.perturb.is_empty() {
                    return c.err(Some(r.span()), "random.perturb", "needs at least one [[random.perturb]] with a key and relative_sd or uniform");
                }
                let mut perturb = Vec::new();
                for (i, p) in rr.perturb.iter().enumerate() {
                    let name = format!("random.perturb[{}]", i + 1);
                    let pr = p.get_ref();
                    let (k, _) = key(&pr.key, &format!("{name}.key"))?;
                    let law = match (&pr.relative_sd, &pr.uniform) {
                        (Some(sd), None) => {
                            let s = *sd.get_ref();
                            if !(s.is_finite() && s >= 0.0) {
                                return c.err(
                                    Some(sd.span()),
                                    &format!("{name}.relative_sd"),
                                    format!("must be finite and >= 0, got {s}"),
                                );
                            }
                            Perturbation::Normal { relative_sd: s }
                        }
                        (None, Some(u)) => {
                            let [low, high] = *u.get_ref();
                            if !(low.is_finite() && high.is_finite() && low < high && low > -1.0) {
                                return c.err(
                                    Some(u.span()),
                                    &format!("{name}.uniform"),
                                    format!("need -1 < low < high (relative), got [{low}, {high}]"),
                                );
                            }
                            Perturbation::Uniform { low, high }
                        }
                        _ => {
                            return c.err(
                                Some(p.span()),
                                &name,
                                "give exactly one of `relative_sd = S` or `uniform = [low, high]`",
                            )
                        }
                    };
                    perturb.push(Perturb { key: k, law });
                }
                grid = grid.saturating_mul(samples as u64);
                Some(RandomDraws {
                    samples: samples as u64,
                    seed: seed as u64,
                    perturb,
                })
            }
        };
        if grid > MAX_POINTS {
            return c.err(
                None,
                "vary",
                format!("the study has {grid} points: at most {MAX_POINTS}"),
            );
        }
        Ok(Study {
            path: path.to_path_buf(),
            text: text.to_string(),
            case_path,
            case_text,
            command: raw.command.into_inner(),
            args: raw.args,
            vary,
            random,
        })
    }

    /// Number of grid points (product of the `[[vary]]` lengths; 1 without any).
    pub fn grid_points(&self) -> u64 {
        self.vary.iter().map(|v| v.len() as u64).product()
    }

    /// Number of points: grid points × samples.
    pub fn points(&self) -> u64 {
        self.grid_points() * self.random.as_ref().map_or(1, |r| r.samples)
    }
}
