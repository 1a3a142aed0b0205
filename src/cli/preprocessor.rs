//! `dynbook mdbook-preprocessor`: the mdBook preprocessor protocol.

use anyhow::Context;
use dynbook::book::DynbookPreprocessor;
use dynbook::homework::Catalog;
use mdbook_preprocessor::Preprocessor;

use super::Outcome;

/// Run as an mdBook preprocessor, for people who build with the stock `mdbook` command.
///
/// Add to book.toml:
///   [preprocessor.dynbook]
///   command = "dynbook mdbook-preprocessor"
///
/// mdBook first asks `dynbook mdbook-preprocessor supports <renderer>`, then sends the
/// book as JSON on standard input and reads the processed book from standard output.
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    #[command(subcommand)]
    supports: Option<Supports>,
}

#[derive(Debug, clap::Subcommand)]
enum Supports {
    /// Exit 0 when the renderer is supported (all are).
    Supports { renderer: String },
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let pre = DynbookPreprocessor::new(Catalog::embedded()?);
    if let Some(Supports::Supports { renderer }) = args.supports {
        return Ok(if pre.supports_renderer(&renderer)? {
            Outcome::Success
        } else {
            Outcome::Failure
        });
    }
    let (ctx, book) = mdbook_preprocessor::parse_input(std::io::stdin().lock())
        .context("standard input: not an mdBook preprocessor request")?;
    let book = pre.run(&ctx, book)?;
    let json = serde_json::to_string(&book).context("serializing the book")?;
    super::print(&json)?;
    Ok(Outcome::Success)
}
