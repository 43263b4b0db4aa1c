//! Keywords of the spec language, in one place.

/// `controller Name { … }`.
pub const CONTROLLER: &str = "controller";
/// `chain Name { … }`: a strict-feedback chain (paper §3).
pub const CHAIN: &str = "chain";
/// `signals v, w;` — the measured signals x.
pub const SIGNALS: &str = "signals";
/// `error e: rate k, known φ₀;` — eq. (2) with rate k and known part φ₀.
pub const ERROR: &str = "error";
/// `rate k` inside `error`.
pub const RATE: &str = "rate";
/// `known φ₀` inside `error`.
pub const KNOWN: &str = "known";
/// `input b(x)` in the error item: ė = −k·e + φ₀ + f + b(x)·u.
pub const INPUT: &str = "input";
/// `limit u in [lo, hi];`: the actuator range, with adaptation frozen while u is clipped.
pub const LIMIT: &str = "limit";
/// `params a >= 0, b;` — the unknown parameters θ.
pub const PARAMS: &str = "params";
/// `ref θ₀` after a parameter's range: the reference point the laws compare f(x, θ) with.
pub const REF: &str = "ref";
/// `init θ̂(0)` after a parameter or term.
pub const INIT: &str = "init";
/// `gain γ` after a parameter or term.
pub const GAIN: &str = "gain";
/// `linear θᵀφ(x);` — gradient law.
pub const LINEAR: &str = "linear";
/// `lipschitz f(x, θ) bounds {θ_j: L_j(x)};` — Theorems 1–4.
pub const LIPSCHITZ: &str = "lipschitz";
/// `product [g…] * [h…] bounds g: […], h: […];` — Theorem 5.
pub const PRODUCT: &str = "product";
/// `bounds` after a term.
pub const BOUNDS: &str = "bounds";
/// `bounds auto`: derive every bound of the term.
pub const AUTO: &str = "auto";
/// `g:` in the bounds of a product.
pub const G: &str = "g";
/// `h:` in the bounds of a product.
pub const H: &str = "h";
/// `gbar: ḡ(x)` — Remark 2's bound ḡ(x) ≥ ‖g(x, 0)‖₁.
pub const GBAR: &str = "gbar";
/// `hbar: h̄(x)` — Remark 2's bound h̄(x) ≥ ‖h(x, 0)‖∞.
pub const HBAR: &str = "hbar";
/// `law sign;` or `law smooth(eps = ε);`.
pub const LAW: &str = "law";
/// The discontinuous law, eq. (9)–(10).
pub const SIGN: &str = "sign";
/// The continuous law with a boundary layer, eq. (12)–(15).
pub const SMOOTH: &str = "smooth";
/// `eps = ε` inside `smooth(…)`.
pub const EPS: &str = "eps";
/// `estimator full;` or `estimator scalar;`.
pub const ESTIMATOR: &str = "estimator";
/// One estimate per parameter, Theorem 1.
pub const FULL: &str = "full";
/// One estimate per term, Theorem 2.
pub const SCALAR: &str = "scalar";
/// `const name = value;`.
pub const CONST: &str = "const";
/// `real f32;` — the floating-point type of the emitted code.
pub const REAL: &str = "real";
/// `plant { … }` — the plant, for simulation and the check of the error dynamics.
pub const PLANT: &str = "plant";
/// `states s = s(0), …;` in the plant.
pub const STATES: &str = "states";
/// `der(s) = …;` in the plant.
pub const DER: &str = "der";
/// `signal x = …;` in the plant.
pub const SIGNAL: &str = "signal";
/// `theta θ_j = …;` in the plant: the true parameters.
pub const THETA: &str = "theta";
/// `track s = r(t);` in the plant: the state s is meant to follow the reference r(t).
pub const TRACK: &str = "track";

/// The items of a controller spec: what the parser accepts at the head of an item, and the
/// list an unknown one is told.
pub const ITEMS: &[&str] = &[
    SIGNALS, ERROR, PARAMS, CONST, LINEAR, LIPSCHITZ, PRODUCT, LAW, ESTIMATOR, LIMIT, REAL, PLANT,
];

/// Names the spec cannot use for its own signals, parameters or constants.
pub const RESERVED: &[&str] = &[
    "exp",
    "ln",
    "sqrt",
    "sin",
    "cos",
    "tanh",
    "abs",
    "sgn",
    "min",
    "max",
    "pi",
    "self",
    "Self",
    // names the emitted code uses for its own arguments and locals
    "theta",
    "dt",
    "u",
    "xs",
    "sigma",
    "e_bar",
    "abs_e_bar",
];

/// Whether a name would clash with the emitted code's locals (`t1`, `r0`, …) or Rust keywords.
pub fn is_reserved(name: &str) -> bool {
    let numbered = |p: char| {
        name.len() > 1 && name.starts_with(p) && name[1..].bytes().all(|b| b.is_ascii_digit())
    };
    RESERVED.contains(&name)
        || numbered('t')
        || numbered('r')
        || numbered('l')
        || name.starts_with("__")
}
