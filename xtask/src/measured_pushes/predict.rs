//! Predicting a measured push with a limit-surface model.

use super::data::{start_gap, Push, Shape, PUSHER_RADIUS};
use crate::DynResult;
use graspless_core_types::Pose2;
use graspless_quasistatic_push::pusher::{
    Finger, LimitSurface, PushSettings, PushSimulator, Pusher,
};

/// A model ready to predict pushes of one shape.
pub struct Predictor<L: LimitSurface> {
    sim: PushSimulator<L>,
    finger: Finger,
}

impl<L: LimitSurface> Predictor<L> {
    /// The simulator of `shape` on `surface` with a finger of friction `mu_f`.
    pub fn new(shape: &Shape, surface: L, mu_f: f64, settings: PushSettings) -> DynResult<Self> {
        Ok(Self {
            sim: PushSimulator::new(shape.part.clone(), surface, settings)?,
            finger: Finger::new(PUSHER_RADIUS, mu_f)?,
        })
    }

    /// The predicted final pose (data convention: shape origin) of `push`. A pusher that
    /// starts inside the outline starts 10 mm further back on its line (it then meets the
    /// part where its path first touches it).
    pub fn predict(&self, shape: &Shape, push: &Push) -> DynResult<Pose2> {
        let [a, b] = push.pusher;
        let dir = (b - a).normalize();
        let start = if start_gap(shape, push) < 0.0 {
            a - dir * 0.01
        } else {
            a
        };
        let pusher = Pusher::single(self.finger, vec![start, b])?;
        let run = self.sim.simulate(shape.to_com(&push.start), &pusher)?;
        Ok(shape.to_data(&run.final_pose))
    }
}
