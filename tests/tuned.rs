//! The specs `lipgen tune` wrote, checked in under `generated/tuned/`: each compiles where it
//! stands (its URDF found from there), and each report's "spec lines to change" are lines of
//! the spec beside it, so a report cannot describe a design the spec does not hold.

use std::path::{Path, PathBuf};

fn tuned() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/tuned");
    let mut specs: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lac"))
        .collect();
    specs.sort();
    specs
}

/// The lines a report asks to change: those indented under "spec lines to change:".
fn changed_lines(report: &str) -> Vec<String> {
    report
        .lines()
        .skip_while(|l| l.trim() != "spec lines to change:")
        .skip(1)
        .take_while(|l| l.starts_with("        "))
        .map(|l| l.trim().to_string())
        .collect()
}

/// A spec's text with every run of whitespace one space, so a line the report prints on one
/// line matches however the spec wraps it.
fn squeezed(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn every_tuned_spec_compiles_and_holds_its_reports_lines() {
    let specs = tuned();
    assert!(specs.len() >= 3, "{specs:?}");
    let mut reports = 0;
    for spec in &specs {
        let text = std::fs::read_to_string(spec).unwrap();
        let file = spec.to_str().unwrap();
        lac_generator::robot::compile_str(file, &text).unwrap_or_else(|d| panic!("{d}"));
        let report = spec.with_extension("txt");
        if !spec.to_string_lossy().contains("_tuned_") {
            continue;
        }
        let report = std::fs::read_to_string(&report)
            .unwrap_or_else(|e| panic!("{}: {e}", report.display()));
        reports += 1;
        let stem = spec.file_stem().unwrap().to_string_lossy();
        let period = stem.rsplit('_').next().unwrap();
        let dt = period.strip_suffix("ms").unwrap().parse::<f64>().unwrap() * 1e-3;
        assert!(
            report.contains(&format!("for T = {dt} s")),
            "{stem}: the report is not for {period}"
        );
        let body = squeezed(&text);
        let lines = changed_lines(&report);
        assert!(!lines.is_empty(), "{stem}: the report changes nothing");
        for line in lines {
            assert!(
                body.contains(&squeezed(&line)),
                "{stem}: `{line}` is not in the spec"
            );
        }
    }
    assert!(reports >= 3);
}

#[test]
fn a_report_line_missing_from_its_spec_is_seen() {
    let report = "    spec lines to change:\n        kd [1, 2];\n\n    wrote x\n";
    assert_eq!(changed_lines(report), ["kd [1, 2];"]);
    assert!(!squeezed("kd [1,\n   3];").contains(&squeezed("kd [1, 2];")));
    assert!(squeezed("kd [1,\n   2];").contains(&squeezed("kd [1, 2];")));
}
