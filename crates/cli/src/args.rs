//! Arguments shared by the subcommands — the part file, the support flags, the start and
//! goal poses, each one clap `Args` struct that the commands flatten — and the parsers of
//! comma-separated vectors.

use crate::error::CliError;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel, DEFAULT_GRAVITY};

/// Parses `N` comma-separated finite numbers (`"-0.2,0.25,2.98"`).
pub fn parse_vec<const N: usize>(what: &str, s: &str) -> Result<[f64; N], CliError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(CliError::Usage(format!(
            "{what} takes {N} comma-separated numbers, got {:?}",
            s
        )));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(&parts) {
        let v: f64 = p
            .parse()
            .map_err(|_| CliError::Usage(format!("{what}: {p:?} is not a number")))?;
        if !v.is_finite() {
            return Err(CliError::Usage(format!("{what}: {p:?} is not finite")));
        }
        *o = v;
    }
    Ok(out)
}

/// Parses `X,Y,TH` as a pose.
pub fn parse_pose(what: &str, s: &str) -> Result<Pose2, CliError> {
    parse_vec::<3>(what, s).map(Pose2::from)
}

/// Parses an optional pose, defaulting to (0, 0, 0).
pub fn parse_pose_or_identity(what: &str, s: Option<&str>) -> Result<Pose2, CliError> {
    s.map_or(Ok(Pose2::IDENTITY), |s| parse_pose(what, s))
}

/// Parses `VX,VY,W` as a twist whose speed `|(VX, VY)|` is finite too.
pub fn parse_twist(what: &str, s: &str) -> Result<Twist2, CliError> {
    let [a, b, c] = parse_vec::<3>(what, s)?;
    if !a.hypot(b).is_finite() {
        return Err(CliError::Usage(format!(
            "{what}: the speed |(VX, VY)| overflows f64"
        )));
    }
    Ok(Twist2::new(a, b, c))
}

/// Parses a single finite number.
pub fn parse_number(what: &str, s: &str) -> Result<f64, CliError> {
    parse_vec::<1>(what, s).map(|[v]| v)
}

/// The support of a quasi-static command (`push`, `fence-push`): quasi-static motion depends
/// on the support's pressure, not on its μ (which scales every force alike; those answers
/// hold no force), so no `--mu` is asked for: the part file's support if it gives one (its
/// pressure), else the part's weight with a unit μ.
pub fn quasi_static_support(part: &Part) -> Result<SupportModel, CliError> {
    match part.support() {
        Some(s) => Ok(s.clone()),
        None => SupportModel::with_friction(1.0).map_err(|source| CliError::Argument {
            flag: "--part",
            source,
        }),
    }
}

/// Reads and validates a part file.
pub fn load_part(path: &str) -> Result<Part, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: format!("part file {path}"),
        source,
    })?;
    Part::from_json_str(&text).map_err(|source| CliError::Part {
        path: path.to_string(),
        source,
    })
}

/// `--part PART.json`: the part file.
#[derive(Debug, Clone, clap::Args)]
pub struct PartFlag {
    /// Part file (JSON).
    #[arg(long)]
    pub part: String,
}

impl PartFlag {
    /// Reads and validates the part file.
    pub fn load(&self) -> Result<Part, CliError> {
        load_part(&self.part)
    }
}

/// `--start X,Y,TH`: the part's start pose (default the origin).
#[derive(Debug, Clone, clap::Args)]
pub struct StartFlag {
    /// Start pose X,Y,TH of the centre of mass (m, m, rad; default 0,0,0).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
}

impl StartFlag {
    /// The start pose.
    pub fn pose(&self) -> Result<Pose2, CliError> {
        parse_pose_or_identity("--start", self.start.as_deref())
    }
}

/// `--goal X,Y,TH`: the goal pose.
#[derive(Debug, Clone, clap::Args)]
pub struct GoalFlag {
    /// Goal pose X,Y,TH of the centre of mass (m, m, rad).
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
}

impl GoalFlag {
    /// The goal pose.
    pub fn pose(&self) -> Result<Pose2, CliError> {
        parse_pose("--goal", &self.goal)
    }
}

/// `--finger-radius R --finger-friction MU_F`: round fingers (default points without friction).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct FingerFlags {
    /// Finger radius (m, ≥ 0; default 0, a point finger).
    #[arg(long, allow_hyphen_values = true)]
    pub finger_radius: Option<String>,
    /// Finger–part friction μ_f (≥ 0; default 0, frictionless).
    #[arg(long, allow_hyphen_values = true)]
    pub finger_friction: Option<String>,
}

impl FingerFlags {
    /// The radius (m), 0 when not given.
    pub fn radius(&self) -> Result<f64, CliError> {
        self.finger_radius
            .as_deref()
            .map_or(Ok(0.0), |s| parse_number("--finger-radius", s))
    }

    /// The friction μ_f, 0 when not given.
    pub fn friction(&self) -> Result<f64, CliError> {
        self.finger_friction
            .as_deref()
            .map_or(Ok(0.0), |s| parse_number("--finger-friction", s))
    }
}

/// `--mu MU --g G`: the support the part rests on, over the part file's `support`.
#[derive(Debug, Clone, clap::Args)]
pub struct SupportFlags {
    /// Support friction coefficient μ (overrides the part file's `support.mu`).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Gravity (m/s²; overrides the part file's `support.gravity`, default 9.8).
    #[arg(long, allow_hyphen_values = true)]
    pub g: Option<String>,
}

impl SupportFlags {
    /// The support model: the part file's `support` with `--mu` and `--g` replacing its
    /// friction and gravity; without a `support` in the file, `--mu` is needed and `--g`
    /// defaults to [`DEFAULT_GRAVITY`].
    pub fn model(&self, part: &Part) -> Result<SupportModel, CliError> {
        let mu = self
            .mu
            .as_deref()
            .map(|s| parse_number("--mu", s))
            .transpose()?;
        let g = self
            .g
            .as_deref()
            .map(|s| parse_number("--g", s))
            .transpose()?;
        support_for(part, mu, g)
    }
}

/// The support `part` rests on: the part file's `support` with `mu` and `g` replacing its
/// friction and gravity; without a `support` in the file, `mu` is needed and `g` defaults to
/// [`DEFAULT_GRAVITY`].
pub fn support_for(part: &Part, mu: Option<f64>, g: Option<f64>) -> Result<SupportModel, CliError> {
    let flag = |source| CliError::Argument {
        flag: "--mu/--g",
        source,
    };
    let base = match (part.support(), mu) {
        (Some(s), _) => s.clone(),
        (None, Some(mu)) => SupportModel::new(mu, DEFAULT_GRAVITY).map_err(flag)?,
        (None, None) => {
            return Err(CliError::Usage(
                "the part file gives no support: pass --mu".into(),
            ))
        }
    };
    let with_mu = match mu {
        Some(mu) => base.with_mu(mu).map_err(flag)?,
        None => base,
    };
    match g {
        Some(g) => with_mu.with_gravity(g).map_err(flag),
        None => Ok(with_mu),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_negative_vectors() {
        assert_eq!(
            parse_vec::<3>("goal", "-0.2,0.25,2.98").unwrap(),
            [-0.2, 0.25, 2.98]
        );
        assert!(parse_vec::<3>("goal", "1,2").is_err());
        assert!(parse_vec::<3>("goal", "1,x,2").is_err());
        assert!(parse_vec::<3>("goal", "1,NaN,2").is_err());
    }
}
