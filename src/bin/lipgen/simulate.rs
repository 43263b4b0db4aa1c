//! `lipgen simulate`: a controller spec's closed loop with its plant block, its summary, CSV
//! and figure; a manipulator spec goes to [`crate::arm`].

use std::path::Path;

use crate::machine::{self, Format};
use crate::sim_args::{SimArgs, fixed, initial_state, say, sensor_text, shown, true_theta};
use crate::{Failure, arm, csv, plot, progress, read_source};

/// `lipgen simulate`: the closed loop through the law's IR, with a summary and a figure.
pub fn simulate(spec: &Path, args: &SimArgs, format: Format) -> Result<(), Failure> {
    use lac_verify::simulate::{number, simulate_with};
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        let c = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
        return arm::simulate(&file, &c, args, format);
    }
    if lac_generator::backstep::is_chain(&source) {
        return Err(format!(
            "{file}: `lipgen simulate` runs a controller's plant block or a robot; a chain has neither: `lipgen verify {file} --dt T` runs its sampled loop on the chain's own dynamics"
        )
        .into());
    }
    let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
    let model = &compiled.model;
    let plant = model
        .plant
        .as_ref()
        .ok_or_else(|| format!("{file}: no `plant {{ … }}` block to simulate"))?;
    let setup = setup_of(&file, model, plant, args)?;
    setup
        .steps()
        .map_err(|e| Failure::Usage(format!("--time, --dt: {e}")))?;
    say(
        format,
        format!(
            "simulating `{}`: θ = ({}), dt = {} s, {} s{}",
            model.name,
            shown(&model.params, &setup.theta),
            number(args.dt),
            number(args.time),
            sensor_text(&setup.sensor)
        ),
    );
    let start = std::time::Instant::now();
    let mut meter = progress::Meter::new(args.progress, args.time);
    let result = simulate_with(&compiled, &setup, |p| meter.update(p));
    meter.finish();
    let result = result?;
    let fields: Vec<String> = compiled
        .law
        .estimates
        .iter()
        .map(|e| e.field.clone())
        .collect();
    if format == Format::Human {
        report(&result, start.elapsed().as_secs_f64());
    } else {
        let seconds = start.elapsed().as_secs_f64();
        machine::simulated(
            format,
            &simulated(&file, model, &setup, &result, &fields, seconds),
        )?;
    }
    if let Some(path) = &args.csv {
        csv::controller(&result, &fields, path)?;
        say(format, format!("    wrote {}", path.display()));
    }
    if let Some(path) = &args.plot {
        plot::run(
            &result,
            &format!("{} — closed loop, {file}", model.name),
            path,
        )?;
        say(format, format!("    wrote {}", path.display()));
    }
    Ok(())
}

/// The run `args` ask for on the spec's plant: its truth (or `--theta`), its start (or
/// `--x0`), the sensor.
fn setup_of(
    file: &str,
    model: &lac_generator::model::Model,
    plant: &lac_generator::model::plant::Plant,
    args: &SimArgs,
) -> Result<lac_verify::simulate::Setup, Failure> {
    let state_names: Vec<String> = plant.states.iter().map(|s| s.to_string()).collect();
    let theta =
        true_theta(&model.params, plant.theta.clone(), &args.theta).map_err(Failure::Usage)?;
    if let Some(j) = theta.iter().position(|v| v.is_nan()) {
        let at = plant.span.start();
        let name = &model.params[j].name;
        return Err(Failure::Usage(format!(
            "{file}:{}:{}: the plant gives no true value for `{name}`: add it to the plant's `theta` item, or run with --theta {name}=…",
            at.line,
            at.column + 1
        )));
    }
    Ok(lac_verify::simulate::Setup {
        theta,
        dt: args.dt,
        t_end: args.time,
        substeps: 4,
        sensor: lac_verify::simulate::Sensor {
            noise: args.noise,
            quantum: args.quantize,
            filter: args.velocity_filter,
        },
        eps: None,
        init: Some(
            initial_state(&state_names, plant.init.clone(), &args.x0).map_err(Failure::Usage)?,
        ),
    })
}

/// The run for `--format json|junit`.
fn simulated(
    file: &str,
    model: &lac_generator::model::Model,
    setup: &lac_verify::simulate::Setup,
    result: &lac_verify::simulate::Run,
    fields: &[String],
    seconds: f64,
) -> machine::Simulated {
    let sm = &result.summary;
    machine::Simulated {
        file: file.to_owned(),
        name: model.name.to_string(),
        theta: model
            .params
            .iter()
            .map(|p| p.name.to_string())
            .zip(setup.theta.iter().copied())
            .collect(),
        dt: setup.dt,
        time: setup.t_end,
        seconds,
        samples: sm.samples,
        diverged: result.diverged.as_ref().map(|d| (d.t, d.what.clone())),
        estimates: fields.iter().cloned().zip(sm.estimates.clone()).collect(),
        kind: machine::SimKind::Controller {
            e0: sm.e0,
            v_first: sm.v_first,
            v_last: sm.v_last,
            max_rise: sm.max_rise,
            tail: sm.tail_error,
            band: result.eps.map(|eps| machine::Band {
                eps,
                entered: result.entered(),
                closest: result.closest(),
            }),
        },
    }
}

/// The summary of a run: how e, V and the estimates went, or where the loop diverged; never a
/// number computed past the divergence, never inf or NaN.
pub fn report(result: &lac_verify::simulate::Run, seconds: f64) {
    let sm = &result.summary;
    println!("    {} samples in {seconds:.2} s", sm.samples);
    if let Some(d) = &result.diverged {
        println!(
            "    the loop diverged at t = {:.6} s: {} became infinite or not a number after {} finite \
             sample{}; nothing past that point is reported",
            d.t,
            d.what,
            sm.samples,
            if sm.samples == 1 { "" } else { "s" }
        );
    }
    if let (Some(e0), None) = (sm.e0, &result.diverged) {
        println!(
            "    e(0) = {e0:.4}, max |e| over the last quarter = {:.4e}",
            result.tail_error()
        );
    } else if let Some(e0) = sm.e0 {
        println!("    e(0) = {e0:.4}");
    }
    match (result.eps, result.entered()) {
        (Some(eps), Some(t)) => println!("    e entered |e| ≤ ε = {eps} at t = {t:.3} s"),
        (Some(eps), None) if result.diverged.is_none() => match result.closest() {
            Some((m, t)) => println!(
                "    e did not enter |e| ≤ ε = {eps}: the closest was |e| = {m:.6e} at t = {} s, {:.3e} above ε",
                lac_verify::simulate::time(t),
                m - eps
            ),
            None => println!("    e did not enter |e| ≤ ε = {eps}"),
        },
        _ => {}
    }
    if let (Some(first), Some(last)) = (sm.v_first, sm.v_last) {
        let rise = sm
            .max_rise
            .map_or(String::from("none (one sample)"), |r| format!("{r:.2e}"));
        println!("    V: {first:.4e} → {last:.4e}, largest rise between samples {rise}");
    }
    if sm.samples > 0 {
        let ends: Vec<String> = result
            .names
            .iter()
            .zip(&sm.estimates)
            .map(|(name, v)| format!("{name} = {}", fixed(*v)))
            .collect();
        let when = if result.diverged.is_some() {
            "at the last finite sample"
        } else {
            "at the end"
        };
        println!("    estimates {when}: {}", ends.join(", "));
    }
}
