//! `dynbook init DIR`: an instructor's own course folder, ready to build.
//!
//! The folder is a book folder (`book.toml`, `src/`, `theme/`) with a chapter per kind of
//! directive, the assets its pages need ([`ASSETS`]: the MathML styles and fonts, the
//! practice checker), one example robot under `robots/` and one homework item under
//! `homework/`. Every file is compiled into the binary, so `init` needs neither the
//! repository nor the network.
//!
//! The folder is written all or nothing: into a hidden sibling first, renamed into place
//! when complete. An existing non-empty folder, a symbolic link or a file at `DIR` is
//! refused, so nothing of the user's is ever overwritten or written through.

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The assets a built page may point to, relative to the book folder, with their
/// contents: what [`super::missing_assets`] looks for and what `init` writes.
pub const ASSETS: &[(&str, &[u8])] = &[
    (
        "theme/head.hbs",
        include_bytes!("../../book/theme/head.hbs"),
    ),
    (
        "src/mathml/styles.css",
        include_bytes!("../../book/src/mathml/styles.css"),
    ),
    (
        "src/mathml/font/latinmodern-math.woff2",
        include_bytes!("../../book/src/mathml/font/latinmodern-math.woff2"),
    ),
    (
        "src/mathml/font/lmroman12-regular.woff2",
        include_bytes!("../../book/src/mathml/font/lmroman12-regular.woff2"),
    ),
    (
        "src/mathml/font/lmroman12-bold.woff2",
        include_bytes!("../../book/src/mathml/font/lmroman12-bold.woff2"),
    ),
    (
        "src/mathml/font/lmroman12-italic.woff2",
        include_bytes!("../../book/src/mathml/font/lmroman12-italic.woff2"),
    ),
    (
        "src/mathml/LICENSE-pulldown-latex.txt",
        include_bytes!("../../book/src/mathml/LICENSE-pulldown-latex.txt"),
    ),
    (
        "src/mathml/NOTICE.md",
        include_bytes!("../../book/src/mathml/NOTICE.md"),
    ),
    (
        "src/practice/practice.js",
        include_bytes!("../../book/src/practice/practice.js"),
    ),
];

/// The course's own files (chapters, configuration, the example robot and homework item).
const COURSE: &[(&str, &[u8])] = &[
    (".gitignore", b"build/\n"),
    (
        "book.toml",
        include_bytes!("../../templates/course/book.toml"),
    ),
    (
        "src/SUMMARY.md",
        include_bytes!("../../templates/course/src/SUMMARY.md"),
    ),
    (
        "src/introduction.md",
        include_bytes!("../../templates/course/src/introduction.md"),
    ),
    (
        "src/homework.md",
        include_bytes!("../../templates/course/src/homework.md"),
    ),
    (
        "src/model.md",
        include_bytes!("../../templates/course/src/model.md"),
    ),
    (
        "src/regressor.md",
        include_bytes!("../../templates/course/src/regressor.md"),
    ),
    (
        "src/identify.md",
        include_bytes!("../../templates/course/src/identify.md"),
    ),
    (
        "src/motion.md",
        include_bytes!("../../templates/course/src/motion.md"),
    ),
    (
        "src/exercises/sheet.md",
        include_bytes!("../../templates/course/src/exercises/sheet.md"),
    ),
    (
        "src/exercises/solutions.md",
        include_bytes!("../../templates/course/src/exercises/solutions.md"),
    ),
    (
        "src/exercises/practice.md",
        include_bytes!("../../templates/course/src/exercises/practice.md"),
    ),
    (
        "robots/rr_planar.toml",
        include_bytes!("../../robots/rr_planar.toml"),
    ),
    (
        "homework/steiner.toml",
        include_bytes!("../../homework/steiner.toml"),
    ),
];

/// Why a course folder could not be made.
#[derive(Debug, thiserror::Error)]
pub enum InitError {
    #[error("{dir}: {rule}")]
    Refused { dir: PathBuf, rule: &'static str },
    #[error("{dir}: cannot write the course folder: {source}")]
    Io {
        dir: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Every file `init` writes, relative to the course folder, in a fixed order.
pub fn files() -> impl Iterator<Item = (&'static str, &'static [u8])> {
    COURSE.iter().chain(ASSETS).copied()
}

/// Writes a new course folder at `dir` (see the module documentation) and returns the
/// relative paths of the files written. `dir` must not exist or be an empty folder; its
/// parent folders are created.
pub fn init(dir: &Path) -> Result<Vec<&'static str>, InitError> {
    let refused = |rule| InitError::Refused {
        dir: dir.to_path_buf(),
        rule,
    };
    let io = |source| InitError::Io {
        dir: dir.to_path_buf(),
        source,
    };
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => {
            return Err(refused(
                "is a symbolic link; give the path of a new or empty folder",
            ));
        }
        Ok(m) if !m.is_dir() => {
            return Err(refused("exists and is not a folder"));
        }
        Ok(_) => {
            if std::fs::read_dir(dir).map_err(io)?.next().is_some() {
                return Err(refused(
                    "is not empty; dynbook init writes only into a new or empty folder",
                ));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io(e)),
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = match dir.file_name() {
        Some(n) => n.to_string_lossy().into_owned(),
        None => return Err(refused("names no folder (give a path such as `course`)")),
    };
    std::fs::create_dir_all(&parent).map_err(io)?;
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{base}.tmp-"))
        .tempdir_in(&parent)
        .map_err(io)?;
    let mut written = Vec::new();
    for (rel, bytes) in files() {
        let path = tmp.path().join(rel);
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).map_err(io)?;
        }
        let mut f = std::fs::File::create(&path).map_err(io)?;
        f.write_all(bytes).and_then(|()| f.flush()).map_err(io)?;
        written.push(rel);
    }
    // A folder that appeared meanwhile is not replaced unless it is still empty.
    if dir.exists() && std::fs::read_dir(dir).map_err(io)?.next().is_some() {
        return Err(refused(
            "is not empty; dynbook init writes only into a new or empty folder",
        ));
    }
    crate::fsutil::replace_dir(tmp, dir, &parent, &base).map_err(io)?;
    Ok(written)
}
