//! # graspless — the command-line front end
//!
//! Every planner and simulator of the workspace from JSON part files, answering in JSON on
//! stdout. Errors print one line on stderr and exit with code 2 (work beyond a documented
//! ceiling: code 3, [`CliError::TooMuchWork`]); a planner that runs but does not reach its
//! goal prints its answer and a one-line reason on stderr and exits with code 1.
//! No answer ever contains a non-finite number (JSON `null` in its place): such inputs are
//! refused with exit code 2. Vectors and poses are given as comma-separated numbers
//! (`--goal -0.2,0.25,2.98`); poses are printed as `{x, y, theta}` and twists as
//! `{vx, vy, omega}` everywhere. See `docs/cli.md`.
//!
//! The library entry point [`run`] is what the binary calls; tests drive it directly.
//! [`answers`] builds each command's JSON answer from the library's typed results, for
//! other front ends that must answer in the same form (the Python package's `to_dict()`).
//!
//! ```
//! let out = graspless_cli::run(["graspless", "stable-push", "--goal", "5,0,4.71238898038469"]);
//! assert_eq!(out.code, 0);
//! let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
//! assert_eq!(v["sequence"], "PRP");
//! let bad = graspless_cli::run(["graspless", "stable-push", "--goal", "1,x,2"]);
//! assert_eq!(bad.code, 2);
//! assert_eq!(bad.stderr.lines().count(), 1);
//! ```

#![warn(missing_docs)]

mod answer;
pub mod answers;
mod args;
mod commands;
mod error;

pub use error::{CliError, TOO_MUCH_WORK_EXIT_CODE};

use clap::{Parser, Subcommand};
use std::ffi::OsString;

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
    /// Simulate a free slide from a release velocity (thesis ch. 4).
    SimulateSlide(commands::slide::SimulateArgs),
    /// Plan the release velocity that slides a part to a goal pose (thesis ch. 4).
    Slide(commands::slide::SlideArgs),
    /// A part pushed by a round finger along a polyline (quasi-static simulation).
    Push(commands::push::Args),
    /// Two-finger virtual-fence push plan, replayed in the quasi-static referee (thesis ch. 3).
    /// Takes no support μ: the quasi-static motion does not depend on it.
    FencePush(commands::fence_push::Args),
    /// Cooperative dynamic pushing: tracking control and force distribution, simulated in
    /// closed loop on the plant (thesis ch. 5-6).
    PushControl(commands::push_control::Args),
    /// Run a whole transfer (accelerate, release, slide; Fig. 1.2) from a task file.
    Run(commands::run::Args),
}

fn dispatch(cli: &Cli) -> Result<serde_json::Value, CliError> {
    match &cli.command {
        Command::Part(a) => commands::part::run_part(a),
        Command::SupportLoad(a) => commands::part::run_support_load(a),
        Command::StablePush(a) => commands::stable_push::run(a),
        Command::SimulateSlide(a) => commands::slide::run_simulate(a),
        Command::Slide(a) => commands::slide::run_slide(a),
        Command::Push(a) => commands::push::run(a),
        Command::FencePush(a) => commands::fence_push::run(a),
        Command::PushControl(a) => commands::push_control::run(a),
        Command::Run(a) => commands::run::run(a),
    }
}

/// What a run of the command line produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    /// The exit code: 0 answered, 1 a plan that missed its goal (answer still printed),
    /// 2 refused input or failure, 3 work beyond a documented ceiling
    /// ([`TOO_MUCH_WORK_EXIT_CODE`]).
    pub code: i32,
    /// What goes to stdout: pretty JSON and a newline (or the help text), or nothing.
    pub stdout: String,
    /// What goes to stderr: at most one line, `graspless: <why>`.
    pub stderr: String,
}

impl Outcome {
    fn error(message: &str) -> Self {
        Self {
            code: 2,
            stdout: String::new(),
            stderr: format!("graspless: {}\n", one_line(message)),
        }
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn pretty(v: &serde_json::Value) -> Result<String, Outcome> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Outcome::error(&format!("cannot serialise the answer: {e}")))
}

/// Runs the command line `args` (the first item is the program name) and returns what it
/// printed and its exit code. Never panics on any input.
pub fn run<I, T>(args: I) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                return Outcome {
                    code: 0,
                    stdout: e.to_string(),
                    stderr: String::new(),
                };
            }
            let msg = e.to_string();
            let first = msg
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("invalid arguments")
                .trim_start_matches("error: ")
                .to_string();
            return Outcome::error(&first);
        }
    };
    match dispatch(&cli) {
        Ok(v) => match pretty(&v) {
            Ok(stdout) => Outcome {
                code: 0,
                stdout,
                stderr: String::new(),
            },
            Err(o) => o,
        },
        Err(CliError::NotReached { output, message }) => match pretty(&output) {
            // The answer is still printed (it says how close the plan got), but the command
            // fails: a plan that misses its goal is not a result.
            Ok(stdout) => Outcome {
                code: 1,
                stdout,
                stderr: format!("graspless: {}\n", one_line(&message)),
            },
            Err(o) => o,
        },
        Err(e @ CliError::TooMuchWork { .. }) => Outcome {
            code: TOO_MUCH_WORK_EXIT_CODE,
            ..Outcome::error(&e.to_string())
        },
        Err(e) => Outcome::error(&e.to_string()),
    }
}
