//! `dynbook book`: build the whole workbook.

use std::path::PathBuf;

use super::Outcome;

/// Build the workbook: an mdBook whose chapters pull in verified derivations.
///
/// The `{{#dynbook ...}}` directives of the chapters are expanded and all math is
/// converted to MathML at build time, so the HTML works offline, with no JavaScript
/// for math and no remote fonts or scripts.
///
/// Without --book-dir it builds the workbook of the dynbook repository (book/, writing
/// book/build/index.html). A course of your own starts with `dynbook init`, which writes
/// the assets the pages need; a book folder that lacks one builds with a warning.
///
/// Examples:
///   dynbook init my-course
///   dynbook book --book-dir my-course     # writes my-course/build/index.html
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The folder holding book.toml and src/.
    #[arg(long, value_name = "DIR", default_value = "book")]
    book_dir: PathBuf,
    /// Read the homework items from DIR/*.toml instead of the built-in ones.
    #[arg(long, value_name = "DIR")]
    homework_dir: Option<PathBuf>,
    /// Open the built workbook in the desktop's browser (xdg-open or open) when one is
    /// available; otherwise just say where it is.
    #[arg(long)]
    open: bool,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let catalog = super::homework::catalog(args.homework_dir.as_deref())?;
    let built = dynbook::book::build_report(&args.book_dir, catalog)?;
    let index = built.index;
    if !built.missing.is_empty() {
        eprintln!(
            "dynbook: warning: {}: the pages need {}, which this book folder lacks \
             (`dynbook init NEW_DIR` writes them; copy them from there)",
            args.book_dir.display(),
            built.missing.join(", ")
        );
    }
    super::println(&format!(
        "Workbook built: open {} in a browser.",
        index.display()
    ))?;
    if args.open {
        open_in_browser(&index)?;
    }
    Ok(Outcome::Success)
}

/// Best effort: a machine without a desktop has no opener, which is not an error.
fn open_in_browser(page: &std::path::Path) -> anyhow::Result<()> {
    for opener in ["xdg-open", "open"] {
        let launched = std::process::Command::new(opener)
            .arg(page)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status();
        if launched.is_ok_and(|s| s.success()) {
            return Ok(());
        }
    }
    super::println("(no browser opener found on this machine; open the file above by hand)")
}
