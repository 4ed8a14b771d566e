//! Arbitrary numbers (NaN, infinities, zero, subnormal, huge) through every validating
//! constructor of core-types: the error kind says what was wrong, and a value accepted is
//! the value given. `PROPTEST_CASES` raises the count (`cargo xtask proptest`).

use graspless_core_types::strategies::{any_f64, cases};
use graspless_core_types::{
    ensure_finite, FrictionCoefficient, Length, Mass, Pose2, Positive, QuantityError, Speed, Twist2,
};
use proptest::prelude::*;

fn kind_ok(r: Result<f64, QuantityError>, v: f64) -> Result<(), TestCaseError> {
    match r {
        Ok(x) => prop_assert!(v.is_finite() && v > 0.0 && x == v),
        Err(QuantityError::NonFinite { .. }) => prop_assert!(!v.is_finite()),
        Err(QuantityError::NonPositive { .. }) => prop_assert!(v.is_finite() && v <= 0.0),
        #[allow(unreachable_patterns)]
        Err(e) => prop_assert!(false, "unexpected {:?}", e),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(512)))]

    #[test]
    fn positive_quantities_validate(v in any_f64()) {
        kind_ok(Positive::named("x", v).map(|q| q.get()), v)?;
        kind_ok(Mass::new(v).map(|q| q.get()), v)?;
        kind_ok(Length::new(v).map(|q| q.get()), v)?;
        kind_ok(Speed::new(v).map(|q| q.get()), v)?;
        kind_ok(FrictionCoefficient::new(v).map(|q| q.get()), v)?;
        prop_assert_eq!(ensure_finite("x", v).is_ok(), v.is_finite());
    }

    #[test]
    fn poses_and_twists_validate(a in any_f64(), b in any_f64(), c in any_f64()) {
        let all_finite = a.is_finite() && b.is_finite() && c.is_finite();
        match Pose2::try_new(a, b, c) {
            Ok(p) => prop_assert!(all_finite && p == Pose2::new(a, b, c)),
            Err(e) => prop_assert!(!all_finite && matches!(e, QuantityError::NonFinite { .. }), "{:?}", e),
        }
        match Twist2::try_new(a, b, c) {
            Ok(t) => prop_assert!(all_finite && t == Twist2::new(a, b, c)),
            Err(e) => prop_assert!(!all_finite && matches!(e, QuantityError::NonFinite { .. }), "{:?}", e),
        }
        prop_assert_eq!(Pose2::new(a, b, c).validate().is_ok(), all_finite);
    }
}
