//! `lipgen tune`'s search: each constraint makes a design inadmissible when broken, the search
//! turns the paper's arm diverging at 2 ms into one that tracks, and the spec it writes is the
//! design it scored.

use std::time::Duration;

use lac_generator::robot::CompiledRobot;
use lac_verify::simulate::sampled;
use lac_verify::tune::{self, Knobs, Request};

const ARM2: &str = include_str!("../../generated/specs/arm2_95.lac");

fn compile(source: &str) -> CompiledRobot {
    lac_generator::robot::compile_str("arm2.lac", source).unwrap_or_else(|d| panic!("{d}"))
}

fn request(dt: f64, time: f64) -> Request {
    Request {
        dt,
        time,
        budget: Duration::from_secs(600),
        max_torque_rate: None,
    }
}

#[test]
fn each_constraint_makes_a_design_inadmissible() {
    let c = compile(ARM2);
    let knobs = Knobs::of(&c);
    // At the paper's 0.2 ms the spec's own design tracks in every scenario.
    let fine = tune::evaluate(&c, &knobs, &request(2e-4, 1.0)).unwrap();
    assert!(fine.admissible(), "{:?}", fine.fault);
    assert!(fine.rms.is_finite() && fine.rms > 0.0 && fine.lost == 0.0);
    assert!(fine.peak_torque > 0.0 && fine.peak_rate > 0.0);
    // At 2 ms it diverges: the time lost is what the search climbs on.
    let coarse = tune::evaluate(&c, &knobs, &request(2e-3, 1.0)).unwrap();
    let why = coarse.fault.clone().unwrap();
    assert!(why.contains("diverged"), "{why}");
    assert!(coarse.lost > 0.0 && coarse.lost < 3.0, "{}", coarse.lost);
    // A torque rate bound below the design's peak.
    let bounded = Request {
        max_torque_rate: Some(0.5 * fine.peak_rate),
        ..request(2e-4, 1.0)
    };
    let rated = tune::evaluate(&c, &knobs, &bounded).unwrap();
    assert!(
        rated.fault.as_deref().unwrap().contains("N·m/s"),
        "{:?}",
        rated.fault
    );
    let loose = Request {
        max_torque_rate: Some(2.0 * fine.peak_rate),
        ..request(2e-4, 1.0)
    };
    assert!(tune::evaluate(&c, &knobs, &loose).unwrap().admissible());
    // Torque limits the law hits most of the time.
    let tight = compile(&ARM2.replace(
        "    law smooth(",
        "    limit tau in [[-0.01, 0.01], [-0.01, 0.01]];\n    law smooth(",
    ));
    let clipped = tune::evaluate(&tight, &Knobs::of(&tight), &request(2e-4, 1.0)).unwrap();
    assert!(
        clipped.fault.as_deref().unwrap().contains("at its limit"),
        "{:?}",
        clipped.fault
    );
}

#[test]
fn the_search_makes_the_paper_arm_track_at_2_ms_and_writes_what_it_scored() {
    let c = compile(ARM2);
    let req = request(2e-3, 1.0);
    let tuned = tune::search(&c, &req, |_, _| {}).unwrap();
    assert!(!tuned.cut_short, "the search converges within the budget");
    assert!(
        !tuned.before.1.admissible(),
        "the spec's design diverges at 2 ms"
    );
    let (knobs, score) = &tuned.after;
    assert!(score.admissible(), "{:?}", score.fault);
    assert!(score.rms.is_finite());
    // The design is reproducible: scoring it again gives the same numbers.
    assert_eq!(&tune::evaluate(&c, knobs, &req).unwrap(), score);
    // The spec written from it compiles to the same design.
    let text = tune::rewrite(ARM2, &knobs.lines(&c));
    let again = compile(&text);
    assert_eq!(Knobs::of(&again).lines(&again), knobs.lines(&c));
    assert_eq!(again.robot.kd, knobs.kd);
    assert_eq!(again.robot.lambda, knobs.lambda);
    assert_eq!(again.robot.law.eps().map(<[f64]>::to_vec), knobs.eps);
    // It passes the sampled-data check at its period over the same horizon, as written.
    let opts = sampled::Options {
        t_end: Some(req.time),
        ..sampled::Options::default()
    };
    let verdict = sampled::check(sampled::Spec::Robot(&again), req.dt, None, &opts).unwrap();
    let failed: Vec<_> = verdict
        .outcomes
        .iter()
        .filter_map(|o| o.failure.as_ref())
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
}

#[test]
fn a_trial_stops_only_once_it_cannot_win_and_is_judged_as_a_full_one() {
    let c = compile(ARM2);
    let req = request(2e-4, 0.5);
    let origin = Knobs::of(&c);
    let bar = tune::evaluate(&c, &origin, &req).unwrap();
    assert!(bar.admissible() && !bar.stopped, "{:?}", bar.fault);
    let n = tune::scenarios(&c, &req).len();
    let in_rounds = lac_verify::parallel::threads(0, n) < n;
    // A bar no design can reach: every trial loses, and stops after its first round when the
    // scenarios take more than one.
    let unbeatable = tune::Score {
        rms: 1e-12,
        ..bar.clone()
    };
    let trials: Vec<Knobs> = [(0, 2.0), (0, 0.5), (origin.len() - 1, 2.0)]
        .iter()
        .filter_map(|&(k, f)| origin.scaled(k, f))
        .collect();
    assert_eq!(trials.len(), 3);
    for trial in &trials {
        let full = tune::evaluate(&c, trial, &req).unwrap();
        assert!(!full.stopped);
        for against in [&bar, &unbeatable] {
            let quick = tune::evaluate_against(&c, trial, &req, Some(against)).unwrap();
            assert_eq!(quick.beats(against), full.beats(against), "{trial:?}");
            if quick.stopped {
                assert!(
                    !full.beats(against),
                    "a stopped trial would have won: {trial:?}"
                );
            } else {
                assert_eq!(
                    (quick.rms, quick.peak_torque, &quick.fault),
                    (full.rms, full.peak_torque, &full.fault)
                );
            }
        }
        let hopeless = tune::evaluate_against(&c, trial, &req, Some(&unbeatable)).unwrap();
        assert_eq!(hopeless.stopped, in_rounds, "{trial:?}");
    }
    // The scenario that set the bar's error runs first and is named as the worst.
    assert!(bar.worst < n);
    let again = tune::evaluate_against(&c, &origin, &req, Some(&unbeatable)).unwrap();
    assert_eq!(again.worst, bar.worst);
}
