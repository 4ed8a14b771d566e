//! `graspless simulate-slide` and `graspless slide` (thesis ch. 4).

use crate::error::CliError;

/// Arguments of `graspless simulate-slide`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Part file (JSON).
    #[arg(long)]
    pub part: String,
    /// Release velocity VX,VY,W (world frame, m/s and rad/s).
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: String,
    /// Start pose X,Y,TH (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Support friction coefficient (overrides the part's `friction`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s², default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
}

/// Arguments of `graspless slide`.
#[derive(Debug, clap::Args)]
pub struct SlideArgs {
    /// Part file (JSON).
    #[arg(long)]
    pub part: String,
    /// Goal pose X,Y,TH.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Start pose X,Y,TH (default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Planning method.
    #[arg(long)]
    pub method: Option<String>,
    /// Initial guess VX,VY,W.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    /// Support friction coefficient (overrides the part's `friction`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s², default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
}

/// Runs `simulate-slide` (filled in by the sliding issue).
pub fn run_simulate(_args: &SimulateArgs) -> Result<serde_json::Value, CliError> {
    Err(CliError::Method("simulate-slide is not implemented yet".into()))
}

/// Runs `slide` (filled in by the sliding issue).
pub fn run_slide(_args: &SlideArgs) -> Result<serde_json::Value, CliError> {
    Err(CliError::Method("slide is not implemented yet".into()))
}
