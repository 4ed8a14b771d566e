//! `graspless stable-push`: the time-optimal R/P plan (thesis ch. 2).

use crate::error::CliError;

/// Arguments of `graspless stable-push`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Goal pose X,Y,TH (m, m, rad).
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Start pose X,Y,TH (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Radius r of the R motion (m, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<String>,
    /// Angular speed ω of the R motion (rad/s, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// Speed v of the P motion (m/s, default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
}

/// Runs the command (filled in by the stable-push issue).
pub fn run(_args: &Args) -> Result<serde_json::Value, CliError> {
    Err(CliError::Method("stable-push is not implemented yet".into()))
}
