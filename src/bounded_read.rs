//! Reading an input file whole, safely: only a regular file (a character
//! device such as /dev/zero, a FIFO or a socket never ends, or blocks, and
//! would be read until memory runs out), and only up to a size limit, so
//! the memory a read takes is known before it starts.

use std::fs::{File, Metadata, OpenOptions};
use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use crate::limits::{Limit, LimitError};

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Opening or reading failed. (Not a `source`: the message says it all,
    /// and a chain would repeat it.)
    #[error("cannot read: {0}")]
    Io(std::io::Error),
    /// The path is no regular file.
    #[error("cannot read: it is {0}, allowed: a regular file")]
    NotRegular(&'static str),
    /// The file is larger than the limit.
    #[error("{0}")]
    TooLarge(LimitError),
}

impl From<std::io::Error> for ReadError {
    fn from(e: std::io::Error) -> Self {
        ReadError::Io(e)
    }
}

/// What a non-regular file is, in words.
pub fn kind_of(file_type: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_dir() {
        "a directory"
    } else if file_type.is_char_device() {
        "a character device"
    } else if file_type.is_block_device() {
        "a block device"
    } else if file_type.is_fifo() {
        "a FIFO (named pipe)"
    } else if file_type.is_socket() {
        "a socket"
    } else if file_type.is_symlink() {
        "a symbolic link"
    } else {
        "a regular file"
    }
}

/// Opens `path` for reading if it is a regular file; its metadata. It is
/// opened non-blocking: opening a FIFO with no writer would otherwise wait
/// forever before its type could be seen.
pub fn open_regular(path: &Path) -> Result<(File, Metadata), ReadError> {
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let meta = file.metadata()?;
    if meta.is_file() {
        Ok((file, meta))
    } else {
        Err(ReadError::NotRegular(kind_of(meta.file_type())))
    }
}

/// The bytes of the regular file at `path` if it holds at most `limit`
/// bytes. The type and size are those of the opened file (not of a second
/// look at the path), and at most `limit + 1` bytes are ever read, so a
/// file that grows while it is read is refused too.
pub fn read_whole(path: &Path, limit: &Limit) -> Result<Vec<u8>, ReadError> {
    let (file, meta) = open_regular(path)?;
    let too_large = |size: u64| limit.check("the file", size).map_err(ReadError::TooLarge);
    too_large(meta.len())?;
    let max = limit.value().map_err(ReadError::TooLarge)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
    too_large(bytes.len() as u64)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::MAX_TOML_BYTES;

    #[test]
    fn devices_and_directories_are_refused_by_type() {
        let e = read_whole(Path::new("/dev/zero"), &MAX_TOML_BYTES).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        let e = read_whole(Path::new("/"), &MAX_TOML_BYTES).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
    }
}
