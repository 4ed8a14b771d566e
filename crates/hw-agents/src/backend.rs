//! Planning apart from execution: timed command streams, the [`Backend`] trait that executes
//! them, a [`Recorder`] that keeps what a back end was sent and answered, and a
//! [`ReplayBackend`] that plays a recorded session back.
//!
//! An agent (the mobile robot, the fence thrower, …) turns a plan into a
//! [`CommandStream`]: plain serde data, so a driver for real hardware can read it from JSON
//! and a session can be recorded and replayed. A back end is anything that executes a stream:
//! the crate's simulators, a user's hardware driver, or a replay of a recording.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_hw_agents::backend::{Backend, CommandStream, Recorder, ReplayBackend, Timed};
//!
//! // A toy back end that counts commands.
//! struct Counter;
//! impl Backend<u32> for Counter {
//!     type Report = usize;
//!     fn agent(&self) -> &str { "counter" }
//!     fn execute(&mut self, s: &CommandStream<u32>) -> Result<usize, graspless_hw_agents::AgentError> {
//!         Ok(s.commands.len())
//!     }
//! }
//! let stream = CommandStream::new("counter", Pose2::IDENTITY, Pose2::new(1.0, 0.0, 0.0),
//!     vec![Timed::new(0.0, 7), Timed::new(0.5, 8)])?;
//! let mut rec = Recorder::new(Counter);
//! assert_eq!(rec.execute(&stream)?, 2);
//! let json = rec.to_json()?;
//! // Played back, the same stream gets the recorded answer; another stream is refused.
//! let mut replay: ReplayBackend<u32, usize> = ReplayBackend::from_json(&json)?;
//! assert_eq!(replay.execute(&stream)?, 2);
//! assert!(replay.execute(&stream).is_err()); // the recording holds one session
//! # Ok::<(), graspless_hw_agents::AgentError>(())
//! ```

use crate::AgentError;
use graspless_core_types::Pose2;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// One command at its time (s from the start of the stream).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Timed<C> {
    /// When the command takes effect (s, ≥ 0, non-decreasing along a stream).
    pub t: f64,
    /// The command.
    pub command: C,
}

impl<C> Timed<C> {
    /// `command` at time `t`.
    pub fn new(t: f64, command: C) -> Self {
        Self { t, command }
    }
}

/// A timed command stream for one agent, with the part's start pose and the goal the plan
/// expects it to reach (world frame). Serialises to JSON as
/// `{"agent": .., "start": {"x", "y", "theta"}, "goal": {..}, "commands": [{"t": .., "command": ..}]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(deserialize = "C: Deserialize<'de>"))]
pub struct CommandStream<C> {
    /// The agent that plays it (`"two-mode-robot"`, `"fence-thrower"`, …).
    pub agent: String,
    /// The part's pose when the stream starts.
    pub start: Pose2,
    /// The part's pose the plan expects at the end.
    pub goal: Pose2,
    /// The commands in time order.
    pub commands: Vec<Timed<C>>,
}

impl<C> CommandStream<C> {
    /// A checked stream: poses finite, times finite, non-negative and non-decreasing.
    pub fn new(
        agent: impl Into<String>,
        start: Pose2,
        goal: Pose2,
        commands: Vec<Timed<C>>,
    ) -> Result<Self, AgentError> {
        let s = Self {
            agent: agent.into(),
            start,
            goal,
            commands,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the poses and the times (for streams read from JSON).
    pub fn validate(&self) -> Result<(), AgentError> {
        self.start.validate()?;
        self.goal.validate()?;
        let mut last = 0.0;
        for (index, c) in self.commands.iter().enumerate() {
            if !(c.t.is_finite() && c.t >= last) {
                return Err(AgentError::Stream {
                    index,
                    reason: format!("time {} is not finite and ≥ the previous {last}", c.t),
                });
            }
            last = c.t;
        }
        Ok(())
    }

    /// Checks that the stream is addressed to `agent`.
    pub fn expect_agent(&self, agent: &str) -> Result<(), AgentError> {
        if self.agent == agent {
            Ok(())
        } else {
            Err(AgentError::WrongAgent {
                expected: agent.to_string(),
                got: self.agent.clone(),
            })
        }
    }

    /// The time of the last command (s; 0 for an empty stream).
    pub fn duration(&self) -> f64 {
        self.commands.last().map_or(0.0, |c| c.t)
    }
}

impl<C: Serialize> CommandStream<C> {
    /// The stream as pretty JSON.
    pub fn to_json(&self) -> Result<String, AgentError> {
        Ok(serde_json::to_string_pretty(self)?)
    }
}

impl<C: DeserializeOwned> CommandStream<C> {
    /// Reads and validates a stream from JSON.
    pub fn from_json(text: &str) -> Result<Self, AgentError> {
        let s: Self = serde_json::from_str(text)?;
        s.validate()?;
        Ok(s)
    }
}

/// Executes command streams: a simulator, a hardware driver, or a replay.
///
/// Implement it to drive real hardware: receive the stream, play its commands at their times,
/// and report what the sensors saw. The planners never call a back end; agents produce
/// streams, and whoever holds a back end decides where they run.
pub trait Backend<C> {
    /// What an execution reports (final pose, errors, samples, …).
    type Report;

    /// The agent name this back end drives (checked against [`CommandStream::agent`]).
    fn agent(&self) -> &str;

    /// Executes one stream.
    fn execute(&mut self, stream: &CommandStream<C>) -> Result<Self::Report, AgentError>;
}

/// One recorded execution: the stream sent and the report received.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "C: Serialize, R: Serialize",
    deserialize = "C: Deserialize<'de>, R: Deserialize<'de>"
))]
pub struct Session<C, R> {
    /// The stream executed.
    pub stream: CommandStream<C>,
    /// What the back end reported.
    pub report: R,
}

/// Wraps a back end and records every session it executes (for replay or for a hardware log).
#[derive(Debug, Clone)]
pub struct Recorder<B, C, R> {
    inner: B,
    sessions: Vec<Session<C, R>>,
}

impl<B, C, R> Recorder<B, C, R>
where
    B: Backend<C, Report = R>,
{
    /// Records what `inner` executes.
    pub fn new(inner: B) -> Self {
        Self {
            inner,
            sessions: Vec::new(),
        }
    }

    /// The sessions so far.
    pub fn sessions(&self) -> &[Session<C, R>] {
        &self.sessions
    }

    /// The wrapped back end.
    pub fn into_inner(self) -> B {
        self.inner
    }
}

impl<B, C: Serialize, R: Serialize> Recorder<B, C, R> {
    /// The recorded sessions as JSON (an array of `{stream, report}`).
    pub fn to_json(&self) -> Result<String, AgentError> {
        Ok(serde_json::to_string_pretty(&self.sessions)?)
    }
}

impl<B, C, R> Backend<C> for Recorder<B, C, R>
where
    B: Backend<C, Report = R>,
    C: Clone,
    R: Clone,
{
    type Report = R;

    fn agent(&self) -> &str {
        self.inner.agent()
    }

    fn execute(&mut self, stream: &CommandStream<C>) -> Result<R, AgentError> {
        let report = self.inner.execute(stream)?;
        self.sessions.push(Session {
            stream: stream.clone(),
            report: report.clone(),
        });
        Ok(report)
    }
}

/// Plays a recording back: the k-th execution must send the k-th recorded stream (compared
/// as JSON, exactly) and gets the recorded report; anything else is
/// [`AgentError::Replay`]. Use it to regression-test a planner against a logged hardware
/// session, or to hand a recorded stream to a driver ([`ReplayBackend::streams`]).
#[derive(Debug, Clone)]
pub struct ReplayBackend<C, R> {
    sessions: Vec<Session<C, R>>,
    next: usize,
}

impl<C: DeserializeOwned + Serialize, R: DeserializeOwned + Clone> ReplayBackend<C, R> {
    /// Reads a recording written by [`Recorder::to_json`]; every stream is validated.
    pub fn from_json(text: &str) -> Result<Self, AgentError> {
        let sessions: Vec<Session<C, R>> = serde_json::from_str(text)?;
        for s in &sessions {
            s.stream.validate()?;
        }
        Ok(Self { sessions, next: 0 })
    }

    /// The recorded streams in order.
    pub fn streams(&self) -> impl Iterator<Item = &CommandStream<C>> {
        self.sessions.iter().map(|s| &s.stream)
    }

    /// How many recorded sessions are left.
    pub fn remaining(&self) -> usize {
        self.sessions.len() - self.next
    }
}

impl<C: DeserializeOwned + Serialize, R: DeserializeOwned + Clone> Backend<C>
    for ReplayBackend<C, R>
{
    type Report = R;

    fn agent(&self) -> &str {
        self.sessions
            .get(self.next)
            .or(self.sessions.last())
            .map_or("", |s| s.stream.agent.as_str())
    }

    fn execute(&mut self, stream: &CommandStream<C>) -> Result<R, AgentError> {
        let Some(session) = self.sessions.get(self.next) else {
            return Err(AgentError::Replay(format!(
                "the recording holds {} sessions, all played",
                self.sessions.len()
            )));
        };
        stream.expect_agent(&session.stream.agent)?;
        let want = serde_json::to_value(&session.stream)?;
        let got = serde_json::to_value(stream)?;
        if want != got {
            let (a, b) = (&want["commands"], &got["commands"]);
            let index = (0..).find(|&i| a.get(i) != b.get(i)).unwrap_or(0);
            return Err(AgentError::Replay(format!(
                "session {}: the stream differs from the recording (first at command {index}, or its start/goal)",
                self.next
            )));
        }
        self.next += 1;
        Ok(session.report.clone())
    }
}
