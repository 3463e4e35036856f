//! Channels that are zero by structure, not by result: a coordinate that is not a degree of
//! freedom, or a motion the loads cannot excite by symmetry, comes out of the solver as exact
//! zeros or as round-off (relative size ~1e−16). Such a channel is not a level to report
//! (`max −221 dB` is round-off, not a quiet paw).
//!
//! A channel is structurally zero when its largest amplitude is at most [`ROUNDOFF_RATIO`]
//! times the largest amplitude of its kind (e.g. every observed acceleration) — 200 dB below,
//! six orders of magnitude above double-precision round-off and far below any measurable level.

/// Amplitude ratio at or below which a channel is structurally zero (1e−10, i.e. 200 dB).
pub const ROUNDOFF_RATIO: f64 = 1e-10;

/// Whether a channel whose largest amplitude is `channel_max` is structurally zero among
/// channels of the same kind whose largest amplitude is `kind_max`.
pub fn structurally_zero(channel_max: f64, kind_max: f64) -> bool {
    channel_max == 0.0 || channel_max <= ROUNDOFF_RATIO * kind_max
}
