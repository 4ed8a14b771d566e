//! The final pose's Jacobian with respect to the release velocity, by internal numerical
//! differentiation on the nominal slide's steps.

use super::dynamics::norm3;
use super::{check_finite_pose, SlideSimulator, LN_S, M};
use crate::{SlideSensitivity, SlidingBody, SlidingError};
use graspless_core_types::{Pose2, Twist2};

impl<B: SlidingBody + ?Sized> SlideSimulator<'_, B> {
    /// The pose at rest and its Jacobian with respect to the release velocity.
    ///
    /// Three copies of the slide, each with one velocity component perturbed by
    /// `relative_step` (times the release speed, divided by k for the spin), are integrated on
    /// the nominal slide's steps (internal numerical differentiation): the derivative of the
    /// discrete solution, free of the noise that step-size control puts into plain finite
    /// differences. One call costs about four slides.
    pub fn final_pose_sensitivity(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        relative_step: f64,
    ) -> Result<SlideSensitivity, SlidingError> {
        if !(relative_step.is_finite() && relative_step > 0.0 && relative_step < 0.1) {
            return Err(SlidingError::setting(
                "relative_step",
                format!("must be in (0, 0.1), got {relative_step}"),
            ));
        }
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Err(SlidingError::Quantity(
                "the sensitivity of a slide needs a nonzero release velocity".into(),
            ));
        };
        let k = self.props.gyration_radius;
        let q = [velocity.vx, velocity.vy, k * velocity.omega];
        let dq = relative_step * sc.s0;
        let mut y = [0.0; 4 * M];
        y[..M].copy_from_slice(&y0);
        for j in 0..3 {
            let mut qj = q;
            qj[j] += dq;
            let sj = norm3(&qj);
            let o = (j + 1) * M;
            y[o + 3] = qj[0] / sj;
            y[o + 4] = qj[1] / sj;
            y[o + 5] = qj[2] / sj;
            y[o + LN_S] = (sj / sc.s0).ln();
        }
        let end = self.run(&sc, y, |_, _, _| false)?;
        let (p0, t0) = self.close(&sc, &end.y[..M], &end.f[..M]);
        check_finite_pose(&p0)?;
        // Column j: the pose at rest of member j + 1, differenced against the nominal.
        let column = |j: usize| {
            let o = (j + 1) * M;
            let (pj, _) = self.close(&sc, &end.y[o..o + M], &end.f[o..o + M]);
            let step = if j == 2 { dq / k } else { dq };
            [
                (pj.x - p0.x) / step,
                (pj.y - p0.y) / step,
                (pj.theta - p0.theta) / step,
            ]
        };
        let cols = [column(0), column(1), column(2)];
        let jac: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]));
        if jac.iter().flatten().any(|v| !v.is_finite()) {
            return Err(SlidingError::Quantity(
                "the slide's Jacobian is not finite".into(),
            ));
        }
        Ok(SlideSensitivity {
            final_pose: p0,
            travel_time: t0,
            jacobian: jac,
            stats: end.stats,
        })
    }
}
