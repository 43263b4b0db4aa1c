//! The arc of eq. (79): where the robot law's switching function c(s) leaves the line √3·|s|
//! for a circular arc, and the ε for which its constants are normal f64s.

/// The constants c(s) of eq. (79) is built from, for one joint's ε: the line √3·|s| meets the arc
/// tangentially at κ = (√3−1)ε/2, the arc has radius r = (√3−1)ε and centre height b = (2−√3)ε.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// κ, where the line meets the arc (also the width of sat(s/κ), eq. 84).
    pub kappa: f64,
    /// r², as emitted.
    pub r2: f64,
    /// b.
    pub b: f64,
}

impl Arc {
    /// The constants for ε.
    pub fn new(eps: f64) -> Arc {
        let r3 = 3f64.sqrt();
        let r = (r3 - 1.0) * eps;
        Arc {
            kappa: r / 2.0,
            r2: r * r,
            b: (2.0 - r3) * eps,
        }
    }

    /// Whether every constant is a normal f64 (finite, and not so small that it lost its
    /// precision or became 0), as the emitted law needs.
    pub fn fits(&self) -> bool {
        [self.kappa, self.r2, self.b].iter().all(|x| x.is_normal())
    }

    /// The smallest and the largest ε whose constants all fit (r² = ((√3−1)ε)² decides both).
    pub fn eps_range() -> (f64, f64) {
        let r3m1 = 3f64.sqrt() - 1.0;
        (f64::MIN_POSITIVE.sqrt() / r3m1, f64::MAX.sqrt() / r3m1)
    }
}
