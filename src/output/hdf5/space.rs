//! The sink's disk space (module docs of [`super`]): every block of rows is preceded by a
//! reservation past the end of the file that keeps a closing margin free; on a full disk the
//! rows that still fit are written and nothing more, and when not even the skeleton fits the
//! path gets the smallest honest file ([`write_tombstone`]).

use super::*;

impl Inner {
    /// Reserve `bytes` plus the closing margin past the end of the file. The first full-disk
    /// failure is returned and stops all further writing, after keeping what still fits
    /// ([`Self::keep_what_fits`]); later calls succeed without writing, so that the file can
    /// still be closed (module docs).
    pub(super) fn reserve_bytes(&mut self, path: &Path, bytes: u64) -> Result<(), OutputError> {
        self.reserve_with(path, bytes, self.closing)
    }

    /// [`Self::reserve_bytes`] with the closing margin `closing`.
    pub(super) fn reserve_with(
        &mut self,
        path: &Path,
        bytes: u64,
        closing: u64,
    ) -> Result<(), OutputError> {
        use crate::output::reserve::{is_disk_full, reserve};
        let (Some(f), None) = (&self.sync, &self.disk_full) else {
            return Ok(());
        };
        let len = bytes + closing;
        match reserve(f, len) {
            Ok(_) => Ok(()),
            Err(e) => {
                let full = is_disk_full(&e);
                let err = OutputError::io(
                    path,
                    format!("reserve {len} bytes of disk space for the next rows"),
                    e,
                );
                if full {
                    self.keep_what_fits(path, &err);
                }
                Err(err)
            }
        }
    }

    /// The disk is full (`err`): write the buffered rows that still fit — the further tables'
    /// (a few rows) if they do, then as many of the main table's as the space left holds
    /// ([`crate::output::reserve::reserve_most`]) — drop the rest and stop all further writing.
    pub(super) fn keep_what_fits(&mut self, path: &Path, err: &OutputError) {
        use crate::output::reserve::{reserve, reserve_most};
        let Some(f) = self.sync.as_ref() else {
            return;
        };
        let closing = self.closing;
        let extra = self.extra_bytes();
        let keep_extra = extra > 0 && reserve(f, extra + closing).is_ok();
        let base = if keep_extra { extra } else { 0 } + closing;
        let n = self.buffered();
        let k = if n == 0 {
            0
        } else {
            reserve_most(f, n as u64, |k| base + self.rows_bytes(k as usize))
                .ok()
                .flatten()
                .unwrap_or(0) as usize
        };
        let mut lost = String::new();
        if keep_extra {
            if let Err(e) = self.write_extra_rows(path) {
                lost = format!(" ({e})");
            }
        }
        if let Err(e) = self.write_main_rows(path, k) {
            lost = format!(" ({e})");
        }
        let dropped = self.buffered();
        self.clear_buffers();
        self.disk_full = Some(format!(
            "disk full: {err}; the file holds the {} rows written before ({dropped} computed rows \
             did not fit){lost}",
            self.rows_written
        ));
    }
}

/// The closing margin of a file of `channels` datasets (see [`CLOSING_BYTES_PER_CHANNEL`]).
pub(super) fn closing_margin(channels: usize) -> u64 {
    CLOSING_MARGIN + CLOSING_BYTES_PER_CHANNEL * channels as u64
}

/// Write, at `path`, the smallest honest file of a run whose trace did not fit on the disk:
/// the standard attributes, `complete = false`, `steps_written = 0` and `stop_reason = why`
/// (built beside it and renamed into place; nothing is left when even that does not fit).
pub(super) fn write_tombstone(path: &Path, why: &str) {
    let building = crate::output::atomic_target(path);
    let written = (|| -> ::hdf5::Result<()> {
        let file = File::with_options()
            .with_fapl(file_access)
            .create(&building)?;
        for (name, value) in crate::output::standard_attrs() {
            put_attr(&file, &name, &value)?;
        }
        put_attr(&file, "complete", &AttrValue::Bool(false))?;
        put_attr(&file, "steps_written", &AttrValue::U64(0))?;
        put_attr(&file, "stop_reason", &AttrValue::Str(why.to_owned()))?;
        file.flush()?;
        file.close()
    })();
    let synced = written.is_ok()
        && std::fs::File::open(&building).is_ok_and(|f| f.sync_all().is_ok())
        && std::fs::rename(&building, path).is_ok();
    if !synced {
        let _ = std::fs::remove_file(&building);
    }
}
