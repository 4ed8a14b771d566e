//! The scenario files of `docs/data/scenarios/` are the thesis's scenarios written out
//! (`Scenario::thesis`), in the one support form, and they build. Run with
//! `GRASPLESS_BLESS=1` to rewrite them after a deliberate change of the scenarios.

use graspless_cooperative_control::{Scenario, SCENARIOS};
use graspless_thesis_data::data_path;

#[test]
fn scenario_files_are_the_thesis_scenarios() {
    for name in SCENARIOS {
        let path = data_path(format!("scenarios/{name}.json"));
        let thesis = Scenario::thesis(name, None).unwrap();
        if std::env::var_os("GRASPLESS_BLESS").is_some() {
            let text = serde_json::to_string_pretty(&thesis).unwrap() + "\n";
            std::fs::write(&path, text).unwrap();
        }
        let file = Scenario::from_file(&path).unwrap();
        assert_eq!(
            file,
            thesis,
            "{} differs from Scenario::thesis",
            path.display()
        );
        file.build().unwrap();
    }
}
