//! Chapter 6 H∞ cooperative pushing: Figs. 6.3–6.13, P of (6.22) against the printed P, the
//! eigenvalues (ERRATA 17), the lowest stable sampling rate per γ, tracking and peak forces, and
//! the where-to-push search against the thesis's edge choice.

use super::ch5::{force_series, run_rows, run_scenario};
use super::plot::{plot_series, plot_series_clipped};
use super::{Report, Verdict};
use crate::DynResult;
use graspless_cooperative_control::placement::{
    choose_contacts, feedforward_wrenches, peak_normal_force, PlacementSettings, PlacementStatus,
    SubsetPeak,
};
use graspless_cooperative_control::thesis::{self, Edge};
use graspless_cooperative_control::{
    sampling, ClosedLoopRun, Controller, PointContact, PushedPlant,
};
use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::SimulationSettings;
use nalgebra::{DMatrix, Vector3};
use std::path::Path;

/// Figs. 6.9–6.10 scale their force axis to the samples from this time (s) on.
const FORCE_AXIS_FROM: f64 = 0.05;

fn tolerance_4_sig(v: f64) -> f64 {
    0.5 * 10f64.powi(v.abs().log10().floor() as i32 - 3)
}

#[allow(clippy::needless_range_loop)]
fn tracking_figures(
    out: &Path,
    run: &ClosedLoopRun,
    figs: [&str; 3],
    label: &str,
) -> DynResult<()> {
    let t: Vec<f64> = run.samples.iter().map(|s| s.t).collect();
    let names = ["X", "Y", "θ"];
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    let q = |p: Pose2| Vector3::from(p);
    let v = |t: Twist2| Vector3::from(t);
    for k in 0..3 {
        pos.push((
            names[k].to_string(),
            run.samples.iter().map(|s| q(s.pose)[k]).collect(),
        ));
        pos.push((
            format!("{} desired", names[k]),
            run.samples.iter().map(|s| q(s.desired.pose)[k]).collect(),
        ));
        vel.push((
            format!("d{}/dt", names[k]),
            run.samples.iter().map(|s| v(s.velocity)[k]).collect(),
        ));
        vel.push((
            format!("d{}/dt desired", names[k]),
            run.samples
                .iter()
                .map(|s| v(s.desired.velocity)[k])
                .collect(),
        ));
    }
    // "fig6_3" -> "Fig. 6.3".
    let title = |f: &str| format!("Fig. {}", f.trim_start_matches("fig").replace('_', "."));
    plot_series(
        &out.join(format!("{}.svg", figs[0])),
        &format!("{}: H∞ tracking of positions ({label})", title(figs[0])),
        "m, rad",
        &t,
        &pos,
    )?;
    plot_series(
        &out.join(format!("{}.svg", figs[1])),
        &format!("{}: H∞ tracking of velocities ({label})", title(figs[1])),
        "m/s, rad/s",
        &t,
        &vel,
    )?;
    if !figs[2].is_empty() {
        let gen: Vec<(String, Vec<f64>)> = (0..3)
            .map(|k| {
                (
                    ["ū₁ (N)", "ū₂ (N)", "ū₃ (N·m)"][k].to_string(),
                    run.samples
                        .iter()
                        .map(|s| Vector3::from(s.generalized_force)[k])
                        .collect(),
                )
            })
            .collect();
        // The first tick's spike flattens the rest, as in Figs. 6.9–6.10: clipped.
        plot_series_clipped(
            &out.join(format!("{}.svg", figs[2])),
            &format!("{}: generalized forces ({label})", title(figs[2])),
            "ū (N, N·m)",
            &t,
            &gen,
            Some(FORCE_AXIS_FROM),
        )?;
    }
    Ok(())
}

/// The rows of our P of (6.22) against the printed P: its nine printed entries to 4
/// significant digits and the printed zeros.
fn p_rows(report: &mut Report, p: &DMatrix<f64>) {
    let printed = thesis::PRINTED_P;
    for (i, j, v) in printed {
        report.matches(
            "§6.3.1 P",
            &format!("P[{},{}]", i + 1, j + 1),
            v,
            p[(i, j)],
            tolerance_4_sig(v),
            "",
            "R_c = γ² I: Lyapunov PA + AᵀP + Q = 0 (ERRATA 18), 4 significant digits",
        );
    }
    let off: f64 = (0..6)
        .flat_map(|i| (0..6).map(move |j| (i, j)))
        .filter(|(i, j)| {
            !printed
                .iter()
                .any(|p| (p.0 == *i && p.1 == *j) || (p.0 == *j && p.1 == *i))
        })
        .map(|(i, j)| p[(i, j)].abs())
        .fold(0.0, f64::max);
    report.matches(
        "§6.3.1 P",
        "largest off-pattern entry",
        0.0,
        off,
        1e-9,
        "",
        "printed zeros",
    );
}

/// Draws Figs. 6.3–6.13 and adds the chapter's rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    // P against the printed P (ERRATA 18: R_c = γ² I reduces (6.22) to Lyapunov).
    let law = Controller::thesis_h_infinity(0.1).design()?;
    let d = law.h_infinity().ok_or("not an H-infinity law")?;
    p_rows(report, &d.p);
    // Nominal eigenvalues: real ones as printed, the θ pair differs (ERRATA 17).
    for v in [-0.3467, -8.6533, -6.7016, -0.2984] {
        let ours = d
            .nominal_eigenvalues
            .iter()
            .filter(|e| e[1] == 0.0)
            .map(|e| e[0])
            .min_by(|a, b| (a - v).abs().total_cmp(&(b - v).abs()))
            .unwrap_or(f64::NAN);
        report.matches(
            "§6.3.1",
            "eigenvalue of A",
            v,
            ours,
            1e-4,
            "1/s",
            "K₁ = diag(3, 2, 8), K₂ = diag(9, 7, 5)",
        );
    }
    let pair = d
        .nominal_eigenvalues
        .iter()
        .find(|e| e[1] > 0.0)
        .ok_or("no complex pair")?;
    report.matches(
        "§6.3.1",
        "θ-channel eigenvalue, real part",
        -2.5,
        pair[0],
        1e-9,
        "1/s",
        "",
    );
    report.row(Verdict::Differs, "§6.3.1", "θ-channel eigenvalue, imaginary part", "±2.7839", format!("±{:.4}", pair[1]), "1/s", "ERRATA 17: s² + 5s + 8 gives ±1.3229; ±2.7839 would need K₁θ = 14, but the printed P matches K₁θ = 8");

    for gamma in [0.1, 0.05] {
        let law = Controller::thesis_h_infinity(gamma).design()?;
        let d = law.h_infinity().ok_or("not an H-infinity law")?;
        let fastest = d
            .closed_loop_eigenvalues
            .iter()
            .map(|e| e[0])
            .fold(0.0, f64::min);
        report.row(
            Verdict::Beyond,
            "§6.3.1",
            &format!("fastest closed-loop pole under (6.21), γ = {gamma}"),
            "not printed",
            format!("{fastest:.1}"),
            "1/s",
            "eig(A − B R_c⁻¹ BᵀP): the auxiliary gain is γ⁻² P's lower rows",
        );
        let (kp, kd) = law.error_gains();
        let lowest = sampling::lowest_stable_rate(&kp, &kd)?;
        report.row(
            Verdict::Beyond,
            "§6.3.1",
            &format!("lowest stable ZOH rate, γ = {gamma}"),
            "not computed (the thesis's loop is continuous time)",
            format!("{lowest:.0}"),
            "Hz",
            "spectral radius of the sampled error map < 1",
        );
    }

    // Figs. 6.3-6.10: three agents, γ = 0.1 and 0.05.
    let (_, g1) = run_scenario("ch6-three-agent", Some(0.1))?;
    tracking_figures(out, &g1, ["fig6_3", "fig6_4", "fig6_5"], "γ = 0.1")?;
    let t: Vec<f64> = g1.samples.iter().map(|s| s.t).collect();
    // The first tick's spike (the part starts off the trajectory) would flatten the
    // oscillation and the near-constant forces the thesis discusses: the axis is clipped.
    plot_series_clipped(
        &out.join("fig6_9.svg"),
        "Fig. 6.9: normal forces, three agents (γ = 0.1)",
        "F_n (N)",
        &t,
        &force_series(&g1, true),
        Some(FORCE_AXIS_FROM),
    )?;
    run_rows(
        report,
        "Figs. 6.3-6.5, 6.9 (γ = 0.1)",
        &g1,
        "initial (1, 0.5, 0.2) at rest, 10 % disturbance seed 0",
    );
    let (_, g2) = run_scenario("ch6-three-agent", Some(0.05))?;
    tracking_figures(out, &g2, ["fig6_6", "fig6_7", "fig6_8"], "γ = 0.05")?;
    let t: Vec<f64> = g2.samples.iter().map(|s| s.t).collect();
    // The first tick's spike (the part starts off the trajectory) would flatten the
    // oscillation and the near-constant forces the thesis discusses: the axis is clipped.
    plot_series_clipped(
        &out.join("fig6_10.svg"),
        "Fig. 6.10: normal forces, three agents (γ = 0.05)",
        "F_n (N)",
        &t,
        &force_series(&g2, true),
        Some(FORCE_AXIS_FROM),
    )?;
    run_rows(
        report,
        "Figs. 6.6-6.8, 6.10 (γ = 0.05)",
        &g2,
        "initial (1, 0.5, 0.2) at rest, 10 % disturbance seed 0",
    );
    let better = if g2.tracking_cost < g1.tracking_cost {
        "γ = 0.05"
    } else {
        "γ = 0.1"
    };
    report.matches_text(
        "§6.3.1",
        "the γ that tracks better (smaller ∫|e|² dt)",
        "γ = 0.05",
        better,
        &format!(
            "the thesis states the ordering only (smaller γ tracks better); ours ∫|e|² dt = {:.4} (γ = 0.1) vs {:.4} m²·s (γ = 0.05)",
            g1.tracking_cost, g2.tracking_cost
        ),
    );

    // Figs. 6.11-6.13: two agents, γ = 0.05.
    let (_, two) = run_scenario("ch6-two-agent", Some(0.05))?;
    tracking_figures(
        out,
        &two,
        ["fig6_11", "fig6_12", ""],
        "two agents, γ = 0.05",
    )?;
    let t: Vec<f64> = two.samples.iter().map(|s| s.t).collect();
    let mut series = force_series(&two, true);
    series.extend(force_series(&two, false));
    plot_series(
        &out.join("fig6_13.svg"),
        "Fig. 6.13: force coordination, two agents (LP 6.32)",
        "force (N)",
        &t,
        &series,
    )?;
    run_rows(
        report,
        "Figs. 6.11-6.13",
        &two,
        "start on the trajectory at rest, 10 % disturbance seed 0",
    );

    where_to_push(report)?;
    Ok(())
}

/// The where-to-push search (beyond the thesis) against the thesis's edge contacts.
fn where_to_push(report: &mut Report) -> DynResult<()> {
    let part = thesis::triangle()?;
    let model = PushedPlant::new(
        part.clone(),
        thesis::support()?,
        SimulationSettings::default(),
    )?;
    let k = 24;
    let candidates: Vec<PointContact> = (0..k)
        .map(|i| PointContact::at_parameter(&part, (i as f64 + 0.5) / k as f64, thesis::CONTACT_MU))
        .collect::<Result<_, _>>()?;
    for (item, traj, edges, agents) in [
        (
            "where to push, (6.38) three agents",
            thesis::trajectory_circle(),
            vec![Edge::Ac, Edge::Bc, Edge::Ab],
            3,
        ),
        (
            "where to push, (5.26) two agents",
            thesis::trajectory_translation(),
            vec![Edge::Ac, Edge::Bc],
            2,
        ),
    ] {
        let settings = PlacementSettings {
            agents,
            ..PlacementSettings::default()
        };
        let wrenches = feedforward_wrenches(&model, &traj, &settings)?;
        let edge = thesis::edge_contacts(&part, &edges)?;
        let thesis_peak = peak_normal_force(&edge, &wrenches, part.radius(), None)?;
        // The thesis's contacts are among the candidates: the search never loses to them.
        let offered: Vec<PointContact> = candidates.iter().chain(&edge).copied().collect();
        let best = choose_contacts(&model, &offered, &traj, &settings)?;
        // A fine exhaustive search over boundary samples alone (no refinement): the gap.
        let fine_k = if agents == 2 { 96 } else { 48 };
        let fine: Vec<PointContact> = (0..fine_k)
            .map(|i| {
                PointContact::at_parameter(
                    &part,
                    (i as f64 + 0.5) / fine_k as f64,
                    thesis::CONTACT_MU,
                )
            })
            .collect::<Result<_, _>>()?;
        let exhaustive = choose_contacts(
            &model,
            &fine,
            &traj,
            &PlacementSettings {
                refine_subsets: 0,
                ..settings
            },
        )?;
        match (thesis_peak, best) {
            (SubsetPeak::Feasible { peak: tp }, b) if b.status == PlacementStatus::Found => {
                let saving = 100.0 * (1.0 - b.peak_normal_force / tp);
                report.row(
                    Verdict::Beyond,
                    item,
                    "peak normal force: at the thesis's edge contacts → at the chosen contacts",
                    "not computed (§6.4 names the choice future work)",
                    format!("{tp:.3} → {:.3}", b.peak_normal_force),
                    "N",
                    &format!(
                        "both ours: feed-forward wrench, {k} boundary samples and the thesis's contacts, {} subsets, the best {} refined along the boundary ({} evaluations; {:.3} N before); saving {saving:.1} %",
                        b.subsets, settings.refine_subsets, b.refine_evaluations, b.discrete_peak_normal_force
                    ),
                );
                // Issue 19: the three-agent saving was 43.6 % before the refinement.
                if agents == 3 && saving < 43.6 {
                    report.fail(format!(
                        "{item}: the saving fell to {saving:.1} % (< 43.6 %)"
                    ));
                }
                // A sanity check only: the thesis's contacts are among the candidates, so the
                // search cannot lose to them by construction (no report row claims it).
                if b.peak_normal_force > tp * (1.0 + 1e-9) {
                    report.fail(format!(
                        "{item}: the chosen contacts ({:.4} N) lose to the thesis's ({tp:.4} N)",
                        b.peak_normal_force
                    ));
                }
                if exhaustive.status == PlacementStatus::Found {
                    let gap = b.peak_normal_force - exhaustive.peak_normal_force;
                    report.checks_at_most(
                        item,
                        "peak normal force: chosen minus a finer exhaustive search",
                        0.0,
                        gap,
                        "N",
                        &format!(
                            "the best of {fine_k} boundary samples ({} subsets, no refinement; not among the search's candidates) peaks at {:.4} N; the refined choice must not be worse",
                            exhaustive.subsets, exhaustive.peak_normal_force
                        ),
                    );
                }
            }
            (tp, b) => report.fail(format!(
                "{item}: thesis edges {tp:?}, search {:?}",
                b.status
            )),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The real P rows on our design pass; the same rows with one entry perturbed by one unit
    /// of the printed precision, or a printed zero made non-zero, fail.
    #[test]
    fn the_p_rows_flip_when_our_p_is_perturbed() {
        let law = Controller::thesis_h_infinity(0.1).design().unwrap();
        let p = law.h_infinity().unwrap().p.clone();
        let mut report = Report::default();
        p_rows(&mut report, &p);
        assert!(report.failures.is_empty(), "{:?}", report.failures);
        assert_eq!(report.rows.len(), 10);

        let mut perturbed = p.clone();
        perturbed[(1, 4)] += 2.0 * tolerance_4_sig(25.0);
        let mut report = Report::default();
        p_rows(&mut report, &perturbed);
        assert_eq!(report.failures.len(), 1, "{:?}", report.failures);
        assert!(
            report.failures[0].contains("P[2,5]"),
            "{:?}",
            report.failures
        );

        let mut perturbed = p;
        perturbed[(0, 1)] = 1e-6;
        let mut report = Report::default();
        p_rows(&mut report, &perturbed);
        assert_eq!(report.failures.len(), 1, "{:?}", report.failures);
        assert!(
            report.failures[0].contains("off-pattern"),
            "{:?}",
            report.failures
        );
    }
}
