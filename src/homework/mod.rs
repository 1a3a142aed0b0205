//! Worked homework items of the course notes.
//!
//! Each item is described by a TOML file `homework/<id>.toml`:
//!
//! ```toml
//! id = "steiner"                  # must equal the file name
//! title = "Homework 3: the Steiner theorem"
//! generator = "steiner"           # which generator writes the derivation
//! statement = "Prove that ..."    # the problem, math between $ signs
//!
//! [instance]                      # the numbers of the worked numeric instance
//! mass = 2.0
//! ```
//!
//! The generator (one Rust function per kind of derivation, see [`GENERATORS`]) builds
//! a [`Page`] whose every computable claim was checked numerically against an
//! independent computation (exact Gauss quadrature of the defining integrals).
//! The items shipped with dynbook are compiled in; `--homework-dir` reads another folder.

mod generators;
pub mod quadrature;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::page::{Format, Page, PageError, Prose, RenderError, render};

/// The generator names and the functions behind them.
pub const GENERATORS: &[(&str, generators::Generator)] = generators::ALL;

/// The homework items compiled into dynbook, as `(file name, text)`.
const EMBEDDED: &[(&str, &str)] = &[
    (
        "homework/euler-matrix.toml",
        include_str!("../../homework/euler-matrix.toml"),
    ),
    (
        "homework/trace-identity.toml",
        include_str!("../../homework/trace-identity.toml"),
    ),
    (
        "homework/steiner.toml",
        include_str!("../../homework/steiner.toml"),
    ),
    (
        "homework/koenig.toml",
        include_str!("../../homework/koenig.toml"),
    ),
    (
        "homework/body-inertia.toml",
        include_str!("../../homework/body-inertia.toml"),
    ),
];

/// Errors of the homework catalogue.
#[derive(Debug, thiserror::Error)]
pub enum HomeworkError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: not a valid homework file: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: id '{id}' must equal the file name '{stem}'")]
    IdMismatch {
        path: PathBuf,
        id: String,
        stem: String,
    },
    #[error("{path}: unknown generator '{generator}' (known: {known})")]
    UnknownGenerator {
        path: PathBuf,
        generator: String,
        known: String,
    },
    #[error("{path}: [instance]: {message}")]
    Instance { path: PathBuf, message: String },
    #[error("unknown homework id '{id}' (valid ids: {valid})")]
    UnknownId { id: String, valid: String },
    #[error("{dir}: no homework files (*.toml) found")]
    Empty { dir: PathBuf },
    #[error("{path}: {source}")]
    Page {
        path: PathBuf,
        #[source]
        source: PageError,
    },
    #[error("{path}: {source}")]
    Render {
        path: PathBuf,
        #[source]
        source: RenderError,
    },
}

/// One homework item as read from its file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Item {
    pub id: String,
    pub title: String,
    pub generator: String,
    pub statement: String,
    #[serde(default)]
    pub instance: toml::Table,
    /// Where the item was read from (for error messages).
    #[serde(skip)]
    pub path: PathBuf,
}

impl Item {
    /// Parses an item from the text of `path`, checking its id and generator.
    pub fn parse(path: &Path, text: &str) -> Result<Item, HomeworkError> {
        let mut item: Item = toml::from_str(text).map_err(|e| HomeworkError::Parse {
            path: path.to_owned(),
            message: one_line(&e.to_string()),
        })?;
        item.path = path.to_owned();
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if item.id != stem {
            return Err(HomeworkError::IdMismatch {
                path: path.to_owned(),
                id: item.id,
                stem,
            });
        }
        if generators::find(&item.generator).is_none() {
            return Err(HomeworkError::UnknownGenerator {
                path: path.to_owned(),
                generator: item.generator,
                known: GENERATORS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        Ok(item)
    }

    /// Reads the `[instance]` table into the generator's own parameter type.
    pub fn instance<T: serde::de::DeserializeOwned>(&self) -> Result<T, HomeworkError> {
        self.instance
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| self.instance_error(one_line(&e.to_string())))
    }

    /// An error about the `[instance]` table of this item.
    pub fn instance_error(&self, message: impl Into<String>) -> HomeworkError {
        HomeworkError::Instance {
            path: self.path.clone(),
            message: message.into(),
        }
    }

    /// An empty page for this item: its title and statement come from the user's file,
    /// so they are escaped per format and their math is kept only when it is safe
    /// (see [`crate::page::prose`]).
    pub fn new_page(&self) -> Page {
        Page::new(
            &self.id,
            Prose::user(&self.title),
            Prose::user(self.statement.trim()),
        )
    }

    /// Runs the item's generator: the verified page.
    pub fn page(&self) -> Result<Page, HomeworkError> {
        let generator =
            generators::find(&self.generator).ok_or_else(|| HomeworkError::UnknownGenerator {
                path: self.path.clone(),
                generator: self.generator.clone(),
                known: String::new(),
            })?;
        generator(self)
    }
}

/// Folds a multi-line parser message onto one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// All homework items, sorted by id.
#[derive(Debug, Clone)]
pub struct Catalog {
    items: BTreeMap<String, Item>,
}

impl Catalog {
    /// The items shipped with dynbook.
    pub fn embedded() -> Result<Catalog, HomeworkError> {
        let mut items = BTreeMap::new();
        for (path, text) in EMBEDDED {
            let item = Item::parse(Path::new(path), text)?;
            items.insert(item.id.clone(), item);
        }
        Ok(Catalog { items })
    }

    /// Every `*.toml` file of `dir`.
    pub fn from_dir(dir: &Path) -> Result<Catalog, HomeworkError> {
        let io = |source| HomeworkError::Io {
            path: dir.to_owned(),
            source,
        };
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(io)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        paths.sort();
        if paths.is_empty() {
            return Err(HomeworkError::Empty {
                dir: dir.to_owned(),
            });
        }
        let mut items = BTreeMap::new();
        for path in paths {
            let text = crate::fsutil::read_text(&path).map_err(|source| HomeworkError::Io {
                path: path.clone(),
                source,
            })?;
            let item = Item::parse(&path, &text)?;
            items.insert(item.id.clone(), item);
        }
        Ok(Catalog { items })
    }

    /// The items in id order.
    pub fn items(&self) -> impl Iterator<Item = &Item> {
        self.items.values()
    }

    /// The item `id`, or an error listing the valid ids.
    pub fn get(&self, id: &str) -> Result<&Item, HomeworkError> {
        self.items.get(id).ok_or_else(|| HomeworkError::UnknownId {
            id: id.to_owned(),
            valid: self.items.keys().cloned().collect::<Vec<_>>().join(", "),
        })
    }

    /// Derives and lays out item `id`.
    pub fn render(
        &self,
        id: &str,
        format: Format,
        standalone: bool,
    ) -> Result<String, HomeworkError> {
        let item = self.get(id)?;
        let d = item.page()?;
        render(&d, format, standalone).map_err(|source| HomeworkError::Render {
            path: item.path.clone(),
            source,
        })
    }
}
