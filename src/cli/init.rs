//! `dynbook init`: a new course folder.

use std::path::PathBuf;

use super::Outcome;

/// Make a new course folder, ready to build: book.toml, src/SUMMARY.md, a chapter per
/// kind of directive, the assets the pages need (MathML styles and fonts, the practice
/// checker, theme/head.hbs), robots/ with an example robot and homework/ with an item.
///
/// DIR must not exist or be an empty folder; nothing is written on an error.
///
/// Examples:
///   dynbook init course
///   dynbook book --book-dir course --homework-dir course/homework
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The new folder.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let files = dynbook::book::init::init(&args.dir)?;
    let dir = args.dir.display();
    super::println(&format!(
        "Course folder {dir} written ({} files). Build it with:\n  \
         dynbook book --book-dir {dir} --homework-dir {dir}/homework",
        files.len()
    ))?;
    Ok(Outcome::Success)
}
