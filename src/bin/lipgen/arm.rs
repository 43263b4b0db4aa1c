//! `lipgen simulate` of a manipulator spec: the closed loop through the law's IR
//! (`lac_verify::simulate::arm`) from rest at q_d(0) (or `--x0`) along the spec's `desired`
//! trajectory with its `truth`, a summary per joint and the figure. A trajectory or a start
//! outside the joints' limits is a warning first; an offset start without `startup T;` a note.

use lac_verify::simulate::arm::{ArmSetup, simulate_with};
use lac_verify::simulate::number;
use lac_verify::simulate::robot::{Hardware, Run};

use crate::machine::{Format, SimKind, Simulated};
use crate::sim_args::{SimArgs, fixed, say, shown, true_theta};
use crate::{Failure, plot};

/// Simulates the compiled manipulator `c` of `file` as `args` say.
pub fn simulate(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    args: &SimArgs,
    format: Format,
) -> Result<(), Failure> {
    let base = ArmSetup::of_spec(c, args.dt, args.time);
    let setup = setup_of(c, &base, args)?;
    limit_warnings(file, c, &setup, &base.q0, args.time);
    announce(c, &setup, &base.q0, args, format);
    let start = std::time::Instant::now();
    let run = simulate_with(c, &setup, |_, _| {}).map_err(Failure::Usage)?;
    let seconds = start.elapsed().as_secs_f64();
    if format != Format::Human {
        crate::machine::simulated(format, &simulated(file, c, &setup, &run, args, seconds))?;
    } else {
        print_summary(file, c, &run, args, seconds);
    }
    write_files(file, c, &run, args, format)
}

/// The run `args` ask for: the spec's truth unless `--theta`, the start `--x0` or rest at
/// q_d(0) (`base`), the sensor's noise, quantum and velocity filter.
fn setup_of(
    c: &lac_generator::robot::CompiledRobot,
    base: &ArmSetup,
    args: &SimArgs,
) -> Result<ArmSetup, Failure> {
    let r = &c.robot;
    let theta = true_theta(&r.params, r.truth.clone(), &args.theta).map_err(Failure::Usage)?;
    let names: Vec<String> = (1..=r.n)
        .map(|i| format!("q{i}"))
        .chain((1..=r.n).map(|i| format!("dq{i}")))
        .collect();
    let x0 = crate::sim_args::initial_state(
        &names,
        [base.q0.clone(), base.dq0.clone()].concat(),
        &args.x0,
    )
    .map_err(Failure::Usage)?;
    Ok(ArmSetup {
        theta,
        q0: x0[..r.n].to_vec(),
        dq0: x0[r.n..].to_vec(),
        hardware: Hardware {
            quantum: args.quantize,
            noise: args.noise,
            velocity_filter: args.velocity_filter,
            ..Hardware::default()
        },
        ..base.clone()
    })
}

/// The line that says what is simulated.
fn announce(
    c: &lac_generator::robot::CompiledRobot,
    setup: &ArmSetup,
    qd0: &[f64],
    args: &SimArgs,
    format: Format,
) {
    let r = &c.robot;
    let sensor = crate::sim_args::sensor_text(&lac_verify::simulate::Sensor {
        noise: args.noise,
        quantum: args.quantize,
        filter: 0.0,
    });
    let lag = if args.velocity_filter > 0.0 {
        format!(
            ", q̇ from a difference filtered with τ = {} s",
            number(args.velocity_filter)
        )
    } else {
        String::new()
    };
    say(
        format,
        format!(
            "simulating `{}` ({} joints) {} along its desired trajectory{}: truth ({}), dt = {} s, {} s{sensor}{lag}",
            r.name,
            r.n,
            start_text(setup, qd0),
            r.startup
                .map(|t| format!(", blended in over {} s (`startup`)", number(t)))
                .unwrap_or_default(),
            shown(&r.params, &setup.theta),
            number(args.dt),
            number(args.time)
        ),
    );
}

/// The run for `--format json|junit`.
fn simulated(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    setup: &ArmSetup,
    run: &Run,
    args: &SimArgs,
    seconds: f64,
) -> Simulated {
    let r = &c.robot;
    let after = args.time / 2.0;
    Simulated {
        file: file.to_owned(),
        name: r.name.to_string(),
        theta: r
            .params
            .iter()
            .map(|p| p.name.to_string())
            .zip(setup.theta.iter().copied())
            .collect(),
        dt: args.dt,
        time: args.time,
        seconds,
        samples: run.t.len(),
        diverged: run.diverged.as_ref().map(|d| (d.t, d.what.clone())),
        estimates: c
            .law
            .estimates
            .iter()
            .zip(&run.estimates)
            .filter_map(|(e, tr)| tr.last().map(|v| (e.field.clone(), *v)))
            .collect(),
        kind: SimKind::Robot {
            after,
            joints: (0..r.n)
                .map(|i| {
                    (
                        run.max_error(i, after),
                        run.rms_error(i, after),
                        run.max_torque(i),
                    )
                })
                .collect(),
        },
    }
}

/// The summary for a person: per joint, and the estimates at the end (or what to run when
/// the loop diverged).
fn print_summary(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    run: &Run,
    args: &SimArgs,
    seconds: f64,
) {
    println!("    {} samples in {seconds:.2} s", run.t.len());
    for line in run.summary(args.time / 2.0).lines() {
        println!("    {line}");
    }
    if run.diverged.is_some() {
        println!(
            "    `lipgen verify {file} --dt {}` finds the largest period that passes and the ε that would pass at this one",
            number(args.dt)
        );
    } else {
        let last: Vec<String> = run
            .estimates
            .iter()
            .zip(&c.law.estimates)
            .filter_map(|(tr, e)| tr.last().map(|v| format!("{} = {}", e.symbol, fixed(*v))))
            .collect();
        println!("    estimates at the end: {}", last.join(", "));
    }
}

/// `from rest at q_d(0)`, or the start `--x0` gave.
fn start_text(setup: &ArmSetup, qd0: &[f64]) -> String {
    let at_rest = setup.dq0.iter().all(|&v| v == 0.0);
    match (setup.q0.as_slice() == qd0, at_rest) {
        (true, true) => "from rest at q_d(0)".into(),
        _ => {
            let q: Vec<String> = setup.q0.iter().map(|v| fixed(*v)).collect();
            let dq: Vec<String> = setup.dq0.iter().map(|v| fixed(*v)).collect();
            format!("from q(0) = ({}), q̇(0) = ({})", q.join(", "), dq.join(", "))
        }
    }
}

/// Warnings on standard error: where q_d leaves a joint's range or speed limit, a start outside
/// a range, and a start away from q_d(0) that no start-up blend eases.
fn limit_warnings(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    setup: &ArmSetup,
    qd0: &[f64],
    t_end: f64,
) {
    use lac_verify::simulate::joint_limits;
    for e in joint_limits::trajectory(c, t_end, 1e-3) {
        eprintln!("{file}: warning: the desired trajectory {e}");
    }
    for (i, (lo, hi)) in joint_limits::outside(c, &setup.q0) {
        eprintln!(
            "{file}: warning: the start q{} = {} lies outside the joint's range [{lo}, {hi}]",
            i + 1,
            setup.q0[i]
        );
    }
    let offset = setup
        .q0
        .iter()
        .zip(qd0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if offset > 0.0 && c.robot.startup.is_none() {
        eprintln!(
            "{file}: note: the start is {} rad from q_d(0) and the law meets that step at once; \
             a `startup T;` line blends the reference in from the measured start over T seconds",
            fixed(offset)
        );
    }
}

/// The `--csv` and `--plot` files of a run, each announced as `format` says.
fn write_files(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    run: &lac_verify::simulate::robot::Run,
    args: &SimArgs,
    format: Format,
) -> Result<(), Failure> {
    if let Some(path) = &args.csv {
        let fields: Vec<String> = c.law.estimates.iter().map(|e| e.field.clone()).collect();
        super::csv::robot(run, &fields, path)?;
        say(format, format!("    wrote {}", path.display()));
    }
    if let Some(path) = &args.plot {
        let names: Vec<String> = c.law.estimates.iter().map(|e| e.symbol.clone()).collect();
        plot::arm(
            run,
            &names,
            &format!("{} — closed loop, {}", c.robot.name, file),
            path,
        )?;
        say(format, format!("    wrote {}", path.display()));
    }
    Ok(())
}
