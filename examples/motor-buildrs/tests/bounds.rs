//! The shaft's bounds proved again, as a test a user keeps in CI: `build.rs` proved them before
//! it generated the controller (a refuted one stops the build); this test proves each with z3
//! from the `SPEC` the generated controller carries, so a test run shows it.

use motor_buildrs::Shaft;

#[test]
fn the_shafts_four_bounds_are_proved_by_z3() {
    let report = lac_verify::prove(Shaft::SPEC);
    assert_eq!(
        report.verdicts.len(),
        4,
        "the shaft's four claims:\n{report}"
    );
    report.assert_all_proved();
}
