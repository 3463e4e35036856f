//! `--set KEY=VALUE`: overrides applied to the case TOML before validation (SPEC §6).
//!
//! A key is a dotted path into the case document, `absorber[2].tuned_hz`,
//! `materials.mount.A`, `absorber[*].mass`: every segment is a bare key, optionally followed
//! by `[i]` (1-based, into an array of tables such as `[[absorber]]` or into an array value
//! such as `mass = [9.0, 3.0]`) or `[*]` (every element). The value is a TOML value
//! (`[50.5]`, `0.012`, `"direct"`). The overridden document is then validated by the very
//! same validator as a file ([`Case::parse`]), so an overridden value meets every rule a
//! written one does; an error that points at an overridden entry (by its key, or by its place
//! in the edited text) names the override instead of a line of a file that does not say so.
//!
//! The tables along the path must exist (an index out of range or a missing table is an error
//! that lists what exists); the last key may be new (an optional key the file leaves out,
//! e.g. `absorber[1].damping`); an unknown key is then rejected by the validator, with its
//! nearest valid key.
//!
//! The speed programme is one choice of three: setting `rotor.speed_hz`, `rotor.run_up` or
//! `rotor.profile` replaces the programme (the other two keys are removed), and creates the
//! `[rotor]` table of a case that has none (`--set rotor.profile=[[0,0],[10,50]]`).

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use toml_edit::{Document, DocumentMut, Item, Table, Value};

use crate::model::error::Location;
use crate::model::{Case, CaseError, Diagnostic, Model};

/// One step of a concrete path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Step {
    /// A table key.
    Key(String),
    /// 0-based.
    Index(usize),
}

/// An index in a key as written.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Selector {
    /// 1-based as written, stored 0-based.
    One(usize),
    All,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Segment {
    key: String,
    indices: Vec<Selector>,
}

/// A parsed key: `absorber[*].tuned_hz`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath {
    written: String,
    segments: Vec<Segment>,
}

/// A concrete path (no `*`), e.g. `absorber[2].tuned_hz`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ConcretePath(pub Vec<Step>);

impl fmt::Display for ConcretePath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Step::Key(k) if i == 0 => write!(f, "{k}")?,
                Step::Key(k) => write!(f, ".{k}")?,
                Step::Index(n) => write!(f, "[{}]", n + 1)?,
            }
        }
        Ok(())
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.written)
    }
}

/// A key that cannot be used, or a value that is not TOML.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--set {given}: {message}")]
pub struct OverrideError {
    /// The override as given, `KEY=VALUE`.
    pub given: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

fn bad<T>(given: &str, message: impl Into<String>) -> Result<T, OverrideError> {
    Err(OverrideError {
        given: given.to_string(),
        message: message.into(),
    })
}

const KEY_HELP: &str =
    "expected KEY=VALUE with KEY a dotted path such as absorber[2].tuned_hz, absorber[*].mass or materials.mount.A (indices from 1, * = every element) and VALUE a TOML value such as [50.5], 0.012 or \"direct\"";

impl KeyPath {
    /// Parse `absorber[*].tuned_hz`.
    pub fn parse(written: &str) -> Result<KeyPath, OverrideError> {
        let w = written.trim();
        let mut segments = Vec::new();
        if w.is_empty() {
            return bad(written, format!("empty key: {KEY_HELP}"));
        }
        for part in w.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if key.is_empty()
                || !key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return bad(
                    written,
                    format!("`{part}` is not a key segment: {KEY_HELP}"),
                );
            }
            let mut indices = Vec::new();
            while !rest.is_empty() {
                let Some(close) = rest.find(']') else {
                    return bad(written, format!("`{part}`: unclosed `[`: {KEY_HELP}"));
                };
                let inner = rest[1..close].trim();
                if !rest.starts_with('[') {
                    return bad(written, format!("`{part}`: {KEY_HELP}"));
                }
                indices.push(if inner == "*" {
                    Selector::All
                } else {
                    match inner.parse::<usize>() {
                        Ok(n) if n >= 1 => Selector::One(n - 1),
                        _ => {
                            return bad(
                                written,
                                format!("`[{inner}]` is not an index: indices count from 1, or `*` for every element"),
                            )
                        }
                    }
                });
                rest = &rest[close + 1..];
            }
            segments.push(Segment {
                key: key.to_string(),
                indices,
            });
        }
        Ok(KeyPath {
            written: w.to_string(),
            segments,
        })
    }

    /// The concrete paths this key stands for in `doc` (`*` expanded in document order).
    pub fn expand(&self, doc: &DocumentMut) -> Result<Vec<ConcretePath>, String> {
        let mut out = Vec::new();
        let mut steps = Vec::new();
        expand_into(doc.as_item(), &self.segments, 0, 0, &mut steps, &mut out)?;
        Ok(out)
    }
}

/// What a table holds, for messages.
fn keys_of(item: &Item) -> String {
    match item.as_table_like() {
        Some(t) => {
            let keys: Vec<String> = t.iter().map(|(k, _)| format!("`{k}`")).collect();
            if keys.is_empty() {
                "it is empty".into()
            } else {
                format!("keys there: {}", keys.join(", "))
            }
        }
        None => "it holds a value, not a table".into(),
    }
}

fn len_of(item: &Item) -> Option<usize> {
    match item {
        Item::ArrayOfTables(a) => Some(a.len()),
        Item::Value(Value::Array(a)) => Some(a.len()),
        _ => None,
    }
}

fn describe(steps: &[Step]) -> String {
    if steps.is_empty() {
        "the case".into()
    } else {
        format!("`{}`", ConcretePath(steps.to_vec()))
    }
}

fn expand_into(
    item: &Item,
    segments: &[Segment],
    seg: usize,
    idx: usize,
    steps: &mut Vec<Step>,
    out: &mut Vec<ConcretePath>,
) -> Result<(), String> {
    let Some(s) = segments.get(seg) else {
        out.push(ConcretePath(steps.clone()));
        return Ok(());
    };
    if idx == 0 {
        // the key of this segment
        let Some(table) = item.as_table_like() else {
            return Err(format!(
                "{} is a value, not a table: it has no key `{}`",
                describe(steps),
                s.key
            ));
        };
        match table.get(&s.key) {
            Some(child) if !child.is_none() => {
                steps.push(Step::Key(s.key.clone()));
                let r = expand_into(child, segments, seg, 1, steps, out);
                steps.pop();
                r
            }
            _ if seg + 1 == segments.len() && s.indices.is_empty() => {
                // a new last key: the validator decides whether it is a valid one
                steps.push(Step::Key(s.key.clone()));
                out.push(ConcretePath(steps.clone()));
                steps.pop();
                Ok(())
            }
            _ => Err(format!(
                "{} has no `{}`: {}",
                describe(steps),
                s.key,
                keys_of(item)
            )),
        }
    } else if let Some(sel) = s.indices.get(idx - 1) {
        let Some(n) = len_of(item) else {
            return Err(format!(
                "{} is not an array: it cannot be indexed",
                describe(steps)
            ));
        };
        let range: Vec<usize> = match sel {
            Selector::All => (0..n).collect(),
            Selector::One(i) if *i < n => vec![*i],
            Selector::One(i) => {
                return Err(format!(
                    "index {} is out of range: {} has {n} element{}{}",
                    i + 1,
                    describe(steps),
                    if n == 1 { "" } else { "s" },
                    if n == 0 {
                        String::new()
                    } else {
                        format!(" ([1] to [{n}])")
                    }
                ))
            }
        };
        for i in range {
            let child = item
                .get(i)
                .ok_or_else(|| format!("{}: no element {}", describe(steps), i + 1))?;
            steps.push(Step::Index(i));
            let r = expand_into(child, segments, seg, idx + 1, steps, out);
            steps.pop();
            r?;
        }
        Ok(())
    } else {
        expand_into(item, segments, seg + 1, 0, steps, out)
    }
}

/// One `--set KEY=VALUE`.
#[derive(Debug, Clone)]
pub struct Override {
    /// The key, possibly with `*`.
    pub key: KeyPath,
    /// The TOML value set.
    pub value: Value,
}

impl Override {
    /// Parse `KEY=VALUE` (the value is TOML).
    pub fn parse(given: &str) -> Result<Override, OverrideError> {
        let Some((k, v)) = given.split_once('=') else {
            return bad(given, format!("no `=`: {KEY_HELP}"));
        };
        let key = KeyPath::parse(k).map_err(|e| OverrideError {
            given: given.to_string(),
            message: e.message,
        })?;
        let value: Value = match v.trim().parse() {
            Ok(v) => v,
            Err(e) => {
                let first = e.message().lines().next().unwrap_or("").trim().to_string();
                return bad(
                    given,
                    format!(
                        "`{}` is not a TOML value ({first}); e.g. 0.012, [50.5], [[1.0, 2.0]], \"direct\" (strings in double quotes)",
                        v.trim()
                    ),
                );
            }
        };
        Ok(Override::new(key, value))
    }

    /// An override from a parsed key and a value (decoration removed).
    pub fn new(key: KeyPath, mut value: Value) -> Override {
        value.decor_mut().clear();
        Override { key, value }
    }

    /// `KEY=VALUE` as it would be typed.
    pub fn given(&self) -> String {
        format!("{}={}", self.key, self.value)
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.given())
    }
}

/// A case that could not be loaded with its overrides.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The case file itself (unreadable or invalid, before any override).
    #[error(transparent)]
    Case(#[from] CaseError),
    /// An override that cannot be applied (syntax, path, value).
    #[error("{}: {error}", file.display())]
    Override {
        /// The case file.
        file: PathBuf,
        /// The override and why.
        error: OverrideError,
    },
    /// The validator rejected an overridden entry.
    #[error("{}: --set {given}: {}", diagnostic.file.display(), key_message(diagnostic))]
    Invalid {
        /// The override blamed, `KEY=VALUE`.
        given: String,
        /// The validator's finding, at the overridden entry.
        diagnostic: Box<Diagnostic>,
    },
    /// The overridden case is invalid elsewhere than at an overridden entry.
    #[error("{}: with --set {given}: {}", diagnostic.file.display(), key_message(diagnostic))]
    InvalidWith {
        /// Every override, `KEY=VALUE --set …`.
        given: String,
        /// The validator's finding.
        diagnostic: Box<Diagnostic>,
    },
}

fn key_message(d: &Diagnostic) -> String {
    if d.key.is_empty() {
        d.message.clone()
    } else {
        format!("`{}`: {}", d.key, d.message)
    }
}

/// The document with every override applied, and for each override the concrete paths it set.
pub fn apply(
    text: &str,
    overrides: &[Override],
) -> Result<(DocumentMut, Vec<Vec<ConcretePath>>), OverrideError> {
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| OverrideError {
            given: overrides.first().map(Override::given).unwrap_or_default(),
            message: format!("the case is not valid TOML: {}", e.message()),
        })?;
    let mut set = Vec::new();
    for o in overrides {
        replace_programme(&mut doc, &o.key);
        let paths = o.key.expand(&doc).map_err(|m| OverrideError {
            given: o.given(),
            message: m,
        })?;
        if paths.is_empty() {
            return Err(OverrideError {
                given: o.given(),
                message: format!(
                    "`{}` selects nothing: the array it runs over is empty",
                    o.key
                ),
            });
        }
        for p in &paths {
            set_at(&mut doc, p, o.value.clone()).map_err(|m| OverrideError {
                given: o.given(),
                message: m,
            })?;
        }
        set.push(paths);
    }
    Ok((doc, set))
}

/// The keys of `[rotor]` that each give a whole speed programme (module docs).
const SPEED_PROGRAMMES: [&str; 3] = ["speed_hz", "run_up", "profile"];

/// Before `key` = `rotor.<programme>` is set: the `[rotor]` table exists, and holds no other
/// programme (module docs).
fn replace_programme(doc: &mut DocumentMut, key: &KeyPath) {
    let [rotor, programme] = key.segments.as_slice() else {
        return;
    };
    if rotor.key != "rotor"
        || !rotor.indices.is_empty()
        || !programme.indices.is_empty()
        || !SPEED_PROGRAMMES.contains(&programme.key.as_str())
    {
        return;
    }
    let root = doc.as_table_mut();
    if !root.contains_key("rotor") {
        root.insert("rotor", Item::Table(Table::new()));
    }
    if let Some(t) = root.get_mut("rotor").and_then(Item::as_table_like_mut) {
        for k in SPEED_PROGRAMMES.iter().filter(|k| **k != programme.key) {
            t.remove(k);
        }
    }
}

/// The value at a concrete path, if there is one.
pub fn get<'a>(doc: &'a DocumentMut, path: &ConcretePath) -> Option<&'a Item> {
    let mut item = doc.as_item();
    for s in &path.0 {
        item = match s {
            Step::Key(k) => item.get(k.as_str())?,
            Step::Index(i) => item.get(*i)?,
        };
    }
    Some(item)
}

fn set_at(doc: &mut DocumentMut, path: &ConcretePath, value: Value) -> Result<(), String> {
    let (last, parent) = path.0.split_last().ok_or("empty key")?;
    let mut item = doc.as_item_mut();
    for s in parent {
        item = match s {
            Step::Key(k) => item.get_mut(k.as_str()),
            Step::Index(i) => item.get_mut(*i),
        }
        .ok_or_else(|| format!("`{path}` does not exist"))?;
    }
    match last {
        Step::Key(k) => {
            let table = item
                .as_table_like_mut()
                .ok_or_else(|| format!("`{path}`: the parent is not a table"))?;
            if matches!(table.get(k), Some(Item::Table(_) | Item::ArrayOfTables(_))) {
                return Err(format!(
                    "`{path}` is a table: set one of its keys ({})",
                    keys_of(table.get(k).unwrap_or(&Item::None))
                ));
            }
            let mut v = value;
            if let Some(Item::Value(old)) = table.get(k) {
                *v.decor_mut() = old.decor().clone();
            }
            table.insert(k, Item::Value(v));
        }
        Step::Index(i) => match item {
            Item::Value(Value::Array(a)) => {
                a.replace(*i, value);
            }
            _ => {
                return Err(format!(
                    "`{path}` is a table: set one of its keys ({})",
                    keys_of(item.get(*i).unwrap_or(&Item::None))
                ))
            }
        },
    }
    Ok(())
}

/// The extent in `text` of the entry at `path` (key and value for a table entry).
fn span_of(doc: &Document<&str>, path: &ConcretePath) -> Option<Range<usize>> {
    let (last, parent) = path.0.split_last()?;
    let mut item = doc.as_item();
    for s in parent {
        item = match s {
            Step::Key(k) => item.get(k.as_str())?,
            Step::Index(i) => item.get(*i)?,
        };
    }
    match last {
        Step::Key(k) => {
            let (key, value) = item.as_table_like()?.get_key_value(k)?;
            let end = value.span()?.end;
            Some(key.span().map_or(value.span()?.start, |s| s.start)..end)
        }
        Step::Index(i) => match item {
            Item::Value(Value::Array(a)) => a.get(*i)?.span(),
            _ => None,
        },
    }
}

fn within(l: &Location, text: &str, span: &Range<usize>) -> bool {
    let a = Location::of_offset(text, span.start);
    let b = Location::of_offset(text, span.end);
    (a.line, a.column) <= (l.line, l.column) && (l.line, l.column) <= (b.line, b.column)
}

/// Whether a diagnostic key is `path` or inside it.
fn key_under(key: &str, path: &str) -> bool {
    key == path
        || key
            .strip_prefix(path)
            .is_some_and(|r| r.starts_with('.') || r.starts_with('['))
}

/// The case of `text` and its model: [`Case::parse`] then [`Model::build`], the checks a file
/// passes.
fn build(path: &Path, text: &str) -> Result<(Case, Model), CaseError> {
    let case = Case::parse(path, text)?;
    let model = Model::build(&case)?;
    Ok((case, model))
}

/// Validate case text with overrides and build its model; `path` names the file in messages.
pub fn parse_with(
    path: &Path,
    text: &str,
    overrides: &[Override],
) -> Result<(Case, Model), LoadError> {
    if overrides.is_empty() {
        return Ok(build(path, text)?);
    }
    let (doc, set) = apply(text, overrides).map_err(|error| {
        // a file that is not TOML at all is the file's error, with its line
        match Case::parse(path, text) {
            Err(e) => LoadError::Case(e),
            Ok(_) => LoadError::Override {
                file: path.to_path_buf(),
                error,
            },
        }
    })?;
    let edited = doc.to_string();
    let err = match build(path, &edited) {
        Ok(built) => return Ok(built),
        Err(e) => e,
    };
    let Some(d) = err.diagnostic() else {
        return Err(err.into());
    };
    let spans = Document::parse(edited.as_str()).ok();
    let at_entry = |p: &ConcretePath| {
        key_under(&d.key, &p.to_string())
            || match (&d.location, &spans) {
                (Some(l), Some(im)) => span_of(im, p).is_some_and(|s| within(l, &edited, &s)),
                _ => false,
            }
    };
    // a rule about a whole table (`materials.mount`: ∫R < 1) that an override inside it broke
    let in_table = |p: &ConcretePath| !d.key.is_empty() && key_under(&p.to_string(), &d.key);
    let blamed = [&at_entry as &dyn Fn(&ConcretePath) -> bool, &in_table]
        .iter()
        .find_map(|rule| {
            overrides
                .iter()
                .zip(&set)
                .rev()
                .find_map(|(o, paths)| paths.iter().find(|p| rule(p)).map(|p| (o, p)))
        });
    if let Some((o, p)) = blamed {
        {
            let mut d = d.clone();
            d.location = None;
            // the parser names the bare key (`mass`): name the entry the override set
            let full = p.to_string();
            if d.key.is_empty() || (full != d.key && full.ends_with(&format!(".{}", d.key))) {
                d.key = full;
            }
            return Err(LoadError::Invalid {
                given: o.given(),
                diagnostic: Box::new(d),
            });
        }
    }
    // not at an overridden entry: the file's own error (with its real line), if it has one
    build(path, text)?;
    let mut d = d.clone();
    d.location = None;
    Err(LoadError::InvalidWith {
        given: overrides
            .iter()
            .map(Override::given)
            .collect::<Vec<_>>()
            .join(" --set "),
        diagnostic: Box::new(d),
    })
}

/// Read a case file, validate it with overrides and build its model.
pub fn load_with(path: &Path, overrides: &[Override]) -> Result<(Case, Model), LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_with(path, &text, overrides)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_with_indices_and_stars() {
        let k = KeyPath::parse("absorber[*].tuned_hz[2]").unwrap();
        assert_eq!(k.segments.len(), 2);
        assert_eq!(k.segments[0].indices, vec![Selector::All]);
        assert_eq!(k.segments[1].indices, vec![Selector::One(1)]);
        assert!(KeyPath::parse("absorber[0].mass").is_err());
        assert!(KeyPath::parse("a..b").is_err());
        assert!(KeyPath::parse("absorber[1").is_err());
    }

    #[test]
    fn a_speed_programme_override_replaces_the_programme() {
        let text = "title = \"t\"\n[rotor]\nspeed_hz = 50.0 # was\n";
        let o = Override::parse("rotor.profile=[[0,0],[10,50]]").unwrap();
        let (doc, _) = apply(text, &[o]).unwrap();
        assert_eq!(
            doc.to_string(),
            "title = \"t\"\n[rotor]\nprofile = [[0,0],[10,50]]\n"
        );
        // a case without [rotor] gains one
        let o = Override::parse("rotor.speed_hz=49.5").unwrap();
        let (doc, _) = apply("title = \"t\"\n", &[o]).unwrap();
        assert_eq!(
            doc.to_string(),
            "title = \"t\"\n\n[rotor]\nspeed_hz = 49.5\n"
        );
        // a key inside the programme edits it and keeps the rest
        let o = Override::parse("rotor.run_up.from_hz=0.0").unwrap();
        let text = "[rotor]\nrun_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }\n";
        let (doc, _) = apply(text, &[o]).unwrap();
        assert!(doc.to_string().contains("from_hz = 0.0, to_hz = 53.0"));
    }

    #[test]
    fn overrides_edit_only_their_entry() {
        let text = "a = 1 # keep\n[[t]]\nx = [1.0]\n[[t]]\nx = [2.0]\n";
        let o = Override::parse("t[*].x=[5.0]").unwrap();
        let (doc, set) = apply(text, &[o]).unwrap();
        assert_eq!(set[0].len(), 2);
        assert_eq!(
            doc.to_string(),
            "a = 1 # keep\n[[t]]\nx = [5.0]\n[[t]]\nx = [5.0]\n"
        );
        let e = apply(text, &[Override::parse("t[3].x=1").unwrap()]).unwrap_err();
        assert!(e.message.contains("`t` has 2 elements ([1] to [2])"), "{e}");
        let e = apply(text, &[Override::parse("u.x=1").unwrap()]).unwrap_err();
        assert!(
            e.message.contains("has no `u`: keys there: `a`, `t`"),
            "{e}"
        );
    }
}
