//! `graspless push-control`: the cooperative-pushing closed loop (thesis ch. 5–6) on a named
//! thesis scenario or a scenario file.

use crate::args::parse_number;
use crate::error::CliError;
use graspless_cooperative_control::{BuiltScenario, ClosedLoopRun, ClosedLoopStatus, Scenario};

/// Arguments of `graspless push-control`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A thesis scenario: ch5-two-agent, ch5-three-agent, ch6-three-agent, ch6-two-agent.
    #[arg(
        long,
        conflicts_with = "scenario_file",
        required_unless_present = "scenario_file"
    )]
    pub scenario: Option<String>,
    /// A scenario JSON file (part, support, contacts, trajectory, controller, settings, initial).
    #[arg(long)]
    pub scenario_file: Option<String>,
    /// Attenuation level γ of an H∞ scenario (ch6-*).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<String>,
    /// Control rate (Hz); default from the design's fastest pole.
    #[arg(long, allow_hyphen_values = true)]
    pub rate: Option<String>,
    /// Seed of the disturbance.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Include every recorded tick (`samples`) in the output.
    #[arg(long)]
    pub samples: bool,
}

/// Runs the command: the run's summary as JSON (`status`, `rate`, `ticks`,
/// `max_position_error`, `final_position_error`, `max_normal_force`, `max_cone_violation`, …),
/// with `samples` on request. A run that does not track exits 1.
pub fn run(args: &Args) -> Result<serde_json::Value, CliError> {
    let gamma = args
        .gamma
        .as_deref()
        .map(|g| parse_number("--gamma", g))
        .transpose()?;
    let mut scenario = match (&args.scenario, &args.scenario_file) {
        (Some(name), _) => Scenario::thesis(name, gamma)?,
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
                path: format!("scenario file {path}"),
                source,
            })?;
            let s = Scenario::from_json_str(&text).map_err(|source| {
                CliError::ScenarioFile {
                    path: path.clone(),
                    source,
                }
                .ceilings_typed()
            })?;
            match gamma {
                Some(g) => with_gamma(s, g)?,
                None => s,
            }
        }
        (None, None) => {
            return Err(CliError::Usage(
                "give --scenario NAME or --scenario-file PATH".into(),
            ))
        }
    };
    if let Some(r) = &args.rate {
        scenario.settings.rate = Some(parse_number("--rate", r)?);
    }
    if let Some(seed) = args.seed {
        scenario.settings.seed = seed;
    }
    if !args.samples {
        scenario.settings.record_every = 0;
    }
    let built = scenario.build()?;
    let run = built.run()?;
    let value = push_control_answer(&scenario, &built, &run, args.samples)?;
    match run.status {
        ClosedLoopStatus::Tracked | ClosedLoopStatus::Saturated => Ok(value),
        s => Err(CliError::NotReached {
            output: value,
            message: format!(
                "the closed loop did not track ({s:?}): final position error {:.3e} m",
                run.final_position_error
            ),
        }),
    }
}

/// `scenario` with the attenuation level γ of its H∞ controller replaced by `gamma`
/// (`--gamma` on a scenario file); a usage error for any other controller.
pub fn with_gamma(mut scenario: Scenario, gamma: f64) -> Result<Scenario, CliError> {
    match &mut scenario.controller {
        graspless_cooperative_control::Controller::HInfinity { gamma: g, .. } => {
            *g = gamma;
            Ok(scenario)
        }
        _ => Err(CliError::Usage(
            "--gamma applies to an H-infinity scenario only".into(),
        )),
    }
}

/// The answer of `push-control`: the summary of `run` (the closed loop of `built`, from
/// `scenario`), with its recorded ticks when `samples`.
pub fn push_control_answer(
    scenario: &Scenario,
    built: &BuiltScenario,
    run: &ClosedLoopRun,
    samples: bool,
) -> Result<serde_json::Value, CliError> {
    let mut value = crate::answer::answer(run)?;
    if let Some(obj) = value.as_object_mut() {
        obj.insert(
            "scenario".into(),
            serde_json::Value::String(scenario.name.clone()),
        );
        if !samples {
            obj.remove("samples");
        }
        if let Some(d) = built.closed_loop.law().h_infinity() {
            obj.insert("gamma".into(), d.gamma.into());
        }
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(scenario: Option<&str>, file: Option<&str>) -> Args {
        Args {
            scenario: scenario.map(String::from),
            scenario_file: file.map(String::from),
            gamma: None,
            rate: None,
            seed: None,
            samples: false,
        }
    }

    #[test]
    fn unknown_scenario_and_bad_file_are_errors() {
        assert!(matches!(
            run(&args(Some("ch9"), None)),
            Err(CliError::Control(_))
        ));
        assert!(matches!(
            run(&args(None, Some("/nonexistent.json"))),
            Err(CliError::Io { .. })
        ));
        let mut a = args(Some("ch5-two-agent"), None);
        a.gamma = Some("0.1".into());
        assert!(matches!(
            run(&a),
            Err(CliError::Control(_)) | Err(CliError::ScenarioFile { .. })
        ));
        let mut a = args(Some("ch6-three-agent"), None);
        a.gamma = Some("0.05".into());
        a.rate = Some("1000".into());
        let e = run(&a).unwrap_err().to_string();
        assert!(e.contains("lowest stable rate"), "{e}");
    }

    #[test]
    fn ch5_two_agent_reports_the_summary() {
        let mut a = args(Some("ch5-two-agent"), None);
        a.rate = Some("500".into());
        let v = run(&a).unwrap();
        for key in [
            "max_position_error",
            "final_position_error",
            "max_normal_force",
            "max_cone_violation",
            "rate",
            "ticks",
        ] {
            assert!(v.get(key).is_some(), "missing {key}");
        }
        assert_eq!(v["ticks"], 5000);
        assert!(v["final_position_error"].as_f64().unwrap() < 0.01);
    }
}
