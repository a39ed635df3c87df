//! Files written whole or not at all, under names nobody can guess.
//!
//! Every file is first written under a temporary name in its destination directory
//! (`.NAME.throng-XXXXXXXXXXXXXXXX.tmp`, sixteen hex digits from the operating system's random
//! source), created with `create_new` (`O_EXCL`: it fails if anything, a symbolic link
//! included, already has that name, so a planted link is never followed), flushed to disk,
//! and only then renamed over `NAME`. A rename within one directory is atomic and replaces a
//! symbolic link at `NAME` rather than writing through it, so a reader sees either the old
//! file, or no file, or the complete new one — never a half-written file, even when the run
//! is killed. A temporary file that is dropped without [`AtomicFile::commit`] is deleted.
//!
//! A whole run goes one level further and publishes its files as one set
//! ([`crate::output::publish`]).

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The marker in the name of every temporary file and folder Throng makes.
pub const TEMP_MARK: &str = ".throng-";

/// Sixteen hex digits from the operating system's random source.
///
/// # Errors
///
/// The operating system gives no random bytes.
pub fn random_suffix() -> io::Result<String> {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes).map_err(|e| io::Error::other(format!("no random bytes: {e}")))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Whether `s` is a suffix made by [`random_suffix`].
pub fn is_random_suffix(s: &str) -> bool {
    s.len() == 16 && s.bytes().all(|b| b.is_ascii_hexdigit())
}

/// A new temporary name beside `dest`: `.NAME.throng-XXXXXXXXXXXXXXXX.tmp`.
///
/// # Errors
///
/// The operating system gives no random bytes.
pub fn temp_path(dest: &Path) -> io::Result<PathBuf> {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    Ok(dest.with_file_name(format!(".{name}{TEMP_MARK}{}.tmp", random_suffix()?)))
}

/// Creates `path` for writing; fails if anything (a symbolic link included) is there.
///
/// # Errors
///
/// Something is at `path`, or it cannot be created.
pub fn create_new(path: &Path) -> io::Result<File> {
    OpenOptions::new().write(true).create_new(true).open(path)
}

/// Creates a file under a new temporary name beside `dest` (retrying on the unlikely clash
/// of two random names) and returns it with its path.
///
/// # Errors
///
/// The file cannot be created.
pub fn create_temp(dest: &Path) -> io::Result<(File, PathBuf)> {
    let mut last = None;
    for _ in 0..4 {
        let tmp = temp_path(dest)?;
        match create_new(&tmp) {
            Ok(file) => return Ok((file, tmp)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("cannot find a free temporary name")))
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

    /// Renames the guarded file to `dest` (replacing whatever is there, a symbolic link
    /// itself rather than its target) and stops guarding it.
    ///
    /// # Errors
    ///
    /// The rename fails; the file is deleted.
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
    /// Starts writing `dest` (created next to it under a new temporary name).
    ///
    /// # Errors
    ///
    /// The temporary file cannot be created.
    pub fn create(dest: &Path) -> io::Result<Self> {
        let (file, tmp) = create_temp(dest)?;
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
    ///
    /// # Errors
    ///
    /// Writing, syncing or renaming fails; the temporary file is deleted.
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
///
/// # Errors
///
/// The file cannot be written or put in place.
pub fn write_atomic(dest: &Path, bytes: &[u8]) -> io::Result<PathBuf> {
    let mut file = AtomicFile::create(dest)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_puts_the_whole_file_in_place_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("a.txt");
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"hello").unwrap();
        assert!(!dest.exists(), "nothing visible before commit");
        f.commit().unwrap();
        assert_eq!(fs::read(&dest).unwrap(), b"hello");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_dropped_file_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("b.txt");
        {
            let mut f = AtomicFile::create(&dest).unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn temporary_names_are_new_each_time_and_marked() {
        let dest = Path::new("/x/trajectories.csv");
        let a = temp_path(dest).unwrap();
        let b = temp_path(dest).unwrap();
        assert_ne!(a, b);
        let name = a.file_name().unwrap().to_str().unwrap();
        let suffix = name
            .strip_prefix(".trajectories.csv.throng-")
            .and_then(|s| s.strip_suffix(".tmp"))
            .unwrap();
        assert!(is_random_suffix(suffix), "{name}");
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_at_the_final_name_is_replaced_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        fs::write(&victim, b"precious").unwrap();
        let dest = dir.path().join("out.txt");
        std::os::unix::fs::symlink(&victim, &dest).unwrap();
        write_atomic(&dest, b"new").unwrap();
        assert_eq!(fs::read(&victim).unwrap(), b"precious");
        assert!(fs::symlink_metadata(&dest).unwrap().file_type().is_file());
        assert_eq!(fs::read(&dest).unwrap(), b"new");
    }

    #[cfg(unix)]
    #[test]
    fn create_new_refuses_a_symbolic_link() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        fs::write(&victim, b"precious").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        assert_eq!(
            create_new(&link).unwrap_err().kind(),
            io::ErrorKind::AlreadyExists
        );
        assert_eq!(fs::read(&victim).unwrap(), b"precious");
    }
}
