//! Disk space reserved ahead of writing, so that a full disk stops a trace *between* blocks of
//! rows, never in the middle of one (SPEC §6: "that includes a full disk").
//!
//! A library such as HDF5 that runs out of space halfway through writing a block leaves its
//! file inconsistent ("addr overflow" on reopening): the rows already flushed are lost with it.
//! So before each block the writer asks for the space the block can take, past the current end
//! of the file, with `fallocate(fd, FALLOC_FL_KEEP_SIZE, eof, len)`: the blocks are allocated
//! but the file's size is unchanged. When that fails with `ENOSPC` (or `EDQUOT`) nothing more
//! is written: the output is marked incomplete and closed, and the closing writes fit in the
//! space reserved before (every reservation includes [`CLOSING_MARGIN`]).
//!
//! As the disk fills, the reservation shrinks with it ([`reserve_most`]): the largest part of
//! a block that still fits is found and written, so that a disk too small for a whole block
//! still keeps the rows that fit, before the writer stops.
//!
//! A file system without `fallocate` (`EOPNOTSUPP`) gets no reservation; the writer then relies
//! on its own error handling as before.

use std::fs::File;
use std::os::unix::io::AsRawFd;

/// Bytes reserved on top of every block for the metadata the writer adds when it flushes or
/// closes (chunk index, attributes, object headers); a writer adds its own share per column.
pub const CLOSING_MARGIN: u64 = 64 * 1024;

/// Result of a reservation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reserved {
    /// The space is allocated.
    Yes,
    /// The file system cannot reserve space; nothing was done.
    Unsupported,
}

/// Reserve `len` bytes past the current end of `file` without changing its size.
///
/// Errors: `ENOSPC`/`EDQUOT` when the disk is full (see [`is_disk_full`]), any other OS error.
pub fn reserve(file: &File, len: u64) -> std::io::Result<Reserved> {
    let eof = file.metadata()?.len();
    let (Ok(off), Ok(len)) = (libc::off_t::try_from(eof), libc::off_t::try_from(len)) else {
        return Err(std::io::Error::from_raw_os_error(libc::EFBIG));
    };
    if len == 0 {
        return Ok(Reserved::Yes);
    }
    // SAFETY: fallocate on a descriptor owned by `file`, which outlives the call.
    let r = unsafe { libc::fallocate(file.as_raw_fd(), libc::FALLOC_FL_KEEP_SIZE, off, len) };
    if r == 0 {
        return Ok(Reserved::Yes);
    }
    let e = std::io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::EOPNOTSUPP) | Some(libc::ENOSYS) => Ok(Reserved::Unsupported),
        _ => Err(e),
    }
}

/// The largest `k <= max` for which [`reserve`]`(file, bytes_for(k))` succeeds, that space
/// then reserved; `None` when not even `bytes_for(0)` fits. `bytes_for` must not decrease.
/// A bisection: at most `log2(max) + 2` reservations.
///
/// Errors: any OS error other than a full disk.
pub fn reserve_most(
    file: &File,
    max: u64,
    bytes_for: impl Fn(u64) -> u64,
) -> std::io::Result<Option<u64>> {
    let fits = |k: u64| match reserve(file, bytes_for(k)) {
        Ok(_) => Ok(true),
        Err(e) if is_disk_full(&e) => Ok(false),
        Err(e) => Err(e),
    };
    if fits(max)? {
        return Ok(Some(max));
    }
    if !fits(0)? {
        return Ok(None);
    }
    // invariant: `lo` fits (reserved), `hi` does not
    let (mut lo, mut hi) = (0, max);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}

/// Is `e` a full disk (or a full quota)?
pub fn is_disk_full(e: &std::io::Error) -> bool {
    matches!(e.raw_os_error(), Some(libc::ENOSPC) | Some(libc::EDQUOT))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reservation_allocates_without_growing_the_file() {
        use std::os::unix::fs::MetadataExt;
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("f");
        std::fs::write(&p, b"abc").expect("write");
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .expect("open");
        match reserve(&f, 1 << 20).expect("reserve") {
            Reserved::Yes => {
                let m = f.metadata().expect("metadata");
                assert_eq!(m.len(), 3, "size unchanged");
                assert!(
                    m.blocks() * 512 >= 1 << 20,
                    "blocks allocated: {}",
                    m.blocks()
                );
            }
            Reserved::Unsupported => {
                // the temporary directory's file system cannot reserve: nothing to check here;
                // the disk-full test on a tmpfs (tests/it/disk_full.rs) covers the real thing
            }
        }
        // an absurd request on any real disk is refused as a full disk
        let e = reserve(&f, 1 << 62).expect_err("no disk holds 4 EiB");
        assert!(
            is_disk_full(&e) || e.raw_os_error() == Some(libc::EFBIG),
            "{e}"
        );
    }
}
