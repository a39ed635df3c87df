//! Reading a scene file safely: only a regular file, of at most [`MAX_FILE_BYTES`], opened
//! without blocking, read no further than the limit.
//!
//! A path that names a device (`/dev/zero`, directly or through a symbolic link), a FIFO,
//! a socket or a directory is refused before it is opened, so a read can neither run
//! without end nor wait for a writer. The check is repeated on the opened file, so a file
//! swapped for something else in between is refused too.

use crate::error::SceneError;
use std::fs::{File, Metadata};
use std::io::Read;
use std::path::Path;

/// The largest scene file Throng reads, bytes: 256 MiB. A scene of 10 million agents
/// written out one by one stays under it; anything larger is refused before it is read.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The bytes of the scene file at `path`.
pub(crate) fn scene_bytes(path: &Path) -> Result<Vec<u8>, SceneError> {
    let refuse = |message: String| SceneError::new(path, message);
    let meta =
        std::fs::metadata(path).map_err(|e| refuse(format!("cannot read the scene file: {e}")))?;
    check(&meta).map_err(refuse)?;
    let file = open_without_blocking(path)
        .map_err(|e| refuse(format!("cannot read the scene file: {e}")))?;
    let meta = file
        .metadata()
        .map_err(|e| refuse(format!("cannot read the scene file: {e}")))?;
    check(&meta).map_err(refuse)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| refuse(format!("cannot read the scene file: {e}")))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(refuse(too_large(bytes.len() as u64)));
    }
    Ok(bytes)
}

/// Refuses anything but a regular file within the size limit.
fn check(meta: &Metadata) -> Result<(), String> {
    if !meta.is_file() {
        return Err(format!(
            "not a regular file ({}): a scene must be a file Throng can read to its end",
            kind_of(meta)
        ));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_large(meta.len()));
    }
    Ok(())
}

fn too_large(len: u64) -> String {
    format!(
        "the file is {:.1} MiB, over the {} MiB a scene file may have; generate large crowds \
         with [[groups]] or [[spawners]] instead of listing every agent",
        len as f64 / (1 << 20) as f64,
        MAX_FILE_BYTES >> 20
    )
}

#[cfg(unix)]
fn kind_of(meta: &Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else {
        "not a file"
    }
}

#[cfg(not(unix))]
fn kind_of(meta: &Metadata) -> &'static str {
    if meta.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// Opens for reading without waiting: a FIFO put in place after the first check fails
/// instead of blocking until a writer comes.
#[cfg(unix)]
fn open_without_blocking(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
}

#[cfg(not(unix))]
fn open_without_blocking(path: &Path) -> std::io::Result<File> {
    File::open(path)
}
