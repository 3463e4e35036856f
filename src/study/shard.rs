//! Shard selection: `--shard I/N` runs the points with `index mod N = I`; `--shard slurm`
//! takes `I` and `N` from a Slurm job array.
//!
//! From Slurm: `I = (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / step` and
//! `N = SLURM_ARRAY_TASK_COUNT`, with `step = SLURM_ARRAY_TASK_STEP` (1 when unset). The array
//! must be regular (`--array=0-3` or `--array=0-9:3`): when `SLURM_ARRAY_TASK_MAX` is set it
//! must equal `MIN + (COUNT − 1)·step`, otherwise the shards would not cover every point.

use std::fmt;

/// One shard of a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `I` of `I/N`.
    pub index: u64,
    /// `N` of `I/N`.
    pub count: u64,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether the shard runs `point` (`point mod N = I`).
    pub fn contains(&self, point: u64) -> bool {
        point % self.count == self.index
    }

    /// Parse `I/N` with `0 <= I < N`.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s}: expected I/N with 0 <= I < N (e.g. 0/4), or `slurm`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// From a Slurm job array's variables, read through `var` (e.g. `std::env::var`).
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Shard, String> {
        let read = |name: &str, required: bool| -> Result<Option<u64>, String> {
            match var(name) {
                None if required => Err(format!(
                    "--shard slurm: {name} is not set: run inside a Slurm job array (sbatch --array=0-3 …), or give --shard I/N"
                )),
                None => Ok(None),
                Some(v) => v.trim().parse::<u64>().map(Some).map_err(|_| {
                    format!("--shard slurm: {name}={v} is not a whole number >= 0")
                }),
            }
        };
        let id = read("SLURM_ARRAY_TASK_ID", true)?.unwrap_or(0);
        let min = read("SLURM_ARRAY_TASK_MIN", true)?.unwrap_or(0);
        let count = read("SLURM_ARRAY_TASK_COUNT", true)?.unwrap_or(0);
        let step = read("SLURM_ARRAY_TASK_STEP", false)?.unwrap_or(1);
        let max = read("SLURM_ARRAY_TASK_MAX", false)?;
        let vars = format!(
            "SLURM_ARRAY_TASK_ID={id}, SLURM_ARRAY_TASK_MIN={min}, SLURM_ARRAY_TASK_COUNT={count}, SLURM_ARRAY_TASK_STEP={step}{}",
            max.map_or(String::new(), |m| format!(", SLURM_ARRAY_TASK_MAX={m}"))
        );
        if count == 0
            || step == 0
            || id < min
            || (id - min) % step != 0
            || (id - min) / step >= count
        {
            return Err(format!(
                "--shard slurm: inconsistent job array ({vars}): need COUNT >= 1 and ID = MIN + k·STEP with 0 <= k < COUNT"
            ));
        }
        if let Some(m) = max {
            if m != min + (count - 1) * step {
                return Err(format!(
                    "--shard slurm: irregular job array ({vars}): MAX must be MIN + (COUNT − 1)·STEP so that the shards cover every point; use --array=0-{}",
                    count - 1
                ));
            }
        }
        Ok(Shard {
            index: (id - min) / step,
            count,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            pairs
                .iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn shards_parse_and_partition() {
        let s = Shard::parse("1/3").unwrap();
        assert!(s.contains(4) && !s.contains(3));
        assert!(
            Shard::parse("3/3").is_err()
                && Shard::parse("1").is_err()
                && Shard::parse("0/0").is_err()
        );
    }

    #[test]
    fn slurm_arrays_map_to_shards() {
        let v = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
        ];
        assert_eq!(
            Shard::from_slurm(env(&v)).unwrap(),
            Shard { index: 2, count: 4 }
        );
        let e = Shard::from_slurm(env(&v[..2])).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT is not set"), "{e}");
        let irregular = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MAX", "5"),
        ];
        assert!(Shard::from_slurm(env(&irregular))
            .unwrap_err()
            .contains("irregular"));
        let outside = [
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert!(Shard::from_slurm(env(&outside))
            .unwrap_err()
            .contains("inconsistent"));
    }
}
