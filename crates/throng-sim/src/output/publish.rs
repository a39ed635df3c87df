//! A run's files published as one set: a folder never holds files from two runs.
//!
//! A run never writes into its output folder `DIR`. It writes into a fresh *staging* folder
//! beside it, `.NAME.throng-XXXXXXXXXXXXXXXX.staging` (sixteen random hex digits from the
//! operating system, created with `create_dir`, which fails if anything is there), and when
//! the run has stopped and every file is complete, swaps that folder in for `DIR`:
//!
//! - on Linux with one `renameat2(RENAME_EXCHANGE)`, atomic: a reader sees the old set or the
//!   new one, never a mixture and never no folder;
//! - elsewhere, or on a file system without it, with two renames (`DIR` aside as
//!   `.NAME.throng-XXXXXXXXXXXXXXXX.old`, the staging folder to `DIR`), so that `DIR` is
//!   briefly missing but never mixed;
//!
//! then the old set is deleted. A run that fails, or is cancelled, deletes its staging folder,
//! and the parents of `DIR` it created (deepest first, each only if empty); `DIR` is left as it
//! was. A run killed outright (`SIGKILL`) leaves its staging folder behind: the next run into
//! the same `DIR` removes it, and any `.old` folder, before it starts.
//!
//! While a run goes on it holds an advisory lock (`flock`) on `.NAME.throng.lock` beside
//! `DIR`, so that a second run into the same folder fails at once with
//! [`OutputError::Busy`] instead of mixing its files with the first's. The lock dies with the
//! process, whatever the way it ends; the lock file is deleted by the run that holds it.
//!
//! Since the whole folder is replaced, `DIR` must hold nothing but what a run writes
//! ([`OUTPUT_FILES`], and temporary files of Throng's): a folder with other files in it, a
//! symbolic link, a file, or the current folder (or one holding it) is refused with
//! [`OutputError::Refused`] before the run starts.

use crate::atomic::{is_random_suffix, random_suffix, TEMP_MARK};
use std::ffi::OsStr;
use std::fmt;
use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};

/// Every file a run may write into its output folder.
pub const OUTPUT_FILES: [&str; 6] = [
    "trajectories.csv",
    "trajectories.sqlite",
    "trajectories.svg",
    "viewer.html",
    "view.json",
    "summary.json",
];

/// Why a run's output folder cannot be used, or its files cannot be published.
#[derive(Debug)]
pub enum OutputError {
    /// The folder, one of its parents or the staging folder cannot be created, or the lock
    /// cannot be taken.
    Create {
        /// The output folder, as given.
        dir: PathBuf,
        /// What failed.
        source: io::Error,
    },
    /// Another run is writing into the same folder.
    Busy {
        /// The output folder, as given.
        dir: PathBuf,
        /// The lock file that run holds.
        lock: PathBuf,
    },
    /// The folder is not one a run may replace as a whole.
    Refused {
        /// The output folder, as given.
        dir: PathBuf,
        /// Why, e.g. `holds files a run did not write: notes.txt`.
        reason: String,
    },
    /// Swapping the staging folder in failed; the folder is as it was.
    Publish {
        /// The output folder, as given.
        dir: PathBuf,
        /// What failed.
        source: io::Error,
    },
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::Create { dir, source } => {
                write!(
                    f,
                    "cannot create output directory {}: {source}",
                    dir.display()
                )
            }
            OutputError::Busy { dir, lock } => write!(
                f,
                "another run is writing to {} (it holds {})",
                dir.display(),
                lock.display()
            ),
            OutputError::Refused { dir, reason } => {
                write!(
                    f,
                    "cannot use {} as output directory: {reason}",
                    dir.display()
                )
            }
            OutputError::Publish { dir, source } => write!(
                f,
                "cannot put the output files in place in {}: {source}",
                dir.display()
            ),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OutputError::Create { source, .. } | OutputError::Publish { source, .. } => {
                Some(source)
            }
            _ => None,
        }
    }
}

/// A run's staging folder beside its output folder, with the folder's lock; see the module
/// documentation. Dropped without [`Staging::publish`], it deletes the staging folder and the
/// parents it created, and leaves the output folder as it was.
#[derive(Debug)]
pub struct Staging {
    /// The output folder as given (for messages and the paths handed back).
    shown: PathBuf,
    /// The output folder, its parent made canonical.
    target: PathBuf,
    /// The staging folder; `None` once published.
    dir: Option<PathBuf>,
    lock: Option<Lock>,
    /// Parents of the output folder this run created, deepest first.
    created: Vec<PathBuf>,
}

impl Staging {
    /// Prepares a run's output into `dest`: creates its missing parents, takes its lock,
    /// removes what killed runs into it left, checks that it may be replaced, and creates a
    /// fresh staging folder beside it.
    ///
    /// # Errors
    ///
    /// See [`OutputError`]; whatever this created is removed again.
    pub fn create(dest: &Path) -> Result<Self, OutputError> {
        let shown = dest.to_path_buf();
        let create = |source| OutputError::Create {
            dir: shown.clone(),
            source,
        };
        let refused = |reason: String| OutputError::Refused {
            dir: shown.clone(),
            reason,
        };
        let (parent, name) = split(dest).map_err(refused)?;
        let mut staging = Staging {
            shown: shown.clone(),
            target: PathBuf::new(),
            dir: None,
            lock: None,
            created: Vec::new(),
        };
        staging.created = create_parents(&parent).map_err(create)?;
        let parent = fs::canonicalize(&parent).map_err(create)?;
        let target = parent.join(&name);
        staging.target = target.clone();
        if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize) {
            if cwd.starts_with(&target) {
                return Err(refused(
                    "it is the current folder or holds it, and a run replaces its output \
                     folder as a whole"
                        .to_owned(),
                ));
            }
        }
        let lock_path = parent.join(format!(".{name}.throng.lock"));
        staging.lock = match Lock::acquire(&lock_path).map_err(create)? {
            Some(lock) => Some(lock),
            None => {
                return Err(OutputError::Busy {
                    dir: shown.clone(),
                    lock: lock_path,
                })
            }
        };
        check_replaceable(&target).map_err(refused)?;
        remove_leftovers(&parent, &name);
        let dir = create_staging_dir(&parent, &name).map_err(create)?;
        if let Ok(meta) = fs::metadata(&target) {
            // The new folder keeps the old one's permissions.
            let _ = fs::set_permissions(&dir, meta.permissions());
        }
        staging.dir = Some(dir);
        Ok(staging)
    }

    /// The staging folder, where the run writes its files.
    pub fn path(&self) -> &Path {
        self.dir.as_deref().unwrap_or(Path::new(""))
    }

    /// The output folder as given.
    pub fn dest(&self) -> &Path {
        &self.shown
    }

    /// Swaps the staging folder in for the output folder and deletes the old set; returns the
    /// output folder as given. Every file in the staging folder must be complete and synced.
    ///
    /// # Errors
    ///
    /// The output folder was changed meanwhile into one that may not be replaced, or a
    /// rename fails: [`OutputError::Publish`], with the output folder as it was and the
    /// staging folder deleted.
    pub fn publish(mut self) -> Result<PathBuf, OutputError> {
        let fail = |source| OutputError::Publish {
            dir: self.shown.clone(),
            source,
        };
        let staged = self.dir.clone().unwrap_or_default();
        if let Ok(d) = File::open(&staged) {
            let _ = d.sync_all();
        }
        check_replaceable(&self.target).map_err(|reason| fail(io::Error::other(reason)))?;
        let old = swap_in(&staged, &self.target).map_err(fail)?;
        // Published: from here on nothing of the new set may be removed.
        self.dir = None;
        self.created.clear();
        if let Some(old) = old {
            let _ = fs::remove_dir_all(old);
        }
        if let Some(parent) = self.target.parent() {
            if let Ok(d) = File::open(parent) {
                let _ = d.sync_all();
            }
        }
        Ok(self.shown.clone())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if let Some(dir) = self.dir.take() {
            let _ = fs::remove_dir_all(dir);
        }
        // The lock file lives in the parent: release it before removing created parents.
        drop(self.lock.take());
        for dir in &self.created {
            if fs::remove_dir(dir).is_err() {
                break;
            }
        }
    }
}

/// The parent (`.` for a bare name) and the name of the output folder `dest`.
fn split(dest: &Path) -> Result<(PathBuf, String), String> {
    let resolved;
    let dest = if dest.file_name().is_none() {
        // `.`, `..`, `/` or `a/..`: only an existing folder can be meant.
        resolved = fs::canonicalize(dest).map_err(|e| format!("it names no folder ({e})"))?;
        resolved.as_path()
    } else {
        dest
    };
    let name = dest
        .file_name()
        .ok_or_else(|| "a run cannot replace the root folder".to_owned())?
        .to_str()
        .ok_or_else(|| "its name is not valid UTF-8".to_owned())?
        .to_owned();
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// Creates `dir` and its missing ancestors; returns the ones this call created, deepest
/// first. A folder another process creates at the same moment is not counted as created.
fn create_parents(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut missing = Vec::new();
    let mut at = Some(dir);
    while let Some(d) = at {
        if d.as_os_str().is_empty() || fs::symlink_metadata(d).is_ok() {
            break;
        }
        missing.push(d.to_path_buf());
        at = d.parent();
    }
    let mut created = Vec::new();
    for d in missing.iter().rev() {
        match fs::create_dir(d) {
            Ok(()) => created.push(d.clone()),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && d.is_dir() => {}
            Err(e) => {
                created.reverse();
                created.iter().for_each(|c| {
                    let _ = fs::remove_dir(c);
                });
                return Err(e);
            }
        }
    }
    if !dir.is_dir() {
        // An existing ancestor that is a file, say.
        return Err(fs::read_dir(dir)
            .err()
            .unwrap_or_else(|| io::Error::new(io::ErrorKind::NotADirectory, "not a directory")));
    }
    created.reverse();
    Ok(created)
}

/// Whether `name` is one Throng may delete from an output folder: an output file, or a
/// temporary file of Throng's (`.NAME.throng-….tmp`, or `.NAME.PID.tmp` of earlier versions).
pub fn is_ours(name: &OsStr) -> bool {
    let Some(name) = name.to_str() else {
        return false;
    };
    if OUTPUT_FILES.contains(&name) {
        return true;
    }
    let Some(inner) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
        return false;
    };
    OUTPUT_FILES.iter().any(|f| {
        inner.strip_prefix(f).is_some_and(|rest| {
            rest.strip_prefix(TEMP_MARK).is_some_and(is_random_suffix)
                || rest
                    .strip_prefix('.')
                    .is_some_and(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
        })
    })
}

/// `Ok` when `target` is missing, or a folder holding only files (or links) [`is_ours`];
/// otherwise why not.
fn check_replaceable(target: &Path) -> Result<(), String> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e.to_string()),
    };
    if meta.file_type().is_symlink() {
        return Err("it is a symbolic link; name the folder it points to".to_owned());
    }
    if !meta.is_dir() {
        return Err("it exists and is not a folder".to_owned());
    }
    let mut foreign: Vec<String> = Vec::new();
    for entry in fs::read_dir(target).map_err(|e| e.to_string())? {
        let entry = entry.map_err(|e| e.to_string())?;
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(true);
        if is_dir || !is_ours(&entry.file_name()) {
            foreign.push(entry.file_name().to_string_lossy().into_owned());
        }
    }
    if foreign.is_empty() {
        return Ok(());
    }
    foreign.sort();
    let n = foreign.len();
    let mut list = foreign.into_iter().take(5).collect::<Vec<_>>().join(", ");
    if n > 5 {
        list.push_str(&format!(" and {} more", n - 5));
    }
    Err(format!(
        "it holds files a run did not write ({list}), and a run replaces its output folder as \
         a whole; move them, or choose another folder"
    ))
}

/// Whether `file` is `.NAME.throng-XXXXXXXXXXXXXXXX.staging` or `….old` for output folder
/// `name`: what a killed run into it left.
fn is_leftover(file: &OsStr, name: &str) -> bool {
    let Some(file) = file.to_str() else {
        return false;
    };
    let Some(rest) = file
        .strip_prefix('.')
        .and_then(|f| f.strip_prefix(name))
        .and_then(|f| f.strip_prefix(TEMP_MARK))
    else {
        return false;
    };
    [".staging", ".old"]
        .iter()
        .any(|ext| rest.strip_suffix(ext).is_some_and(is_random_suffix))
}

/// Removes the staging and `.old` folders that killed runs into `parent/name` left. Only
/// called with the folder's lock held, so no live run owns them.
fn remove_leftovers(parent: &Path, name: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        if is_dir && is_leftover(&entry.file_name(), name) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// A fresh `.NAME.throng-XXXXXXXXXXXXXXXX.staging` in `parent`.
fn create_staging_dir(parent: &Path, name: &str) -> io::Result<PathBuf> {
    let mut last = None;
    for _ in 0..4 {
        let dir = parent.join(format!(".{name}{TEMP_MARK}{}.staging", random_suffix()?));
        match fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("cannot find a free staging name")))
}

/// Puts `staged` at `target`; returns where the old folder now is, if there was one.
fn swap_in(staged: &Path, target: &Path) -> io::Result<Option<PathBuf>> {
    match fs::symlink_metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            fs::rename(staged, target)?;
            return Ok(None);
        }
        Err(e) => return Err(e),
        Ok(_) => {}
    }
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        match renameat_with(CWD, staged, CWD, target, RenameFlags::EXCHANGE) {
            // The old set is now at the staging name.
            Ok(()) => return Ok(Some(staged.to_path_buf())),
            Err(e)
                if e == rustix::io::Errno::INVAL
                    || e == rustix::io::Errno::NOSYS
                    || e == rustix::io::Errno::NOTSUP => {}
            Err(e) => return Err(e.into()),
        }
    }
    let parent = target.parent().unwrap_or(Path::new("."));
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let old = parent.join(format!(".{name}{TEMP_MARK}{}.old", random_suffix()?));
    fs::rename(target, &old)?;
    if let Err(e) = fs::rename(staged, target) {
        let _ = fs::rename(&old, target);
        return Err(e);
    }
    Ok(Some(old))
}

/// An advisory lock on a lock file, which it deletes when dropped.
#[derive(Debug)]
struct Lock {
    path: PathBuf,
    file: File,
}

impl Lock {
    /// Takes the lock on `path` (created if missing, never through a symbolic link), or
    /// `None` if another process holds it.
    fn acquire(path: &Path) -> io::Result<Option<Lock>> {
        for _ in 0..8 {
            let file = open_lock_file(path)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => return Ok(None),
                Err(fs::TryLockError::Error(e)) => return Err(e),
            }
            // The holder before us deletes the file before it lets go: if the name no longer
            // leads to the file we locked, take the lock again on the new one.
            if same_file(&file, path) {
                return Ok(Some(Lock {
                    path: path.to_path_buf(),
                    file,
                }));
            }
        }
        Err(io::Error::other(format!(
            "the lock file {} keeps changing",
            path.display()
        )))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Deleted while still held, so that nobody locks a file that is about to go.
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

#[cfg(unix)]
fn open_lock_file(path: &Path) -> io::Result<File> {
    use rustix::fs::{open, Mode, OFlags};
    let flags = OFlags::RDWR | OFlags::CREATE | OFlags::NOFOLLOW | OFlags::CLOEXEC;
    let fd = open(path, flags, Mode::from_raw_mode(0o644))?;
    Ok(File::from(fd))
}

#[cfg(not(unix))]
fn open_lock_file(path: &Path) -> io::Result<File> {
    fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.is_file()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ours_are_the_output_files_and_throngs_temporaries() {
        for name in [
            "summary.json",
            "trajectories.csv",
            ".trajectories.csv.4242.tmp",
            ".viewer.html.throng-0123456789abcdef.tmp",
        ] {
            assert!(is_ours(OsStr::new(name)), "{name}");
        }
        for name in [
            "notes.txt",
            ".trajectories.csv.tmp",
            ".trajectories.csv..tmp",
            ".notes.txt.4242.tmp",
            ".viewer.html.throng-xyz.tmp",
            "summary.json.bak",
        ] {
            assert!(!is_ours(OsStr::new(name)), "{name}");
        }
    }

    #[test]
    fn leftovers_are_recognised_by_folder_name_and_random_suffix() {
        assert!(is_leftover(
            OsStr::new(".run.throng-0123456789abcdef.staging"),
            "run"
        ));
        assert!(is_leftover(
            OsStr::new(".run.throng-0123456789abcdef.old"),
            "run"
        ));
        assert!(!is_leftover(
            OsStr::new(".other.throng-0123456789abcdef.staging"),
            "run"
        ));
        assert!(!is_leftover(OsStr::new(".run.throng-1234.staging"), "run"));
        assert!(!is_leftover(OsStr::new(".run.throng.lock"), "run"));
    }

    #[test]
    fn a_second_lock_on_the_same_file_is_refused_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(".x.throng.lock");
        let first = Lock::acquire(&path).unwrap().expect("free");
        assert!(Lock::acquire(&path).unwrap().is_none(), "held");
        drop(first);
        assert!(!path.exists(), "the holder deletes the lock file");
        assert!(Lock::acquire(&path).unwrap().is_some());
    }

    #[test]
    fn split_names_parent_and_folder() {
        assert_eq!(
            split(Path::new("a/b/c")).unwrap(),
            (PathBuf::from("a/b"), "c".to_owned())
        );
        assert_eq!(
            split(Path::new("c")).unwrap(),
            (PathBuf::from("."), "c".to_owned())
        );
        assert!(split(Path::new("/")).is_err());
    }
}
