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
        Verdict::Plot,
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
        Verdict::Plot,
        item,
        "peak normal force",
        "plot only",
        format!("{:.2}", run.max_normal_force),
        "N",
        "read from our closed loop",
    );
    report.checks_at_most(
        item,
        "largest cone/sign violation (constraints (5.3)-(5.4))",
        1e-4,
        run.max_cone_violation,
        "N",
        "the constraints hold exactly in the thesis; ours to the interior-point tolerance of clarabel",
    );
    if run.status != ClosedLoopStatus::Tracked && run.status != ClosedLoopStatus::Saturated {
        report.fail(format!(
            "{item}: the closed loop did not track ({:?})",
            run.status
        ));
    }
}

/// Draws Figs. 5.3–5.5 and adds the chapter's rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let part = thesis::triangle()?;
    report.matches(
        "§5.3",
        "triangle mass m",
        thesis::PRINTED_MASS,
        part.mass(),
        1e-9,
        "kg",
        "a = AB, b = AC at ∠A = π/6, ρ = 200 kg/m² (ERRATA 15)",
    );
    report.matches(
        "§5.3",
        "triangle inertia I₀",
        thesis::PRINTED_INERTIA,
        part.inertia(),
        5e-5,
        "kg·m²",
        "printed to 2 digits, so ±5e-5",
    );
    // The same inertia against the triangle's closed form m (a² + b² + c²) / 36, which shares
    // no code with the polygon quadrature.
    let [a, b, c] = thesis::triangle_vertices();
    let d2 = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
    let closed = part.mass() * (d2(a, b) + d2(b, c) + d2(c, a)) / 36.0;
    report.checks(
        "§5.3",
        "triangle inertia I₀ (all digits)",
        "closed form",
        closed,
        part.inertia(),
        1e-12,
        "kg·m²",
        "m (a² + b² + c²) / 36 for a uniform triangle; the thesis prints 2 digits (row above)",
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
                // ERRATA 15 names the printed entries that do not follow from the printed
                // contacts: all of W2 (BC's normal) and W1's τ-row normal entry. The others
                // must match; the verdict is fixed here, not chosen by the comparison.
                let erratum = i == 1 || (i == 0 && r == 2 && c == 0);
                if !erratum {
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
