//! Push primitives of one virtual edge (§3.2–3.3): the equilibrium and its virtual edge, the
//! basin (θ₋, θ₊) of non-equilibrium pushes it captures, the first-contact placement and push
//! direction for a chosen reorientation, the minimum push distance M_n ([`family`]), and the
//! net motions (3.12)–(3.26).
//!
//! The *branch* of an equilibrium is the stretch of two-point contacts around it, found with
//! geometry's `contact_at` by stepping the contact parameter `t_p` away from the minimum while
//! the push is complete, the depth keeps rising and the second contact moves continuously.
//! Its orientations span `[θ_o − θ₊, θ_o − θ₋]`: a part set between the fingers in two-point
//! contact at orientation `φ` of the branch slides down the depth function to `θ_o`, turning
//! by `θ_n = θ_o − φ` (CCW when `φ < θ_o`). The branch bounds the pushes that start in
//! two-point contact (the complete-push conditions (3.11)); pushes that start on one finger
//! and turn into two-point contact reach farther (the thesis's Fig. 3.15a): the basin θ₊, θ₋
//! is what the referee confirms for both kinds ([`family`]).
//!
//! Whatever the start, a push that settles ends with the part at the equilibrium pose
//! `(x_e, y_e + M, θ_o)` of its initial agent frame, `M` the finger travel: the net motion
//! (3.17)–(3.26) depends on the start placement `(x_p1, y_p1)` and M only. That holds for
//! frictionless fingers; with finger friction the settled part sits elsewhere on the fingers
//! (it slides less along the pushed edge), and the planner places it by the referee's push
//! instead ([`VirtualEdge::push_between`]).

pub mod family;

pub use family::{FirstContact, MinPushTable, PushFamily, PushStart};

use super::plan::{FencePush, PushKind, Turn};
use graspless_core_types::Pose2;
use graspless_geometry::contact::{contact_at, contact_at_orientation};
use graspless_geometry::{Equilibrium, FingerSpacing, Part};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// One two-point contact of a branch: the part's pose in the agent frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// Contact parameter of finger A₁.
    pub t_p: f64,
    /// The part's pose `(x_o, y_o, φ)` in the agent frame (eqs. (3.9)–(3.10)).
    pub pose: Pose2,
}

/// A virtual edge with its push primitives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VirtualEdge {
    /// Geometry's equilibrium (contact, virtual edge PQ).
    pub equilibrium: Equilibrium,
    /// The equilibrium pose `(x_e, y_e, θ_o)` of the part in the agent frame.
    pub pose: Pose2,
    /// Largest CCW reorientation θ₊ of a complete non-equilibrium push that the referee
    /// confirms (rad, ≥ 0): the reach of the CCW push families; before they are computed,
    /// the branch's [`VirtualEdge::branch_plus`].
    pub theta_plus: f64,
    /// Largest CW reorientation θ₋ the referee confirms (rad, ≤ 0; as `theta_plus`).
    pub theta_minus: f64,
    /// The CCW extent of the branch: the largest θ_n of a push that starts in two-point
    /// contact (complete-push conditions (3.11); rad, ≥ 0).
    pub branch_plus: f64,
    /// The CW extent of the branch (rad, ≤ 0).
    pub branch_minus: f64,
    /// The branch, sorted by orientation.
    pub branch: Vec<BranchPoint>,
    /// Push families and M_n for CCW pushes (`θ_n ∈ [0, usable]`).
    pub min_push_ccw: MinPushTable,
    /// Push families and M_n for CW pushes (`|θ_n| ∈ [0, usable]`).
    pub min_push_cw: MinPushTable,
}

/// Walks the branch of `eq` (see the module doc) with step `h` in `t_p`.
pub fn branch_of(part: &Part, spacing: &FingerSpacing, eq: &Equilibrium) -> Vec<BranchPoint> {
    let b = part.boundary();
    let t0 = eq.contact.t_p;
    let mut pts = vec![BranchPoint {
        t_p: t0,
        pose: eq.contact.pose,
    }];
    let h = 1.0 / 8192.0;
    for sign in [-1.0, 1.0] {
        let mut prev = eq.contact;
        let mut k = 1;
        loop {
            let t = t0 + sign * h * k as f64;
            let Some(c) = contact_at(b, t, spacing) else {
                break;
            };
            let dtq = (c.t_q - prev.t_q + 0.5).rem_euclid(1.0) - 0.5;
            let dphi = graspless_core_types::angle::wrap_pi(c.pose.theta - prev.pose.theta);
            // The family ends where the push stops being complete, where the depth falls
            // (another basin), or where it jumps: past a fold of eq. (3.8) the first circle
            // crossing Q leaves for another edge (the circle meets the boundary four times)
            // and the orientations in between have no two-point contact with this t_p. A
            // step of h moves Q by about h and turns the part by about 1e-3 elsewhere.
            if !c.complete
                || c.depth < prev.depth - 1e-15
                || dtq.abs() > 40.0 * h
                || dphi.abs() > 0.02
            {
                break;
            }
            pts.push(BranchPoint {
                t_p: t,
                pose: c.pose,
            });
            prev = c;
            k += 1;
            if k > 8192 {
                break;
            }
        }
    }
    // Unwrap orientations around θ_o and sort.
    let th0 = eq.contact.pose.theta;
    for p in &mut pts {
        p.pose.theta = th0 + graspless_core_types::angle::wrap_pi(p.pose.theta - th0);
    }
    pts.sort_by(|a, b| a.pose.theta.total_cmp(&b.pose.theta));
    pts.dedup_by(|a, b| (a.pose.theta - b.pose.theta).abs() < 1e-15);
    pts
}

impl VirtualEdge {
    /// The equilibrium orientation θ_o in the agent frame.
    pub fn theta_o(&self) -> f64 {
        self.pose.theta
    }

    /// The usable range of θ_n: `[θ₋ + margin, θ₊ − margin]` as covered by the M_n tables.
    pub fn usable(&self) -> (f64, f64) {
        (-self.min_push_cw.max_angle(), self.min_push_ccw.max_angle())
    }

    /// The part's pose in the agent frame in two-point contact at orientation `phi` on the
    /// branch (linear interpolation of the branch samples, `phi` clamped to the branch).
    pub fn contact_pose(&self, phi: f64) -> Pose2 {
        let b = &self.branch;
        let k = b
            .partition_point(|p| p.pose.theta < phi)
            .clamp(1, b.len().max(2) - 1);
        if b.len() < 2 {
            return self.pose;
        }
        let (p, q) = (b[k - 1].pose, b[k].pose);
        let f = if q.theta > p.theta {
            ((phi - p.theta) / (q.theta - p.theta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Pose2::new(
            p.x + f * (q.x - p.x),
            p.y + f * (q.y - p.y),
            p.theta + f * (q.theta - p.theta),
        )
    }

    /// M_n(θ_n) (m), from the table of its side.
    pub fn min_push(&self, theta_n: f64) -> f64 {
        self.table(theta_n).eval(theta_n.abs())
    }

    /// The M_n table of θ_n's side.
    pub fn table(&self, theta_n: f64) -> &MinPushTable {
        if theta_n >= 0.0 {
            &self.min_push_ccw
        } else {
            &self.min_push_cw
        }
    }

    /// How a push of θ_n first touches the part: the first contact of the family that
    /// places it, or two-point where that family's start is on the branch (and without
    /// families).
    pub fn first_contact_kind(&self, theta_n: f64) -> FirstContact {
        self.table(theta_n)
            .family(theta_n.abs())
            .filter(|f| f.placement(theta_n.abs()).is_some())
            .map_or(FirstContact::TwoPoint, |f| f.first_contact)
    }

    /// The part's pose in the agent frame in two-point contact at orientation `phi`, exact:
    /// bisection on `t_p` between the branch samples around `phi` with geometry's
    /// `contact_at` (the orientation is monotone between adjacent samples).
    pub fn contact_pose_exact(&self, part: &Part, spacing: &FingerSpacing, phi: f64) -> Pose2 {
        let b = &self.branch;
        if b.len() < 2 {
            return self.pose;
        }
        let k = b
            .partition_point(|p| p.pose.theta < phi)
            .clamp(1, b.len() - 1);
        let (lo, hi) = (b[k - 1], b[k]);
        if phi <= lo.pose.theta {
            return lo.pose;
        }
        if phi >= hi.pose.theta {
            return hi.pose;
        }
        let th0 = self.pose.theta;
        let orient = |t: f64| {
            contact_at(part.boundary(), t, spacing).map(|c| {
                (
                    th0 + graspless_core_types::angle::wrap_pi(c.pose.theta - th0),
                    c.pose,
                )
            })
        };
        // Regula falsi (Illinois) on θ(t_p) − φ between the samples: the bracket is one
        // branch step wide, so a handful of evaluations reach 1e-14 rad.
        let (mut ta, mut tb) = (lo.t_p, hi.t_p);
        let (mut fa, mut fb) = (lo.pose.theta - phi, hi.pose.theta - phi);
        let mut best = lo.pose;
        let mut side = 0i8;
        for _ in 0..60 {
            let tm = if (fb - fa).abs() > 0.0 {
                let t = tb - fb * (tb - ta) / (fb - fa);
                // Keep strictly inside the bracket.
                if (t - ta) * (t - tb) < 0.0 {
                    t
                } else {
                    0.5 * (ta + tb)
                }
            } else {
                0.5 * (ta + tb)
            };
            let Some((th, pose)) = orient(tm) else { break };
            best = Pose2::new(pose.x, pose.y, th);
            let fm = th - phi;
            if fm.abs() < 1e-14 {
                break;
            }
            if (fm < 0.0) == (fa < 0.0) {
                (ta, fa) = (tm, fm);
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                (tb, fb) = (tm, fm);
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            if (tb - ta).abs() < 1e-16 {
                break;
            }
        }
        if (best.theta - phi).abs() > 1e-9 {
            // A jump between the samples: construct the contact by orientation instead.
            if let Some(p) = contact_at_orientation(part, spacing, phi) {
                return Pose2::new(p.x, p.y, phi);
            }
        }
        best
    }

    /// The part's pose in the agent frame at the start of a non-equilibrium push of
    /// reorientation `theta_n`, moved `clearance` ahead of the fingers (+Y): the first
    /// contact of the push family that places it — on one finger, the family's state at
    /// `θ_o − θ_n`; in two-point contact, the branch's contact at `θ_o − θ_n` (interpolated
    /// between branch samples, or exact with `exact = Some((part, spacing))`).
    /// `theta_n = 0` is the equilibrium push's start.
    pub fn start_pose(
        &self,
        theta_n: f64,
        clearance: f64,
        exact: Option<(&Part, &FingerSpacing)>,
    ) -> Pose2 {
        let phi = self.theta_o() - theta_n;
        let one_finger = (theta_n != 0.0)
            .then(|| self.table(theta_n).family(theta_n.abs()))
            .flatten()
            .and_then(|f| f.placement(theta_n.abs()));
        let c = if theta_n == 0.0 {
            self.pose
        } else if let Some(p) = one_finger {
            Pose2::new(p.x, p.y, phi)
        } else if let Some((part, sp)) = exact {
            self.contact_pose_exact(part, sp, phi)
        } else {
            self.contact_pose(phi)
        };
        Pose2::new(c.x, c.y + clearance, c.theta)
    }

    /// First-contact point of finger A₁ on the part (body frame) for `theta_n`
    /// (`(x_p1, y_p1)` of eq. (3.18)), and the push direction in the part's body frame.
    pub fn first_contact(
        &self,
        part: &Part,
        spacing: &FingerSpacing,
        theta_n: f64,
    ) -> (Vector2<f64>, Vector2<f64>) {
        let s = self.start_pose(theta_n, 0.0, Some((part, spacing)));
        let p1 = s.inverse_transform_point(Vector2::zeros());
        let dir = s.inverse_rotate(Vector2::new(0.0, 1.0));
        (p1, dir)
    }

    /// The net motion of a non-equilibrium push (`theta_n ≠ 0`, eqs. (3.17)–(3.26)) or an
    /// equilibrium push of `m_e` (eqs. (3.12)–(3.15)) of a part at `pose` (world): the push
    /// with its agent frame, distance and the part's pose after it.
    ///
    /// `travel` is the finger travel beyond the clearance: `factor · M_n(θ_n)` for a
    /// non-equilibrium push, `m_e` for an equilibrium one.
    pub fn push_from(
        &self,
        pose: &Pose2,
        theta_n: f64,
        travel: f64,
        clearance: f64,
        exact: Option<(&Part, &FingerSpacing)>,
    ) -> FencePush {
        let start = self.start_pose(theta_n, clearance, exact);
        let distance = clearance + travel;
        let end = Pose2::new(self.pose.x, self.pose.y + distance, self.pose.theta);
        Self::push_between(pose, theta_n, theta_n, distance, &start, &end)
    }

    /// A push of `distance` of a part at `pose` (world) that starts at `start` and ends at
    /// `end` in its agent frame, turning the part by `turn` (unwrapped): [`Self::push_from`]
    /// with the end given (the referee's settled push with finger friction) instead of the
    /// equilibrium pose.
    pub fn push_between(
        pose: &Pose2,
        theta_n: f64,
        turn: f64,
        distance: f64,
        start: &Pose2,
        end: &Pose2,
    ) -> FencePush {
        // Agent frame: pose = A ∘ start  ⇒  A = pose ∘ start⁻¹; θ_a = θ − θ_o + θ_n (3.17).
        let agent = pose.compose(&start.inverse());
        let mut after = agent.compose(end);
        // Keep θ unwrapped.
        after.theta = pose.theta + turn;
        FencePush {
            kind: if theta_n == 0.0 {
                PushKind::Equilibrium
            } else {
                PushKind::NonEquilibrium
            },
            direction: if theta_n > 0.0 {
                Turn::Ccw
            } else if theta_n < 0.0 {
                Turn::Cw
            } else {
                Turn::None
            },
            distance,
            reorientation: theta_n,
            agent_pose: agent,
            part_pose_after: after,
        }
    }

    /// The position change of a non-equilibrium push in the agent frame,
    /// `(Δx_o, Δy_o + M)` of eq. (3.25) with `M` the travel including the clearance.
    pub fn local_displacement(
        &self,
        theta_n: f64,
        travel: f64,
        clearance: f64,
        exact: Option<(&Part, &FingerSpacing)>,
    ) -> Vector2<f64> {
        let s = self.start_pose(theta_n, clearance, exact);
        Vector2::new(self.pose.x - s.x, self.pose.y + clearance + travel - s.y)
    }
}

/// The unit direction of an equilibrium push of a part at world orientation `theta`, eq.
/// (3.16) with θ_a = θ − θ_o (3.13).
pub fn equilibrium_direction(theta: f64, theta_o: f64) -> Vector2<f64> {
    let a = theta - theta_o;
    Vector2::new(-a.sin(), a.cos())
}
