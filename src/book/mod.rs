//! The workbook: an mdBook whose chapters pull generated, verified content in with
//! directives, and whose math is turned into MathML at build time so the HTML needs
//! no JavaScript and no network.
//!
//! Directives have the form `{{#dynbook KIND ARGS...}}`:
//!
//! * `{{#dynbook homework ID}}`: the worked homework item `ID` (see `dynbook homework --list`);
//! * `{{#dynbook derive PATH [--numeric]}}`: the verified derivation of the dynamic model
//!   of the robot file `PATH` (relative to the book folder or to its parent);
//! * `{{#dynbook regressor PATH}}`: the verified minimal linear parametrization
//!   u = Y a of the robot file `PATH` ([`crate::regressor`]);
//! * `{{#dynbook identify PATH SEED NOISE}}`: a worked identification of the robot file's
//!   base parameters from a simulated excitation with Gaussian torque noise of
//!   NOISE × RMS(u), seeded by SEED ([`crate::regressor::example`]);
//! * `{{#dynbook simulate|inverse|learn ROBOT key=value ...}}`: a simulation, an
//!   inverse-dynamics or an iterative-learning figure (inline SVG), see
//!   [`figures::book_directive`]; `simulate ROBOT ... animate` adds the arm moving along
//!   the trajectory ([`crate::draw::animate`]);
//! * `{{#dynbook draw PATH [q=Q1,Q2,..]}}`: the figure of the robot file `PATH` (inline
//!   SVG, [`crate::draw`]) at its default configuration or at `q`;
//! * `{{#dynbook exercise sheet|solutions SEED [kinds...]}}`: an exercise sheet or its
//!   solutions, generated with a fixed seed;
//! * `{{#dynbook export PATH LANG [LIST]}}`: the verified code of `dynbook export PATH
//!   --lang LANG [--what LIST]` as listings ([`crate::export`]);
//! * `{{#dynbook practice SEED [kinds...]}}`: the exercises of a sheet with answer boxes
//!   that check themselves in the browser, see [`crate::exercise::practice`].
//!
//! A backslash before the directive (`\{{#dynbook ...}}`) prints it literally.
//!
//! The same [`DynbookPreprocessor`] runs in-process in `dynbook book` and as
//! `dynbook mdbook-preprocessor` under the stock `mdbook` command. The pages point to
//! the assets of [`init::ASSETS`] (math styles and fonts, the practice checker);
//! [`build_report`] names those a book folder lacks, and [`init::init`] writes a new
//! course folder with all of them.

pub mod figures;
pub mod init;
mod mathml;

pub use mathml::{MathError, latex_to_mathml, markdown_math_to_mathml};

use std::path::{Path, PathBuf};

use mdbook_preprocessor::book::{Book, BookItem};
use mdbook_preprocessor::{Preprocessor, PreprocessorContext};

use crate::homework::Catalog;
use crate::page::Format;

/// Errors raised while expanding the book's directives or building it.
#[derive(Debug, thiserror::Error)]
pub enum BookError {
    #[error("{chapter}: directive `{directive}`: {message}")]
    Directive {
        chapter: String,
        directive: String,
        message: String,
    },
    #[error("{chapter}: unterminated directive starting `{start}` (expected `}}}}`)")]
    Unterminated { chapter: String, start: String },
    #[error("{chapter}: {source}")]
    Math {
        chapter: String,
        #[source]
        source: MathError,
    },
}

/// The dynbook mdBook preprocessor: expands `{{#dynbook ...}}` directives and, for
/// the HTML renderer, converts `$...$` / `$$...$$` math to MathML.
pub struct DynbookPreprocessor {
    catalog: Catalog,
    needs: std::sync::Arc<std::sync::Mutex<Needs>>,
    /// Practice directives expanded so far in the current chapter (their element ids
    /// are numbered by it); reset by [`DynbookPreprocessor::expand`].
    practice_blocks: std::sync::atomic::AtomicUsize,
    /// Figures expanded so far in the current chapter (their ids are prefixed by it).
    figure_blocks: std::sync::atomic::AtomicUsize,
}

/// What the expanded chapters need besides themselves: MathML styles and fonts when a
/// page has math, the checker script when a page has practice boxes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Needs {
    pub math: bool,
    pub practice: bool,
}

impl DynbookPreprocessor {
    /// A preprocessor using the given homework catalogue.
    pub fn new(catalog: Catalog) -> Self {
        DynbookPreprocessor {
            catalog,
            needs: Default::default(),
            practice_blocks: std::sync::atomic::AtomicUsize::new(0),
            figure_blocks: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// What the chapters processed so far need (see [`missing_assets`]).
    pub fn needs(&self) -> Needs {
        *self.needs.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn note(&self, f: impl FnOnce(&mut Needs)) {
        f(&mut self.needs.lock().unwrap_or_else(|e| e.into_inner()));
    }

    /// Expands every directive of one chapter's Markdown.
    pub fn expand(&self, chapter: &str, content: &str, root: &Path) -> Result<String, BookError> {
        const OPEN: &str = "{{#dynbook";
        self.practice_blocks
            .store(0, std::sync::atomic::Ordering::Relaxed);
        self.figure_blocks
            .store(0, std::sync::atomic::Ordering::Relaxed);
        let mut out = String::with_capacity(content.len());
        let mut rest = content;
        while let Some(start) = rest.find(OPEN) {
            // `\{{#dynbook ...}}` stands for the directive's text itself.
            if start > 0 && rest.as_bytes()[start - 1] == b'\\' {
                out.push_str(&rest[..start - 1]);
                out.push_str(OPEN);
                rest = &rest[start + OPEN.len()..];
                continue;
            }
            out.push_str(&rest[..start]);
            let after = &rest[start..];
            let end = after.find("}}").ok_or_else(|| BookError::Unterminated {
                chapter: chapter.to_owned(),
                start: after
                    .chars()
                    .take(40)
                    .map(|c| if c.is_control() { ' ' } else { c })
                    .collect(),
            })?;
            let directive = &after[..end + 2];
            let body = &after[OPEN.len()..end];
            out.push_str(&self.directive(chapter, directive, body, root)?);
            rest = &after[end + 2..];
        }
        out.push_str(rest);
        Ok(out)
    }

    fn directive(
        &self,
        chapter: &str,
        directive: &str,
        body: &str,
        root: &Path,
    ) -> Result<String, BookError> {
        let err = |message: String| BookError::Directive {
            chapter: chapter.to_owned(),
            directive: shorten(directive),
            message: shorten(&message),
        };
        let words: Vec<&str> = body.split_whitespace().collect();
        match words.as_slice() {
            ["homework", id] => self
                .catalog
                .render(id, Format::Md, false)
                .map_err(|e| err(e.to_string())),
            ["homework", ..] => Err(err("expected exactly one homework id".to_owned())),
            ["derive", path, flags @ ..] => {
                let numeric = match flags {
                    [] => false,
                    ["--numeric"] => true,
                    _ => return Err(err("expected `derive PATH [--numeric]`".to_owned())),
                };
                let path = resolve(root, path).map_err(err)?;
                derive_page(&path, numeric).map_err(|e| err(format!("{e:#}")))
            }
            ["derive"] => Err(err("expected a robot file: `derive PATH`".to_owned())),
            [kind @ ("regressor" | "identify"), path, rest @ ..] => {
                let path = resolve(root, path).map_err(err)?;
                let page = match (*kind, rest) {
                    ("regressor", []) => regressor_page(&path),
                    ("identify", [seed, noise]) => {
                        let (Ok(seed), Ok(noise)) = (seed.parse::<u64>(), noise.parse::<f64>())
                        else {
                            return Err(err(
                                "expected `identify PATH SEED NOISE` (an integer seed, the noise \
                                 level as a fraction of the RMS torque)"
                                    .to_owned(),
                            ));
                        };
                        identification_page(&path, seed, noise)
                    }
                    _ => return Err(err(format!("expected `{}`", usage(kind)))),
                };
                page.map_err(|e| err(format!("{e:#}")))
            }
            [kind @ ("regressor" | "identify"), ..] => {
                Err(err(format!("expected `{}`", usage(kind))))
            }
            [kind @ ("simulate" | "inverse" | "learn"), robot, rest @ ..] => {
                let block = self
                    .figure_blocks
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                simulation_figure(kind, robot, rest, root, block).map_err(|e| err(format!("{e:#}")))
            }
            [kind @ ("simulate" | "inverse" | "learn")] => Err(err(format!(
                "expected a robot: `{kind} ROBOT key=value ...`"
            ))),
            ["draw", path, rest @ ..] => {
                let path = resolve(root, path).map_err(err)?;
                let block = self
                    .figure_blocks
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                draw_figure(&path, rest, block).map_err(err)
            }
            ["draw"] => Err(err(
                "expected a robot file: `draw PATH [q=Q1,Q2,..]`".to_owned()
            )),
            ["exercise", part @ ("sheet" | "solutions"), seed, kinds @ ..] => {
                exercise_page(part, seed, kinds).map_err(err)
            }
            ["exercise", ..] => Err(err(
                "expected `exercise sheet|solutions SEED [kinds...]`".to_owned()
            )),
            ["export", path, lang, what @ ..] => {
                let path = resolve(root, path).map_err(err)?;
                export_listing(&path, lang, what).map_err(err)
            }
            ["export", ..] => Err(err(
                "expected `export PATH c|python|rust|matlab [M,c,g,u,fd]`".to_owned(),
            )),
            ["practice", seed, kinds @ ..] => {
                self.note(|n| n.practice = true);
                let block = self
                    .practice_blocks
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                practice_page(chapter, seed, kinds, block).map_err(err)
            }
            ["practice"] => Err(err("expected `practice SEED [kinds...]`".to_owned())),
            [kind, ..] => Err(err(format!(
                "unknown directive kind '{kind}' (known: {KINDS})"
            ))),
            [] => Err(err(format!("missing directive kind (known: {KINDS})"))),
        }
    }

    /// Expands directives and (when `html`) converts math in every chapter of `book`.
    pub fn process(&self, mut book: Book, html: bool, root: &Path) -> Result<Book, BookError> {
        let mut result = Ok(());
        book.for_each_mut(|item| {
            if result.is_err() {
                return;
            }
            if let BookItem::Chapter(ch) = item {
                let name = ch
                    .source_path
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|| ch.name.clone());
                let expanded = self.expand(&name, &ch.content, root).and_then(|text| {
                    if html {
                        let converted =
                            markdown_math_to_mathml(&text).map_err(|source| BookError::Math {
                                chapter: name.clone(),
                                source,
                            });
                        if converted.as_ref().is_ok_and(|t| t.contains("<math")) {
                            self.note(|n| n.math = true);
                        }
                        converted
                    } else {
                        Ok(text)
                    }
                });
                match expanded {
                    Ok(text) => ch.content = text,
                    Err(e) => result = Err(e),
                }
            }
        });
        result.map(|()| book)
    }
}

impl Preprocessor for DynbookPreprocessor {
    fn name(&self) -> &str {
        "dynbook"
    }

    fn run(
        &self,
        ctx: &PreprocessorContext,
        book: Book,
    ) -> mdbook_preprocessor::errors::Result<Book> {
        let html = ctx.renderer == "html";
        Ok(self.process(book, html, &ctx.root)?)
    }

    fn supports_renderer(&self, _renderer: &str) -> mdbook_preprocessor::errors::Result<bool> {
        Ok(true)
    }
}

/// Longest directive or message quoted in an error, in characters: a 10 MB directive
/// gives a one-line error of a few hundred bytes, not a 20 MB one.
const QUOTE_CHARS: usize = 200;

/// `text` on one line (newlines and other control characters as spaces), cut to
/// [`QUOTE_CHARS`] characters with `…` and the number of characters left out.
fn shorten(text: &str) -> String {
    let mut out: String = text
        .chars()
        .take(QUOTE_CHARS)
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let total = text.chars().count();
    if total > QUOTE_CHARS {
        out.push_str(&format!("… ({} more characters)", total - QUOTE_CHARS));
    }
    out
}

/// The directive kinds, for error messages.
const KINDS: &str = "homework, derive, regressor, identify, simulate, inverse, learn, draw, \
                     exercise, practice, export";

/// `export PATH LANG [LIST]`: the verified code `dynbook export PATH --lang LANG --what
/// LIST` writes, as fenced listings (one per file, each after its file name).
fn export_listing(path: &Path, lang: &str, what: &[&str]) -> Result<String, String> {
    use crate::export::emit::{Lang, emit};
    use crate::export::{ExportOptions, Quantity, export};
    let (lang, fence) = match lang {
        "c" => (Lang::C, "c"),
        "python" => (Lang::Python, "python"),
        "rust" => (Lang::Rust, "rust"),
        "matlab" => (Lang::Matlab, "matlab"),
        other => {
            return Err(format!(
                "unknown language {other:?} (c, python, rust, matlab)"
            ));
        }
    };
    let mut opts = ExportOptions::default();
    if let [list] = what {
        opts.what = list
            .split(',')
            .map(|w| Quantity::parse(w).ok_or_else(|| format!("unknown quantity {w:?}")))
            .collect::<Result<_, _>>()?;
    } else if !what.is_empty() {
        return Err("expected one comma-separated list of quantities".to_owned());
    }
    let model = crate::robot::Model::load(path).map_err(|e| e.to_string())?;
    let ex = export(&model, &opts).map_err(|e| e.to_string())?;
    let mut out = String::new();
    for f in emit(&ex, lang) {
        out.push_str(&format!("`{}`:\n\n```{fence}\n{}```\n\n", f.name, f.text));
    }
    Ok(out)
}

/// A simulation, inverse-dynamics or learning figure (inline SVG) for `robot`: a
/// built-in closed-form model (`builtin:pendulum`, `builtin:rr-planar`) or a robot file.
fn simulation_figure(
    kind: &str,
    robot: &str,
    args: &[&str],
    root: &Path,
    block: usize,
) -> anyhow::Result<String> {
    // `animate` (simulate only): the arm moving along the trajectory, after the plot.
    let animate = args.contains(&"animate");
    let args: Vec<&str> = args.iter().copied().filter(|a| *a != "animate").collect();
    if animate && kind != "simulate" {
        anyhow::bail!("`animate` goes with `simulate` only");
    }
    let mut model = None;
    let mut plant = match crate::sim::figures::builtin_plant(robot) {
        Some(p) => p,
        None => {
            let path = resolve(root, robot).map_err(anyhow::Error::msg)?;
            let m = crate::robot::Model::load(path)?;
            let numeric = m.numeric(&std::collections::BTreeMap::new())?;
            model = Some(m);
            Box::new(crate::sim::RobotPlant::new(numeric)) as Box<dyn crate::sim::Plant>
        }
    };
    let (text, traj) = figures::book_directive_with_trajectory(kind, robot, plant.as_mut(), &args)?;
    match (animate, model, traj) {
        (false, _, _) => Ok(text),
        (true, Some(model), Some(traj)) => {
            let qs: Vec<Vec<f64>> = traj.q.chunks(traj.dof).map(<[f64]>::to_vec).collect();
            let svg = crate::draw::animate::animated_svg(
                &model,
                &Default::default(),
                &traj.t,
                &qs,
                &format!("motion-{block}"),
            )?;
            Ok(format!(
                "{text}\n<figure class=\"dynbook-figure\">\n{svg}<figcaption>{} moving along \
                 the simulated trajectory (play/pause; click the bar to jump in time).</figcaption>\n\
                 </figure>\n\n",
                crate::draw::svg::escape(&model.name)
            ))
        }
        (true, _, _) => {
            anyhow::bail!("`animate` needs a robot file to draw ({robot} is a closed-form model)")
        }
    }
}

/// `draw PATH [q=Q1,Q2,..]`: the figure of a robot file as an inline SVG in a
/// `<figure>`, its ids prefixed `figN-` (the N-th figure of the chapter).
fn draw_figure(path: &Path, args: &[&str], block: usize) -> Result<String, String> {
    let q = match args {
        [] => None,
        [arg] => match arg.strip_prefix("q=") {
            Some(list) => {
                Some(crate::sim::parse_numbers(list).map_err(|e| format!("q={list}: {e}"))?)
            }
            None => return Err(format!("unknown argument {arg:?} (expected q=Q1,Q2,..)")),
        },
        _ => return Err("expected `draw PATH [q=Q1,Q2,..]`".to_owned()),
    };
    let model = crate::robot::Model::load(path).map_err(|e| e.to_string())?;
    let fig = crate::draw::figure(&model, &Default::default(), q.as_deref())
        .map_err(|e| e.to_string())?;
    Ok(crate::draw::markdown(&fig, &format!("fig{block}-")))
}

/// A path of a directive: relative to the book folder, or else to its parent (the
/// project, where `robots/` lives).
fn resolve(root: &Path, path: &str) -> Result<PathBuf, String> {
    let p = Path::new(path);
    let confined = || {
        format!(
            "path {path:?} leaves the book folder and its parent project; \
             directive paths are relative and stay inside them"
        )
    };
    if p.is_absolute() || p.has_root() {
        return Err(confined());
    }
    // Lexically: `..` may climb from the book folder to the project, no further.
    let mut depth: i64 = 0;
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => depth -= 1,
            std::path::Component::Normal(_) => depth += 1,
            std::path::Component::CurDir => {}
            _ => return Err(confined()),
        }
        if depth < -1 {
            return Err(confined());
        }
    }
    let project = match root.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => root.join(".."),
    };
    let in_book = root.join(p);
    let chosen = if in_book.exists() {
        in_book
    } else if project.join(p).exists() {
        project.join(p)
    } else {
        in_book
    };
    // Through symbolic links too: the file itself must be inside the project.
    if let (Ok(real), Ok(top)) = (chosen.canonicalize(), project.canonicalize())
        && !real.starts_with(&top)
    {
        return Err(confined());
    }
    // Only regular files: reading a FIFO (or a device) would block the whole build.
    if let Ok(meta) = std::fs::metadata(&chosen)
        && !meta.is_file()
    {
        return Err(format!(
            "path {path:?} is not a regular file (a folder, FIFO or device)"
        ));
    }
    Ok(chosen)
}

/// The derivation page of a robot file, as a Markdown fragment.
fn derive_page(path: &Path, numeric: bool) -> anyhow::Result<String> {
    let model = crate::robot::Model::load(path)?;
    let opts = crate::lagrange::DeriveOptions {
        numeric,
        ..Default::default()
    };
    let page = crate::robot_page::derive_page(&model, opts)?;
    Ok(crate::page::render(&page, Format::Md, false)?)
}

/// The linear-parametrization page of a robot file, as a Markdown fragment.
fn regressor_page(path: &Path) -> anyhow::Result<String> {
    let model = crate::robot::Model::load(path)?;
    let derived = crate::lagrange::derive(&model, Default::default())?;
    let budget = crate::symbolic::Budget::current();
    let r = crate::regressor::regressor(&derived, &model.source, budget)?;
    let page = crate::regressor::page::page(&model, &derived, &r);
    Ok(crate::page::render(&page, Format::Md, false)?)
}

/// The usage of the directives on robot files with arguments.
fn usage(kind: &str) -> &'static str {
    match kind {
        "identify" => "identify PATH SEED NOISE",
        _ => "regressor PATH",
    }
}

/// The worked identification experiment on a robot file (numeric values required), as a
/// Markdown fragment: [`crate::regressor::example::experiment`] with `seed` and `noise`.
fn identification_page(path: &Path, seed: u64, noise: f64) -> anyhow::Result<String> {
    let model = crate::robot::Model::load(path)?;
    let numeric = model.numeric(&Default::default())?;
    let e = crate::regressor::example::experiment(&numeric, seed, noise)?;
    let page = crate::regressor::page::identification_page(&model.name, &e, seed, noise)?;
    Ok(crate::page::render(&page, Format::Md, false)?)
}

/// Builds the workbook in `book_dir` with the in-process preprocessor and returns the
/// path of the HTML entry page (see [`build_report`], which also says which assets the
/// pages miss).
pub fn build(book_dir: &Path, catalog: Catalog) -> anyhow::Result<PathBuf> {
    build_report(book_dir, catalog).map(|b| b.index)
}

/// A built workbook: its HTML entry page, and the assets its pages point to that the
/// book folder lacks (relative to the book folder, e.g. `src/practice/practice.js`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Built {
    pub index: PathBuf,
    pub missing: Vec<String>,
}

/// The assets of [`init::ASSETS`] that pages with `needs` point to and the book folder
/// lacks: `theme/head.hbs` (which links the math styles; it must name
/// `mathml/styles.css`), the styles and fonts under the source folder `src_dir` when a
/// page has math, the checker script when a page has practice boxes.
pub fn missing_assets(
    book_dir: &Path,
    src_dir: &Path,
    theme_dir: &Path,
    needs: Needs,
) -> Vec<String> {
    let mut missing = Vec::new();
    for (rel, _) in init::ASSETS {
        let wanted = match *rel {
            "theme/head.hbs" => needs.math,
            r if r.starts_with("src/mathml/") => {
                needs.math && (r.ends_with(".css") || r.ends_with(".woff2"))
            }
            r if r.starts_with("src/practice/") => needs.practice,
            _ => false,
        };
        if !wanted {
            continue;
        }
        let path = match (rel.strip_prefix("src/"), rel.strip_prefix("theme/")) {
            (Some(r), _) => src_dir.join(r),
            (_, Some(r)) => theme_dir.join(r),
            _ => book_dir.join(rel),
        };
        let present = if *rel == "theme/head.hbs" {
            std::fs::read_to_string(&path).is_ok_and(|t| t.contains("mathml/styles.css"))
        } else {
            path.is_file()
        };
        if !present {
            let shown = path.strip_prefix(book_dir).unwrap_or(&path);
            missing.push(shown.display().to_string());
        }
    }
    missing
}

/// Builds the workbook in `book_dir` (see [`build`]) and lists the assets its pages miss.
pub fn build_report(book_dir: &Path, catalog: Catalog) -> anyhow::Result<Built> {
    use anyhow::Context as _;
    let toml = book_dir.join("book.toml");
    if !toml.is_file() {
        anyhow::bail!(
            "{}: no book.toml here (pass --book-dir pointing at the workbook folder)",
            book_dir.display()
        );
    }
    let mut book = mdbook_driver::MDBook::load(book_dir)
        .with_context(|| format!("{}: cannot load the book", book_dir.display()))?;
    let pre = DynbookPreprocessor::new(catalog);
    let needs = std::sync::Arc::clone(&pre.needs);
    book.with_preprocessor(pre);
    // All or nothing: build into a hidden sibling of the build folder and rename it
    // into place only when the whole book built, so a failed or killed build never
    // wipes or half-replaces the previous one.
    let final_dir = book.root.join(&book.config.build.build_dir);
    let parent = final_dir
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let base = final_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "build".into());
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("{}: cannot create", parent.display()))?;
    // One build of a folder at a time: a second `dynbook book` of the same folder waits
    // here (an OS lock on `.NAME.lock`, released when the build ends or is killed), so it
    // never deletes the temporary folder of the first.
    let lock_path = parent.join(format!(".{base}.lock"));
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .with_context(|| format!("{}: cannot create the build lock", lock_path.display()))?;
    lock.lock()
        .with_context(|| format!("{}: cannot take the build lock", lock_path.display()))?;
    crate::fsutil::remove_stale_siblings(&final_dir)
        .with_context(|| format!("{}: cannot clean up", parent.display()))?;
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{base}.tmp-"))
        .tempdir_in(&parent)
        .with_context(|| format!("{}: cannot create a build folder", parent.display()))?;
    book.config.build.build_dir = tmp.path().to_path_buf();
    book.build()
        .with_context(|| format!("{}: building the book failed", book_dir.display()))?;
    let html = book.build_dir_for("html");
    let rel = html
        .strip_prefix(tmp.path())
        .unwrap_or(Path::new(""))
        .to_path_buf();
    crate::fsutil::replace_dir(tmp, &final_dir, &parent, &base)
        .with_context(|| format!("{}: cannot replace", final_dir.display()))?;
    let needs = *needs.lock().unwrap_or_else(|e| e.into_inner());
    let missing = missing_assets(&book.root, &book.source_dir(), &book.theme_dir(), needs);
    Ok(Built {
        index: final_dir.join(rel).join("index.html"),
        missing,
    })
}

/// The sheet or the solutions of `{{#dynbook exercise sheet|solutions SEED [kinds...]}}`,
/// without the file header (the chapter gives its own title).
fn exercise_page(part: &str, seed: &str, kinds: &[&str]) -> Result<String, String> {
    let seed: u64 = seed
        .parse()
        .map_err(|_| format!("seed '{seed}': expected a non-negative integer"))?;
    let kinds = crate::exercise::parse_kinds(&kinds.join(",")).map_err(|e| e.to_string())?;
    let count = if kinds.is_empty() {
        crate::exercise::Kind::DEFAULT.len()
    } else {
        kinds.len()
    };
    let sheet = crate::exercise::generate(seed, count, &kinds).map_err(|e| e.to_string())?;
    let md = crate::exercise::render::markdown_fragment(&sheet, part == "solutions")
        .map_err(|e| e.to_string())?;
    with_exercise_figures(&md, &sheet, part)
}

/// The Markdown of a sheet with the figure of each robot exercise after its heading
/// (`## Exercise n: ...`): the robot at the configuration of the statement for a
/// numeric instance, at the default one otherwise. Ids are prefixed `{prefix}-eN-`.
fn with_exercise_figures(
    md: &str,
    sheet: &crate::exercise::Sheet,
    prefix: &str,
) -> Result<String, String> {
    use crate::exercise::Subject;
    let mut out = String::with_capacity(md.len());
    for line in md.split_inclusive('\n') {
        out.push_str(line);
        let Some(rest) = line.strip_prefix("## Exercise ") else {
            continue;
        };
        let Some(n) = rest.split(':').next().and_then(|t| t.parse::<usize>().ok()) else {
            continue;
        };
        let Some(e) = n.checked_sub(1).and_then(|k| sheet.exercises.get(k)) else {
            continue;
        };
        let (robot, q) = match &e.subject {
            Subject::Body(_) => continue,
            Subject::Robot(robot) => (robot, None),
            Subject::NumericInstance { robot, q, .. } => (robot, Some(q.as_slice())),
        };
        let fig = crate::draw::figure(robot, &Default::default(), q)
            .map_err(|err| format!("exercise {n}: its figure: {err}"))?;
        out.push('\n');
        out.push_str(&crate::draw::markdown(&fig, &format!("{prefix}-e{n}-")));
    }
    Ok(out)
}

/// The practice page of `{{#dynbook practice SEED [kinds...]}}`: the sheet's exercises
/// with self-checking answer boxes; the script is found relative to the chapter.
fn practice_page(
    chapter: &str,
    seed: &str,
    kinds: &[&str],
    block: usize,
) -> Result<String, String> {
    let seed: u64 = seed
        .parse()
        .map_err(|_| format!("seed '{seed}': expected a non-negative integer"))?;
    let kinds = crate::exercise::parse_kinds(&kinds.join(",")).map_err(|e| e.to_string())?;
    let count = if kinds.is_empty() {
        crate::exercise::Kind::DEFAULT.len()
    } else {
        kinds.len()
    };
    let sheet = crate::exercise::generate(seed, count, &kinds).map_err(|e| e.to_string())?;
    let depth = Path::new(chapter).components().count().saturating_sub(1);
    // No figures here: the page's size budget (tests/suite/practice.rs, 200 KB for ten
    // exercises) is nearly spent by the answer boxes' data; the sheet has them.
    crate::exercise::practice::markdown_numbered(&sheet, &"../".repeat(depth), block)
        .map_err(|e| e.to_string())
}
