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
mod draw;
mod eval;
mod exercise;
mod export;
mod expr;
mod grade;
mod homework;
mod identify;
mod init;
mod inverse;
mod learn;
mod preprocessor;
mod regressor;
mod simulate;

/// dynbook: the Lagrangian dynamic model of robots as a verified workbook.
///
/// Every formula dynbook prints has been checked against independent numeric
/// algorithms first; a formula that fails its check is an error, never a page.
#[derive(Debug, Parser)]
#[command(
    name = "dynbook",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = "Examples:
  dynbook init course
  dynbook book --book-dir course --homework-dir course/homework
  dynbook derive robots/rr_planar.toml --out rr.md
  dynbook exercise --seed 7 --count 3 --out week3

Every command has examples in its --help (dynbook COMMAND --help)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    budget: BudgetArgs,
}

/// Size budgets for expressions read from the command line and from files
/// (defaults in `dynbook::symbolic::Budget`; each also read from the
/// environment variable named in its help).
#[derive(Debug, clap::Args)]
struct BudgetArgs {
    /// Largest number of terms of an expression [env: DYNBOOK_MAX_TERMS; default 20000].
    #[arg(long, global = true, value_name = "N")]
    max_terms: Option<u64>,
    /// Largest exponent of one symbol [env: DYNBOOK_MAX_EXPONENT; default 1000].
    #[arg(long, global = true, value_name = "N")]
    max_exponent: Option<u64>,
    /// Largest coefficient, in bits of numerator plus denominator
    /// [env: DYNBOOK_MAX_COEFF_BITS; default 4096].
    #[arg(long, global = true, value_name = "N")]
    max_coeff_bits: Option<u64>,
}

impl BudgetArgs {
    /// The budget from the flags, else the environment, else the defaults.
    fn resolve(&self) -> anyhow::Result<dynbook::symbolic::Budget> {
        let mut b = dynbook::symbolic::Budget::default();
        // 0 is refused from the flag as from the environment (it would mean no value
        // at all may be built; `Budget::install` used to turn it into 1 for the flag).
        let pick = |flag: Option<u64>, var: &str, dflt: u64| -> anyhow::Result<u64> {
            if let Some(v) = flag {
                if v == 0 {
                    let name = var.trim_start_matches("DYNBOOK_").to_ascii_lowercase();
                    anyhow::bail!(
                        "--{} 0: expected a positive integer",
                        name.replace('_', "-")
                    );
                }
                return Ok(v);
            }
            match std::env::var(var) {
                Ok(s) => s
                    .trim()
                    .parse::<u64>()
                    .ok()
                    .filter(|&v| v > 0)
                    .ok_or_else(|| {
                        anyhow::anyhow!(
                            "environment variable {var}: expected a positive integer, found {s:?}"
                        )
                    }),
                Err(_) => Ok(dflt),
            }
        };
        b.max_terms = pick(self.max_terms, "DYNBOOK_MAX_TERMS", b.max_terms)?;
        b.max_exponent = pick(self.max_exponent, "DYNBOOK_MAX_EXPONENT", b.max_exponent)?;
        b.max_coeff_bits = pick(
            self.max_coeff_bits,
            "DYNBOOK_MAX_COEFF_BITS",
            b.max_coeff_bits,
        )?;
        Ok(b)
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    Init(init::Args),
    Homework(homework::Args),
    Book(book::Args),
    Expr(expr::Args),
    Eval(eval::Args),
    Check(check::Args),
    Derive(derive::Args),
    Draw(draw::Args),
    Simulate(simulate::Args),
    Inverse(inverse::Args),
    Learn(learn::Args),
    Exercise(exercise::Args),
    Export(export::Args),
    Grade(grade::Args),
    Regressor(regressor::Args),
    Identify(identify::Args),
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
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    match cli.budget.resolve() {
        Ok(b) => b.install(),
        Err(err) => {
            eprintln!("dynbook: error: {err:#}");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Init(args) => init::run(args),
        Command::Homework(args) => homework::run(args),
        Command::Book(args) => book::run(args),
        Command::Expr(args) => expr::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Check(args) => check::run(args),
        Command::Derive(args) => derive::run(args),
        Command::Draw(args) => draw::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Inverse(args) => inverse::run(args),
        Command::Learn(args) => learn::run(args),
        Command::Exercise(args) => exercise::run(args),
        Command::Export(args) => export::run(args),
        Command::Grade(args) => grade::run(args),
        Command::Regressor(args) => regressor::run(args),
        Command::Identify(args) => identify::run(args),
        Command::MdbookPreprocessor(args) => preprocessor::run(args),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::Failure) => ExitCode::from(1),
        Err(err) if stdout_error(&err).is_some() => match stdout_error(&err) {
            // The reader went away (`| head`): nothing left to say to anyone.
            Some(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Some(e) => {
                eprintln!(
                    "dynbook: error: standard output: {}",
                    one_line(&e.to_string())
                );
                ExitCode::from(2)
            }
            None => unreachable!(),
        },
        Err(err) => {
            // `{:#}` joins the context chain on one line: "file: item: rule".
            eprintln!("dynbook: error: {}", one_line(&format!("{err:#}")));
            ExitCode::from(2)
        }
    }
}

/// Help and version go to standard output as clap renders them; a usage error
/// becomes one line on standard error (clap's message without its usage block),
/// exit 2.
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let text = e.render().to_string();
        let code = if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        };
        return match print(&text) {
            Ok(()) => code,
            Err(err) => match stdout_error(&err) {
                Some(io) if io.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                _ => ExitCode::from(2),
            },
        };
    }
    let rendered = e.render().to_string();
    let mut parts = Vec::new();
    for line in rendered.lines() {
        let line = line.trim();
        if line.starts_with("Usage:") || line.starts_with("For more information") {
            break;
        }
        if !line.is_empty() {
            parts.push(line.strip_prefix("error: ").unwrap_or(line).to_owned());
        }
    }
    eprintln!(
        "dynbook: error: {} (see --help)",
        one_line(&parts.join("; ").replace(":; ", ": "))
    );
    ExitCode::from(2)
}

/// `text` on one line: newlines, carriage returns and other control characters
/// (which may come from user text echoed in a message) are escaped.
pub fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// A failed write to standard output: a broken pipe ends the command quietly
/// with exit 0, any other error (a full disk) is exit 2 with one line.
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl std::fmt::Display for StdoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

fn stdout_error(err: &anyhow::Error) -> Option<&std::io::Error> {
    err.chain()
        .find_map(|e| e.downcast_ref::<StdoutError>())
        .map(|e| &e.0)
}

/// The one writer of standard output for every command: writes `text` and
/// flushes, so that a write error is seen here (as a [`StdoutError`]) and never
/// lost or turned into a panic.
pub fn print(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| anyhow::Error::new(StdoutError(e)))
}

/// [`print`] followed by a newline.
pub fn println(text: &str) -> anyhow::Result<()> {
    print(&format!("{text}\n"))
}

/// True for the output path `-`, which means standard output.
pub fn is_stdout(path: &std::path::Path) -> bool {
    path.as_os_str() == "-"
}

/// Writes `text` to `out` (see [`dynbook::fsutil::write_atomic`]: atomic for a
/// file, written through a symbolic link, streamed to a FIFO or device), or to
/// standard output when `out` is `None` or `-`.
pub fn emit(out: Option<&std::path::Path>, text: &str) -> anyhow::Result<Outcome> {
    write_file(out, text.as_bytes())?;
    Ok(Outcome::Success)
}

/// Writes the data of a command (`out`, standard output when `None` or `-`) and its
/// plot (`plot`) together: when both go to files, both are written before either
/// replaces its target ([`dynbook::fsutil::write_all_atomic`]).
pub fn emit_with_plot(
    out: Option<&std::path::Path>,
    data: &[u8],
    plot: Option<(&std::path::Path, &[u8])>,
) -> anyhow::Result<()> {
    use anyhow::Context as _;
    let mut files: Vec<(&std::path::Path, &[u8])> = Vec::new();
    if let Some((p, bytes)) = plot {
        files.push((p, bytes));
    }
    let to_file = out.filter(|p| !is_stdout(p));
    if let Some(p) = to_file {
        files.push((p, data));
    }
    let names: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
    dynbook::fsutil::write_all_atomic(&files)
        .with_context(|| format!("{}: cannot write", names.join(", ")))?;
    if to_file.is_none() {
        print(&String::from_utf8_lossy(data))?;
    }
    Ok(())
}

/// Writes `bytes` to the file `out`, or to standard output when `out` is `None` or `-`.
pub fn write_file(out: Option<&std::path::Path>, bytes: &[u8]) -> anyhow::Result<()> {
    use anyhow::Context as _;
    match out {
        Some(path) if !is_stdout(path) => dynbook::fsutil::write_atomic(path, bytes)
            .with_context(|| format!("{}: cannot write", path.display())),
        _ => print(&String::from_utf8_lossy(bytes)),
    }
}
