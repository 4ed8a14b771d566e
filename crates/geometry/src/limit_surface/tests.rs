//! Limit surfaces: the three models against the exact integral and each other, the table's
//! linearity in the pressure, and typed refusals.

use super::*;
use crate::density::Region;
use crate::{Part, SupportModel};
use nalgebra::Vector2;

fn rectangle() -> Part {
    Part::polygon(
        &[
            [-0.045, -0.03],
            [0.045, -0.03],
            [0.045, 0.03],
            [-0.045, 0.03],
        ],
        10.0,
    )
    .unwrap()
}

fn exact(part: &Part) -> ExactLimitSurface {
    ExactLimitSurface::new(part, &SupportModel::new(0.3, 9.8).unwrap()).unwrap()
}

fn twists() -> Vec<Twist2> {
    (0..40)
        .map(|k| {
            let a = 0.37 * k as f64;
            Twist2::new(a.cos() * 0.1, a.sin() * 0.1, 3.0 * (0.7 * a).sin())
        })
        .collect()
}

/// Every model is odd, homogeneous of degree 0 and dissipative.
#[test]
fn odd_homogeneous_dissipative() {
    let part = rectangle();
    let e = exact(&part);
    let t = TabulatedLimitSurface::new(&e, 32).unwrap();
    let el = EllipsoidLimitSurface::fit(&e, 10).unwrap();
    let models: [&dyn LimitSurface; 3] = [&e, &t, &el];
    for m in models {
        for xi in twists() {
            let w = m.load(&xi);
            let neg = m.load(&Twist2::new(-xi.vx, -xi.vy, -xi.omega));
            let big = m.load(&Twist2::new(7.0 * xi.vx, 7.0 * xi.vy, 7.0 * xi.omega));
            assert!((w + neg).force().norm() < 1e-9 && (w.torque + neg.torque).abs() < 1e-9);
            assert!((w - big).force().norm() < 1e-9 && (w.torque - big.torque).abs() < 1e-9);
            assert!(w.power(&xi) < 0.0);
        }
        assert_eq!(m.load(&Twist2::ZERO), Wrench2::ZERO);
        assert!(m.load(&Twist2::new(f64::NAN, 0.0, 0.0)).fx.is_nan());
    }
}

/// The table is within its stated error of the exact surface, and the error shrinks with
/// the resolution.
#[test]
fn table_error_is_stated_and_shrinks() {
    let part = rectangle();
    let e = exact(&part);
    let coarse = TabulatedLimitSurface::new(&e, 16).unwrap();
    let fine = TabulatedLimitSurface::new(&e, 64).unwrap();
    assert!(
        fine.max_error() < 0.2 * coarse.max_error(),
        "{} {}",
        fine.max_error(),
        coarse.max_error()
    );
    assert!(fine.max_error() < 5e-4, "{}", fine.max_error());
    for xi in twists() {
        let d = (fine.load(&xi) - e.load(&xi)).force().norm() / e.force_limit();
        assert!(d < 2.0 * fine.max_error(), "{d}");
    }
}

/// Tables are linear in the pressure: the table of `p₁ + 2 p₂` is `T₁ + 2 T₂`.
#[test]
fn tables_combine_linearly() {
    let part = rectangle();
    let b = part.boundary().clone();
    let one = Region::new(b.clone(), 1.0, Vector2::zeros());
    let slope = Region::new(b.clone(), 1.0, Vector2::new(5.0, 0.0));
    let sum = Region::new(b, 3.0, Vector2::new(10.0, 0.0));
    let table = |r: Region| {
        TabulatedLimitSurface::new(
            &ExactLimitSurface::from_regions(&part, vec![r], 1.0).unwrap(),
            32,
        )
        .unwrap()
    };
    let (t1, t2, t3) = (table(one), table(slope), table(sum));
    let c = TabulatedLimitSurface::combine(&[(1.0, &t1), (2.0, &t2)]).unwrap();
    assert!((c.force_limit() - t3.force_limit()).abs() < 1e-9 * t3.force_limit());
    for xi in twists() {
        assert!((c.load(&xi) - t3.load(&xi)).force().norm() < 1e-9 * t3.force_limit());
    }
    // The pressure's gradient moves the friction's centre: a pure spin meets a force.
    assert!(t2.load(&Twist2::new(0.0, 0.0, 1.0)).force().norm() > 1e-3 * t2.force_limit());
}

/// For a disk the fitted ellipsoid is the circular one: equal force axes, no coupling.
#[test]
fn disk_ellipsoid_is_symmetric() {
    let e = exact(&Part::disk(0.05, 10.0).unwrap());
    let el = EllipsoidLimitSurface::fit(&e, 16).unwrap();
    let a = el.inverse_matrix();
    assert!((a[(0, 0)] - a[(1, 1)]).abs() < 1e-3 * a[(0, 0)], "{a}");
    assert!(
        a[(0, 1)].abs() < 1e-3 * a[(0, 0)] && a[(0, 2)].abs() < 1e-3 * a[(0, 0)],
        "{a}"
    );
    assert!(el.max_error() < 0.2);
}

#[test]
fn refusals() {
    let part = rectangle();
    let e = exact(&part);
    assert!(matches!(
        TabulatedLimitSurface::new(&e, 3),
        Err(LimitSurfaceError::Resolution { .. })
    ));
    assert!(TabulatedLimitSurface::new(&e, 513).is_err());
    assert!(EllipsoidLimitSurface::fit(&e, 2).is_err());
    let b = part.boundary().clone();
    let negative = Region::new(b.clone(), -1.0, Vector2::zeros());
    assert!(ExactLimitSurface::from_regions(&part, vec![negative], 1.0).is_err());
    let ok = Region::new(b, 1.0, Vector2::zeros());
    assert!(ExactLimitSurface::from_regions(&part, vec![ok.clone()], f64::NAN).is_err());
    assert!(ExactLimitSurface::from_regions(&part, Vec::new(), 0.3).is_err());
    let t16 = TabulatedLimitSurface::new(&e, 16).unwrap();
    let t8 = TabulatedLimitSurface::new(&e, 8).unwrap();
    assert!(matches!(
        TabulatedLimitSurface::combine(&[(1.0, &t16), (1.0, &t8)]),
        Err(LimitSurfaceError::Combine(_))
    ));
    assert!(TabulatedLimitSurface::combine(&[]).is_err());
    assert!(TabulatedLimitSurface::combine(&[(f64::NAN, &t16)]).is_err());
    assert!(matches!(
        TabulatedLimitSurface::combine(&[(1.0, &t16), (-1.0, &t16)]),
        Err(LimitSurfaceError::Degenerate(_))
    ));
}

/// A table resolution or an ellipsoid sample count above its ceiling is too much work
/// (refused before any sampling); below its minimum, a resolution error.
#[test]
fn resolutions_above_their_ceilings_are_too_much_work() {
    let e = exact(&rectangle());
    let over = TabulatedLimitSurface::MAX_RESOLUTION + 1;
    let t = TabulatedLimitSurface::new(&e, over).unwrap_err();
    assert_eq!(
        t,
        LimitSurfaceError::TooMuchWork {
            what: "limit-surface table resolution",
            value: over as f64,
            ceiling: TabulatedLimitSurface::MAX_RESOLUTION as f64,
        }
    );
    assert_eq!(
        t.work_ceiling(),
        Some(graspless_core_types::WorkCeiling::asked(
            "limit-surface table resolution",
            513.0,
            512.0
        ))
    );
    let f = EllipsoidLimitSurface::fit(&e, 101).unwrap_err();
    assert!(
        matches!(f, LimitSurfaceError::TooMuchWork { value, ceiling, .. } if (value, ceiling) == (101.0, 100.0)),
        "{f:?}"
    );
    let below = EllipsoidLimitSurface::fit(&e, 2).unwrap_err();
    assert!(matches!(below, LimitSurfaceError::Resolution { .. }));
    assert_eq!(below.work_ceiling(), None);
}
