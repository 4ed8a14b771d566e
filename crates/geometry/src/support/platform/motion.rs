//! The second platform's motion and what it does to a part on it (issue 17).
//!
//! The platform turns about two axes that cross at its [pivot](SecondPlatform::pivot) `O`
//! (α about the world x direction, β about the world y direction, `R = R_x(α) R_y(β)`), so
//! its angular velocity and acceleration in its own axes are
//! `Ω = (α̇ cos β, β̇, α̇ sin β)` and
//! `Ω̇ = (α̈ cos β − α̇ β̇ sin β, β̈, α̈ sin β + α̇ β̇ cos β)` (differentiating `R`). A part's
//! coordinates are its platform's own (the plane's coordinates turn with it), so in that
//! rotating frame, whose origin `O` stays put, a point at `r = x − O` moving at `v` feels per
//! unit mass, besides gravity, the rotating-frame terms
//! `a = −2 Ω × v − Ω × (Ω × r) − Ω̇ × r` (Coriolis, centrifugal, Euler; e.g. Goldstein,
//! *Classical Mechanics*, §4.10). Ω lies nearly in the plane (its normal component is
//! `α̇ sin β`), so:
//!
//! - **Normal load.** The normal component `a_n` changes the load each cell presses the
//!   platform with: `N/m = g cos α cos β − a_n` per unit mass, with
//!   `a_n = −2 (Ω_x v_y − Ω_y v_x) − Ω_z (Ω · r) − (Ω̇_x r_y − Ω̇_y r_x)`. The Euler part is
//!   linear over the footprint (a friction torque as well as a force), the Coriolis part
//!   follows each cell's velocity. `N` is affine in the cell's position for a rigid twist, so
//!   the friction of a uniform-density part stays an integral of an affine pressure, taken by
//!   the one friction integral of `support::on_part` (cells where `N < 0` would lift off:
//!   the region is clipped there).
//! - **In-plane pull.** The in-plane part of `a` joins gravity's pull: the centrifugal
//!   `|Ω|² r − Ω_∥ (Ω_∥ · r)` (≤ |Ω|²|r|), the Euler `Ω̇_z (r_y, −r_x)` and the Coriolis
//!   `2 Ω_z (v_y, −v_x)`. Affine in the position, its force and torque over the cells beyond
//!   the line are those of the mass, first and second moments of those cells.
//!
//! A part with a graded density (`ρ = a + b · p`) on a moving platform has the quadratic
//! pressure `ρ N`; its product term `(b · p)(∇N · p)` is replaced by its tangent at the
//! region's interior point (the error, `(b · δ)(∇N · δ)` at `δ` from it, is second order in
//! the region's size; exact for uniform density, which the stage-3 parts have).

use super::{Beyond, Footprint, SecondPlatform, Tilt};
use crate::density::{kept_moments, Region};
use crate::mass::{moments_and_second, second_moments};
use crate::math::cross;
use crate::part::Part;
use crate::support::on_part::smooth_rule_nodes;
use crate::support::SupportModel;
use graspless_core_types::{Pose2, Twist2, Wrench2};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// The second platform's motion at one instant: its tilt and the tilt's first two time
/// derivatives. [`PlatformMotion::still`] is a tilt held (no rotating-frame terms).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlatformMotion {
    /// The tilt.
    pub tilt: Tilt,
    /// `(α̇, β̇)` (rad/s).
    pub rate: [f64; 2],
    /// `(α̈, β̈)` (rad/s²).
    pub acceleration: [f64; 2],
}

impl From<Tilt> for PlatformMotion {
    fn from(tilt: Tilt) -> Self {
        Self::still(tilt)
    }
}

impl PlatformMotion {
    /// The tilt held still.
    pub fn still(tilt: Tilt) -> Self {
        Self {
            tilt,
            rate: [0.0, 0.0],
            acceleration: [0.0, 0.0],
        }
    }

    /// Whether the platform is still (rates and accelerations zero).
    pub fn is_still(&self) -> bool {
        self.rate == [0.0, 0.0] && self.acceleration == [0.0, 0.0]
    }

    /// The angular velocity Ω in the platform's own axes (rad/s):
    /// `(α̇ cos β, β̇, α̇ sin β)` (see the module docs).
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.angular_motion().0
    }

    /// The angular acceleration Ω̇ in the platform's own axes (rad/s²):
    /// `(α̈ cos β − α̇ β̇ sin β, β̈, α̈ sin β + α̇ β̇ cos β)`.
    pub fn angular_acceleration(&self) -> Vector3<f64> {
        self.angular_motion().1
    }

    /// [`Self::angular_velocity`] and [`Self::angular_acceleration`] from one `sin_cos` of β
    /// ([`Self::frame_acceleration`] needs both at every point of the load).
    fn angular_motion(&self) -> (Vector3<f64>, Vector3<f64>) {
        let (sb, cb) = self.tilt.beta.sin_cos();
        let [da, db] = self.rate;
        let [dda, ddb] = self.acceleration;
        (
            Vector3::new(da * cb, db, da * sb),
            Vector3::new(dda * cb - da * db * sb, ddb, dda * sb + da * db * cb),
        )
    }

    /// The rotating-frame acceleration per unit mass `−2 Ω × v − Ω × (Ω × r) − Ω̇ × r` of a
    /// point at `r` from the pivot moving at `v` (platform axes, in the plane): its in-plane
    /// part and its component along the platform's normal.
    pub fn frame_acceleration(&self, r: Vector2<f64>, v: Vector2<f64>) -> (Vector2<f64>, f64) {
        let (om, dom) = self.angular_motion();
        let (r3, v3) = (Vector3::new(r.x, r.y, 0.0), Vector3::new(v.x, v.y, 0.0));
        let a = -2.0 * om.cross(&v3) - om.cross(&om.cross(&r3)) - dom.cross(&r3);
        (Vector2::new(a.x, a.y), a.z)
    }

    /// What a point mass at `r` from the pivot moving at `v` (platform axes, in the plane)
    /// feels per unit mass under gravity `g`: the in-plane pull (gravity's along the tilted
    /// plane plus the in-plane rotating-frame terms) and the normal load as a share of `g`
    /// (`cos α cos β − a_n / g`).
    pub fn on_point(&self, r: Vector2<f64>, v: Vector2<f64>, g: f64) -> (Vector2<f64>, f64) {
        let (a, an) = self.frame_acceleration(r, v);
        (
            self.tilt.in_plane_gravity(g) + a,
            self.tilt.normal_factor() - an / g,
        )
    }
}

impl SecondPlatform {
    /// The normal load per unit mass on the platform at the world point `x` moving at `v`
    /// (world, in the plane), as a share of `g`: `cos α cos β − a_n / g` with `a_n` the normal
    /// component of [`PlatformMotion::frame_acceleration`] (1 on a still level platform;
    /// below 0 the point would lift off).
    pub fn normal_share(
        &self,
        x: Vector2<f64>,
        v: Vector2<f64>,
        motion: &PlatformMotion,
        g: f64,
    ) -> f64 {
        motion.on_point(x - self.pivot(), v, g).1
    }

    /// [`SecondPlatform::normal_share`] over a part at `pose` moving with the body twist
    /// `moving`, as the affine field `s₀ + s₁ · p` of the body-frame position `p` (centre of
    /// mass at the origin): `(s₀, s₁)`. Exact: the share is affine in the position for a
    /// rigid twist.
    fn share_field(
        &self,
        pose: &Pose2,
        moving: &Twist2,
        motion: &PlatformMotion,
        g: f64,
    ) -> (f64, Vector2<f64>) {
        let world = moving.body_to_world(pose);
        let rot = Pose2::new(0.0, 0.0, pose.theta);
        let at = |p: Vector2<f64>| {
            let d = rot.rotate(p);
            self.normal_share(pose.position() + d, world.point_velocity(d), motion, g)
        };
        let s0 = at(Vector2::zeros());
        (
            s0,
            Vector2::new(at(Vector2::x()) - s0, at(Vector2::y()) - s0),
        )
    }
}

/// The field `(a + b · p)(s₀ + s₁ · p)` of `region` as an affine one (exact for `b = 0`; the
/// product term by its tangent at the region's interior point otherwise), clipped to where
/// the share is non-negative. With `keep` (a region used again, a part's own), an unclipped
/// result integrates on the nodes `region` keeps ([`Region::with_field`]).
fn weighted(region: &Region, s0: f64, s1: Vector2<f64>, keep: bool) -> Option<Region> {
    let lowest = if s1 == Vector2::zeros() {
        s0
    } else {
        s0 + s1.dot(&region.boundary.support(-s1).1)
    };
    let boundary = if lowest >= 0.0 {
        None
    } else if s1 == Vector2::zeros() {
        return None;
    } else {
        // Keep `s₀ + s₁ · p ≥ 0`: the cells that still press on the platform.
        Some(region.boundary.clip(-s1, s0)?)
    };
    let (a, b) = (region.a, region.b);
    let (a2, b2) = if b == Vector2::zeros() {
        (a * s0, s1 * a)
    } else {
        let q = region.boundary.interior_point();
        let (bq, sq) = (b.dot(&q), s1.dot(&q));
        (a * s0 - bq * sq, s1 * a + b * s0 + b * sq + s1 * bq)
    };
    Some(match boundary {
        // The whole region: its boundary's fan nodes serve the new field.
        None if keep => region.with_field(a2, b2, smooth_rule_nodes),
        None => Region::new(region.boundary.clone(), a2, b2),
        Some(boundary) => Region::new(boundary, a2, b2),
    })
}

impl SupportModel {
    /// [`SupportModel::load_at`] on a second platform in `motion`: each cell on it presses
    /// with its own normal load ([`SecondPlatform::normal_share`], the Coriolis term from the
    /// cell's velocity under the body twist `moving` — the part's actual twist; zero at rest)
    /// and the friction's direction field is that of `body_twist`. Equals `load_at` for a
    /// still platform.
    pub fn load_moving(
        &self,
        part: &Part,
        pose: &Pose2,
        body_twist: &Twist2,
        motion: &PlatformMotion,
        moving: &Twist2,
    ) -> Wrench2 {
        let [a, b] = self.platform_loads_moving(part, pose, body_twist, motion, moving);
        a + b
    }

    /// [`SupportModel::load_moving`] split by platform, as [`SupportModel::platform_loads`].
    pub fn platform_loads_moving(
        &self,
        part: &Part,
        pose: &Pose2,
        body_twist: &Twist2,
        motion: &PlatformMotion,
        moving: &Twist2,
    ) -> [Wrench2; 2] {
        let Some(s) = self.second.as_ref().filter(|_| !motion.is_still()) else {
            return self.platform_loads(part, pose, body_twist, &motion.tilt);
        };
        let fw = super::super::on_part::friction_wrench;
        let unit = self.load_unit();
        let cut;
        let (first, beyond, keep) = match self.footprint(part, pose) {
            Footprint::First => return [self.load(part, body_twist), Wrench2::ZERO],
            Footprint::Second => (Wrench2::ZERO, self.regions_of(part), true),
            Footprint::Straddling { first, second } => {
                cut = second;
                (
                    fw(&first, body_twist, part.radius()) * (self.mu() * unit),
                    &cut[..],
                    false,
                )
            }
        };
        // The share of g as a share of the level load: the pressure is the level one.
        let (s0, s1) = s.share_field(pose, moving, motion, self.gravity);
        let cells: Vec<Region> = beyond
            .iter()
            .filter_map(|r| weighted(r, s0, s1, keep))
            .collect();
        [
            first,
            fw(&cells, body_twist, part.radius()) * (s.mu() * unit),
        ]
    }

    /// The in-plane pull on `part` at `pose` on a second platform in `motion` (world force and
    /// torque about the centre of mass): gravity's ([`SupportModel::gravity_at`]) and the
    /// in-plane rotating-frame terms (centrifugal, Euler and Coriolis, the last from the
    /// cells' velocities under the body twist `moving`) over the cells beyond the line.
    /// Equals `gravity_at` for a still platform.
    pub fn pull_moving(
        &self,
        part: &Part,
        pose: &Pose2,
        motion: &PlatformMotion,
        moving: &Twist2,
    ) -> Wrench2 {
        let Some(s) = self.second.as_ref().filter(|_| !motion.is_still()) else {
            return self.gravity_at(part, pose, &motion.tilt);
        };
        // One cut and one walk over its nodes for gravity's pull and the motion's (the same
        // numbers as `gravity_at` and `second_moments` each on its own).
        let level = motion.tilt.is_level();
        let (gravity, moments) = match self.mass_beyond(part, pose) {
            Beyond::None => return Wrench2::ZERO,
            Beyond::All => (
                if level {
                    Wrench2::ZERO
                } else {
                    self.gravity_beyond(part, pose, &motion.tilt, None)
                },
                kept_moments(part.regions(), second_moments),
            ),
            Beyond::Cut(r) => {
                let (first, second) = moments_and_second(&r);
                (
                    if level {
                        Wrench2::ZERO
                    } else {
                        self.gravity_beyond(part, pose, &motion.tilt, Some(first))
                    },
                    second,
                )
            }
        };
        gravity + s.motion_pull(pose, motion, moving, moments)
    }
}

impl SecondPlatform {
    /// The in-plane rotating-frame pull of [`SupportModel::pull_moving`] on cells of mass,
    /// first and second moments `[m, m x, m y, m x², m x y, m y²]` (body frame, about the
    /// centre of mass) of a part at `pose` moving with the body twist `moving`.
    fn motion_pull(
        &self,
        pose: &Pose2,
        motion: &PlatformMotion,
        moving: &Twist2,
        [m, fx, fy, sxx, sxy, syy]: [f64; 6],
    ) -> Wrench2 {
        let s = self;
        let f = Vector2::new(fx, fy);
        // The in-plane term at the COM and its (exact, affine) Jacobian in world axes.
        let world = moving.body_to_world(pose);
        let at = |d: Vector2<f64>| {
            let r = pose.position() + d - s.pivot();
            motion.frame_acceleration(r, world.point_velocity(d)).0
        };
        let a0 = at(Vector2::zeros());
        let (j0, j1) = (at(Vector2::x()) - a0, at(Vector2::y()) - a0);
        let rot = Pose2::new(0.0, 0.0, pose.theta);
        let fw = rot.rotate(f);
        // Second moments in world axes: R S Rᵀ.
        let (sn, cs) = pose.theta.sin_cos();
        let mxx = cs * cs * sxx - 2.0 * sn * cs * sxy + sn * sn * syy;
        let myy = sn * sn * sxx + 2.0 * sn * cs * sxy + cs * cs * syy;
        let mxy = sn * cs * (sxx - syy) + (cs * cs - sn * sn) * sxy;
        // Force ∫ρ (a₀ + J d) = m a₀ + J f; torque ∫ρ d × (a₀ + J d).
        let force = a0 * m + j0 * fw.x + j1 * fw.y;
        let torque = cross(fw, a0) + j0.y * mxx + (j1.y - j0.x) * mxy - j1.x * myy;
        Wrench2::new(force.x, force.y, torque)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6 cm × 4 cm plate (uniform) with its centre of mass at the origin.
    fn plate() -> Part {
        Part::polygon(
            &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
            36.45,
        )
        .unwrap()
    }

    /// Level, μ₁ = 0.1, μ₂ = 0.2 for x > 0.5, the tilt axes crossing at `pivot`.
    fn two(pivot: [f64; 2]) -> SupportModel {
        let s = SupportModel::new(0.1, 9.8)
            .unwrap()
            .with_second_platform([[0.5, 1.0], [0.5, -1.0]], 0.2)
            .unwrap();
        s.with_platform_pivot(pivot).unwrap()
    }

    fn accelerating(dda: f64, ddb: f64) -> PlatformMotion {
        PlatformMotion {
            acceleration: [dda, ddb],
            ..PlatformMotion::default()
        }
    }

    /// A part at rest on a level platform whose tilt accelerates by α̈ about the x axis
    /// through the part's centre: each cell at `y` from the axis is pressed by
    /// `1 + α̈ y / g` of its weight (the side rising, y > 0, more; the brief's `1 − Ω̇ r / g`
    /// on the side going down); β̈ about the y axis: `1 − β̈ x / g` (+x goes down for β̇ > 0).
    #[test]
    fn the_euler_term_loads_each_cell_by_its_lever() {
        let centre = [1.0, 0.2];
        let s = two(centre);
        let p = s.second_platform().unwrap();
        let c = Vector2::from(centre);
        for (dda, ddb) in [(3.0, 0.0), (0.0, -7.0), (10.0, 4.0)] {
            let m = accelerating(dda, ddb);
            for d in [[0.03, -0.02], [-0.01, 0.02], [0.0, 0.0]] {
                let d = Vector2::from(d);
                let share = p.normal_share(c + d, Vector2::zeros(), &m, 9.8);
                let expect = 1.0 + dda * d.y / 9.8 - ddb * d.x / 9.8;
                assert!((share - expect).abs() < 1e-15, "{share} vs {expect}");
            }
        }
    }

    /// The same part translating along x over the platform accelerating about the x axis
    /// through its centre: the normal load sums to the weight (the lever averages out) and
    /// its first moment `α̈ S_yy` (S_yy = m b²/12) gives the friction the torque
    /// `μ α̈ S_yy` about the centre of mass; about the y axis through the part the
    /// `−β̈ S_xx` moment is along the motion and gives none. The Coriolis term of a
    /// translation `v` under `β̇` presses by `g − 2 β̇ v`, uniformly.
    #[test]
    fn translating_on_an_accelerating_platform_closed_forms() {
        let part = plate();
        let pose = Pose2::new(1.0, 0.2, 0.0);
        let s = two([1.0, 0.2]);
        let mu2 = 0.2;
        let m = part.mass();
        let syy = m * 0.04 * 0.04 / 12.0;
        let v = Twist2::new(0.4, 0.0, 0.0);
        let dda = 6.0;
        let w = s.load_moving(&part, &pose, &v, &accelerating(dda, 0.0), &v);
        let tol = 1e-12 * mu2 * m * 9.8;
        assert!(
            (w.fx + mu2 * m * 9.8).abs() < tol && w.fy.abs() < tol,
            "{w:?}"
        );
        assert!(
            (w.torque - mu2 * dda * syy).abs() < 1e-9 * mu2 * dda * syy,
            "{w:?}"
        );
        let w = s.load_moving(&part, &pose, &v, &accelerating(0.0, 5.0), &v);
        assert!(
            (w.fx + mu2 * m * 9.8).abs() < tol && w.torque.abs() < 1e-15,
            "{w:?}"
        );
        // Coriolis: Ω = (0, β̇, 0), v along x.
        let spinning = PlatformMotion {
            rate: [0.0, 0.2],
            ..PlatformMotion::default()
        };
        let w = s.load_moving(&part, &pose, &v, &spinning, &v);
        let n = 9.8 - 2.0 * 0.2 * 0.4;
        assert!(
            (w.fx + mu2 * m * n).abs() < tol && w.torque.abs() < 1e-15,
            "{w:?}"
        );
        // At rest the Coriolis term is off: the friction limit is the weight's.
        let w = s.load_moving(&part, &pose, &v, &spinning, &Twist2::ZERO);
        assert!((w.fx + mu2 * m * 9.8).abs() < tol, "{w:?}");
        // Still: load_at, bit for bit; on the first platform nothing changes.
        let still = PlatformMotion::still(Tilt::new(0.03, -0.02).unwrap());
        assert_eq!(
            s.load_moving(&part, &pose, &v, &still, &v),
            s.load_at(&part, &pose, &v, &still.tilt)
        );
        let home = Pose2::new(0.0, 0.0, 0.3);
        assert_eq!(
            s.load_moving(&part, &home, &v, &accelerating(9.0, 9.0), &v),
            s.load(&part, &v)
        );
    }

    /// The one-pass moments are the plain integrals.
    #[test]
    fn moments_in_one_pass() {
        let part = Part::polygon(&[[0.0, 0.0], [0.05, 0.01], [0.03, 0.04]], 20.0).unwrap();
        let m = crate::mass::second_moments(part.regions());
        let plain: [fn(Vector2<f64>) -> f64; 6] = [
            |_| 1.0,
            |p| p.x,
            |p| p.y,
            |p| p.x * p.x,
            |p| p.x * p.y,
            |p| p.y * p.y,
        ];
        for (k, f) in plain.iter().enumerate() {
            let v = crate::mass::integrate_regions(part.regions(), f);
            assert!(
                (m[k] - v).abs() <= 1e-15 * part.mass(),
                "{k}: {} vs {v}",
                m[k]
            );
        }
    }

    /// `pull_moving` with one cut and one walk over its nodes (and the part's own moments
    /// kept): the bits of gravity's pull plus the motion's from the separate walks
    /// (`gravity_at`, `second_moments` of the cells beyond), wholly beyond, straddling and
    /// before the line, on repeated calls; kept moments are never stale.
    #[test]
    fn the_pull_in_one_walk_keeps_its_bits() {
        let part = plate();
        let s = two([0.6, -0.1]);
        let p = s.second_platform().unwrap();
        let body = Twist2::new(0.3, -0.1, 2.0);
        let tilted = PlatformMotion {
            tilt: Tilt::new(0.08, 0.05).unwrap(),
            rate: [0.2, -0.15],
            acceleration: [10.0, -6.0],
        };
        let level = PlatformMotion {
            tilt: Tilt::LEVEL,
            ..tilted
        };
        let mut cases = 0;
        for motion in [tilted, level] {
            for pose in [
                Pose2::new(0.9, 0.1, 0.7),
                Pose2::new(0.51, 0.0, 0.3),
                Pose2::new(0.2, 0.0, 0.0),
            ] {
                let moments = match s.mass_beyond(&part, &pose) {
                    Beyond::None => None,
                    Beyond::All => Some(second_moments(part.regions())),
                    Beyond::Cut(r) => Some(second_moments(&r)),
                };
                let reference = s.gravity_at(&part, &pose, &motion.tilt)
                    + moments.map_or(Wrench2::ZERO, |m| p.motion_pull(&pose, &motion, &body, m));
                for _ in 0..3 {
                    assert_eq!(s.pull_moving(&part, &pose, &motion, &body), reference);
                }
                cases += usize::from(moments.is_some());
            }
        }
        assert_eq!(cases, 4);
        // Kept moments follow a changed region.
        let mut regions = part.regions().to_vec();
        let first = kept_moments(&regions, second_moments);
        assert_eq!(first, second_moments(&regions));
        regions[0].a *= 2.0;
        let changed = kept_moments(&regions, second_moments);
        assert_eq!(changed, second_moments(&regions));
        assert_ne!(changed, first);
    }

    /// The in-plane pull of the rotating frame on a part wholly beyond the line: the force
    /// is the mass times the term at the centre of mass (affine), and a spin-up about the
    /// normal (α̈ sin β) pulls with the torque `−Ω̇_z I₀` about the centre of mass, `I₀` the
    /// polar moment; against the cell-by-cell sum of the terms.
    #[test]
    fn the_in_plane_pull_is_the_sum_over_the_cells() {
        let part = plate();
        let s = two([0.6, -0.1]);
        let pose = Pose2::new(0.9, 0.1, 0.7);
        let motion = PlatformMotion {
            tilt: Tilt::new(0.08, 0.05).unwrap(),
            rate: [0.2, -0.15],
            acceleration: [10.0, -6.0],
        };
        let body = Twist2::new(0.3, -0.1, 2.0);
        let w =
            s.pull_moving(&part, &pose, &motion, &body) - s.gravity_at(&part, &pose, &motion.tilt);
        // Cell sum on a fine grid.
        let n = 200;
        let (mut f, mut t) = (Vector2::zeros(), 0.0);
        let rot = Pose2::new(0.0, 0.0, pose.theta);
        let world = body.body_to_world(&pose);
        let cell = 0.06 * 0.04 / (n * n) as f64 * 36.45;
        for i in 0..n {
            for j in 0..n {
                let p = Vector2::new(
                    -0.03 + 0.06 * (i as f64 + 0.5) / n as f64,
                    -0.02 + 0.04 * (j as f64 + 0.5) / n as f64,
                );
                let d = rot.rotate(p);
                let v = world.linear() + world.omega * Vector2::new(-d.y, d.x); // v + ω × d
                let (a, _) =
                    motion.frame_acceleration(pose.position() + d - Vector2::new(0.6, -0.1), v);
                f += a * cell;
                t += cross(d, a) * cell;
            }
        }
        assert!(
            (w.force() - f).norm() < 1e-9 * f.norm().max(1e-9),
            "{w:?} {f}"
        );
        // The midpoint rule is second order in the cell: ~3e-5 of the torque.
        assert!(
            (w.torque - t).abs() < 1e-4 * t.abs().max(1e-12),
            "{} {t}",
            w.torque
        );
        let spin = PlatformMotion {
            tilt: Tilt::new(0.0, 0.05).unwrap(),
            rate: [0.0, 0.0],
            acceleration: [4.0, 0.0],
        };
        let at_pivot = Pose2::new(0.6, -0.1, 0.0);
        let w = s.pull_moving(&part, &at_pivot, &spin, &Twist2::ZERO)
            - s.gravity_at(&part, &at_pivot, &spin.tilt);
        let dz = spin.angular_acceleration().z;
        assert!(w.force().norm() < 1e-15, "{w:?}");
        assert!((w.torque + dz * part.inertia()).abs() < 1e-12 * dz * part.inertia());
    }
}
