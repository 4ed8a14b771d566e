//! Bounded proptest strategies shared by every crate's property tests
//! (feature `proptest-support`).

use crate::{Pose2, Twist2};
use proptest::prelude::*;

/// A pose with |x|, |y| ≤ `extent` and θ in (-π, π].
pub fn pose(extent: f64) -> impl Strategy<Value = Pose2> {
    (
        -extent..=extent,
        -extent..=extent,
        -std::f64::consts::PI..=std::f64::consts::PI,
    )
        .prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// A twist with components bounded by `v` (linear) and `w` (spin).
pub fn twist(v: f64, w: f64) -> impl Strategy<Value = Twist2> {
    (-v..=v, -v..=v, -w..=w).prop_map(|(a, b, c)| Twist2::new(a, b, c))
}

/// A release twist bounded like [`twist`] that reaches the hard cases of a slide: half the
/// draws general, a quarter near-pure translation (|ω| below 1e-3 of `w`), a quarter
/// near-pure spin (|v| below 1e-3 of `v`). Never exactly zero in both parts.
pub fn release_twist(v: f64, w: f64) -> impl Strategy<Value = Twist2> {
    let small = |x: f64| -1e-3 * x..=1e-3 * x;
    prop_oneof![
        2 => twist(v, w),
        1 => (-v..=v, -v..=v, small(w), any::<bool>()).prop_map(move |(a, b, c, s)| {
            // Not both linear components tiny: a translation of at least a tenth of `v`.
            let a = if a.hypot(b) < 0.1 * v { if s { 0.1 * v } else { -0.1 * v } } else { a };
            Twist2::new(a, b, c)
        }),
        1 => (small(v), small(v), 0.1 * w..=w, any::<bool>())
            .prop_map(|(a, b, c, s)| Twist2::new(a, b, if s { c } else { -c })),
    ]
}

/// A Coulomb friction coefficient in [0.05, 1.0].
pub fn friction() -> impl Strategy<Value = f64> {
    0.05f64..=1.0
}

/// Any f64 at all, NaN and infinities included, for no-panic tests.
pub fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        proptest::num::f64::ANY,
        -10.0f64..10.0,
    ]
}

/// A goal for a two-mode stable-push planner with R radius `radius`, in the start's frame,
/// at the degenerate turns and on the edge of the PRP region (Theorem 2.5, with the
/// start at the origin): the turn is exactly or within a hair of 0, π or 2π (or anything),
/// and the position is anywhere within `extent`, or on one of the two lines that bound the
/// PRP region — `x = r(cos θ − 1)` (the last push heading straight back to COR₁) and the
/// first push of length zero, `y = r tan(θ/2) − x cot θ` for θ < π,
/// `y = −r tan(π − θ/2) − x cot θ` for θ > π — give or take 1e-12 … 1e-6 of r.
pub fn stable_push_goal(radius: f64, extent: f64) -> impl Strategy<Value = Pose2> {
    use std::f64::consts::{PI, TAU};
    let turn = prop_oneof![
        Just(0.0),
        Just(PI),
        Just(TAU),
        Just(-PI),
        (-12.0f64..-6.0, any::<bool>()).prop_map(|(e, s)| if s {
            10f64.powf(e)
        } else {
            -10f64.powf(e)
        }),
        (-12.0f64..-6.0, any::<bool>())
            .prop_map(|(e, s)| PI + if s { 10f64.powf(e) } else { -10f64.powf(e) }),
        (-12.0f64..-6.0).prop_map(|e| TAU - 10f64.powf(e)),
        -PI..=PI,
    ];
    (
        turn,
        -extent..=extent,
        -extent..=extent,
        0u8..3,
        -12.0f64..-6.0,
        any::<bool>(),
    )
        .prop_map(move |(th, x, y, line, e, s)| {
            let nudge = radius * if s { 10f64.powf(e) } else { -10f64.powf(e) };
            let t = th.rem_euclid(TAU);
            match line {
                0 => Pose2::new(x, y, th),
                1 => Pose2::new(radius * (t.cos() - 1.0) + nudge, y, th),
                _ => {
                    let (sn, c) = t.sin_cos();
                    if sn.abs() < 1e-9 {
                        return Pose2::new(x, y + nudge, th);
                    }
                    let y0 = if t < PI {
                        radius * (t / 2.0).tan()
                    } else {
                        -radius * (PI - t / 2.0).tan()
                    };
                    // Keep the goal within reach when cot θ is huge (θ a hair off 0 or π).
                    // (Near θ = π the line itself runs off to infinity: then any position.)
                    let x = x * sn.abs();
                    let on_line = y0 - x * c / sn + nudge;
                    if on_line.abs() > 2.0 * extent {
                        return Pose2::new(x, y, th);
                    }
                    Pose2::new(x, on_line, th)
                }
            }
        })
}

/// A speed (m/s or rad/s) log-uniform from `max`·1e-6 to `max`, either sign, or exactly 0.
pub fn signed_speed(max: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        9 => (-6.0f64..=0.0, any::<bool>()).prop_map(move |(e, s)| {
            let v = max * 10f64.powf(e);
            if s { v } else { -v }
        }),
    ]
}

/// The number of cases a property test runs: `PROPTEST_CASES` if set (as
/// `cargo xtask proptest` does), else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
