//! File output that never leaves a partial file behind and never replaces
//! something that is not a regular file (a symbolic link is written through,
//! a FIFO or a device is streamed to, a directory is an error).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Largest number of symbolic links followed when resolving an output path.
const MAX_LINKS: usize = 40;

/// What an output path names, after following symbolic links.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A regular file or a missing one, at this (link-free) path: written atomically.
    File(PathBuf),
    /// A FIFO or a character device (a terminal, `/dev/null`): written directly.
    Stream(PathBuf),
}

/// Resolves `path` for writing: symbolic links are followed (relative targets are
/// relative to the link's folder, a dangling link names the file to create), a
/// directory or another special file (block device, socket) is an error.
pub fn output_target(path: &Path) -> io::Result<Target> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Target::File(p)),
            Err(e) => return Err(e),
        };
        let ft = meta.file_type();
        if ft.is_symlink() {
            let link = std::fs::read_link(&p)?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            continue;
        }
        if ft.is_file() {
            return Ok(Target::File(p));
        }
        if ft.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "is a directory, expected a file name",
            ));
        }
        if is_stream(&ft) {
            return Ok(Target::Stream(p));
        }
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is neither a regular file, a FIFO nor a character device",
        ));
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

/// Largest input file read by any command (robot files, answers, keys, CSV data,
/// torque tables, book directives): 64 MiB, far above any real input (the largest
/// shipped robot file is a few KB, an `identify` CSV of 100 000 samples of a 7-joint arm
/// about 40 MB). Reading stops one byte past it, so `/dev/urandom` or an endless FIFO
/// costs at most this much memory and time.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads the UTF-8 text of `path`, at most `limit` bytes: a longer input (a device, a
/// FIFO fed without end, a huge file) is an error, not a hang or an out-of-memory.
pub fn read_text_limited(path: &Path, limit: u64) -> io::Result<String> {
    use std::io::Read;
    let f = std::fs::File::open(path)?;
    if f.metadata()?.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "is a directory, expected a file",
        ));
    }
    let mut bytes = Vec::new();
    f.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("is larger than the input limit of {limit} bytes"),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "is not UTF-8 text"))
}

/// [`read_text_limited`] with [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> io::Result<String> {
    read_text_limited(path, MAX_INPUT_BYTES)
}

/// [`read_text`] of a file that must be a regular file (after following symbolic
/// links): a FIFO or a device is refused before it is opened, so nothing can block
/// (a book directive naming a FIFO would hang the whole build).
pub fn read_regular_text(path: &Path) -> io::Result<String> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is not a regular file (a folder, FIFO or device)",
        ));
    }
    read_text(path)
}

#[cfg(unix)]
fn is_stream(ft: &std::fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    ft.is_fifo() || ft.is_char_device()
}

#[cfg(not(unix))]
fn is_stream(_ft: &std::fs::FileType) -> bool {
    false
}

/// Writes `bytes` to `path` without ever leaving a partial file or replacing a
/// non-regular file:
///
/// * a regular or missing file is written atomically: the data goes to a temporary
///   file in the same directory, which is then renamed over it (on any error the
///   file is left untouched and the temporary removed);
/// * a symbolic link is written *through*: the file it points to is replaced
///   atomically, in that file's directory, and the link stays;
/// * a FIFO or a character device is opened and written directly (streamed);
/// * a directory or another special file is an error.
///
/// A replaced file keeps its permissions; a new one gets `rw-r--r--` (the temporary
/// file itself is private until it is renamed).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    match output_target(path)? {
        Target::Stream(p) => {
            let mut f = std::fs::OpenOptions::new().write(true).open(p)?;
            f.write_all(bytes)?;
            f.flush()
        }
        Target::File(p) => replace_file(&p, bytes),
    }
}

/// Writes several files as [`write_atomic`] does, all or nothing as far as writing
/// goes: every regular file is first written in full to a temporary file beside it, and
/// only when all of them are written are they renamed into place (then the streams, a
/// FIFO or a device, are written). A failure while writing (a full disk) leaves every
/// target as it was and no temporary file behind.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> io::Result<()> {
    let mut prepared = Vec::new();
    let mut streams = Vec::new();
    for (path, bytes) in files {
        match output_target(path)? {
            Target::Stream(p) => streams.push((p, *bytes)),
            Target::File(p) => {
                let dir = match p.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
                    _ => Path::new(".").to_owned(),
                };
                let mut tmp = tempfile::Builder::new()
                    .prefix(".dynbook-")
                    .suffix(".tmp")
                    .tempfile_in(&dir)?;
                tmp.write_all(bytes)?;
                tmp.flush()?;
                set_permissions(tmp.path(), &p)?;
                prepared.push((tmp, p));
            }
        }
    }
    for (tmp, p) in prepared {
        tmp.persist(&p).map_err(|e| e.error)?;
    }
    for (p, bytes) in streams {
        let mut f = std::fs::OpenOptions::new().write(true).open(p)?;
        f.write_all(bytes)?;
        f.flush()?;
    }
    Ok(())
}

/// The atomic rename of [`write_atomic`] for a link-free path.
fn replace_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".dynbook-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.flush()?;
    set_permissions(tmp.path(), path)?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Writes the folder `dir` with exactly `files` (`(file name, contents)`), all or
/// nothing: the files are written into a temporary sibling folder, which is then
/// renamed into place. An existing `dir` is replaced only if it holds nothing but
/// files of the same names (a previous run's output); otherwise it is an error, so
/// no other file is ever deleted. A kill at any moment leaves either the old folder,
/// or the new one, or (between the two renames of a replacement) the old one under
/// a hidden `.NAME.old-*` name beside it; never a mix.
pub fn write_dir_atomic(dir: &Path, files: &[(&str, &[u8])]) -> io::Result<()> {
    write_dir_atomic_owning(dir, files, |_| false)
}

/// [`write_dir_atomic`] where an existing `dir` may also hold files for which `ours`
/// is true (the names a previous run of the same command writes, e.g. the feedback of a
/// student no longer in the class): they go with the old folder.
pub fn write_dir_atomic_owning(
    dir: &Path,
    files: &[(&str, &[u8])],
    ours: impl Fn(&str) -> bool,
) -> io::Result<()> {
    let dir = match output_target(dir) {
        Ok(Target::File(p)) => p,
        Ok(Target::Stream(_)) => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "is a FIFO or device, expected a folder",
            ));
        }
        // A directory (possibly through a link): resolve the links by hand.
        Err(e) if e.kind() == io::ErrorKind::IsADirectory => std::fs::canonicalize(dir)?,
        Err(e) => return Err(e),
    };
    let exists = dir.is_dir();
    if !exists && dir.exists() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "exists and is not a folder",
        ));
    }
    if exists {
        for entry in std::fs::read_dir(&dir)? {
            let entry = entry?;
            let name = entry.file_name();
            let known = files.iter().any(|(n, _)| name.as_os_str() == *n)
                || name.to_str().is_some_and(&ours);
            if !known || !entry.file_type()?.is_file() {
                return Err(io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    format!(
                        "holds {:?}, which dynbook did not write; choose a new or empty folder",
                        name
                    ),
                ));
            }
        }
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{base}.tmp-"))
        .tempdir_in(&parent)?;
    for (name, bytes) in files {
        let mut f = std::fs::File::create(tmp.path().join(name))?;
        f.write_all(bytes)?;
        f.flush()?;
    }
    replace_dir(tmp, &dir, &parent, &base)
}

/// Renames the finished temporary folder `tmp` (a sibling of `dir` in `parent`,
/// `base` being the file name of `dir`) to `dir`, moving an existing `dir` aside
/// first and deleting it after. The new folder gets the mode of the one it replaces, or
/// `rwxr-xr-x`.
pub fn replace_dir(
    tmp: tempfile::TempDir,
    dir: &Path,
    parent: &Path,
    base: &str,
) -> io::Result<()> {
    // A new folder gets rwxr-xr-x; a replaced one keeps its mode (a private 700
    // folder of keys stays private).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = match std::fs::metadata(dir) {
            Ok(m) if m.is_dir() => m.permissions().mode() & 0o7777,
            _ => 0o755,
        };
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(mode))?;
    }
    if dir.exists() {
        let old = tempfile::Builder::new()
            .prefix(&format!(".{base}.old-"))
            .tempdir_in(parent)?;
        let old_path = old.path().join("previous");
        std::fs::rename(dir, &old_path)?;
        if let Err(e) = std::fs::rename(tmp.path(), dir) {
            // Put the previous folder back; the new one is dropped with `tmp`.
            let _ = std::fs::rename(&old_path, dir);
            return Err(e);
        }
        let _ = tmp.keep();
        drop(old);
    } else {
        std::fs::rename(tmp.path(), dir)?;
        let _ = tmp.keep();
    }
    Ok(())
}

/// Removes what killed runs of [`write_dir_atomic`] or [`replace_dir`] may have
/// left beside `dir`: hidden `.NAME.tmp-*` and `.NAME.old-*` folders.
pub fn remove_stale_siblings(dir: &Path) -> io::Result<()> {
    let (Some(parent), Some(base)) = (dir.parent(), dir.file_name()) else {
        return Ok(());
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let base = base.to_string_lossy();
    let (tmp, old) = (format!(".{base}.tmp-"), format!(".{base}.old-"));
    let Ok(entries) = std::fs::read_dir(parent) else {
        return Ok(());
    };
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if (name.starts_with(&tmp) || name.starts_with(&old)) && entry.file_type()?.is_dir() {
            std::fs::remove_dir_all(entry.path())?;
        }
    }
    Ok(())
}

#[cfg(unix)]
fn set_permissions(tmp: &Path, target: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    let mode = match std::fs::metadata(target) {
        Ok(m) => m.permissions().mode(),
        Err(_) => 0o644,
    };
    std::fs::set_permissions(tmp, std::fs::Permissions::from_mode(mode))
}

#[cfg(not(unix))]
fn set_permissions(_tmp: &Path, _target: &Path) -> std::io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
    }

    #[cfg(unix)]
    #[test]
    fn new_files_are_readable_by_others_and_replaced_ones_keep_their_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), 0o644);
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomic(&p, b"y").unwrap();
        assert_eq!(mode(&p), 0o600);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let other = tempfile::tempdir().unwrap();
        let real = other.path().join("real.txt");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        // A relative, dangling link names the file to create beside the link.
        let dangling = dir.path().join("d.txt");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_atomic(&dangling, b"x").unwrap();
        assert_eq!(std::fs::read(dir.path().join("made.txt")).unwrap(), b"x");
        // No temporary left in either folder.
        for d in [dir.path(), other.path()] {
            for e in std::fs::read_dir(d).unwrap() {
                let n = e.unwrap().file_name();
                assert!(!n.to_string_lossy().contains(".tmp"), "{n:?}");
            }
        }
        // A link loop is an error, not a hang.
        let a = dir.path().join("a");
        std::os::unix::fs::symlink(dir.path().join("b"), &a).unwrap();
        std::os::unix::fs::symlink(&a, dir.path().join("b")).unwrap();
        assert!(write_atomic(&a, b"x").is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_streamed_to_and_stays_a_fifo() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo unavailable; skipping");
            return;
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"streamed").unwrap();
        assert_eq!(reader.join().unwrap(), b"streamed");
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        // /dev/null is a character device: written, never replaced.
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert!(
            std::fs::symlink_metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }

    #[test]
    fn a_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::IsADirectory);
    }

    #[test]
    fn a_folder_of_files_is_replaced_whole() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("ex");
        write_dir_atomic(&out, &[("a", b"1"), ("b", b"1")]).unwrap();
        write_dir_atomic(&out, &[("a", b"2"), ("b", b"2")]).unwrap();
        assert_eq!(std::fs::read(out.join("a")).unwrap(), b"2");
        assert_eq!(std::fs::read(out.join("b")).unwrap(), b"2");
        let names: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("ex")],
            "no temporary left"
        );
        // A foreign file in the folder: refused, nothing changed.
        std::fs::write(out.join("notes.txt"), b"mine").unwrap();
        assert!(write_dir_atomic(&out, &[("a", b"3"), ("b", b"3")]).is_err());
        assert_eq!(std::fs::read(out.join("a")).unwrap(), b"2");
        assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"mine");
    }

    #[test]
    fn a_missing_folder_is_an_error_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing").join("a.txt");
        assert!(write_atomic(&p, b"x").is_err());
        assert!(!p.exists());
    }
}
