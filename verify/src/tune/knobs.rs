//! The design knobs of a manipulator spec, as the tuner moves them: K_D and Λ per joint, a
//! factor per adaptation-gain set, ε per joint (moved together) and the start-up blend's
//! duration — and the spec lines that write a design down.

use lac_generator::robot::CompiledRobot;
use lac_generator::robot::arc::Arc;
use lac_generator::robot::lower::RobotLawKind;

use crate::simulate::sampled::Spec;

/// The names of the gain sets, as `gains` writes them.
const SETS: [&str; 3] = ["a", "alpha", "beta"];

/// One design.
#[derive(Clone, Debug, PartialEq)]
pub struct Knobs {
    /// K_D per joint.
    pub kd: Vec<f64>,
    /// Λ per joint.
    pub lambda: Vec<f64>,
    /// Γ_a, Γ_α, Γ_β as factors on the spec's; `None` for a set the law has no estimate of.
    pub gains: [Option<f64>; 3],
    /// ε per joint (smooth and layer laws; `None` for the others).
    pub eps: Option<Vec<f64>>,
    /// The start-up blend's duration (`None` when the spec has no `startup`).
    pub startup: Option<f64>,
}

/// `x` to three significant digits: what a person writes, and what is evaluated — the double
/// nearest the decimal written, as parsing the tuned spec gives it (177·0.01 would be one bit
/// away from 1.77, and a design at the edge of what the loop tolerates can turn on one bit).
fn round3(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.2e}").parse().unwrap_or(x)
}

/// The shortest decimal of `x` rounded to three significant digits.
fn shown(x: f64) -> String {
    // Rust prints the shortest decimal that parses back to the same double.
    format!("{}", round3(x))
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| shown(x)).collect();
    format!("[{}]", items.join(", "))
}

impl Knobs {
    /// The spec's own design.
    pub fn of(c: &CompiledRobot) -> Knobs {
        let r = &c.robot;
        let used = [
            r.n_a > 0,
            r.n_alpha > 0,
            r.nonlinear.iter().any(Option::is_some),
        ];
        Knobs {
            kd: r.kd.clone(),
            lambda: r.lambda.clone(),
            gains: used.map(|u| u.then_some(1.0)),
            eps: r.law.eps().map(<[f64]>::to_vec),
            startup: r.startup,
        }
    }

    /// How many scalar knobs the search moves: K_D and Λ per joint, the gain sets in use, ε
    /// (one factor) and the blend.
    pub fn len(&self) -> usize {
        2 * self.kd.len()
            + self.gains.iter().flatten().count()
            + usize::from(self.eps.is_some())
            + usize::from(self.startup.is_some())
    }

    /// Whether there is nothing to move (never: every robot has K_D and Λ).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The design with knob `k` (in [`Knobs::len`]'s order) multiplied by `f` and rounded to
    /// three significant digits; `None` when that leaves what the law can hold (an ε whose
    /// constants would not fit) or changes nothing.
    pub fn scaled(&self, k: usize, f: f64) -> Option<Knobs> {
        let mut out = self.clone();
        let n = self.kd.len();
        let mut k = k;
        if k < n {
            out.kd[k] = round3(self.kd[k] * f);
        } else if k < 2 * n {
            out.lambda[k - n] = round3(self.lambda[k - n] * f);
        } else {
            k -= 2 * n;
            let sets: Vec<usize> = (0..3).filter(|&s| self.gains[s].is_some()).collect();
            if k < sets.len() {
                let s = sets[k];
                out.gains[s] = self.gains[s].map(|g| round3(g * f));
            } else if k == sets.len() && self.eps.is_some() {
                let eps: Vec<f64> = self.eps.as_ref()?.iter().map(|e| round3(e * f)).collect();
                if !eps.iter().all(|&e| e > 0.0 && Arc::new(e).fits()) {
                    return None;
                }
                out.eps = Some(eps);
            } else {
                out.startup = self.startup.map(|t| round3(t * f));
            }
        }
        (out != *self).then_some(out)
    }

    /// The robot with this design, its law derived again.
    pub fn apply(&self, c: &CompiledRobot) -> Result<CompiledRobot, String> {
        let mut robot = c.robot.clone();
        robot.kd.clone_from(&self.kd);
        robot.lambda.clone_from(&self.lambda);
        for (set, factor) in self.gains.iter().enumerate() {
            if let Some(f) = factor {
                // Rounded as `lines` writes them, so the spec written is the design scored.
                for g in &mut robot.gains[set] {
                    *g = round3(*g * f);
                }
            }
        }
        if let Some(eps) = &self.eps {
            robot.law = robot.law.with_eps(eps);
        }
        robot.startup = self.startup;
        if self
            .kd
            .iter()
            .chain(&self.lambda)
            .any(|&x| x.is_nan() || x <= 0.0)
        {
            return Err("K_D and Λ must be positive".into());
        }
        let law = lac_generator::robot::law::derive(&mut robot);
        Ok(CompiledRobot { robot, law })
    }

    /// The spec items that write this design, `(item, line)` in spec order: `lambda`, `kd`,
    /// `gains`, `law` (only for a law with ε) and `startup` (only with a blend).
    pub fn lines(&self, c: &CompiledRobot) -> Vec<(&'static str, String)> {
        let r = &c.robot;
        let mut out = vec![
            ("lambda", format!("lambda {};", list(&self.lambda))),
            ("kd", format!("kd {};", list(&self.kd))),
        ];
        let sets: Vec<String> = (0..3)
            .filter_map(|s| {
                let f = self.gains[s]?;
                let spec = &r.gains[s];
                // Every entry the spec wrote (a gain vector is not broadcast: an estimate past
                // its end has gain 1), each scaled.
                let v: Vec<f64> = if spec.is_empty() {
                    vec![f]
                } else {
                    spec.iter().map(|g| g * f).collect()
                };
                Some(format!("{} {}", SETS[s], list(&v)))
            })
            .collect();
        if !sets.is_empty() {
            out.push(("gains", format!("gains {};", sets.join(", "))));
        }
        if let (Some(eps), RobotLawKind::Smooth(_) | RobotLawKind::Layer(_)) = (&self.eps, &r.law) {
            let rounded: Vec<f64> = eps.iter().map(|&e| round3(e)).collect();
            let line = Spec::Robot(c).law_line(&rounded);
            out.push(("law", line));
        }
        if let Some(t) = self.startup {
            out.push(("startup", format!("startup {};", shown(t))));
        }
        out
    }
}

/// The spec's text with each item of `lines` replaced (from its keyword at the start of a line
/// to the `;` that ends it), or inserted before the closing `}` when the spec lacks it.
pub fn rewrite(source: &str, lines: &[(&str, String)]) -> String {
    let mut text = source.to_string();
    for (item, line) in lines {
        match find_item(&text, item) {
            Some((start, end)) => text.replace_range(start..end, line),
            None => {
                if let Some(close) = text.rfind('}') {
                    text.insert_str(close, &format!("    {line}\n"));
                }
            }
        }
    }
    text
}

/// The byte range of item `item` in `text`: from its keyword, first on its line, to its `;`
/// (outside comments it may span lines; a `;` always ends an item).
fn find_item(text: &str, item: &str) -> Option<(usize, usize)> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_start();
        let indent = line.len() - body.len();
        let word: String = body
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if word == item {
            let start = offset + indent;
            let end = start + text[start..].find(';')? + 1;
            return Some((start, end));
        }
        offset += line.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits() {
        assert_eq!(round3(1.7712).to_bits(), 1.77f64.to_bits());
        assert_eq!(round3(-0.066049), -0.066);
        assert_eq!(round3(0.012345), 0.0123);
        assert_eq!(round3(98765.0), 98800.0);
        assert_eq!(shown(20.0), "20");
        assert_eq!(shown(0.0707), "0.0707");
        assert_eq!(shown(1.23456), "1.23");
        assert_eq!(shown(0.0000123456), "0.0000123");
    }

    #[test]
    fn rewrite_replaces_items_and_adds_missing_ones() {
        let spec = "pub robot R {\n    joints 1;\n    kd [10];\n    law smooth(eps = [\n        0.05]);\n}\n";
        let out = rewrite(
            spec,
            &[
                ("kd", "kd [20];".into()),
                ("law", "law smooth(eps = [0.1]);".into()),
                ("startup", "startup 0.5;".into()),
            ],
        );
        assert_eq!(
            out,
            "pub robot R {\n    joints 1;\n    kd [20];\n    law smooth(eps = [0.1]);\n    startup 0.5;\n}\n"
        );
        // A word that only starts like an item is not it.
        assert_eq!(find_item("    kdx [1];\n", "kd"), None);
    }
}
