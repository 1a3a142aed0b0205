//! `dynbook homework`.

use super::Outcome;

/// homework (not yet implemented).
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<Outcome> {
    Ok(Outcome::Success)
}
