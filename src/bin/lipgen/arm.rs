//! `lipgen simulate` of a manipulator spec: the closed loop through the law's IR
//! (`lac_verify::arm`) from rest at q = 0 along the spec's `desired` trajectory with its
//! `truth`, a summary per joint and the figure.

use lac_verify::arm::{ArmSetup, simulate_with};
use lac_verify::robot::Hardware;
use lac_verify::simulate::number;

use crate::{Failure, SimArgs, fixed, plot, shown, true_theta};

/// Simulates the compiled manipulator `c` of `file` as `args` say.
pub fn simulate(
    file: &str,
    c: &lac_generator::robot::CompiledRobot,
    args: &SimArgs,
) -> Result<(), Failure> {
    let r = &c.robot;
    let theta = true_theta(&r.params, r.truth.clone(), &args.theta).map_err(Failure::Usage)?;
    let base = ArmSetup::of_spec(c, args.dt, args.time);
    let names: Vec<String> = (1..=r.n)
        .map(|i| format!("q{i}"))
        .chain((1..=r.n).map(|i| format!("dq{i}")))
        .collect();
    let x0 = crate::initial_state(
        &names,
        [base.q0.clone(), base.dq0.clone()].concat(),
        &args.x0,
    )
    .map_err(Failure::Usage)?;
    let setup = ArmSetup {
        theta,
        q0: x0[..r.n].to_vec(),
        dq0: x0[r.n..].to_vec(),
        hardware: Hardware {
            quantum: args.quantize,
            noise: args.noise,
            velocity_filter: args.velocity_filter,
            ..Hardware::default()
        },
        ..base
    };
    let sensor = crate::sensor_text(&lac_verify::simulate::Sensor {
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
    println!(
        "simulating `{}` ({} joints) from rest along its desired trajectory: truth ({}), dt = {} s, {} s{sensor}{lag}",
        r.name,
        r.n,
        shown(&r.params, &setup.theta),
        number(args.dt),
        number(args.time)
    );
    let start = std::time::Instant::now();
    let run = simulate_with(c, &setup, |_, _| {}).map_err(Failure::Usage)?;
    println!(
        "    {} samples in {:.2} s",
        run.t.len(),
        start.elapsed().as_secs_f64()
    );
    let names: Vec<String> = c.law.estimates.iter().map(|e| e.symbol.clone()).collect();
    let after = args.time / 2.0;
    for line in run.summary(after).lines() {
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
            .zip(&names)
            .filter_map(|(tr, n)| tr.last().map(|v| format!("{n} = {}", fixed(*v))))
            .collect();
        println!("    estimates at the end: {}", last.join(", "));
    }
    if let Some(path) = &args.csv {
        let fields: Vec<String> = c.law.estimates.iter().map(|e| e.field.clone()).collect();
        super::csv::robot(&run, &fields, path)?;
        println!("    wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        plot::arm(
            &run,
            &names,
            &format!("{} — closed loop, {file}", r.name),
            path,
        )?;
        println!("    wrote {}", path.display());
    }
    Ok(())
}
