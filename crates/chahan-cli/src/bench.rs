//! `chahan bench` (being written).
use crate::args::CliError;
pub const USAGE: &str = "chahan bench [--json]";
pub fn command(_rest: &[String]) -> Result<(), CliError> {
    Err(CliError::Failed("bench is not built yet".into()))
}
