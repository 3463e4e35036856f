//! One named result channel: a column of a result table, a dataset of an HDF5 file, a
//! compared quantity of the cross-validation. Every producer (the integrator's trace, the
//! response table, the tuning curve, the steady-state comparison) and every exporter uses this
//! one type, so names and units are written once, where the quantity is computed.

/// A named 1-D channel.
///
/// ```
/// use rheodyn::Channel;
/// let c = Channel::nested("body/displacement/x", "m", "body displacement x");
/// assert_eq!(c.csv_name, "body.displacement.x");
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Channel {
    /// HDF5 path without leading slash, e.g. `"body/displacement/x"` or `"f_hz"`.
    pub path: String,
    /// CSV column header, e.g. `"f_hz"` or `"body.x.amp_m"`.
    pub csv_name: String,
    /// Units (ASCII in the HDF5 file), e.g. `"m s-2"`.
    pub units: String,
    /// Human-readable description (ASCII in the HDF5 file).
    pub long_name: String,
}

impl Channel {
    /// A channel with every field given.
    pub fn new(path: &str, csv_name: &str, units: &str, long_name: &str) -> Self {
        Channel {
            path: path.to_owned(),
            csv_name: csv_name.to_owned(),
            units: units.to_owned(),
            long_name: long_name.to_owned(),
        }
    }

    /// A flat channel: the same name as HDF5 path and CSV header (result tables).
    pub fn flat(name: impl Into<String>, units: &str, long_name: impl Into<String>) -> Self {
        let name = name.into();
        Channel {
            csv_name: name.clone(),
            path: name,
            units: units.to_owned(),
            long_name: long_name.into(),
        }
    }

    /// A channel in a group hierarchy: the CSV header is the path with `/` → `.` (traces).
    pub fn nested(path: impl Into<String>, units: &str, long_name: impl Into<String>) -> Self {
        let path = path.into();
        Channel {
            csv_name: path.replace('/', "."),
            path,
            units: units.to_owned(),
            long_name: long_name.into(),
        }
    }

    /// The channel's name (its CSV header).
    pub fn name(&self) -> &str {
        &self.csv_name
    }
}
