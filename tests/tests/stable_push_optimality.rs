//! Theorem 2.2 checked numerically, not assumed: no alternating P/R sequence of up to five
//! segments reaches the goal faster than the planner (thesis §2.2, §2.3.4, ERRATA 5).
//!
//! # The brute force
//!
//! The control set is the one of eq. (2.6)/(2.52): `u ∈ {(1, 0), (0, 1)}`, so R turns only
//! counter-clockwise and P pushes only forward (every duration ≥ 0). For each alternating
//! sequence R, P, RP, PR, RPR, PRP, RPRP, PRPR, RPRPR, PRPRP and each winding `m ∈ {0, 1, 2}`
//! (total R turn `Φ + 2πm`, `Φ` the goal turn mod 2π), the search
//!
//! - grids the free durations (all R turns but the last, all P lengths but the last two),
//! - sets the last R turn from the orientation constraint and solves the two remaining
//!   unknowns (the last two P lengths, or the first turn and the push length for RPR) from
//!   the position constraint by Newton's method with a finite-difference Jacobian from
//!   several starts,
//! - keeps the feasible points (all durations ≥ 0, goal reached within 1e-9), and polishes
//!   the best ones by a pattern search.
//!
//! Endpoints come from composing the exact flows of the two vector fields written out here,
//! not from the planner. The search is also required to be sharp: it must find the
//! planner's time within 1e-6, so that "never beaten" is not vacuous.
//!
//! Cases: `PROPTEST_CASES` (default 24); `cargo xtask proptest` runs many more.

use graspless_core_types::strategies::cases;
use graspless_core_types::{angle::wrap_two_pi, strategies, Pose2};
use graspless_quasistatic_push::stable_push::{plan, Motion, PushPrimitives};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

const REL_TOL: f64 = 1e-6;

#[derive(Clone, Copy)]
struct Problem {
    start: [f64; 3],
    goal: [f64; 3],
    r: f64,
    w: f64,
    v: f64,
}

/// Exact flow of one segment: `amount` is the turn (rad) of R or the push length of P.
fn flow(p: &Problem, m: Motion, q: [f64; 3], amount: f64) -> [f64; 3] {
    let (s0, c0) = q[2].sin_cos();
    match m {
        Motion::P => [q[0] - amount * s0, q[1] + amount * c0, q[2]],
        Motion::R => {
            let th = q[2] + amount;
            let (s1, c1) = th.sin_cos();
            [q[0] + p.r * (c1 - c0), q[1] + p.r * (s1 - s0), th]
        }
    }
}

fn position_error(p: &Problem, seq: &[Motion], amounts: &[f64]) -> [f64; 2] {
    let mut q = p.start;
    for (m, a) in seq.iter().zip(amounts) {
        q = flow(p, *m, q, *a);
    }
    [q[0] - p.goal[0], q[1] - p.goal[1]]
}

fn time_of(p: &Problem, seq: &[Motion], amounts: &[f64]) -> f64 {
    seq.iter()
        .zip(amounts)
        .map(|(m, a)| match m {
            Motion::R => a / p.w,
            Motion::P => a / p.v,
        })
        .sum()
}

/// Newton / Gauss–Newton on the unknown entries `idx` of `amounts` for the 2 position
/// equations (finite-difference Jacobian). Returns the solved amounts if converged.
fn newton(
    p: &Problem,
    seq: &[Motion],
    mut amounts: Vec<f64>,
    idx: &[usize],
    scale: f64,
) -> Option<Vec<f64>> {
    for _ in 0..40 {
        let e = position_error(p, seq, &amounts);
        let norm = e[0].hypot(e[1]);
        if norm < 1e-12 * scale {
            return Some(amounts);
        }
        // Jacobian columns.
        let mut jac = [[0.0; 2]; 2];
        for (k, &i) in idx.iter().enumerate() {
            let h = 1e-7 * (1.0 + amounts[i].abs());
            let mut a = amounts.clone();
            a[i] += h;
            let e2 = position_error(p, seq, &a);
            jac[k] = [(e2[0] - e[0]) / h, (e2[1] - e[1]) / h];
        }
        match idx.len() {
            1 => {
                let j = jac[0];
                let jj = j[0] * j[0] + j[1] * j[1];
                if jj < 1e-300 {
                    return None;
                }
                let step = (j[0] * e[0] + j[1] * e[1]) / jj;
                amounts[idx[0]] -= step;
                if step.abs() < 1e-14 * (1.0 + amounts[idx[0]].abs()) {
                    break;
                }
            }
            _ => {
                let (a, b, c, d) = (jac[0][0], jac[1][0], jac[0][1], jac[1][1]);
                let det = a * d - b * c;
                if det.abs() < 1e-14 {
                    return None;
                }
                let s0 = (d * e[0] - b * e[1]) / det;
                let s1 = (-c * e[0] + a * e[1]) / det;
                amounts[idx[0]] -= s0;
                amounts[idx[1]] -= s1;
            }
        }
        if amounts.iter().any(|x| !x.is_finite()) {
            return None;
        }
    }
    let e = position_error(p, seq, &amounts);
    (e[0].hypot(e[1]) < 1e-10 * scale).then_some(amounts)
}

/// Feasible (all ≥ 0 within 1e-10, goal reached within 1e-9) → its time.
fn feasible_time(p: &Problem, seq: &[Motion], amounts: &mut [f64], scale: f64) -> Option<f64> {
    if amounts.iter().any(|a| a.is_nan() || *a < -1e-10) {
        return None;
    }
    for a in amounts.iter_mut() {
        *a = a.max(0.0);
    }
    let e = position_error(p, seq, amounts);
    (e[0].hypot(e[1]) < 1e-9 * scale).then(|| time_of(p, seq, amounts))
}

fn alternating(k: usize, first: Motion) -> Vec<Motion> {
    (0..k)
        .map(|i| match (first, i % 2) {
            (Motion::R, 0) | (Motion::P, 1) => Motion::R,
            _ => Motion::P,
        })
        .collect()
}

/// Minimises `f` from `x0` by a compass search with steps halving to `1e-13`.
fn pattern_search(f: &dyn Fn(&[f64]) -> f64, x0: Vec<f64>, step0: f64) -> f64 {
    let mut x = x0;
    let mut fx = f(&x);
    let mut step = step0;
    let mut iters = 0;
    while step > 1e-13 && iters < 5000 {
        iters += 1;
        let mut improved = false;
        for i in 0..x.len() {
            for dir in [1.0, -1.0] {
                let mut y = x.clone();
                y[i] += dir * step;
                let fy = f(&y);
                if fy < fx {
                    x = y;
                    fx = fy;
                    improved = true;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    fx
}

/// The fastest time the search finds for `seq` (any winding), or `INFINITY`.
fn search_sequence(p: &Problem, seq: &[Motion], upper: f64) -> f64 {
    let n_r = seq.iter().filter(|m| **m == Motion::R).count();
    let r_idx: Vec<usize> = (0..seq.len()).filter(|&i| seq[i] == Motion::R).collect();
    let p_idx: Vec<usize> = (0..seq.len()).filter(|&i| seq[i] == Motion::P).collect();
    let phi = wrap_two_pi(p.goal[2] - p.start[2]);
    let dist = (p.goal[0] - p.start[0]).hypot(p.goal[1] - p.start[1]);
    let scale = p.r + dist;
    let mut best = f64::INFINITY;
    let windings: &[usize] = if n_r == 0 { &[0] } else { &[0, 1, 2] };
    for &m in windings {
        let total = if n_r == 0 {
            if phi > 1e-12 && phi < TAU - 1e-12 {
                continue;
            }
            0.0
        } else {
            phi + TAU * m as f64
        };
        // Free variables: R turns but the last, P lengths but the last two.
        let free_r = &r_idx[..n_r.saturating_sub(1)];
        let free_p: &[usize] = if p_idx.len() > 2 {
            &p_idx[..p_idx.len() - 2]
        } else {
            &[]
        };
        let unknown: Vec<usize> = match p_idx.len() {
            0 => vec![],
            1 if n_r == 2 => vec![r_idx[0], p_idx[0]], // RPR: first turn and push length
            1 => vec![p_idx[0]],
            n => p_idx[n - 2..].to_vec(),
        };
        let free: Vec<usize> = free_r
            .iter()
            .chain(free_p)
            .copied()
            .filter(|i| !unknown.contains(i))
            .collect();
        let last_r = r_idx.last().copied();
        // Completes the free values into a feasible solution.
        let complete = |fv: &[f64], starts: &[Vec<f64>]| -> f64 {
            let mut best_t = f64::INFINITY;
            for s in starts {
                let mut a = vec![0.0; seq.len()];
                for (k, &i) in free.iter().enumerate() {
                    a[i] = fv[k];
                }
                for (k, &i) in unknown.iter().enumerate() {
                    a[i] = s[k];
                }
                let set_last = |a: &mut Vec<f64>| {
                    if let Some(l) = last_r {
                        let others: f64 = r_idx.iter().filter(|&&i| i != l).map(|&i| a[i]).sum();
                        a[l] = total - others;
                    }
                };
                set_last(&mut a);
                let solved = if unknown.is_empty() {
                    Some(a)
                } else if unknown.len() == 2 && unknown.contains(&r_idx[0]) && last_r.is_some() {
                    // RPR: the last turn depends on the first; fold it into the residual.
                    let seq2 = seq.to_vec();
                    newton_rpr(p, &seq2, a, total, scale)
                } else {
                    newton(p, seq, a, &unknown, scale)
                };
                if let Some(mut a) = solved {
                    if let Some(t) = feasible_time(p, seq, &mut a, scale) {
                        best_t = best_t.min(t);
                    }
                }
            }
            best_t
        };
        let length_guess = dist + 2.0 * p.r;
        let starts: Vec<Vec<f64>> = match unknown.len() {
            0 => vec![vec![]],
            1 => vec![vec![length_guess]],
            _ if n_r == 2 && p_idx.len() == 1 => (0..16)
                .map(|k| vec![total * (k as f64 + 0.5) / 16.0, length_guess])
                .collect(),
            _ => vec![vec![length_guess, length_guess]],
        };
        if free.is_empty() {
            best = best.min(complete(&[], &starts));
            continue;
        }
        // Grid the free variables: turns in [0, total], lengths in [0, v·upper].
        let l_max = p.v * upper.min(1e6);
        let range = |i: usize| if seq[i] == Motion::R { total } else { l_max };
        let n = if free.len() == 1 { 160 } else { 48 };
        let mut pts: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut idx = vec![0usize; free.len()];
        loop {
            let fv: Vec<f64> = idx
                .iter()
                .zip(&free)
                .map(|(&k, &i)| range(i) * k as f64 / (n - 1) as f64)
                .collect();
            let t = complete(&fv, &starts);
            if t.is_finite() {
                pts.push((t, fv));
            }
            // Next grid index.
            let mut d = 0;
            while d < idx.len() {
                idx[d] += 1;
                if idx[d] < n {
                    break;
                }
                idx[d] = 0;
                d += 1;
            }
            if d == idx.len() {
                break;
            }
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, fv) in pts.iter().take(3) {
            best = best.min(*t);
            let step = free
                .iter()
                .map(|&i| range(i) / (n - 1) as f64)
                .fold(0.0, f64::max);
            let f = |x: &[f64]| complete(x, &starts);
            best = best.min(pattern_search(&f, fv.clone(), step));
        }
    }
    best
}

/// Newton for RPR on (first turn, push length), with the last turn = total − first.
fn newton_rpr(
    p: &Problem,
    seq: &[Motion],
    mut a: Vec<f64>,
    total: f64,
    scale: f64,
) -> Option<Vec<f64>> {
    let res = |a0: f64, l: f64| position_error(p, seq, &[a0, l, total - a0]);
    for _ in 0..60 {
        let e = res(a[0], a[1]);
        if e[0].hypot(e[1]) < 1e-12 * scale {
            a[2] = total - a[0];
            return Some(a);
        }
        let h0 = 1e-7;
        let h1 = 1e-7 * (1.0 + a[1].abs());
        let ea = res(a[0] + h0, a[1]);
        let el = res(a[0], a[1] + h1);
        let (j00, j10) = ((ea[0] - e[0]) / h0, (ea[1] - e[1]) / h0);
        let (j01, j11) = ((el[0] - e[0]) / h1, (el[1] - e[1]) / h1);
        let det = j00 * j11 - j01 * j10;
        if det.abs() < 1e-14 {
            return None;
        }
        a[0] -= (j11 * e[0] - j01 * e[1]) / det;
        a[1] -= (-j10 * e[0] + j00 * e[1]) / det;
        if !(a[0].is_finite() && a[1].is_finite()) {
            return None;
        }
    }
    a[2] = total - a[0];
    let e = position_error(p, seq, &a);
    (e[0].hypot(e[1]) < 1e-10 * scale).then_some(a)
}

/// Best time per sequence length class: (≤ 3 segments, 4–5 segments).
fn brute_force(p: &Problem) -> (f64, f64) {
    let mut short = f64::INFINITY;
    for k in 1..=3 {
        for first in [Motion::R, Motion::P] {
            short = short.min(search_sequence(p, &alternating(k, first), f64::INFINITY));
        }
    }
    let mut long = f64::INFINITY;
    for k in 4..=5 {
        for first in [Motion::R, Motion::P] {
            long = long.min(search_sequence(p, &alternating(k, first), short));
        }
    }
    (short, long)
}

fn check(start: Pose2, goal: Pose2, prims: PushPrimitives) -> Result<(), TestCaseError> {
    let planned = plan(&start, &goal, &prims).expect("valid input");
    let p = Problem {
        start: start.to_array(),
        goal: goal.to_array(),
        r: prims.radius,
        w: prims.omega,
        v: prims.speed,
    };
    let (short, long) = brute_force(&p);
    let searched = short.min(long);
    let t = planned.total_time;
    prop_assert!(
        t <= searched * (1.0 + REL_TOL),
        "search beat the planner: {searched} < {t} ({}), long {long}",
        planned.sequence
    );
    prop_assert!(
        searched <= t * (1.0 + REL_TOL),
        "search not sharp: found {searched}, planner {t} ({})",
        planned.sequence
    );
    prop_assert!(
        long.is_nan() || long >= t * (1.0 - REL_TOL),
        "a 4–5 segment sequence beat the plan"
    );
    Ok(())
}

fn primitives() -> impl Strategy<Value = PushPrimitives> {
    (0.2f64..2.0, 0.3f64..3.0, 0.2f64..3.0)
        .prop_map(|(r, w, v)| PushPrimitives::new(r, w, v).expect("positive"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    #[test]
    fn planner_is_never_beaten_by_brute_force(
        start in strategies::pose(4.0),
        goal in strategies::pose(4.0),
        prims in primitives(),
    ) {
        check(start, goal, prims)?;
    }
}

/// The thesis's cases (r = ω = v = 1) and a PRP-optimal goal with general primitives.
#[test]
fn thesis_cases_are_optimal_against_brute_force() {
    let u = PushPrimitives::UNIT;
    for goal in [
        Pose2::new(5.0, 0.0, 1.5 * PI),
        Pose2::new(5.0, 5.0, PI / 2.0),
        Pose2::new(-2.3, -2.7, 1.75 * PI),
    ] {
        check(Pose2::IDENTITY, goal, u).unwrap();
    }
    let prims = PushPrimitives::new(0.5, 2.0, 0.7).unwrap();
    let start = Pose2::new(1.0, 1.0, 0.4);
    let goal = start.compose(&Pose2::new(2.0, 1.0, 1.5 * PI));
    assert_eq!(plan(&start, &goal, &prims).unwrap().sequence, "PRP");
    check(start, goal, prims).unwrap();
}
