//! What the commands found, as data: decided once, then written for a person, as JSON
//! ([`crate::json`]) or as JUnit ([`crate::cases`]) by [`crate::machine`].

use lac_verify::prove::Verdict;

/// How a command writes its results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Text for a person (tables, summaries).
    Human,
    /// One JSON document (its schema: docs/reference.md, "Machine-readable output").
    Json,
    /// A JUnit XML report, one test case per claim (or per check or simulation outcome).
    Junit,
}

/// Every claim of a spec decided, and the sampled-data check when asked for.
pub struct Decided {
    /// The spec file, as given.
    pub file: String,
    /// Its text.
    pub source: String,
    /// The controller's or robot's name.
    pub name: String,
    /// One verdict per claim, in claim order.
    pub verdicts: Vec<Verdict>,
    /// With `--dt`: the check at that period.
    pub sampled: Option<Sampled>,
}

/// The sampled-data check of `verify --dt T`, in both machine forms.
pub struct Sampled {
    /// The period T.
    pub dt: f64,
    /// The `sampled` member of the JSON document.
    pub json: serde_json::Value,
    /// Each scenario: its label, and why it failed.
    pub scenarios: Vec<(String, Option<String>)>,
    /// Whether the loop passed at T.
    pub passed: bool,
}

/// What `check` found in a spec that compiles.
pub struct Checked {
    /// The controller's or robot's name.
    pub name: String,
    /// The control and update laws, one per line.
    pub law: Vec<String>,
    /// The bounds the generator derived, `(name, L)`.
    pub derived: Vec<(String, String)>,
    /// Design warnings, `file:line:col: warning: …`.
    pub warnings: Vec<String>,
}

/// The outcome of `check`: what it found, or the spec's mistakes.
pub type CheckOutcome = Result<Checked, lac_generator::Diagnostics>;

/// A finished `simulate` run, for the machine formats.
pub struct Simulated {
    /// The spec file, as given.
    pub file: String,
    /// The controller's or robot's name.
    pub name: String,
    /// The true parameters, by name.
    pub theta: Vec<(String, f64)>,
    /// The controller's sample time in seconds.
    pub dt: f64,
    /// The simulated time in seconds.
    pub time: f64,
    /// Wall-clock seconds the run took.
    pub seconds: f64,
    /// Samples with finite values.
    pub samples: usize,
    /// When and what left the reals, if the loop diverged.
    pub diverged: Option<(f64, String)>,
    /// Each estimate at the last finite sample, by field name.
    pub estimates: Vec<(String, f64)>,
    /// What only a controller or only a robot has.
    pub kind: SimKind,
}

/// The part of a run's summary particular to controllers or to robots.
pub enum SimKind {
    /// A scalar-error controller.
    Controller {
        /// e at t = 0.
        e0: Option<f64>,
        /// V at t = 0.
        v_first: Option<f64>,
        /// V at the last finite sample.
        v_last: Option<f64>,
        /// V's largest rise between consecutive samples.
        max_rise: Option<f64>,
        /// max |e| over the last quarter of the run.
        tail: Option<f64>,
        /// The smooth law's band |e| ≤ ε.
        band: Option<Band>,
    },
    /// A manipulator: per joint max |q̃|, RMS q̃ (for t ≥ `after`) and max |τ|.
    Robot {
        /// The start of the window of the error figures.
        after: f64,
        /// `(max |q̃_i|, RMS q̃_i, max |τ_i|)` per joint.
        joints: Vec<(Option<f64>, Option<f64>, Option<f64>)>,
    },
}

/// How e met the smooth law's band |e| ≤ ε in a run.
#[derive(Clone, Copy)]
pub struct Band {
    /// ε.
    pub eps: f64,
    /// When e first entered the band.
    pub entered: Option<f64>,
    /// When it did not: the smallest |e| and when it was first reached.
    pub closest: Option<(f64, f64)>,
}
