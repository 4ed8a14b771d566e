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

/// The number of cases a property test runs: `PROPTEST_CASES` if set (as
/// `cargo xtask proptest` does), else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
