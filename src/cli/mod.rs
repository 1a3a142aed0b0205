//! Command-line interface. Each subcommand lives in its own file; this module only
//! parses arguments, dispatches, and maps errors to exit codes:
//!
//! * `0`: success;
//! * `1`: the command ran but what it checked does not hold (a failed identity, unequal
//!   expressions);
//! * `2`: bad input or usage (malformed files, unknown ids, invalid numbers), reported as
//!   one line on standard error.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod book;
mod check;
mod derive;
mod eval;
mod exercise;
mod expr;
mod grade;
mod homework;
mod inverse;
mod learn;
mod preprocessor;
mod simulate;

/// dynbook: the Lagrangian dynamic model of robots as a verified workbook.
///
/// Every formula dynbook prints has been checked against independent numeric
/// algorithms first; a formula that fails its check is an error, never a page.
#[derive(Debug, Parser)]
#[command(name = "dynbook", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Homework(homework::Args),
    Book(book::Args),
    Expr(expr::Args),
    Eval(eval::Args),
    Check(check::Args),
    Derive(derive::Args),
    Simulate(simulate::Args),
    Inverse(inverse::Args),
    Learn(learn::Args),
    Exercise(exercise::Args),
    Grade(grade::Args),
    #[command(name = "mdbook-preprocessor")]
    MdbookPreprocessor(preprocessor::Args),
}

/// What a subcommand reports when it finishes without an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Everything asked for was done and holds (exit code 0).
    Success,
    /// The command ran, but what it checked does not hold (exit code 1).
    Failure,
}

/// Entry point used by `main.rs`.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Homework(args) => homework::run(args),
        Command::Book(args) => book::run(args),
        Command::Expr(args) => expr::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Check(args) => check::run(args),
        Command::Derive(args) => derive::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Inverse(args) => inverse::run(args),
        Command::Learn(args) => learn::run(args),
        Command::Exercise(args) => exercise::run(args),
        Command::Grade(args) => grade::run(args),
        Command::MdbookPreprocessor(args) => preprocessor::run(args),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::Failure) => ExitCode::from(1),
        Err(err) => {
            // `{:#}` joins the context chain on one line: "file: item: rule".
            eprintln!("dynbook: error: {err:#}");
            ExitCode::from(2)
        }
    }
}

/// Writes `text` to `out` atomically, or to standard output when `out` is `None`.
pub fn emit(out: Option<&std::path::Path>, text: &str) -> anyhow::Result<Outcome> {
    use anyhow::Context as _;
    match out {
        Some(path) => dynbook::fsutil::write_atomic(path, text.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))?,
        None => {
            use std::io::Write as _;
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (e.g. `| head`) is not an error worth reporting.
            let _ = stdout.write_all(text.as_bytes());
        }
    }
    Ok(Outcome::Success)
}
