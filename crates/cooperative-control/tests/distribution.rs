//! Force distribution by clarabel: random feasible wrenches give forces that produce them
//! within the cones (checked here from the contacts' geometry, not the distributor's report);
//! wrenches no cone force can produce give the typed infeasibility, or the least-violation
//! forces on request.

use graspless_cooperative_control::{
    ContactForces, ControlError, DistributionSettings, ForceDistributor, InfeasiblePolicy,
    Objective, PointContact,
};
use graspless_core_types::strategies::cases;
use graspless_core_types::Wrench2;
use nalgebra::{DMatrix, Vector2};
use proptest::prelude::*;

/// The distributor for `cs` (the contact layer builds its wrench matrix and cone rows).
fn distributor(
    cs: &[([f64; 2], [f64; 2], f64)],
    settings: DistributionSettings,
) -> Result<ForceDistributor, ControlError> {
    let contacts: Vec<PointContact> = cs
        .iter()
        .map(|(p, n, mu)| PointContact {
            point: Vector2::from(*p),
            normal: Vector2::from(*n),
            mu: *mu,
        })
        .collect();
    ForceDistributor::new(&contacts, 0.1, settings)
}

fn wr(w: [f64; 3]) -> Wrench2 {
    Wrench2::new(w[0], w[1], w[2])
}

/// (points, inward normals, μ) of N contacts on a unit-ish part.
fn contacts(min: usize, max: usize) -> impl Strategy<Value = Vec<([f64; 2], [f64; 2], f64)>> {
    proptest::collection::vec(
        (
            (-0.1..0.1f64, -0.1..0.1f64),
            0.0..std::f64::consts::TAU,
            0.0..1.0f64,
        )
            .prop_map(|((x, y), a, mu)| ([x, y], [a.cos(), a.sin()], mu)),
        min..=max,
    )
}

/// Eq. (5.2) written out: columns (n, p × n) and (t, p × t), t = n turned +90°.
fn wrench_matrix(cs: &[([f64; 2], [f64; 2], f64)]) -> DMatrix<f64> {
    let mut w = DMatrix::zeros(3, 2 * cs.len());
    for (i, (p, n, _)) in cs.iter().enumerate() {
        let t = [-n[1], n[0]];
        for (k, d) in [n, &t].iter().enumerate() {
            w[(0, 2 * i + k)] = d[0];
            w[(1, 2 * i + k)] = d[1];
            w[(2, 2 * i + k)] = p[0] * d[1] - p[1] * d[0];
        }
    }
    w
}

fn check_forces(
    cs: &[([f64; 2], [f64; 2], f64)],
    f: &ContactForces,
    target: [f64; 3],
    scale: f64,
) -> Result<(), TestCaseError> {
    let w = wrench_matrix(cs);
    let got = &w * nalgebra::DVector::from_column_slice(&f.forces);
    for k in 0..3 {
        prop_assert!(
            (got[k] - target[k]).abs() <= 1e-6 * scale,
            "row {k}: {} vs {}",
            got[k],
            target[k]
        );
    }
    for (i, (_, _, mu)) in cs.iter().enumerate() {
        let (fnn, ft) = (f.forces[2 * i], f.forces[2 * i + 1]);
        prop_assert!(fnn >= -1e-7 * scale, "normal {fnn}");
        prop_assert!(
            ft.abs() <= mu * fnn + 1e-7 * scale,
            "cone |{ft}| > {mu} {fnn}"
        );
    }
    Ok(())
}

fn settings(minmax: bool, policy: InfeasiblePolicy) -> DistributionSettings {
    DistributionSettings {
        objective: if minmax {
            Objective::MinMax
        } else {
            Objective::Quadratic {
                weights: Vec::new(),
            }
        },
        infeasible: policy,
        ..DistributionSettings::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    #[test]
    fn feasible_wrenches_are_produced(
        cs in contacts(1, 4),
        raw in proptest::collection::vec((0.0..10.0f64, -1.0..1.0f64), 4),
        minmax in any::<bool>(),
    ) {
        // A wrench made by cone forces is feasible by construction.
        let u: Vec<f64> = cs.iter().zip(&raw).flat_map(|((_, _, mu), (fnn, s))| [*fnn, s * mu * fnn]).collect();
        let w = wrench_matrix(&cs) * nalgebra::DVector::from_column_slice(&u);
        let target = [w[0], w[1], w[2]];
        let d = distributor(&cs, settings(minmax, InfeasiblePolicy::Error)).unwrap();
        let f = d.distribute(&wr(target), None).unwrap();
        let scale = 1.0 + u.iter().map(|v| v.abs()).fold(0.0, f64::max);
        check_forces(&cs, &f, target, scale)?;
        prop_assert!(!f.least_violation);
        // Optimality against the constructing forces.
        if minmax {
            let gen_max = u.iter().step_by(2).cloned().fold(0.0, f64::max);
            prop_assert!(f.max_normal <= gen_max + 1e-6 * scale);
        } else {
            let gen: f64 = u.iter().map(|v| v * v).sum();
            let got: f64 = f.forces.iter().map(|v| v * v).sum();
            prop_assert!(got <= gen * (1.0 + 1e-6) + 1e-9);
        }
    }

    /// The distributor keeps one solver and only updates its data between calls; a clone
    /// builds its own on first use. Tick after tick — feasible and (likely) infeasible wrenches,
    /// with and without the previous forces, both objectives, with smoothing and a force
    /// limit — the kept solver must answer what the fresh one answers: the same
    /// infeasibility, forces that produce the wrench within the cones, and the same optimal
    /// value (unless one side's solver fails, see below). (Not the same forces: clarabel's relative gap 1e-8 on objectives of order 10³ N²
    /// lets two solvers' forces differ by ~1e-3 N even where the optimum is unique.)
    #[test]
    fn kept_solver_matches_a_fresh_one(
        cs in contacts(2, 4),
        ticks in proptest::collection::vec(
            (proptest::collection::vec((0.0..10.0f64, -1.0..1.0f64), 4), any::<bool>(), any::<bool>()),
            6,
        ),
        minmax in any::<bool>(),
        smoothing in prop_oneof![Just(0.0), 0.1..1.0f64],
        limit in prop_oneof![Just(None), (20.0..40.0f64).prop_map(Some)],
    ) {
        let mut s = settings(minmax, InfeasiblePolicy::Error);
        s.smoothing = smoothing;
        s.force_limit = limit;
        let d = distributor(&cs, s).unwrap();
        let mut prev: Option<Vec<f64>> = None;
        for (raw, pull, use_prev) in &ticks {
            let u: Vec<f64> = cs.iter().zip(raw).flat_map(|((_, _, mu), (fnn, s))| [*fnn, s * mu * fnn]).collect();
            let w = wrench_matrix(&cs) * nalgebra::DVector::from_column_slice(&u);
            let sign = if *pull { -1.0 } else { 1.0 };
            let target = [sign * w[0], sign * w[1], sign * w[2]];
            let p = if *use_prev { prev.as_deref() } else { None };
            let kept = d.distribute(&wr(target), p);
            let fresh = d.clone().distribute(&wr(target), p);
            match (&kept, &fresh) {
                (Ok(k), Ok(f)) => {
                    let scale = 1.0 + u.iter().chain(&k.forces).map(|v| v.abs()).fold(0.0, f64::max);
                    check_forces(&cs, k, target, scale)?;
                    // The objective, with the smoothing term when it applies.
                    let objective = |f: &ContactForces| {
                        let base = if minmax {
                            f.max_normal
                        } else {
                            0.5 * f.forces.iter().map(|v| v * v).sum::<f64>()
                        };
                        base + p.map_or(0.0, |p| {
                            0.5 * smoothing * f.forces.iter().zip(p).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
                        })
                    };
                    let (ok, of) = (objective(k), objective(f));
                    prop_assert!((ok - of).abs() <= 1e-6 * (1.0 + of.abs()), "objective {ok} kept vs {of} fresh");
                    prev = Some(k.forces.clone());
                }
                // A solver failure on one side (clarabel's own defaults, which both fall back
                // to, can run out of iterations on near-degenerate random contacts; the two
                // equilibrations differ): the other side's forces must still be right.
                (Ok(one), Err(ControlError::Solver(_))) | (Err(ControlError::Solver(_)), Ok(one)) => {
                    let scale = 1.0 + u.iter().chain(&one.forces).map(|v| v.abs()).fold(0.0, f64::max);
                    check_forces(&cs, one, target, scale)?;
                    prev = Some(one.forces.clone());
                }
                // Both refuse: each with the typed infeasibility or a solver failure, and the
                // infeasibility only for a pulled wrench (an unpulled one is made of cone
                // forces of at most 10·√2 N, within every force limit drawn: feasible).
                (Err(a), Err(b)) => {
                    for e in [a, b] {
                        let infeasible = matches!(e, ControlError::Infeasible { .. });
                        prop_assert!(
                            infeasible || matches!(e, ControlError::Solver(_)),
                            "refused with {e:?}"
                        );
                        prop_assert!(*pull || !infeasible, "a feasible wrench refused: {e:?}");
                    }
                }
                _ => prop_assert!(false, "kept {kept:?} vs fresh {fresh:?}"),
            }
        }
    }

    #[test]
    fn pulling_is_infeasible(
        cs in contacts(1, 1),
        fnn in 0.5..10.0f64,
        s in -1.0..1.0f64,
        minmax in any::<bool>(),
    ) {
        // One contact: −W u for a cone force u with Fⁿ > 0 needs Fⁿ < 0.
        let mu = cs[0].2;
        let w = wrench_matrix(&cs) * nalgebra::DVector::from_vec(vec![fnn, s * mu * fnn]);
        let target = [-w[0], -w[1], -w[2]];
        let d = distributor(&cs, settings(minmax, InfeasiblePolicy::Error)).unwrap();
        let infeasible = matches!(d.distribute(&wr(target), None), Err(ControlError::Infeasible { .. }));
        prop_assert!(infeasible);
        // On request: least violation, within the cone, and no better than doing nothing
        // (the zero force leaves the whole wrench as violation).
        let d = distributor(&cs, settings(minmax, InfeasiblePolicy::LeastViolation)).unwrap();
        let f = d.distribute(&wr(target), None).unwrap();
        prop_assert!(f.least_violation);
        prop_assert!(f.cone_violation <= 1e-6 * fnn);
        let norm = |v: Wrench2| (v.fx * v.fx + v.fy * v.fy + v.torque * v.torque / 0.01).sqrt();
        prop_assert!(norm(f.violation) <= norm(wr(target)) * (1.0 + 1e-6));
    }

    #[test]
    fn upward_pushers_cannot_pull_down(
        n in 2usize..4,
        angles in proptest::collection::vec(-0.3..0.3f64, 4),
        fy in -10.0..-0.1f64,
    ) {
        // Normals within 0.3 rad of +y, μ = 0.2: every cone edge points up, Fy < 0 is out.
        let cs: Vec<_> = (0..n).map(|i| ([0.02 * i as f64, -0.05], [-angles[i].sin(), angles[i].cos()], 0.2)).collect();
        let d = distributor(&cs, settings(true, InfeasiblePolicy::Error)).unwrap();
        let infeasible = matches!(d.distribute(&wr([0.0, fy, 0.0]), None), Err(ControlError::Infeasible { .. }));
        prop_assert!(infeasible);
    }

    #[test]
    fn bad_input_is_typed(v in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0)]) {
        let one = |mu: f64| [([0.0, 0.0], [1.0, 0.0], mu)];
        prop_assert!(distributor(&one(v), DistributionSettings::default()).is_err());
        let s = DistributionSettings { force_limit: Some(v), ..DistributionSettings::default() };
        let refused = matches!(distributor(&one(0.5), s), Err(ControlError::InvalidSetting { .. }));
        prop_assert!(refused);
        let d = distributor(&one(0.5), DistributionSettings::default()).unwrap();
        if !v.is_finite() {
            let refused = matches!(d.distribute(&wr([v, 0.0, 0.0]), None), Err(ControlError::InvalidSetting { .. }));
            prop_assert!(refused);
        }
    }
}

#[test]
fn force_limit_is_respected_or_reported() {
    // Two opposed pushers along x: fx = 5 needs Fⁿ₁ − Fⁿ₂ = 5.
    let cs = vec![
        ([-0.05, 0.0], [1.0, 0.0], 0.5),
        ([0.05, 0.0], [-1.0, 0.0], 0.5),
    ];
    let limited = |limit: f64, policy| {
        distributor(
            &cs,
            DistributionSettings {
                force_limit: Some(limit),
                infeasible: policy,
                ..DistributionSettings::default()
            },
        )
        .unwrap()
    };
    let f = limited(10.0, InfeasiblePolicy::Error)
        .distribute(&wr([5.0, 0.0, 0.0]), None)
        .unwrap();
    assert!((f.forces[0] - 5.0).abs() < 1e-6 && f.forces[2].abs() < 1e-6);
    assert!(matches!(
        limited(3.0, InfeasiblePolicy::Error).distribute(&wr([5.0, 0.0, 0.0]), None),
        Err(ControlError::Infeasible { .. })
    ));
    let f = limited(3.0, InfeasiblePolicy::LeastViolation)
        .distribute(&wr([5.0, 0.0, 0.0]), None)
        .unwrap();
    assert!(f.least_violation && f.at_limit);
    assert!((f.achieved.fx - 3.0).abs() < 1e-5 && (f.violation.fx - 2.0).abs() < 1e-5);
}

#[test]
fn smoothing_pulls_towards_the_previous_forces() {
    // Three pushers with a redundant direction: the smoothing term picks the solution nearest
    // the previous forces.
    let s3 = 3f64.sqrt() / 2.0;
    let cs = vec![
        ([0.0, -0.05], [0.0, 1.0], 0.3),
        ([0.043, 0.025], [-s3, -0.5], 0.3),
        ([-0.043, 0.025], [s3, -0.5], 0.3),
    ];
    let make = |smoothing| {
        distributor(
            &cs,
            DistributionSettings {
                objective: Objective::Quadratic {
                    weights: Vec::new(),
                },
                smoothing,
                ..DistributionSettings::default()
            },
        )
        .unwrap()
    };
    let prev = vec![20.0, 0.0, 20.0, 0.0, 20.0, 0.0];
    let plain = make(0.0)
        .distribute(&wr([0.0, 1.0, 0.0]), Some(&prev))
        .unwrap();
    let smooth = make(10.0)
        .distribute(&wr([0.0, 1.0, 0.0]), Some(&prev))
        .unwrap();
    let dist = |f: &ContactForces| {
        f.forces
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
    };
    assert!(
        dist(&smooth) < 0.5 * dist(&plain),
        "{} vs {}",
        dist(&smooth),
        dist(&plain)
    );
    check_forces(&cs, &smooth, [0.0, 1.0, 0.0], 20.0).unwrap();
}
