//! Files written whole or not at all.
//!
//! Every output file is first written under a temporary name in its destination directory
//! (`.NAME.PID.tmp`), flushed to disk, and only then renamed over `NAME`. A rename within
//! one directory is atomic, so a reader sees either the old file, or no file, or the complete
//! new one — never a half-written file, even when the run is killed. A temporary file that
//! is dropped without [`AtomicFile::commit`] is deleted.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary name used while `dest` is being written: `.NAME.PID.tmp` beside it.
pub fn temp_path(dest: &Path) -> PathBuf {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    dest.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Deletes a temporary file when dropped, unless [`TempGuard::disarm`]ed.
#[derive(Debug)]
pub struct TempGuard {
    path: Option<PathBuf>,
}

impl TempGuard {
    /// Guards `path`.
    pub fn new(path: PathBuf) -> Self {
        TempGuard { path: Some(path) }
    }

    /// The guarded path.
    pub fn path(&self) -> &Path {
        self.path.as_deref().unwrap_or(Path::new(""))
    }

    /// Renames the guarded file to `dest` and stops guarding it.
    pub fn persist(mut self, dest: &Path) -> io::Result<()> {
        if let Some(path) = self.path.take() {
            if let Err(e) = fs::rename(&path, dest) {
                let _ = fs::remove_file(&path);
                return Err(e);
            }
        }
        Ok(())
    }

    /// Stops guarding without touching the file.
    pub fn disarm(mut self) {
        self.path = None;
    }
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(path) = self.path.take() {
            let _ = fs::remove_file(path);
        }
    }
}

/// A file being written under a temporary name; [`AtomicFile::commit`] puts it in place.
#[derive(Debug)]
pub struct AtomicFile {
    dest: PathBuf,
    writer: BufWriter<File>,
    guard: TempGuard,
}

impl AtomicFile {
    /// Starts writing `dest` (created next to it under its temporary name).
    pub fn create(dest: &Path) -> io::Result<Self> {
        let tmp = temp_path(dest);
        let file = File::create(&tmp)?;
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            writer: BufWriter::with_capacity(1 << 16, file),
            guard: TempGuard::new(tmp),
        })
    }

    /// Where the file will be once committed.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(self) -> io::Result<PathBuf> {
        let AtomicFile {
            dest,
            writer,
            guard,
        } = self;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        guard.persist(&dest)?;
        Ok(dest)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.flush()
    }
}

/// Writes `bytes` to `dest` atomically.
pub fn write_atomic(dest: &Path, bytes: &[u8]) -> io::Result<PathBuf> {
    let mut file = AtomicFile::create(dest)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("throng-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn commit_puts_the_whole_file_in_place_and_leaves_no_temporary() {
        let dir = scratch_dir("commit");
        let dest = dir.join("a.txt");
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"hello").unwrap();
        assert!(!dest.exists(), "nothing visible before commit");
        f.commit().unwrap();
        assert_eq!(fs::read(&dest).unwrap(), b"hello");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_dropped_file_leaves_nothing_behind() {
        let dir = scratch_dir("drop");
        let dest = dir.join("b.txt");
        {
            let mut f = AtomicFile::create(&dest).unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        fs::remove_dir_all(dir).unwrap();
    }
}
