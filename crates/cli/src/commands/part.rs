//! `graspless part` and `graspless support-load`.

use crate::args::{load_part, parse_number, parse_twist, parse_vec};
use crate::error::CliError;
use graspless_geometry::contact::equilibria;
use graspless_geometry::FingerSpacing;
use serde_json::json;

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
    /// Support friction coefficient (overrides the part's `friction`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s², default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
}

/// Runs `graspless part`.
pub fn run_part(args: &PartArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let com = part.com();
    let mut out = json!({
        "mass": part.mass(),
        "com": [com.x, com.y],
        "inertia": part.inertia(),
        "friction": part.friction(),
    });
    if let Some(s) = &args.spacing {
        let [x, y] = parse_vec::<2>("--spacing", s)?;
        let spacing = FingerSpacing::new(x, y)?;
        let eq: Vec<_> = equilibria(&part, &spacing)
            .iter()
            .map(|e| {
                let c = &e.contact;
                json!({
                    "theta": c.pose.theta,
                    "x_e": c.pose.x,
                    "y_e": c.pose.y,
                    "t_p": c.t_p,
                    "t_q": c.t_q,
                    "virtual_edge": [[c.p.x, c.p.y], [c.q.x, c.q.y]],
                })
            })
            .collect();
        out["spacing"] = json!([x, y]);
        out["equilibria"] = json!(eq);
    }
    Ok(out)
}

/// The support friction coefficient and gravity for a command: `--mu` overrides the part
/// file's `friction`; g defaults to 9.8 m/s².
pub fn friction_and_gravity(
    part: &graspless_geometry::Part,
    mu: Option<&str>,
    g: Option<&str>,
) -> Result<(f64, f64), CliError> {
    let mu = match mu {
        Some(s) => parse_number("--mu", s)?,
        None => part
            .friction()
            .ok_or_else(|| CliError::Usage("the part file gives no friction: pass --mu".into()))?,
    };
    let g = g.map_or(Ok(9.8), |s| parse_number("--g", s))?;
    if !(mu > 0.0) {
        return Err(CliError::Usage(format!("--mu must be positive, got {mu}")));
    }
    if !(g > 0.0) {
        return Err(CliError::Usage(format!("--g must be positive, got {g}")));
    }
    Ok((mu, g))
}

/// Runs `graspless support-load`.
pub fn run_support_load(args: &SupportLoadArgs) -> Result<serde_json::Value, CliError> {
    let part = load_part(&args.part)?;
    let twist = parse_twist("--twist", &args.twist)?;
    let (mu, g) = friction_and_gravity(&part, args.mu.as_deref(), args.g.as_deref())?;
    let support =
        graspless_geometry::SupportModel::new(mu, g).map_err(|e| CliError::Usage(e.to_string()))?;
    let w = support.load(&part, &twist);
    Ok(json!({
        "force": [w.fx, w.fy],
        "torque": w.torque,
        "power": -w.power(&twist),
        "mu": mu,
        "g": g,
    }))
}
