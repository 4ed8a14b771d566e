//! Argument helpers shared by the subcommands: comma-separated vectors and part files.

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

/// Reads and validates a part file.
pub fn load_part(path: &str) -> Result<Part, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_string(),
        source,
    })?;
    Part::from_json_str(&text).map_err(|source| CliError::Part {
        path: path.to_string(),
        source,
    })
}

/// The support model of a command: `--mu` overrides the part file's `friction`; `--g`
/// defaults to [`DEFAULT_GRAVITY`]. Validated by [`SupportModel::new`].
pub fn support_model(
    part: &Part,
    mu: Option<&str>,
    g: Option<&str>,
) -> Result<SupportModel, CliError> {
    let mu = match mu {
        Some(s) => parse_number("--mu", s)?,
        None => part
            .friction()
            .ok_or_else(|| CliError::Usage("the part file gives no friction: pass --mu".into()))?,
    };
    let g = g.map_or(Ok(DEFAULT_GRAVITY), |s| parse_number("--g", s))?;
    SupportModel::new(mu, g).map_err(|source| CliError::Argument {
        flag: "--mu/--g",
        source,
    })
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
