//! `cargo xtask measured-pushes [--data DIR] [--out DIR] [--subset N] [--check FILE]`:
//! quasi-static pushing against 10 665 measured pushes (the MIT pushing data set as reduced
//! by Zhou; `docs/measured-pushes.md`).
//!
//! Every push is predicted from its measured start pose and pusher path by the workspace's
//! quasi-static pusher simulator, with: the exact limit surface of a uniform pressure
//! (`ours`, nothing fitted; tabulated, the table's measured error stated), its fitted
//! ellipsoid (`ours_ellipsoid`), and the identified model (`ours_identified`: a pressure
//! field and the pusher friction fitted per part and surface on the calibration split).
//! Beside them: Zhou's ellipsoid and poly4 predictions (CSV columns) and "the part does not
//! move" (`static`). Errors are in the data's pose convention (shape origin).
//!
//! Glitches: a push whose pusher starts more than 2 mm from touching (centre-to-outline
//! distance minus the radius) is left out of every column's statistics (10 215 clean of
//! 10 665), but predicted like all others (and timed).

mod data;
mod identify;
mod predict;
mod report;
mod stats;

use crate::DynResult;
use data::{read_pushes, read_shapes, start_gap, Push, Shape, GLITCH_GAP, PUSHER_FRICTION};
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_quasistatic_push::pusher::{
    EllipsoidLimitSurface, ExactLimitSurface, LimitSurface, PushSettings, TabulatedLimitSurface,
};
use predict::Predictor;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Cells per cube face of the limit-surface tables.
pub const TABLE_RESOLUTION: usize = 96;
/// Largest finger travel per integration step (m).
pub const MAX_STEP: f64 = 2e-3;
/// Largest part turn per integration step, per metre of the step's travel bound (rad/m):
/// 20 mrad at 2 mm steps.
pub const TURN_PER_STEP: f64 = 10.0;
/// Calibration pushes per part and surface in a `--subset` run.
pub const SUBSET_CALIBRATION: usize = 16;

/// The options of a run.
pub struct Options {
    /// The data folder.
    pub data: PathBuf,
    /// Where to write the report, figure and summary.
    pub out: PathBuf,
    /// Only every `k`-th push of the data (with `k` chosen to give about this many), for CI.
    pub subset: Option<usize>,
    /// A summary to compare against: fail when an error grows by more than 10 %.
    pub check: Option<PathBuf>,
    /// Largest finger travel per step (m; default [`MAX_STEP`]).
    pub step: f64,
    /// Whether `ours` uses the exact limit surface itself instead of its table (slower; for
    /// measuring what the table changes).
    pub exact: bool,
}

/// The simulator settings of the benchmark with steps of at most `step` (m) of travel and
/// `TURN_PER_STEP · step` of turn.
pub fn settings(step: f64) -> PushSettings {
    PushSettings {
        max_step: step,
        max_turn_step: TURN_PER_STEP * step,
        record_samples: false,
        ..PushSettings::default()
    }
}

/// The prediction columns, in report order.
pub const COLUMNS: [&str; 6] = [
    "ours",
    "ours_ellipsoid",
    "ours_identified",
    "ellipsoid",
    "poly4",
    "static",
];

/// One push with its predictions (data convention).
pub struct Predicted {
    /// The push.
    pub push: Push,
    /// Whether it is clean (start gap within [`GLITCH_GAP`]).
    pub clean: bool,
    /// Predictions in [`COLUMNS`] order.
    pub poses: [Pose2; 6],
}

/// Per-shape models.
pub struct ShapeModels {
    /// The exact uniform-pressure limit surface.
    pub exact: ExactLimitSurface,
    /// The uniform-pressure table.
    pub uniform: TabulatedLimitSurface,
    /// Its ellipsoid.
    pub ellipsoid: EllipsoidLimitSurface,
}

/// Runs the benchmark.
pub fn run(opts: &Options) -> DynResult<()> {
    let dir = &opts.data;
    if !dir.join("pushes.csv").exists() || !dir.join("shapes.json").exists() {
        return Err(format!(
            "no measured-push data at {} (expected pushes.csv and shapes.json; pass --data DIR)",
            dir.display()
        )
        .into());
    }
    std::fs::create_dir_all(&opts.out)?;
    let shapes = read_shapes(dir)?;
    let all = read_pushes(dir)?;
    // A subset predicts every k-th push; its identification still uses the calibration
    // split of the whole data, at most `SUBSET_CALIBRATION` pushes per part and surface.
    let (pushes, cap) = match opts.subset {
        Some(n) => {
            let k = (all.len() / n.max(1)).max(1);
            let sub: Vec<Push> = all.iter().step_by(k).cloned().collect();
            (sub, Some(SUBSET_CALIBRATION))
        }
        None => (all.clone(), None),
    };
    let t0 = Instant::now();
    let support = SupportModel::with_friction(1.0)?;
    let models: BTreeMap<String, ShapeModels> = shapes
        .par_iter()
        .map(|(name, s)| -> Result<_, String> {
            let exact = ExactLimitSurface::new(&s.part, &support).map_err(|e| e.to_string())?;
            let uniform =
                TabulatedLimitSurface::new(&exact, TABLE_RESOLUTION).map_err(|e| e.to_string())?;
            let ellipsoid = EllipsoidLimitSurface::fit(&exact, 24).map_err(|e| e.to_string())?;
            Ok((
                name.clone(),
                ShapeModels {
                    exact,
                    uniform,
                    ellipsoid,
                },
            ))
        })
        .collect::<Result<_, String>>()?;
    let t_tables = t0.elapsed().as_secs_f64();
    let shape_of = |p: &Push| -> DynResult<&Shape> {
        shapes
            .get(&p.shape)
            .ok_or_else(|| format!("unknown shape {}", p.shape).into())
    };
    // Identification on the calibration split.
    let t1 = Instant::now();
    let identified = identify::identify_all(&shapes, &all, cap, opts.step)?;
    let t_identify = t1.elapsed().as_secs_f64();
    // Predict every push with every model; `ours` alone first, timed.
    let run_one = |p: &Push, surface: &dyn LimitSurface, mu: f64| -> Result<Pose2, String> {
        let s = shape_of(p).map_err(|e| e.to_string())?;
        Predictor::new(s, surface, mu, settings(opts.step))
            .and_then(|pr| pr.predict(s, p))
            .map_err(|e| format!("{} {} #{}: {e}", p.surface, p.shape, p.index))
    };
    let t_ours = Instant::now();
    let ours: Vec<Pose2> = pushes
        .par_iter()
        .map(|p| {
            let m = &models[&p.shape];
            if opts.exact {
                run_one(p, &m.exact, PUSHER_FRICTION)
            } else {
                run_one(p, &m.uniform, PUSHER_FRICTION)
            }
        })
        .collect::<Result<_, String>>()?;
    let t_ours = t_ours.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let predicted: Vec<Predicted> = pushes
        .par_iter()
        .zip(&ours)
        .map(|(p, ours)| -> Result<Predicted, String> {
            let s = shape_of(p).map_err(|e| e.to_string())?;
            let m = &models[&p.shape];
            let id = identified
                .get(&(p.shape.clone(), p.surface.clone()))
                .ok_or("no identified model")?;
            Ok(Predicted {
                push: p.clone(),
                clean: start_gap(s, p).abs() <= GLITCH_GAP,
                poses: [
                    *ours,
                    run_one(p, &m.ellipsoid, PUSHER_FRICTION)?,
                    run_one(p, &id.surface, id.params.mu_f)?,
                    p.ellipsoid,
                    p.poly4,
                    p.start,
                ],
            })
        })
        .collect::<Result<_, String>>()?;
    let t_predict = t2.elapsed().as_secs_f64();
    let timing = report::Timing {
        tables_s: t_tables,
        identify_s: t_identify,
        predict_ours_s: t_ours,
        predict_other_models_s: t_predict,
        pushes: pushes.len(),
        threads: rayon::current_num_threads(),
    };
    report::write(opts, &shapes, &models, &identified, &predicted, &timing)
}

/// The default data folder: `../shared/data/mit-push` beside the repository root.
pub fn default_data_dir() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    root.join("../shared/data/mit-push")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without the data the command says where it looked (a fresh clone has no `../shared`).
    #[test]
    fn absent_data_is_a_clear_error() {
        let opts = Options {
            data: PathBuf::from("/nonexistent/mit-push"),
            out: std::env::temp_dir().join("graspless-measured-pushes-none"),
            subset: None,
            check: None,
            step: MAX_STEP,
            exact: false,
        };
        let e = run(&opts).unwrap_err().to_string();
        assert!(
            e.contains("no measured-push data at /nonexistent/mit-push"),
            "{e}"
        );
    }

    /// The data's pose (shape origin) and ours (centre of mass) convert both ways; for a
    /// triangle they differ by the centroid's offset.
    #[test]
    fn pose_conventions_round_trip() {
        let v = vec![[0.045, 0.045], [-0.1315, 0.045], [0.045, -0.08061]];
        let part = graspless_geometry::Part::polygon(&v, 1.0).unwrap();
        let shape = Shape {
            com: part.com(),
            part,
            ellipse: None,
            polygon: Some(v),
        };
        let p = Pose2::new(0.3, -0.02, 1.1);
        let com = shape.to_com(&p);
        assert!(((com.position() - p.position()).norm() - shape.com.norm()).abs() < 1e-15);
        assert!(shape.to_data(&com).distance(&p) < 1e-15);
        let centroid = [
            (0.045 - 0.1315 + 0.045) / 3.0,
            (0.045 + 0.045 - 0.08061) / 3.0,
        ];
        assert!((shape.com.x - centroid[0]).abs() < 1e-12);
        assert!((shape.com.y - centroid[1]).abs() < 1e-12);
    }

    #[test]
    fn summaries() {
        let s = stats::Summary::of(&[(1.0, 4.0), (3.0, 1.0), (2.0, 2.0), (10.0, 3.0)]);
        assert_eq!(s.pushes, 4);
        assert_eq!((s.position_mean_mm, s.position_median_mm), (4.0, 2.5));
        assert_eq!(
            (s.orientation_mean_deg, s.orientation_median_deg),
            (2.5, 2.5)
        );
        let (p, o) = stats::error(&Pose2::new(0.001, 0.0, 3.1), &Pose2::new(0.0, 0.0, -3.1));
        assert!(
            (p - 1.0).abs() < 1e-12
                && (o - (std::f64::consts::TAU - 6.2).to_degrees()).abs() < 1e-9
        );
    }
}
