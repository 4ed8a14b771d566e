//! # graspless — the command-line front end
//!
//! Every planner and simulator of the workspace from JSON part files, answering in JSON on
//! stdout. Errors print one line on stderr and exit with code 2; a planner that runs but does not
//! reach its goal prints its answer and a one-line reason on stderr and exits with code 1. Vectors and poses are given
//! as comma-separated numbers (`--goal -0.2,0.25,2.98`). See `docs/cli.md`.

mod args;
mod commands;
mod error;

use clap::{Parser, Subcommand};
use error::CliError;

/// Nonprehensile parts transfer: plans and simulations from JSON, answers in JSON.
#[derive(Debug, Parser)]
#[command(name = "graspless", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Mass properties of a part and, with --spacing, its equilibrium orientations.
    Part(commands::part::PartArgs),
    /// Support friction force and torque on a part moving with a twist.
    SupportLoad(commands::part::SupportLoadArgs),
    /// Time-optimal two-mode (R/P) stable-push plan (thesis ch. 2).
    StablePush(commands::stable_push::Args),
    /// Two-finger virtual-fence push plan, replayed in the quasi-static referee (thesis ch. 3).
    FencePush(commands::fence_push::Args),
    /// Simulate a free slide from a release velocity (thesis ch. 4).
    SimulateSlide(commands::slide::SimulateArgs),
    /// Plan the release velocity that slides a part to a goal pose (thesis ch. 4).
    Slide(commands::slide::SlideArgs),
    /// Run a whole transfer (accelerate, release, slide; Fig. 1.2) from a task file.
    Run(commands::run::Args),
}

fn run(cli: &Cli) -> Result<serde_json::Value, CliError> {
    match &cli.command {
        Command::Part(a) => commands::part::run_part(a),
        Command::SupportLoad(a) => commands::part::run_support_load(a),
        Command::StablePush(a) => commands::stable_push::run(a),
        Command::FencePush(a) => commands::fence_push::run(a),
        Command::SimulateSlide(a) => commands::slide::run_simulate(a),
        Command::Slide(a) => commands::slide::run_slide(a),
        Command::Run(a) => commands::run::run(a),
    }
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                std::process::exit(0);
            }
            let msg = e.to_string();
            let first = msg
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("invalid arguments");
            eprintln!("graspless: {}", first.trim_start_matches("error: "));
            std::process::exit(2);
        }
    };
    match run(&cli) {
        Ok(v) => print_json(&v),
        Err(CliError::NotReached { output, message }) => {
            // The answer is still printed (it says how close the plan got), but the command
            // fails: a plan that misses its goal is not a result.
            print_json(&output);
            eprintln!("graspless: {}", message.replace('\n', " "));
            std::process::exit(1);
        }
        Err(e) => {
            let line = e.to_string().replace('\n', " ");
            eprintln!("graspless: {line}");
            std::process::exit(2);
        }
    }
}

/// Prints pretty JSON on stdout; a closed pipe (`graspless ... | head`) is not an error.
fn print_json(v: &serde_json::Value) {
    use std::io::Write;
    let text = match serde_json::to_string_pretty(v) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("graspless: cannot serialise output: {e}");
            std::process::exit(2);
        }
    };
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{text}").and_then(|()| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("graspless: cannot write output: {e}");
            std::process::exit(2);
        }
    }
}
