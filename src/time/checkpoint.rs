//! Checkpoints of a run (SPEC §9): a run's [`State`](super::State) — and whatever else the
//! caller needs to continue, e.g. the run-up evaluation's
//! [`RunUpState`](crate::evaluation::RunUpState) — as bytes that continue bit for bit.
//!
//! # Format
//!
//! ```text
//! magic      8 bytes  "RHEOCKPT"
//! version    u32 LE   VERSION
//! fingerprint 32 bytes SHA-256 of the run (Fingerprint::of_run)
//! checksum   32 bytes SHA-256 of the payload
//! length     u64 LE   payload bytes
//! payload             postcard encoding of the caller's serde value
//! ```
//!
//! postcard writes every `f64` as its 8 little-endian bytes, so values round-trip to the bit.
//! [`decode`] refuses, each with its own [`CheckpointError`], bytes that are not a
//! checkpoint, another format version, another run's fingerprint (another case text,
//! settings, speed programme or caller's extra), and a payload whose checksum or encoding is
//! wrong (a truncated or damaged file). Writing the bytes atomically (beside the target, then
//! renamed) is the caller's: [`crate::output::write_atomic`].
//!
//! ```
//! use rheodyn::time::checkpoint::{CheckpointError, Fingerprint, decode, encode};
//! use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
//! use rheodyn::model::Rotor;
//! let settings = TimeSettings::new(TimeStep::new(1e-3)?, 0.1, HistoryMethod::Direct, 1)?;
//! let rotor = Rotor::Constant { speed_hz: 10.0 };
//! let run = Fingerprint::of_run("title = \"a\"", &settings, &rotor, &[]);
//! let bytes = encode(&run, &vec![0.1f64, -0.0, f64::MIN_POSITIVE])?;
//! let back: Vec<f64> = decode(&bytes, &run)?;
//! assert_eq!(back[1].to_bits(), (-0.0f64).to_bits());
//! let other = Fingerprint::of_run("title = \"b\"", &settings, &rotor, &[]);
//! assert!(matches!(decode::<Vec<f64>>(&bytes, &other), Err(CheckpointError::Foreign { .. })));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use serde::de::DeserializeOwned;
use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::model::Rotor;
use crate::settings::{HistoryMethod, TimeSettings};

/// Format version of the checkpoint bytes. 2: a fast history's tail holds the scaled states
/// `u_k` of [`crate::time::history`] ("The tail's push"), padded and grouped, where version 1
/// held the tail integrals `T_k`; a version-1 checkpoint is refused, not misread.
pub const VERSION: u32 = 2;

/// The first bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"RHEOCKPT";

/// Bytes before the payload.
const HEADER: usize = 8 + 4 + 32 + 32 + 8;

/// What a checkpoint belongs to: the SHA-256 of the case text, the time settings, the speed
/// programme and the caller's extra strings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fingerprint([u8; 32]);

impl Fingerprint {
    /// The fingerprint of a run of the case `case_text` with `settings` under `rotor`;
    /// `extra`: anything else of the caller's that the continued run must share (e.g. the
    /// trace format). Every float enters by its bits.
    pub fn of_run(
        case_text: &str,
        settings: &TimeSettings,
        rotor: &Rotor,
        extra: &[&str],
    ) -> Fingerprint {
        let mut h = Sha256::new();
        let mut part = |b: &[u8]| {
            h.update((b.len() as u64).to_le_bytes());
            h.update(b);
        };
        part(b"rheodyn checkpoint");
        part(case_text.as_bytes());
        let history = match settings.history() {
            HistoryMethod::Direct => "direct".to_string(),
            HistoryMethod::Fast(t) => format!("fast {:016x}", t.get().to_bits()),
        };
        part(
            format!(
                "dt {:016x} duration {:016x} steps {} every {} history {history}{}",
                settings.dt().get().to_bits(),
                settings.duration().to_bits(),
                settings.steps(),
                settings.every(),
                // a Newmark run's fingerprint is the one of the runs before the scheme existed
                match settings.scheme() {
                    crate::settings::Scheme::Newmark => "",
                    crate::settings::Scheme::Extrapolated => " scheme extrapolated",
                },
            )
            .as_bytes(),
        );
        // Debug of f64 is the shortest string that reads back to the same bits
        part(format!("{rotor:?}").as_bytes());
        for e in extra {
            part(e.as_bytes());
        }
        Fingerprint(h.finalize().into())
    }

    /// The fingerprint as 64 hex digits.
    pub fn hex(&self) -> String {
        self.0.iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Why checkpoint bytes cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// The bytes do not start with [`MAGIC`].
    #[error("not a rheodyn checkpoint")]
    NotACheckpoint,
    /// Another format version.
    #[error("checkpoint format version {found}, this rheodyn reads version {expected}")]
    Version {
        /// Version in the bytes.
        found: u32,
        /// [`VERSION`].
        expected: u32,
    },
    /// Written by a run of another case, settings or speed programme.
    #[error("the checkpoint belongs to another run (another case, --set, --dt, --duration, --history, --tolerance, --every, --scheme, --speed, output format or --plot): fingerprint {found}, this run {expected}")]
    Foreign {
        /// Fingerprint in the bytes (hex).
        found: String,
        /// This run's (hex).
        expected: String,
    },
    /// Truncated, damaged or not decodable as the expected value.
    #[error("the checkpoint is corrupt: {0}")]
    Corrupt(String),
    /// The value could not be encoded.
    #[error("the checkpoint cannot be encoded: {0}")]
    Encode(String),
}

/// The checkpoint bytes of `payload` for the run `fingerprint` (module docs).
pub fn encode<T: Serialize>(
    fingerprint: &Fingerprint,
    payload: &T,
) -> Result<Vec<u8>, CheckpointError> {
    let body = postcard::to_stdvec(payload).map_err(|e| CheckpointError::Encode(e.to_string()))?;
    let mut out = Vec::with_capacity(HEADER + body.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&fingerprint.0);
    out.extend_from_slice(&Sha256::digest(&body));
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&body);
    Ok(out)
}

/// The payload of checkpoint `bytes`, which must belong to the run `expected` (module docs).
pub fn decode<T: DeserializeOwned>(
    bytes: &[u8],
    expected: &Fingerprint,
) -> Result<T, CheckpointError> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint);
    }
    if bytes.len() < HEADER {
        return Err(CheckpointError::Corrupt(format!(
            "{} bytes, shorter than the {HEADER}-byte header",
            bytes.len()
        )));
    }
    let word = |at: usize, n: usize| &bytes[at..at + n];
    let version = u32::from_le_bytes(word(8, 4).try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(CheckpointError::Version {
            found: version,
            expected: VERSION,
        });
    }
    let found = Fingerprint(word(12, 32).try_into().expect("32 bytes"));
    if found != *expected {
        return Err(CheckpointError::Foreign {
            found: found.hex(),
            expected: expected.hex(),
        });
    }
    let checksum = word(44, 32);
    let length = u64::from_le_bytes(word(76, 8).try_into().expect("8 bytes"));
    let body = &bytes[HEADER..];
    if body.len() as u64 != length {
        return Err(CheckpointError::Corrupt(format!(
            "the payload has {} bytes, the header says {length}",
            body.len()
        )));
    }
    if Sha256::digest(body).as_slice() != checksum {
        return Err(CheckpointError::Corrupt(
            "the payload's checksum does not match".into(),
        ));
    }
    postcard::from_bytes(body).map_err(|e| CheckpointError::Corrupt(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::TimeStep;

    fn run(text: &str) -> Fingerprint {
        let settings =
            TimeSettings::new(TimeStep::new(1e-3).unwrap(), 0.1, HistoryMethod::Direct, 1).unwrap();
        Fingerprint::of_run(
            text,
            &settings,
            &Rotor::Constant { speed_hz: 10.0 },
            &["h5"],
        )
    }

    /// Every damage is refused by its own error: foreign fingerprint, version, magic, a
    /// flipped payload bit (checksum), a cut file (length) — and the undamaged bytes decode.
    #[test]
    fn damaged_and_foreign_checkpoints_are_refused() {
        let fp = run("a");
        let value = (7u64, vec![1.5f64, f64::NAN, -0.0]);
        let bytes = encode(&fp, &value).unwrap();
        let back: (u64, Vec<f64>) = decode(&bytes, &fp).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!((back.0, bits(&back.1)), (value.0, bits(&value.1)));
        assert!(matches!(
            decode::<(u64, Vec<f64>)>(&bytes, &run("b")),
            Err(CheckpointError::Foreign { .. })
        ));
        let other_settings = Fingerprint::of_run(
            "a",
            &TimeSettings::new(TimeStep::new(2e-3).unwrap(), 0.1, HistoryMethod::Direct, 1)
                .unwrap(),
            &Rotor::Constant { speed_hz: 10.0 },
            &["h5"],
        );
        assert_ne!(other_settings, fp);
        let mut v = bytes.clone();
        v[8] = 9;
        assert!(matches!(
            decode::<(u64, Vec<f64>)>(&v, &fp),
            Err(CheckpointError::Version { found: 9, .. })
        ));
        assert_eq!(
            decode::<(u64, Vec<f64>)>(b"hello world", &fp),
            Err(CheckpointError::NotACheckpoint)
        );
        let mut v = bytes.clone();
        *v.last_mut().unwrap() ^= 1;
        assert!(matches!(
            decode::<(u64, Vec<f64>)>(&v, &fp),
            Err(CheckpointError::Corrupt(_))
        ));
        assert!(matches!(
            decode::<(u64, Vec<f64>)>(&bytes[..bytes.len() - 3], &fp),
            Err(CheckpointError::Corrupt(_))
        ));
        assert!(matches!(
            decode::<(u64, Vec<f64>)>(&bytes[..20], &fp),
            Err(CheckpointError::Corrupt(_))
        ));
    }
}
