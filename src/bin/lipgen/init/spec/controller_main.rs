//! Runs the controller of `specs/your_spec.lac` on its plant for 20 s and prints how it went.

use your_crate::YourType;
use your_crate::closed_loop::run;

fn main() {
    let (t_end, dt) = (20.0, 1e-3);
    let r = run(t_end, dt);
    println!("`YourType` on its plant, {t_end} s at dt = {dt} s:");
    if let Some(t) = r.diverged {
        println!("    the loop left the reals at t = {t:.3} s");
        return;
    }
    println!(
        "    e(0) = {:.4}, max |e| over the last quarter = {:.4e}",
        r.e0, r.tail
    );
    match (r.eps, r.entered) {
        (Some(eps), Some(t)) => println!("    e entered |e| ≤ ε = {eps} at t = {t:.3} s"),
        (Some(eps), None) => println!("    e did not enter |e| ≤ ε = {eps}"),
        (None, _) => {}
    }
    let estimates: Vec<String> = YourType::ESTIMATE_NAMES
        .iter()
        .zip(&r.estimates)
        .map(|(name, v)| format!("{name} = {v:.4}"))
        .collect();
    println!("    estimates at the end: {}", estimates.join(", "));
}
