//! Orientation sequences (§3.5.1–3.5.2) and the bounded search over them.
//!
//! A candidate is a list of reorientations `θ_n(1..J)`. For it, the equilibrium pushes are
//! optimal by Theorem 3.4 (the net motions of the non-equilibrium pushes depend only on the
//! orientations, eq. (3.25), so the goal offset `b` of eq. (3.48) is fixed by the list). The
//! cost is the total finger travel plus the set-up cost per push.
//!
//! The search enumerates, for the main direction CCW and CW: `r = 0 … max_reversals`
//! opposite pushes first (all of one angle from a grid of `angle_grid` values over the usable
//! basin), then `J = J_min … J_min + extra_pushes` main pushes (3.35) whose angles follow one
//! of three patterns — the thesis's (3.36)–(3.37) (largest first, remainder last), remainder
//! first, or equal — and refines the cheapest by coordinate descent on the angles. When the
//! basin is usable on one side only (no reversal pushes, one main direction), the main total
//! is also tried one full turn larger (Theorem 3.1's proof, 2π periodicity; see
//! `full_turns`). The result is optimal over that family (and locally in the angles), not
//! globally.
//!
//! The thesis's procedure (Fig. 3.12) is the subset: `r ∈ {0, 1}` with the reversal at its
//! largest angle, `J = J_min`, the thesis's pattern; its cheapest feasible member is reported
//! by [`super::FencePlanner::thesis_plan`].

use std::f64::consts::TAU;

/// The main direction of a sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Main {
    Ccw,
    Cw,
}

/// Bounds of one side of the usable basin (magnitudes, rad).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Usable {
    pub ccw: f64,
    pub cw: f64,
}

/// Patterns of `J` main angles summing to `total`, each in `(0, max]`.
fn patterns(total: f64, j: usize, max: f64) -> Vec<Vec<f64>> {
    if j == 0 {
        return if total.abs() < 1e-12 {
            vec![Vec::new()]
        } else {
            Vec::new()
        };
    }
    let mut out = Vec::new();
    let rem = total - (j - 1) as f64 * max;
    if rem > 1e-6 && rem <= max + 1e-12 {
        let mut a = vec![max; j - 1];
        a.push(rem.min(max));
        out.push(a.clone());
        a.rotate_right(1);
        out.push(a);
    }
    let eq = total / j as f64;
    if eq > 1e-6 && eq <= max + 1e-12 {
        out.push(vec![eq.min(max); j]);
    }
    out.dedup();
    out
}

/// The fewest main pushes for `total` (3.35), 0 for no turn.
fn j_min(total: f64, max: f64) -> usize {
    if total <= 1e-12 {
        0
    } else {
        (total / max - 1e-9).ceil().max(1.0) as usize
    }
}

/// The total turn of the main sequence for a CCW turn `delta ∈ [0, 2π)` (3.32)–(3.33).
fn main_total(main: Main, delta: f64) -> f64 {
    match main {
        Main::Ccw => delta,
        Main::Cw => {
            if delta <= 1e-12 {
                TAU
            } else {
                TAU - delta
            }
        }
    }
}

/// Signed angle lists of the thesis's procedure: CCW, CW, CW-CCW, CCW-CW with (3.35)–(3.37)
/// and one reversal push at its largest angle.
pub(crate) fn thesis_candidates(delta: f64, u: Usable) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for main in [Main::Ccw, Main::Cw] {
        let (mmax, rmax, sign) = match main {
            Main::Ccw => (u.ccw, u.cw, 1.0),
            Main::Cw => (u.cw, u.ccw, -1.0),
        };
        if mmax <= 0.0 {
            continue;
        }
        for r in 0..=1usize {
            if r == 1 && rmax <= 0.0 {
                continue;
            }
            let alpha = if r == 1 { rmax } else { 0.0 };
            let total = main_total(main, delta) + alpha;
            let j = j_min(total, mmax);
            if let Some(p) = patterns(total, j, mmax).into_iter().next() {
                let mut seq: Vec<f64> = (0..r).map(|_| -sign * alpha).collect();
                seq.extend(p.iter().map(|a| sign * a));
                out.push(seq);
            }
        }
    }
    out
}

/// Extra full turns of the main sequence: one when the opposite side of the basin is not
/// usable, none otherwise.
///
/// Theorem 3.1's proof turns the part through the goal orientation "considering the 2π
/// periodicity" until the equilibrium-push directions sweep more than π. With both sides
/// usable, the CCW or the CW total (3.32)–(3.33) is at least π and reversal pushes close the
/// Δθ = π dead zone, so no full turn is needed. With one side only (the referee confirmed no
/// push on the other), the main total is Δθ (or 2π − Δθ) and its cone may miss the goal; a
/// total of Δθ + 2π sweeps the directions all the way round in steps no larger than the
/// usable basin (below π), so they positively span R² (Fig. 3.7): every goal position is
/// reachable.
fn full_turns(rmax: f64) -> usize {
    usize::from(rmax <= 0.0)
}

/// Every signed angle list of the search family (see the module doc).
pub(crate) fn search_candidates(
    delta: f64,
    u: Usable,
    extra: usize,
    max_rev: usize,
    grid: usize,
) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for main in [Main::Ccw, Main::Cw] {
        let (mmax, rmax, sign) = match main {
            Main::Ccw => (u.ccw, u.cw, 1.0),
            Main::Cw => (u.cw, u.ccw, -1.0),
        };
        if mmax <= 0.0 {
            continue;
        }
        for r in 0..=max_rev {
            let alphas: Vec<f64> = if r == 0 {
                vec![0.0]
            } else if rmax <= 0.0 {
                Vec::new()
            } else {
                (1..=grid).map(|k| rmax * k as f64 / grid as f64).collect()
            };
            for alpha in alphas {
                for turns in 0..=full_turns(rmax) {
                    let total = main_total(main, delta) + r as f64 * alpha + turns as f64 * TAU;
                    let j0 = j_min(total, mmax);
                    for j in j0..=j0 + extra {
                        for p in patterns(total, j, mmax) {
                            let mut seq: Vec<f64> = (0..r).map(|_| -sign * alpha).collect();
                            seq.extend(p.iter().map(|a| sign * a));
                            out.push(seq);
                        }
                    }
                }
            }
        }
    }
    out
}

/// Coordinate descent on a candidate's angles: moves turn between neighbouring pushes and
/// between each push and the last one (same sense: keeping the total; a reversal and a main
/// push: growing both), while
/// every angle stays in its usable range; accepts strict improvements of `cost`.
pub(crate) fn refine(
    seq: &[f64],
    u: Usable,
    sweeps: usize,
    mut cost: impl FnMut(&[f64]) -> Option<f64>,
) -> (Vec<f64>, f64) {
    let mut best = seq.to_vec();
    let Some(mut best_cost) = cost(&best) else {
        return (best, f64::INFINITY);
    };
    let in_range = |a: f64| {
        if a > 0.0 {
            a <= u.ccw + 1e-12
        } else {
            -a <= u.cw + 1e-12
        }
    };
    let mut step = 0.1;
    for _ in 0..sweeps {
        let n = best.len();
        for i in 0..n {
            // Neighbours and the last push: O(n) pairs per sweep.
            let mut js = vec![(i + 1) % n, n - 1];
            js.dedup();
            for j in js {
                if i == j {
                    continue;
                }
                for d in [step, -step] {
                    let mut t = best.clone();
                    let same = t[i].signum() == t[j].signum();
                    t[i] += d * t[i].signum();
                    if same {
                        t[j] -= d * t[j].signum();
                    } else {
                        // A reversal grows: the opposite push must make up for it.
                        t[j] += d * t[j].signum();
                    }
                    if t.iter().all(|&a| a.abs() > 1e-6 && in_range(a)) {
                        if let Some(c) = cost(&t) {
                            if c < best_cost - 1e-12 {
                                best = t;
                                best_cost = c;
                            }
                        }
                    }
                }
            }
        }
        step *= 0.4;
    }
    (best, best_cost)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn turns(seq: &[f64]) -> f64 {
        seq.iter().sum()
    }

    /// One usable side: the main total is also tried one full turn larger (and only then).
    #[test]
    fn a_one_sided_basin_adds_a_full_turn() {
        let delta = 0.3;
        let one = search_candidates(delta, Usable { ccw: 0.7, cw: 0.0 }, 2, 2, 6);
        assert!(one.iter().all(|s| s.iter().all(|&a| a > 0.0)));
        assert!(one.iter().any(|s| (turns(s) - delta).abs() < 1e-9));
        assert!(one.iter().any(|s| (turns(s) - delta - TAU).abs() < 1e-9));
        let two = search_candidates(delta, Usable { ccw: 0.7, cw: 0.5 }, 2, 2, 6);
        // Both sides: CCW totals Δθ (+ reversals), CW totals 2π − Δθ (+ reversals), no full turn.
        assert!(two.iter().all(|s| turns(s).abs() < TAU - 1e-9));
    }
}
