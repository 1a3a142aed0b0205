//! `dynbook book`: build the whole workbook.

use std::path::PathBuf;

use super::Outcome;

/// Build the workbook: an mdBook whose chapters pull in verified derivations.
///
/// The `{{#dynbook ...}}` directives of the chapters are expanded and all math is
/// converted to MathML at build time, so the HTML works offline, with no JavaScript
/// for math and no remote fonts or scripts.
///
/// Example:
///   dynbook book                # writes book/build/index.html
///   dynbook book --book-dir my-course
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The folder holding book.toml and src/.
    #[arg(long, value_name = "DIR", default_value = "book")]
    book_dir: PathBuf,
    /// Read the homework items from DIR/*.toml instead of the built-in ones.
    #[arg(long, value_name = "DIR")]
    homework_dir: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let catalog = super::homework::catalog(args.homework_dir.as_deref())?;
    let index = dynbook::book::build(&args.book_dir, catalog)?;
    println!("Workbook built: open {} in a browser.", index.display());
    Ok(Outcome::Success)
}
