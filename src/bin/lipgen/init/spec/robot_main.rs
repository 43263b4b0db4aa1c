//! Runs the controller of `specs/your_spec.lac` on the arm's own model for 10 s and prints how
//! it went.

use your_crate::closed_loop::run;

fn main() {
    // The period this crate simulates at; `lipgen verify specs/your_spec.lac --dt T` checks the
    // loop at your board's T, and `lipgen tune` chooses gains for it.
    let (t_end, dt) = (10.0, YOUR_DT);
    let r = run(t_end, dt);
    println!("`YourType` on its model, {t_end} s at dt = {dt} s, from rest at q_d(0):");
    if let Some(t) = r.diverged {
        println!("    the loop left the reals at t = {t:.3} s");
        return;
    }
    for (i, (e, tau)) in r.tail.iter().zip(&r.peak_torque).enumerate() {
        println!(
            "    joint {}: max |q̃| over the second half = {e:.4e}, peak |τ| = {tau:.4}",
            i + 1
        );
    }
}
