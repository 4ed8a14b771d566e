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
pub const MAX_STEP: f64 = 1e-3;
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

/// The simulator settings of the benchmark with steps of at most `step` (m).
pub fn settings(step: f64) -> PushSettings {
    PushSettings {
        max_step: step,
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
