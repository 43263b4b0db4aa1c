//! The bias torque C(q, q̇)·q̇ + g(q) of a robot's model as the C emits it: the entries of C
//! that are not identically zero and g, printed from the model's IR as the other model
//! functions are, then summed row by row, column by column and g last — the order of the
//! Rust's `coriolis(q, q̇)·q̇ + gravity(q)`, so the two agree to round-off.

use crate::ir::Id;

use super::lower::Robot;

/// The bias's roots and how each row sums them.
pub(crate) struct Bias {
    /// Every root to print: row by row, the non-zero C entries then g.
    pub roots: Vec<Id>,
    /// Per row, its terms: `(k, Some(j))` for `roots[k]·q̇_j` (j from 0), `(k, None)` for
    /// `roots[k]` (g_i).
    pub rows: Vec<Vec<(usize, Option<usize>)>>,
}

impl Bias {
    /// The bias of `robot`'s model: C(q, q̇) and g as lowered (at the `theta` argument).
    pub fn of(robot: &Robot) -> Bias {
        let (mut roots, mut rows) = (Vec::new(), Vec::new());
        for (c_row, &g) in robot.coriolis.iter().zip(&robot.gravity) {
            let mut row = Vec::new();
            for (j, &c) in c_row.iter().enumerate() {
                if !robot.graph.is_zero(c) {
                    row.push((roots.len(), Some(j)));
                    roots.push(c);
                }
            }
            if !robot.graph.is_zero(g) {
                row.push((roots.len(), None));
                roots.push(g);
            }
            rows.push(row);
        }
        Bias { roots, rows }
    }

    /// Row `i` as one expression: the local `local(k)` holding `roots[k]`, times `dq(j)` for a C
    /// entry, summed left to right; `zero` for a row with no term.
    pub fn sum(
        &self,
        i: usize,
        local: impl Fn(usize) -> String,
        dq: impl Fn(usize) -> String,
        zero: &str,
    ) -> String {
        let terms: Vec<String> = self.rows[i]
            .iter()
            .map(|&(k, j)| match j {
                Some(j) => format!("{} * {}", local(k), dq(j)),
                None => local(k),
            })
            .collect();
        if terms.is_empty() {
            zero.to_owned()
        } else {
            terms.join(" + ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's 2-DOF arm: C = [[h·q̇₂, h·(q̇₁ + q̇₂)], [−h·q̇₁, 0]] and no gravity.
    const ARM: &str = "pub robot A {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        lambda [5, 5];
        kd [10, 10];
        gains a [1, 1, 1];
        law lp;
    }";

    #[test]
    fn capi_bias_sums_the_nonzero_coriolis_entries_and_g() {
        let c = crate::robot::compile_str("a.lac", ARM).unwrap_or_else(|d| panic!("{d}"));
        let bias = Bias::of(&c.robot);
        assert_eq!(
            bias.rows,
            vec![vec![(0, Some(0)), (1, Some(1))], vec![(2, Some(0))]]
        );
        assert_eq!(bias.roots.len(), 3);
        let text = |i| bias.sum(i, |k| format!("b{k}"), |j| format!("dq[{j}]"), "0.0");
        assert_eq!(text(0), "b0 * dq[0] + b1 * dq[1]");
        assert_eq!(text(1), "b2 * dq[0]");
    }

    #[test]
    fn capi_a_row_without_terms_is_zero() {
        let flat = ARM.replace("[a1 * sin(q2) * dq1, 0]", "[0, 0]");
        let c = crate::robot::compile_str("a.lac", &flat).unwrap_or_else(|d| panic!("{d}"));
        let bias = Bias::of(&c.robot);
        assert!(bias.rows[1].is_empty());
        assert_eq!(
            bias.sum(1, |k| format!("b{k}"), |j| format!("dq{j}"), "0.0"),
            "0.0"
        );
    }
}
