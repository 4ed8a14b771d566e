//! `graspless part` and `graspless support-load`.

use crate::answer::answer;
use crate::args::{load_part, parse_twist, parse_vec, SupportFlags};
use crate::error::CliError;
use graspless_core_types::{Twist2, Wrench2};
use graspless_geometry::contact::equilibria;
use graspless_geometry::{Equilibrium, FingerSpacing, MassProperties, Part, SupportModel};
use serde::Serialize;

/// Arguments of `graspless part`.
#[derive(Debug, clap::Args)]
pub struct PartArgs {
    /// Part file (JSON).
    pub part: String,
    /// Finger spacing XA2,YA2 (m): also report the equilibrium orientations (thesis §3.2).
    #[arg(long, allow_hyphen_values = true)]
    pub spacing: Option<String>,
}

/// Arguments of `graspless support-load`.
#[derive(Debug, clap::Args)]
pub struct SupportLoadArgs {
    /// Part file (JSON).
    pub part: String,
    /// Twist VX,VY,W: velocity of the centre of mass in the part's frame and spin.
    #[arg(long, allow_hyphen_values = true)]
    pub twist: String,
    #[command(flatten)]
    pub support: SupportFlags,
}

/// The answer of `graspless part`.
#[derive(Debug, Serialize)]
struct PartAnswer {
    /// Mass, centre of mass (file frame), inertia about the COM.
    #[serde(flatten)]
    mass_properties: MassProperties,
    /// The file's support, if it gives one.
    support: Option<SupportModel>,
    /// The finger spacing asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    spacing: Option<FingerSpacing>,
    /// The equilibrium orientations at that spacing.
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<Vec<Equilibrium>>,
}

/// Runs `graspless part`.
pub fn run_part(args: &PartArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let spacing = args
        .spacing
        .as_deref()
        .map(|s| {
            let [x, y] = parse_vec::<2>("--spacing", s)?;
            FingerSpacing::new(x, y).map_err(|source| CliError::Argument {
                flag: "--spacing",
                source,
            })
        })
        .transpose()?;
    part_answer(&part, spacing)
}

/// The answer of `graspless part`: the part's mass properties and support, and with a
/// `spacing` its equilibria.
pub fn part_answer(
    part: &Part,
    spacing: Option<FingerSpacing>,
) -> Result<serde_json::Value, CliError> {
    answer(&PartAnswer {
        mass_properties: part.mass_properties(),
        support: part.support().cloned(),
        equilibria: spacing.map(|s| equilibria(part, &s)),
        spacing,
    })
}

/// The answer of `graspless support-load`.
#[derive(Debug, Serialize)]
struct SupportLoadAnswer {
    /// The twist asked for (part frame).
    twist: Twist2,
    /// The support's friction force (part frame) and torque about the centre of mass.
    #[serde(flatten)]
    wrench: Wrench2,
    /// The power the friction dissipates (W, ≥ 0).
    power: f64,
    /// The support model used.
    support: SupportModel,
}

/// Runs `graspless support-load`.
pub fn run_support_load(args: &SupportLoadArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let twist = parse_twist("--twist", &args.twist)?;
    let support = args.support.model(&part)?;
    support_load_answer(&part, support, twist)
}

/// The answer of `graspless support-load`: the support's friction load on `part` moving
/// with `twist` (part frame) and its power.
pub fn support_load_answer(
    part: &Part,
    support: SupportModel,
    twist: Twist2,
) -> Result<serde_json::Value, CliError> {
    answer(&SupportLoadAnswer {
        twist,
        wrench: support.load(part, &twist),
        power: support.power(part, &twist),
        support,
    })
}
