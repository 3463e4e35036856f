//! A real small file system for the full-disk tests (`disk_full`, `disk_full_sweep`): a tmpfs
//! mounted on a fresh directory (needs root: those tests are ignored by a plain `cargo test`
//! and run by `.ci/run`), and h5py, the reader users have, to check what is left on it.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::Work;

/// A tmpfs of `size` mounted on a fresh directory, unmounted on drop.
pub struct SmallDisk {
    /// The mount point.
    pub dir: PathBuf,
    _parent: tempfile::TempDir,
}

impl SmallDisk {
    /// Mount a tmpfs of `size` (`"2m"`); fails loudly when it cannot (needs root).
    pub fn mount(size: &str) -> SmallDisk {
        let parent = tempfile::tempdir().expect("tempdir");
        let dir = parent.path().join("disk");
        fs::create_dir(&dir).expect("mkdir");
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&dir)
            .output()
            .expect("run mount");
        assert!(
            out.status.success(),
            "cannot mount a {size} tmpfs on {} (these tests need root; .ci/run runs them as root): {}",
            dir.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        SmallDisk {
            dir,
            _parent: parent,
        }
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.dir).status();
    }
}

/// Python with h5py, from `RHEODYN_PYTHON` (required: the check must not be skipped).
pub fn python() -> String {
    std::env::var("RHEODYN_PYTHON").unwrap_or_else(|_| {
        panic!("set RHEODYN_PYTHON to a python with h5py and numpy (.ci/run makes one)")
    })
}

/// `tests/h5py_check.py` on `file` (incomplete allowed) and h5py's own view of the status.
pub fn h5py_check(file: &Path) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/h5py_check.py");
    let out = Command::new(python())
        .arg(&script)
        .arg(file)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "h5py check of {}:\n{}{}",
        file.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let probe = "import sys, h5py\nf = h5py.File(sys.argv[1], 'r')\nassert not f.attrs['complete']\nassert 'disk full' in str(f.attrs['stop_reason'])\nn = int(f.attrs['steps_written'])\nassert n > 0 and f['time'].shape == (n,)\nprint(n)\n";
    let out = Command::new(python())
        .args(["-c", probe])
        .arg(file)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "h5py probe: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A working directory whose `disk/` is a fresh tmpfs of `size`.
pub fn on_small_disk(size: &str) -> (SmallDisk, Work) {
    let disk = SmallDisk::mount(size);
    let w = Work::new();
    std::os::unix::fs::symlink(&disk.dir, w.path("disk")).expect("symlink");
    (disk, w)
}
