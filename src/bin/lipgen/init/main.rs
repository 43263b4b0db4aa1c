//! Runs the controller of `specs/shaft.lac` on its plant for 20 s and prints how it went.

use your_crate::StribeckShaft;
use your_crate::closed_loop::run;

fn main() {
    let (t_end, dt) = (20.0, 1e-3);
    let r = run(t_end, dt);
    println!("`StribeckShaft` on its plant, {t_end} s at dt = {dt} s:");
    println!(
        "    e(0) = {:.4}, max |e| over the last quarter = {:.4e} (ε = {})",
        r.e0, r.tail, r.eps
    );
    match r.entered {
        Some(t) => println!("    e entered |e| ≤ ε at t = {t:.3} s"),
        None => println!("    e did not enter |e| ≤ ε"),
    }
    let estimates: Vec<String> = StribeckShaft::ESTIMATES
        .iter()
        .zip(r.estimates)
        .map(|(name, v)| format!("{name} = {v:.4}"))
        .collect();
    println!("    estimates at the end: {}", estimates.join(", "));
}
