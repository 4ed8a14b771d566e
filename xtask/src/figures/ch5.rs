//! Chapter 5 cooperative pushing with a known pressure distribution: Figs. 5.3–5.5, the
//! triangle's mass properties and its wrench matrices (ERRATA 15), tracking and peak forces of
//! the backstepping + QP closed loop.

use super::plot::plot_series;
use super::{Report, Verdict};
use crate::DynResult;
use graspless_cooperative_control::thesis::{self, PRINTED_WRENCH};
use graspless_cooperative_control::{ClosedLoopRun, ClosedLoopStatus, Scenario};
use std::path::Path;

/// Runs a thesis scenario with about 1000 recorded ticks.
pub fn run_scenario(name: &str, gamma: Option<f64>) -> DynResult<(Scenario, ClosedLoopRun)> {
    let mut s = Scenario::thesis(name, gamma)?;
    let built = s.build()?;
    let ticks = (s.settings.duration * built.closed_loop.rate()).round() as usize;
    s.settings.record_every = (ticks / 1000).max(1);
    let run = s.build()?.run()?;
    Ok((s, run))
}

/// The contact forces of a run: per agent normal and tangential series.
pub fn force_series(run: &ClosedLoopRun, normal: bool) -> Vec<(String, Vec<f64>)> {
    let n = run.kept_pushing.len();
    (0..n)
        .map(|i| {
            let k = if normal { 2 * i } else { 2 * i + 1 };
            (
                format!("F{}{}", i + 1, if normal { "n" } else { "t" }),
                run.samples.iter().map(|s| s.forces.forces[k]).collect(),
            )
        })
        .collect()
}

/// Final-error and peak-force rows of a run (the thesis prints plots only).
pub fn run_rows(report: &mut Report, item: &str, run: &ClosedLoopRun, note: &str) {
    report.row(
        Verdict::Differs,
        item,
        "final position error",
        "tracks (plot only)",
        format!("{:.3e}", run.final_position_error),
        "m",
        &format!(
            "the thesis shows plots, no numbers; ours: {note}, {} Hz ZOH, {} ticks",
            run.rate, run.ticks
        ),
    );
    report.row(
        Verdict::Differs,
        item,
        "peak normal force",
        "plot only",
        format!("{:.2}", run.max_normal_force),
        "N",
        "read from our closed loop; cone violation ≤ solver tolerance",
    );
    report.row(
        Verdict::Differs,
        item,
        "largest cone/sign violation",
        "0 (constraints (5.3)-(5.4))",
        format!("{:.1e}", run.max_cone_violation),
        "N",
        "interior-point tolerance of clarabel",
    );
    if run.status != ClosedLoopStatus::Tracked && run.status != ClosedLoopStatus::Saturated {
        report.fail(format!(
            "{item}: the closed loop did not track ({:?})",
            run.status
        ));
    }
    if run.max_cone_violation > 1e-4 {
        report.fail(format!("{item}: cone violation {}", run.max_cone_violation));
    }
}

/// Draws Figs. 5.3–5.5 and adds the chapter's rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let part = thesis::triangle()?;
    report.matches(
        "§5.3",
        "triangle mass m",
        1.7,
        part.mass(),
        1e-9,
        "kg",
        "a = AB, b = AC at ∠A = π/6, ρ = 200",
    );
    report.matches(
        "§5.3",
        "triangle inertia I₀",
        0.0037,
        part.inertia(),
        5e-5,
        "kg·m²",
        "printed to 2 digits; ours 0.003726",
    );
    let contacts = thesis::edge_contacts(
        &part,
        &[thesis::Edge::Ac, thesis::Edge::Bc, thesis::Edge::Ab],
    )?;
    let w = graspless_cooperative_control::wrench_matrix(&contacts);
    for (i, printed) in PRINTED_WRENCH.iter().enumerate() {
        for (r, row) in printed.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                let ours = w[(r, 2 * i + c)];
                let what = format!("W{} [{}, {}]", i + 1, ["x", "y", "τ"][r], ["n", "t"][c]);
                if (ours - v).abs() <= 2e-3 {
                    report.matches(
                        "Eqs. (5.23)-(5.25)",
                        &what,
                        *v,
                        ours,
                        2e-3,
                        "",
                        "from the contact point and normal, eq. (5.2)",
                    );
                } else {
                    report.row(
                        Verdict::Differs,
                        "Eqs. (5.23)-(5.25)",
                        &what,
                        v,
                        format!("{ours:.4}"),
                        "",
                        "ERRATA 15: printed values do not follow from the printed L_i, n_i; BC's normal on the specified triangle is (-0.849, -0.528), and L₂ is moved onto BC",
                    );
                }
            }
        }
    }

    let (_, two) = run_scenario("ch5-two-agent", None)?;
    let t: Vec<f64> = two.samples.iter().map(|s| s.t).collect();
    let mut series = force_series(&two, true);
    series.extend(force_series(&two, false));
    plot_series(
        &out.join("fig5_3_two_agent_forces.svg"),
        "Fig. 5.3: force coordination, two agents (QP 5.20)",
        "force (N)",
        &t,
        &series,
    )?;
    run_rows(
        report,
        "Fig. 5.3",
        &two,
        "backstepping λ₁ = λ₂ = 4 (not printed)",
    );

    let (_, three) = run_scenario("ch5-three-agent", None)?;
    let t: Vec<f64> = three.samples.iter().map(|s| s.t).collect();
    plot_series(
        &out.join("fig5_4_three_agent_normal.svg"),
        "Fig. 5.4: normal forces, three agents",
        "F_n (N)",
        &t,
        &force_series(&three, true),
    )?;
    plot_series(
        &out.join("fig5_5_three_agent_tangential.svg"),
        "Fig. 5.5: tangential forces, three agents",
        "F_t (N)",
        &t,
        &force_series(&three, false),
    )?;
    run_rows(
        report,
        "Figs. 5.4-5.5",
        &three,
        "backstepping λ₁ = λ₂ = 4 (not printed)",
    );
    Ok(())
}
