//! The points of a study: grid expansion, seeded Monte Carlo draws, stable indices, hashes.
//!
//! **Index.** With `G` grid points and `S` samples (`S = 1` without `[random]`), point
//! `i = g·S + s` is sample `s` of grid point `g`; the grid is enumerated like nested loops in
//! file order, the first `[[vary]]` outermost and the last fastest (`g = Σ d_k Π_{j>k} n_j`
//! with `d_k` the position in the k-th value list). The index depends on the study alone, never
//! on shards or jobs.
//!
//! **Draws.** Point `i` draws from its own ChaCha20 stream: `ChaCha20Rng::seed_from_u64(seed)`
//! with `set_stream(i)` (rand_chacha, whose output is specified bit for bit on every
//! platform). It draws for every `[[random.perturb]]` in file order, every element the key
//! selects (`*` in document order) and every number of an array value in order: a normal
//! perturbation `x (1 + sd·z)` with `z` from `rand_distr::StandardNormal` (ziggurat), a uniform
//! one `x (1 + low + (high − low)·u)` with `u = (next_u64 >> 11)·2⁻⁵³`. A point's draws
//! therefore depend on (seed, index) alone: the same on any machine and for any shard split.
//! The perturbed value is the value of the case after the grid point's overrides.
//!
//! **Hashes** (SHA-256, first 16 hex digits). The study hash covers the rheodyn version, the
//! study file's bytes and the case file's bytes; a point's hash covers the study hash, the
//! point's index and its overrides (`KEY=VALUE`, drawn values included). `--resume` keeps a
//! row only when both match; `merge` calls a row of another study hash foreign.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};
use sha2::{Digest, Sha256};
use toml_edit::{DocumentMut, Item, Value};

use super::file::{Perturbation, Study, VaryValues};
use super::overrides::{apply, get, ConcretePath, KeyPath, Override};

/// One variant of the case.
#[derive(Debug, Clone)]
pub struct Point {
    /// The stable index: grid point × samples + draw.
    pub index: u64,
    /// Grid overrides, then drawn ones.
    pub overrides: Vec<Override>,
    /// How many of `overrides` come from the grid.
    pub grid_overrides: usize,
    /// One cell per value column of the [`Plan`] (TOML text of the value set).
    pub cells: Vec<String>,
    /// Hash of the study, the case and this point's overrides (`--resume` matches it).
    pub hash: String,
}

/// What a study's points are.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Hash of the study and its case.
    pub study_hash: String,
    /// The value columns: every `[[vary]]` key as written, then every element a perturbed key
    /// selects in the case (`absorber[1].tuned_hz`, …).
    pub columns: Vec<String>,
    /// Number of points.
    pub total: u64,
    base: DocumentMut,
    drawn_columns: Vec<String>,
}

fn hex16(bytes: &[u8]) -> String {
    bytes.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// The study hash (module docs).
pub fn study_hash(study: &Study) -> String {
    let mut h = Sha256::new();
    h.update(b"rheodyn study\n");
    h.update(env!("CARGO_PKG_VERSION").as_bytes());
    h.update(b"\n");
    h.update((study.text.len() as u64).to_le_bytes());
    h.update(study.text.as_bytes());
    h.update((study.case_text.len() as u64).to_le_bytes());
    h.update(study.case_text.as_bytes());
    hex16(&h.finalize())
}

fn point_hash(study_hash: &str, index: u64, overrides: &[Override]) -> String {
    let mut h = Sha256::new();
    h.update(study_hash.as_bytes());
    h.update(format!("\n{index}\n").as_bytes());
    for o in overrides {
        h.update(o.given().as_bytes());
        h.update(b"\n");
    }
    hex16(&h.finalize())
}

fn concrete_key(p: &ConcretePath) -> KeyPath {
    KeyPath::parse(&p.to_string()).expect("a concrete path is a valid key")
}

/// A range number in the shape of the value it replaces: every element of a numeric array.
fn shaped(x: f64, old: Option<&Item>) -> Value {
    match old {
        Some(Item::Value(Value::Array(a))) if !a.is_empty() => {
            let mut arr = toml_edit::Array::new();
            for _ in 0..a.len() {
                arr.push(x);
            }
            Value::Array(arr)
        }
        _ => Value::from(x),
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

fn text(v: &Value) -> String {
    let mut v = v.clone();
    v.decor_mut().clear();
    v.to_string()
}

impl Plan {
    /// The points of a study (an error names a key that selects nothing usable).
    pub fn new(study: &Study) -> Result<Plan, String> {
        let base: DocumentMut = study
            .case_text
            .parse()
            .map_err(|e: toml_edit::TomlError| format!("the case is not TOML: {}", e.message()))?;
        let mut drawn_columns = Vec::new();
        if let Some(r) = &study.random {
            for p in &r.perturb {
                for c in p.key.expand(&base)? {
                    let name = c.to_string();
                    if !drawn_columns.contains(&name) {
                        drawn_columns.push(name);
                    }
                }
            }
        }
        let mut columns: Vec<String> = study.vary.iter().map(|v| v.key.to_string()).collect();
        columns.extend(drawn_columns.iter().cloned());
        Ok(Plan {
            study_hash: study_hash(study),
            columns,
            total: study.points(),
            base,
            drawn_columns,
        })
    }

    /// Grid overrides and cells of grid point `g`.
    fn grid(&self, study: &Study, mut g: u64) -> Result<(Vec<Override>, Vec<String>), String> {
        let mut digits = vec![0usize; study.vary.len()];
        for (k, v) in study.vary.iter().enumerate().rev() {
            digits[k] = (g % v.len() as u64) as usize;
            g /= v.len() as u64;
        }
        let mut overrides = Vec::new();
        let mut cells = Vec::new();
        for (v, &d) in study.vary.iter().zip(&digits) {
            match &v.values {
                VaryValues::Values(vals) => {
                    overrides.push(Override::new(v.key.clone(), vals[d].clone()));
                    cells.push(text(&vals[d]));
                }
                VaryValues::Range(xs) => {
                    // the cell is the value as set (of the first element `*` selects)
                    let mut cell = None;
                    for p in v.key.expand(&self.base)? {
                        let value = shaped(xs[d], get(&self.base, &p));
                        cell.get_or_insert_with(|| text(&value));
                        overrides.push(Override::new(concrete_key(&p), value));
                    }
                    cells.push(cell.unwrap_or_else(|| text(&Value::from(xs[d]))));
                }
            }
        }
        Ok((overrides, cells))
    }

    /// Point `index` (< `total`); an error when its draws cannot be made (a perturbed key
    /// that does not hold numbers at this grid point).
    pub fn point(&self, study: &Study, index: u64) -> Result<Point, String> {
        let samples = study.random.as_ref().map_or(1, |r| r.samples);
        let (mut overrides, mut cells) = self.grid(study, index / samples)?;
        let grid_overrides = overrides.len();
        if let Some(r) = &study.random {
            let (doc, _) = apply(&study.case_text, &overrides).map_err(|e| e.to_string())?;
            let mut rng = ChaCha20Rng::seed_from_u64(r.seed);
            rng.set_stream(index);
            let mut drawn = vec![String::new(); self.drawn_columns.len()];
            for p in &r.perturb {
                for c in p.key.expand(&doc)? {
                    let mut draw = |x: f64| -> f64 {
                        match p.law {
                            Perturbation::Normal { relative_sd } => {
                                let z: f64 = StandardNormal.sample(&mut rng);
                                x * (1.0 + relative_sd * z)
                            }
                            Perturbation::Uniform { low, high } => {
                                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                                x * (1.0 + low + (high - low) * u)
                            }
                        }
                    };
                    let not_number = || {
                        format!(
                            "`{c}` (perturbed by `{}`) holds no number or array of numbers",
                            p.key
                        )
                    };
                    let value = match get(&doc, &c) {
                        Some(Item::Value(Value::Array(a))) => {
                            let mut out = toml_edit::Array::new();
                            for v in a.iter() {
                                out.push(draw(number(v).ok_or_else(not_number)?));
                            }
                            Value::Array(out)
                        }
                        Some(Item::Value(v)) => {
                            Value::from(draw(number(v).ok_or_else(not_number)?))
                        }
                        _ => return Err(not_number()),
                    };
                    let name = c.to_string();
                    let col = self
                        .drawn_columns
                        .iter()
                        .position(|n| *n == name)
                        .ok_or_else(|| format!("`{name}` exists at this point but not in the case the columns were made from"))?;
                    drawn[col] = text(&value);
                    overrides.push(Override::new(concrete_key(&c), value));
                }
            }
            cells.extend(drawn);
        }
        let hash = point_hash(&self.study_hash, index, &overrides);
        Ok(Point {
            index,
            overrides,
            grid_overrides,
            cells,
            hash,
        })
    }
}

impl Plan {
    /// The hash recorded for a point whose draws failed (index alone).
    pub fn bare_hash(&self, index: u64) -> String {
        point_hash(&self.study_hash, index, &[])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn study(seed: u64) -> Study {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/studies/x.toml");
        let text = format!(
            "case = \"../paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"body.mass\"\nvalues = [300.0, 400.0]\n[random]\nsamples = 5\nseed = {seed}\n[[random.perturb]]\nkey = \"absorber[*].tuned_hz\"\nrelative_sd = 0.01\n"
        );
        Study::parse(&dir, &text).expect("study")
    }

    #[test]
    fn a_point_depends_on_seed_and_index_only() {
        let s = study(7);
        let plan = Plan::new(&s).unwrap();
        assert_eq!(plan.total, 10);
        let alone = plan.point(&s, 7).unwrap();
        let all: Vec<Point> = (0..10).rev().map(|i| plan.point(&s, i).unwrap()).collect();
        assert_eq!(all[2].cells, alone.cells);
        assert_eq!(all[2].hash, alone.hash);
        // grid point 1 (body.mass = 400) holds samples 5..9; every draw differs
        assert_eq!(alone.cells[0], "400.0");
        assert_eq!(alone.overrides.len(), 1 + 4);
        let other = study(8);
        let p = Plan::new(&other).unwrap().point(&other, 7).unwrap();
        assert_ne!(p.cells[1..], alone.cells[1..]);
        assert_ne!(p.hash, alone.hash, "the study text differs");
        let tunings: std::collections::HashSet<&String> = all.iter().map(|p| &p.cells[1]).collect();
        assert_eq!(tunings.len(), 10);
    }
}
