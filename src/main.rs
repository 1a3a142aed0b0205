#![forbid(unsafe_code)]
//! The `dynbook` command: see `dynbook --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
