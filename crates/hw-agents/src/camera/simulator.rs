//! The camera's back end: `Start`/`Stop` commands played against a true trajectory.

use super::{Camera, CameraSettings, Frame};
use crate::backend::{Backend, CommandStream};
use crate::AgentError;
use graspless_core_types::Pose2;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "camera";

/// The most frames one execution may take (a longer recording is refused).
pub const MAX_FRAMES: usize = 1_000_000;

/// A camera command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CameraCommand {
    /// Start taking frames (the first at the command's time).
    Start,
    /// Stop taking frames (none at the command's time).
    Stop,
}

/// What an execution recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraRun {
    /// The frames in time order.
    pub frames: Vec<Frame>,
}

/// The simulated camera watching a part move along a true trajectory.
#[derive(Debug)]
pub struct CameraSimulator {
    camera: Camera,
    truth: Vec<(f64, Pose2)>,
}

impl CameraSimulator {
    /// A camera (settings validated) over `truth`: at least one time-stamped pose, times
    /// finite and strictly increasing, poses finite.
    pub fn new(settings: CameraSettings, truth: Vec<(f64, Pose2)>) -> Result<Self, AgentError> {
        if truth.is_empty() {
            return Err(AgentError::setting("truth", "needs at least one pose"));
        }
        let mut last = f64::NEG_INFINITY;
        for (t, pose) in &truth {
            crate::error::finite("truth time", *t)?;
            pose.validate()?;
            if !(*t > last) {
                return Err(AgentError::setting(
                    "truth",
                    format!("times must increase strictly ({t} after {last})"),
                ));
            }
            last = *t;
        }
        Ok(Self {
            camera: Camera::new(settings)?,
            truth,
        })
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The true pose at `t`: linear between samples, the first before them, the last after.
    pub fn true_pose(&self, t: f64) -> Pose2 {
        let k = self.truth.partition_point(|(s, _)| *s <= t);
        if k == 0 {
            return self.truth[0].1;
        }
        if k == self.truth.len() {
            return self.truth[k - 1].1;
        }
        let ((ta, a), (tb, b)) = (self.truth[k - 1], self.truth[k]);
        let w = (t - ta) / (tb - ta);
        Pose2::new(
            a.x + w * (b.x - a.x),
            a.y + w * (b.y - a.y),
            a.theta + w * (b.theta - a.theta),
        )
    }
}

impl Backend<CameraCommand> for CameraSimulator {
    type Report = CameraRun;

    fn agent(&self) -> &str {
        AGENT
    }

    fn execute(&mut self, stream: &CommandStream<CameraCommand>) -> Result<CameraRun, AgentError> {
        stream.validate()?;
        stream.expect_agent(AGENT)?;
        let period = self.camera.settings().period();
        // Recording windows [start, stop).
        let mut windows: Vec<(f64, f64)> = Vec::new();
        let mut open: Option<f64> = None;
        for (index, c) in stream.commands.iter().enumerate() {
            match (c.command, open) {
                (CameraCommand::Start, None) => open = Some(c.t),
                (CameraCommand::Stop, Some(s)) => {
                    windows.push((s, c.t));
                    open = None;
                }
                (CameraCommand::Start, Some(_)) => {
                    return Err(AgentError::Stream {
                        index,
                        reason: "start while already recording".into(),
                    })
                }
                (CameraCommand::Stop, None) => {
                    return Err(AgentError::Stream {
                        index,
                        reason: "stop while not recording".into(),
                    })
                }
            }
        }
        if open.is_some() {
            return Err(AgentError::Stream {
                index: stream.commands.len() - 1,
                reason: "the recording is never stopped".into(),
            });
        }
        let count: f64 = windows.iter().map(|(a, b)| ((b - a) / period).ceil()).sum();
        if !(count <= MAX_FRAMES as f64) {
            return Err(AgentError::setting(
                "stream",
                format!("{count} frames exceed the ceiling of {MAX_FRAMES}"),
            ));
        }
        let mut frames = Vec::with_capacity(count as usize);
        for (a, b) in windows {
            let mut k = 0usize;
            loop {
                let t = a + k as f64 * period;
                if t >= b - 1e-9 * period {
                    break;
                }
                let truth = self.true_pose(t);
                frames.push(self.camera.frame(t, &truth)?);
                k += 1;
            }
        }
        Ok(CameraRun { frames })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::Timed;
    use graspless_core_types::noise::PoseNoise;

    fn stream(commands: Vec<Timed<CameraCommand>>) -> CommandStream<CameraCommand> {
        CommandStream::new(AGENT, Pose2::IDENTITY, Pose2::IDENTITY, commands).unwrap()
    }

    fn recording(from: f64, to: f64) -> CommandStream<CameraCommand> {
        stream(vec![
            Timed::new(from, CameraCommand::Start),
            Timed::new(to, CameraCommand::Stop),
        ])
    }

    fn truth() -> Vec<(f64, Pose2)> {
        vec![
            (0.0, Pose2::new(0.0, 0.0, 0.0)),
            (1.0, Pose2::new(0.2, -0.1, 0.5)),
            (2.0, Pose2::new(0.3, -0.1, 0.6)),
        ]
    }

    /// Without noise the frames are the interpolated truth at multiples of the period; with
    /// it, the errors have the stated deviations (4000 frames: within 5 %) and the same seed
    /// gives the same frames.
    #[test]
    fn frames_at_the_rate_with_the_stated_noise() {
        let quiet = CameraSettings {
            noise: PoseNoise::NONE,
            ..CameraSettings::default()
        };
        let run = CameraSimulator::new(quiet, truth())
            .unwrap()
            .execute(&recording(0.5, 1.5))
            .unwrap();
        assert_eq!(run.frames.len(), 100);
        let f = run.frames[50];
        assert!((f.t - 1.0).abs() < 1e-12);
        assert!((f.pose.x - 0.2).abs() < 1e-12 && (f.pose.theta - 0.5).abs() < 1e-12);
        assert!((run.frames[25].pose.y + 0.075).abs() < 1e-12);

        let settings = CameraSettings {
            rate: 1000.0,
            seed: 7,
            ..CameraSettings::default()
        };
        let mut cam = CameraSimulator::new(settings, truth()).unwrap();
        let run = cam.execute(&recording(0.0, 4.0)).unwrap();
        assert_eq!(run.frames.len(), 4000);
        let (mut sx, mut sy, mut st) = (0.0, 0.0, 0.0);
        for f in &run.frames {
            let t = cam.true_pose(f.t);
            sx += (f.pose.x - t.x).powi(2);
            sy += (f.pose.y - t.y).powi(2);
            st += (f.pose.theta - t.theta).powi(2);
        }
        let n = run.frames.len() as f64;
        let n0 = settings.noise;
        for (s, sigma) in [(sx, n0.position), (sy, n0.position), (st, n0.orientation)] {
            let got = (s / n).sqrt();
            assert!((got / sigma - 1.0).abs() < 0.05, "{got} vs {sigma}");
        }
        // After the truth ends the part rests where it stopped.
        assert_eq!(cam.true_pose(3.0), truth()[2].1);
        let again = CameraSimulator::new(settings, truth())
            .unwrap()
            .execute(&recording(0.0, 4.0))
            .unwrap();
        assert_eq!(again, run);
        let other = CameraSimulator::new(
            CameraSettings {
                seed: 8,
                ..settings
            },
            truth(),
        )
        .unwrap()
        .execute(&recording(0.0, 4.0))
        .unwrap();
        assert_ne!(other.frames[0], run.frames[0]);
    }

    #[test]
    fn bad_input_gets_typed_errors() {
        let d = CameraSettings::default();
        for bad in [
            CameraSettings { rate: 0.0, ..d },
            CameraSettings {
                rate: f64::NAN,
                ..d
            },
            CameraSettings { rate: 1e6, ..d },
            CameraSettings {
                noise: PoseNoise {
                    position: -1e-3,
                    orientation: 0.0,
                },
                ..d
            },
        ] {
            assert!(matches!(
                CameraSimulator::new(bad, truth()),
                Err(AgentError::Quantity(_) | AgentError::Setting { .. })
            ));
        }
        let mut unsorted = truth();
        unsorted.swap(0, 1);
        assert!(matches!(
            CameraSimulator::new(d, unsorted),
            Err(AgentError::Setting { name: "truth", .. })
        ));
        assert!(CameraSimulator::new(d, Vec::new()).is_err());
        let mut nan = truth();
        nan[1].1.x = f64::NAN;
        assert!(matches!(
            CameraSimulator::new(d, nan),
            Err(AgentError::Quantity(_))
        ));

        let mut cam = CameraSimulator::new(d, truth()).unwrap();
        let start = Timed::new(0.0, CameraCommand::Start);
        let stop = Timed::new(1.0, CameraCommand::Stop);
        for (cmds, index) in [
            (vec![stop], 0),
            (vec![start, start], 1),
            (vec![start], 0),
            (vec![start, stop, stop], 2),
        ] {
            assert!(matches!(
                cam.execute(&stream(cmds)),
                Err(AgentError::Stream { index: i, .. }) if i == index
            ));
        }
        let mut other = recording(0.0, 1.0);
        other.agent = "tilt-platform".into();
        assert!(matches!(
            cam.execute(&other),
            Err(AgentError::WrongAgent { .. })
        ));
        assert!(matches!(
            cam.execute(&recording(0.0, 1e5)),
            Err(AgentError::Setting { .. })
        ));
        assert!(matches!(
            cam.camera.frame(f64::NAN, &Pose2::IDENTITY),
            Err(AgentError::Quantity(_))
        ));
    }
}
