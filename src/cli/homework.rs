//! `dynbook homework`: print one worked homework item.

use std::path::PathBuf;

use dynbook::homework::Catalog;
use dynbook::page::Format;

use super::Outcome;

/// Print one worked homework item of the course notes as a verified derivation.
///
/// Every step that claims something computable was checked numerically (against exact
/// quadrature of the defining integrals) before the page is written.
///
/// Examples:
///   dynbook homework --list
///   dynbook homework steiner
///   dynbook homework steiner --format tex --out steiner.tex && pdflatex steiner.tex
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The homework id (see --list), e.g. `steiner`.
    #[arg(required_unless_present = "list")]
    id: Option<String>,
    /// List the homework ids with their titles.
    #[arg(long, conflicts_with_all = ["format", "out"])]
    list: bool,
    /// Output format: Markdown with $-math, or a standalone LaTeX document.
    #[arg(long, value_enum, default_value = "md")]
    format: PageFormat,
    /// Write to FILE instead of standard output (atomically: no partial file on error).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Read the homework items from DIR/*.toml instead of the built-in ones.
    #[arg(long, value_name = "DIR")]
    homework_dir: Option<PathBuf>,
}

/// Output formats of a page on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PageFormat {
    /// Markdown with $-math (the workbook's format).
    Md,
    /// A standalone LaTeX document (pdflatex compiles it).
    Tex,
}

impl From<PageFormat> for Format {
    fn from(f: PageFormat) -> Format {
        match f {
            PageFormat::Md => Format::Md,
            PageFormat::Tex => Format::Tex,
        }
    }
}

/// The catalogue to use: a folder given on the command line, or the built-in items.
pub fn catalog(dir: Option<&std::path::Path>) -> anyhow::Result<Catalog> {
    Ok(match dir {
        Some(dir) => Catalog::from_dir(dir)?,
        None => Catalog::embedded()?,
    })
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let catalog = catalog(args.homework_dir.as_deref())?;
    if args.list {
        let width = catalog.items().map(|i| i.id.len()).max().unwrap_or(0);
        let mut out = String::new();
        for item in catalog.items() {
            out.push_str(&format!("{:width$}  {}\n", item.id, item.title));
        }
        super::print(&out)?;
        return Ok(Outcome::Success);
    }
    let id = args.id.as_deref().unwrap_or_default();
    let text = catalog.render(id, args.format.into(), true)?;
    super::emit(args.out.as_deref(), &text)
}
