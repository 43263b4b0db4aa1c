//! The names the emitted code cannot give a spec's identifiers: the keywords of Rust and of C99,
//! the names the headers the C includes (`math.h`, `stdint.h`, `float.h`) and Rust's prelude
//! define, the runtime's, and characters C99 cannot spell. One table for both back ends, so
//! that a spec accepted for one is accepted for the other.

/// Why a name is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Taken {
    /// A keyword (or reserved word) of Rust.
    RustKeyword,
    /// A name of Rust's prelude or a primitive type (`Some`, `Ok`, `f64`, …), which a
    /// parameter or a type of that name would shadow or fail to bind.
    RustPrelude,
    /// A keyword of C99 (or C11's, which a C99 compiler in a newer mode reserves).
    CKeyword,
    /// A name `math.h`, `stdint.h` or `float.h` declares or defines (a function or a macro).
    CLibrary,
    /// The runtime's and the emitted code's own prefix, `lac_` (any case).
    Runtime,
    /// What C reserves for its implementation everywhere: a leading `_` and a capital or a
    /// second `_`. Appending cannot free such a name.
    CReserved,
    /// A character C99 does not allow in an identifier (not ASCII, or not a letter, digit or
    /// `_`).
    Unspellable,
}

impl Taken {
    /// What a message says the name is.
    pub fn describe(self) -> &'static str {
        match self {
            Taken::RustKeyword => "a Rust keyword",
            Taken::RustPrelude => "a name of Rust's prelude",
            Taken::CKeyword => "a C keyword",
            Taken::CLibrary => "a name the C library headers (math.h, stdint.h, float.h) define",
            Taken::Runtime => "in the runtime's namespace (`lac_…`)",
            Taken::CReserved => {
                "reserved to the C implementation (a leading `_` and a capital or a second `_`)"
            }
            Taken::Unspellable => "not a C99 identifier (ASCII letters, digits and `_` only)",
        }
    }
}

/// Rust's strict and reserved keywords (2024 edition), with `Self`.
const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield", "union",
];

/// Rust's prelude names and primitive types an emitted parameter, field or type would clash
/// with.
const RUST_PRELUDE: &[&str] = &[
    "Some",
    "None",
    "Ok",
    "Err",
    "Option",
    "Result",
    "Default",
    "Clone",
    "Copy",
    "Send",
    "Sync",
    "Sized",
    "Drop",
    "Fn",
    "FnMut",
    "FnOnce",
    "Box",
    "Vec",
    "String",
    "ToString",
    "Iterator",
    "IntoIterator",
    "Into",
    "From",
    "AsRef",
    "AsMut",
    "PartialEq",
    "Eq",
    "PartialOrd",
    "Ord",
    "Debug",
    "drop",
    "f32",
    "f64",
    "i8",
    "i16",
    "i32",
    "i64",
    "i128",
    "isize",
    "u8",
    "u16",
    "u32",
    "u64",
    "u128",
    "usize",
    "bool",
    "char",
    "str",
];

/// C99's keywords, and C11's and C23's that newer compilers reserve in every mode.
const C_KEYWORDS: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_Bool",
    "_Complex",
    "_Imaginary",
    "_Alignas",
    "_Alignof",
    "_Atomic",
    "_Generic",
    "_Noreturn",
    "_Static_assert",
    "_Thread_local",
    "bool",
    "true",
    "false",
    "alignas",
    "alignof",
    "nullptr",
    "static_assert",
    "thread_local",
    "typeof",
    "constexpr",
];

/// What the emitted C's headers declare: math.h's functions (with their `f` and `l` forms) and
/// macros, stdint.h's types and limits, float.h's limits.
const C_LIBRARY: &[&str] = &[
    // math.h
    "acos",
    "asin",
    "atan",
    "atan2",
    "cos",
    "sin",
    "tan",
    "acosh",
    "asinh",
    "atanh",
    "cosh",
    "sinh",
    "tanh",
    "exp",
    "exp2",
    "expm1",
    "frexp",
    "ilogb",
    "ldexp",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "modf",
    "scalbn",
    "scalbln",
    "cbrt",
    "fabs",
    "hypot",
    "pow",
    "sqrt",
    "erf",
    "erfc",
    "lgamma",
    "tgamma",
    "ceil",
    "floor",
    "nearbyint",
    "rint",
    "lrint",
    "llrint",
    "round",
    "lround",
    "llround",
    "trunc",
    "fmod",
    "remainder",
    "remquo",
    "copysign",
    "nan",
    "nextafter",
    "nexttoward",
    "fdim",
    "fmax",
    "fmin",
    "fma",
    "fpclassify",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "signbit",
    "isgreater",
    "isgreaterequal",
    "isless",
    "islessequal",
    "islessgreater",
    "isunordered",
    "sincos",
    "HUGE_VAL",
    "HUGE_VALF",
    "HUGE_VALL",
    "INFINITY",
    "NAN",
    "FP_INFINITE",
    "FP_NAN",
    "FP_NORMAL",
    "FP_SUBNORMAL",
    "FP_ZERO",
    "FP_FAST_FMA",
    "FP_ILOGB0",
    "FP_ILOGBNAN",
    "MATH_ERRNO",
    "MATH_ERREXCEPT",
    "math_errhandling",
    "float_t",
    "double_t",
    "M_PI",
    "M_E",
    // stdint.h
    "int8_t",
    "int16_t",
    "int32_t",
    "int64_t",
    "uint8_t",
    "uint16_t",
    "uint32_t",
    "uint64_t",
    "int_least8_t",
    "int_least16_t",
    "int_least32_t",
    "int_least64_t",
    "uint_least8_t",
    "uint_least16_t",
    "uint_least32_t",
    "uint_least64_t",
    "int_fast8_t",
    "int_fast16_t",
    "int_fast32_t",
    "int_fast64_t",
    "uint_fast8_t",
    "uint_fast16_t",
    "uint_fast32_t",
    "uint_fast64_t",
    "intptr_t",
    "uintptr_t",
    "intmax_t",
    "uintmax_t",
    "INT8_MIN",
    "INT8_MAX",
    "INT16_MIN",
    "INT16_MAX",
    "INT32_MIN",
    "INT32_MAX",
    "INT64_MIN",
    "INT64_MAX",
    "UINT8_MAX",
    "UINT16_MAX",
    "UINT32_MAX",
    "UINT64_MAX",
    "INTPTR_MIN",
    "INTPTR_MAX",
    "UINTPTR_MAX",
    "INTMAX_MIN",
    "INTMAX_MAX",
    "UINTMAX_MAX",
    "PTRDIFF_MIN",
    "PTRDIFF_MAX",
    "SIZE_MAX",
    "SIG_ATOMIC_MIN",
    "SIG_ATOMIC_MAX",
    "WCHAR_MIN",
    "WCHAR_MAX",
    "WINT_MIN",
    "WINT_MAX",
    "INT8_C",
    "INT16_C",
    "INT32_C",
    "INT64_C",
    "UINT8_C",
    "UINT16_C",
    "UINT32_C",
    "UINT64_C",
    "INTMAX_C",
    "UINTMAX_C",
    // float.h
    "FLT_RADIX",
    "FLT_ROUNDS",
    "FLT_EVAL_METHOD",
    "DECIMAL_DIG",
    "FLT_MANT_DIG",
    "DBL_MANT_DIG",
    "LDBL_MANT_DIG",
    "FLT_DIG",
    "DBL_DIG",
    "LDBL_DIG",
    "FLT_MIN_EXP",
    "DBL_MIN_EXP",
    "LDBL_MIN_EXP",
    "FLT_MIN_10_EXP",
    "DBL_MIN_10_EXP",
    "LDBL_MIN_10_EXP",
    "FLT_MAX_EXP",
    "DBL_MAX_EXP",
    "LDBL_MAX_EXP",
    "FLT_MAX_10_EXP",
    "DBL_MAX_10_EXP",
    "LDBL_MAX_10_EXP",
    "FLT_MAX",
    "DBL_MAX",
    "LDBL_MAX",
    "FLT_EPSILON",
    "DBL_EPSILON",
    "LDBL_EPSILON",
    "FLT_MIN",
    "DBL_MIN",
    "LDBL_MIN",
    "FLT_TRUE_MIN",
    "DBL_TRUE_MIN",
    "LDBL_TRUE_MIN",
    // what every C program has: the entry point and the names C reserves for assert and errno
    "main",
    "errno",
    "assert",
    "NULL",
    "size_t",
    "ptrdiff_t",
];

/// Why `name` cannot be an identifier of the emitted code, if it cannot.
pub fn taken(name: &str) -> Option<Taken> {
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || name.is_empty()
        || name.starts_with(|c: char| c.is_ascii_digit())
    {
        return Some(Taken::Unspellable);
    }
    if name.to_ascii_lowercase().starts_with("lac_") {
        return Some(Taken::Runtime);
    }
    if is_c_reserved(name) {
        return Some(Taken::CReserved);
    }
    if RUST_KEYWORDS.contains(&name) {
        return Some(Taken::RustKeyword);
    }
    if C_KEYWORDS.contains(&name) {
        return Some(Taken::CKeyword);
    }
    if RUST_PRELUDE.contains(&name) {
        return Some(Taken::RustPrelude);
    }
    if C_LIBRARY.contains(&name) {
        return Some(Taken::CLibrary);
    }
    None
}

/// The identifiers C reserves for the implementation everywhere: a leading underscore with a
/// capital or a second underscore.
fn is_c_reserved(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next() == Some('_')
        && chars
            .next()
            .is_some_and(|c| c == '_' || c.is_ascii_uppercase())
}

/// Whether a name taken for `why` can be freed by appending `_`: not when it cannot be spelled
/// or its prefix is what takes it.
pub fn manglable(why: Option<Taken>) -> bool {
    !matches!(
        why,
        Some(Taken::Unspellable | Taken::Runtime | Taken::CReserved)
    )
}

/// `name` itself when it is free and not in `used`; else `name` with `_` appended until it is
/// (a signal's name in the emitted code, where only the code sees it: parameters and locals).
/// `None` when appending cannot free it ([`manglable`]).
pub fn mangled(name: &str, used: &dyn Fn(&str) -> bool) -> Option<String> {
    if !manglable(taken(name)) {
        return None;
    }
    let mut out = name.to_string();
    while taken(&out).is_some() || used(&out) {
        out.push('_');
    }
    Some(out)
}

/// The emitted code's own identifiers in the scope of the signals and the error — arguments and
/// locals of the Rust and C functions of a controller (`step`'s `u`, `next`, `clipped`, C's
/// `bad` and `out`, the `Terms` methods' `t`, `which`, `k`, `xs`) — besides the numbered ones
/// ([`is_emitted_local`]). Lowering refuses some outright as spec names (`u`, `theta`, `dt`,
/// `xs`, `sigma`, …: see `syntax::symbol::RESERVED`); the others a signal or the error may be
/// named, and the emitted code spells it otherwise ([`inputs`]).
pub const EMITTED_LOCALS: &[&str] = &[
    "u",
    "dt",
    "theta",
    "xs",
    "self",
    "sigma",
    "e_bar",
    "abs_e_bar",
    "out",
    "bad",
    "k",
    "t",
    "which",
    "next",
    "clipped",
];

/// Whether `name` is one of the emitted code's locals: [`EMITTED_LOCALS`], or a numbered one —
/// shared subexpressions `t1, t2, …`, the arrays' elements `r0, …` (rates), `l0, …` (bounds),
/// `w0, w1` (a product's weights).
pub fn is_emitted_local(name: &str) -> bool {
    let numbered = |p: char| {
        name.len() > 1 && name.starts_with(p) && name[1..].bytes().all(|b| b.is_ascii_digit())
    };
    EMITTED_LOCALS.contains(&name) || ['t', 'r', 'l', 'w'].into_iter().any(numbered)
}

/// `StribeckShaft` → `stribeck_shaft`: the prefix of a controller's C functions (in capitals,
/// of its macros).
pub fn snake(name: &str) -> String {
    let mut s = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
    }
    s
}

/// The gain field of an estimate field: `gamma_` and the field without its `_hat`.
pub fn gain_name(field: &str) -> String {
    format!("gamma_{}", field.strip_suffix("_hat").unwrap_or(field))
}

/// The macros the emitted C defines for a controller named `controller` with the estimate
/// fields `fields`: `PREFIX_SIGNALS`, …, and fixed tuning's `PREFIX_GAMMA_…`, `PREFIX_EPS`,
/// `PREFIX_GUARD`. A parameter of that name would be replaced by the macro's value.
fn c_macros(controller: &str, fields: &[String]) -> Vec<String> {
    let p = snake(controller).to_uppercase();
    let fixed = [
        "SIGNALS",
        "PARAMS",
        "ESTIMATES",
        "ESTIMATE_COUNT",
        "ESTIMATE_NAMES",
        "STATES",
        "EPS",
        "GUARD",
    ];
    fixed
        .iter()
        .map(|m| (*m).to_owned())
        .chain(fields.iter().map(|f| gain_name(f).to_uppercase()))
        .map(|m| format!("{p}_{m}"))
        .collect()
}

/// The signals and the error as the emitted Rust and C spell them, where only the emitted code
/// sees them (its functions' arguments and locals).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Inputs {
    /// The signals, in argument order.
    pub signals: Vec<String>,
    /// The error.
    pub error: String,
}

/// [`Inputs`] of `model` whose estimates have the fields `fields`: each spec name itself unless
/// it is taken ([`taken`]), one of the emitted code's locals ([`is_emitted_local`]), the
/// controller's name or one of the C's macros; else the name with `_` appended until it is
/// none of these and meets no other signal's spelling (nor that spelling with the `_` an unused
/// argument gets). The public names (`SIGNALS`, the C header's list) stay the spec's. Every
/// name is spellable: [`check`] refused the others.
pub fn inputs(model: &crate::model::Model, fields: &[String]) -> Inputs {
    let controller = model.name.to_string();
    let macros = c_macros(&controller, fields);
    let spec_names: Vec<String> = model
        .signals
        .iter()
        .chain(std::iter::once(&model.error))
        .map(|s| s.to_string())
        .collect();
    let meets =
        |n: &str, other: &str| n == other || n == format!("_{other}") || other == format!("_{n}");
    let mut chosen: Vec<String> = Vec::new();
    for (i, name) in spec_names.iter().enumerate() {
        let used = |n: &str| {
            is_emitted_local(n)
                || n == controller
                || macros.iter().any(|m| m == n)
                || chosen.iter().any(|c| meets(n, c))
                || spec_names
                    .iter()
                    .enumerate()
                    .any(|(j, s)| j != i && meets(n, s))
        };
        chosen.push(mangled(name, &used).unwrap_or_else(|| name.clone()));
    }
    let error = chosen.pop().expect("the error is last");
    Inputs {
        signals: chosen,
        error,
    }
}

/// The plant block's states as the emitted Rust and C spell them (locals of the `signals`,
/// `error` and `plant_rate` functions, beside their arguments `x`, `t`, `u`, `theta` and C's
/// `lac_x`, `out`, with `_` before an unused one in Rust): each state's name unless it is taken
/// ([`taken`]), one of the emitted code's locals ([`is_emitted_local`]), the controller's name
/// or one of its C macros (estimates with the fields `fields`), else the name with `_`
/// appended until it is none of these and meets no other state.
/// Empty without a plant block. The public list (`STATES`) stays the spec's.
pub fn plant_states(model: &crate::model::Model, fields: &[String]) -> Vec<String> {
    let Some(plant) = &model.plant else {
        return Vec::new();
    };
    let controller = model.name.to_string();
    let spec_names: Vec<String> = plant.states.iter().map(|s| s.to_string()).collect();
    let meets =
        |n: &str, other: &str| n == other || n == format!("_{other}") || other == format!("_{n}");
    let args = ["t", "u", "theta"];
    let macros = c_macros(&controller, fields);
    let mut chosen: Vec<String> = Vec::new();
    for (i, name) in spec_names.iter().enumerate() {
        let used = |n: &str| {
            is_emitted_local(n)
                || n == controller
                || macros.iter().any(|m| m == n)
                || args.iter().any(|a| meets(n, a))
                || chosen.iter().any(|c| meets(n, c))
                || spec_names
                    .iter()
                    .enumerate()
                    .any(|(j, s)| j != i && meets(n, s))
        };
        chosen.push(mangled(name, &used).unwrap_or_else(|| name.clone()));
    }
    chosen
}

/// What to write instead of `name`, taken for `why`: the `help:` of its error.
fn help(name: &str, why: Taken, type_name: bool) -> String {
    let free = |n: &str| taken(n).is_none();
    match why {
        Taken::Unspellable => {
            "use ASCII letters, digits and `_` only, not starting with a digit".to_owned()
        }
        Taken::Runtime => match &name[4..] {
            rest if free(rest) => format!("drop the prefix: `{rest}`"),
            _ => "drop the `lac_` prefix".to_owned(),
        },
        Taken::CReserved => match name.trim_start_matches('_') {
            rest if free(rest) => format!("drop the leading `_`: `{rest}`"),
            _ => "drop the leading `_`".to_owned(),
        },
        _ if type_name => {
            let mut cap = name.to_owned();
            cap[..1].make_ascii_uppercase();
            let cap = if free(&cap) && cap != name {
                cap
            } else {
                format!("{cap}Controller")
            };
            format!("call it `{cap}`")
        }
        _ => format!("call it `{name}_`"),
    }
}

/// Reports `ident` (naming `what`, at `span`) when appending `_` cannot free its spelling
/// ([`manglable`]), with a `help:`; for controllers ([`check`]) and robots' parameters alike.
pub fn check_spellable(
    cx: &mut crate::diag::Ctxt,
    ident: &str,
    span: proc_macro2::Span,
    what: &str,
) {
    let why = taken(ident);
    if let Some(why) = why.filter(|_| !manglable(why)) {
        cx.error(
            span,
            format!(
                "`{ident}` is {}, and it would name {what} in the emitted code\nhelp: {}",
                why.describe(),
                help(ident, why, false)
            ),
        );
    }
}

/// Reports, at its token, a controller's or a robot's name that the emitted code cannot use,
/// with a `help:`: a name that is taken ([`taken`]: it names the emitted controller's type,
/// which the caller's code spells), or one whose C prefix ([`snake`]: the C functions
/// `prefix_…`, the macros `PREFIX_…`) falls in the runtime's namespace, `lac_`, where the C
/// helpers and every include guard (`LAC_…_H`) are.
pub fn check_type_name(name: &syn::Ident, cx: &mut crate::diag::Ctxt) {
    let text = name.to_string();
    if let Some(why) = taken(&text) {
        cx.error(
            name.span(),
            format!(
                "`{text}` is {}, and it would name the emitted controller's type\nhelp: {}",
                why.describe(),
                help(&text, why, true)
            ),
        );
    } else if prefix_is_runtime(&text) {
        let prefix = snake(&text);
        cx.error(
            name.span(),
            format!(
                "`{text}` would prefix the emitted C's functions with `{prefix}_` and its macros with `{}_`, {}\nhelp: {}",
                prefix.to_uppercase(),
                Taken::Runtime.describe(),
                prefix_help(&text)
            ),
        );
    }
}

/// Whether the C prefix of a controller named `name`, [`snake`]`(name)`, is `lac` or starts
/// `lac_`: its functions and macros would be in the runtime's namespace.
fn prefix_is_runtime(name: &str) -> bool {
    let prefix = snake(name).to_ascii_lowercase();
    prefix == "lac" || prefix.starts_with("lac_")
}

/// What to call a controller whose C prefix is the runtime's: the name without its leading
/// `Lac`, when that is a free name with another prefix.
fn prefix_help(name: &str) -> String {
    let rest = name[3..].trim_start_matches('_');
    let mut cap = rest.to_owned();
    if let Some(first) = cap.get_mut(..1) {
        first.make_ascii_uppercase();
    }
    if !cap.is_empty() && taken(&cap).is_none() && !prefix_is_runtime(&cap) {
        format!("call it `{cap}`")
    } else {
        "choose a name whose snake_case form does not start with `lac`".to_owned()
    }
}

/// Reports, at its token, every identifier of `model` that neither back end can emit, with a
/// `help:` saying what to write instead: a controller name that is taken (it names the emitted
/// type, which the caller's code spells), and a signal, error, parameter or term label whose
/// spelling cannot be freed by appending `_` ([`manglable`]: not a C99 identifier, the
/// runtime's namespace, C's reserved prefixes). A signal or the error named like a keyword, a
/// library name or a local of the emitted code is fine: the code spells it otherwise
/// ([`inputs`]); a parameter's or a label's names in the code all have a suffix (`_hat`).
pub fn check(model: &crate::model::Model, cx: &mut crate::diag::Ctxt) {
    check_type_name(&model.name, cx);
    let mut check_one =
        |ident: &str, span: proc_macro2::Span, what: &str| check_spellable(cx, ident, span, what);
    for s in &model.signals {
        check_one(&s.to_string(), s.span(), "a signal");
    }
    check_one(&model.error.to_string(), model.error.span(), "the error");
    for p in &model.params {
        check_one(&p.name.to_string(), p.name.span(), "a parameter's estimate");
    }
    for t in &model.terms {
        if t.labeled {
            check_one(&t.label, t.label_span, "a term's estimates");
        }
    }
    for s in model.plant.iter().flat_map(|p| &p.states) {
        check_one(&s.to_string(), s.span(), "a plant state");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_list_is_consulted() {
        assert_eq!(taken("gen"), Some(Taken::RustKeyword));
        assert_eq!(taken("Self"), Some(Taken::RustKeyword));
        assert_eq!(taken("Some"), Some(Taken::RustPrelude));
        assert_eq!(taken("f64"), Some(Taken::RustPrelude));
        assert_eq!(taken("int"), Some(Taken::CKeyword));
        assert_eq!(taken("fabs"), Some(Taken::CLibrary));
        assert_eq!(taken("NAN"), Some(Taken::CLibrary));
        assert_eq!(taken("UINT32_MAX"), Some(Taken::CLibrary));
        assert_eq!(taken("uint64_t"), Some(Taken::CLibrary));
        assert_eq!(taken("DBL_MAX"), Some(Taken::CLibrary));
        assert_eq!(taken("__x"), Some(Taken::CReserved));
        assert_eq!(taken("_X"), Some(Taken::CReserved));
        assert_eq!(taken("_Bool"), Some(Taken::CReserved));
        assert_eq!(taken("lac_sat"), Some(Taken::Runtime));
        assert_eq!(taken("LAC_SAT"), Some(Taken::Runtime));
        assert_eq!(taken("𝑥"), Some(Taken::Unspellable));
        assert_eq!(taken("vé"), Some(Taken::Unspellable));
        assert_eq!(taken("1x"), Some(Taken::Unspellable));
        assert_eq!(taken(""), Some(Taken::Unspellable));
    }

    #[test]
    fn ordinary_names_are_free() {
        for name in [
            "v", "x1", "fc", "e", "omega", "_x", "a_b", "Bad", "out", "k", "exp_", "sinh2",
        ] {
            assert_eq!(taken(name), None, "{name}");
        }
    }

    #[test]
    fn a_c_prefix_of_lac_is_the_runtime_s() {
        for name in ["Lac", "LacArm", "lacArm", "Lac_arm", "Lac_"] {
            assert!(prefix_is_runtime(name), "{name}");
        }
        // `LAC` gives `l_a_c`, `Lacx` gives `lacx`, `Placard` gives `placard`.
        for name in ["LAC", "Lacx", "Placard", "Arm", "C"] {
            assert!(!prefix_is_runtime(name), "{name}");
        }
        assert_eq!(prefix_help("LacArm"), "call it `Arm`");
        assert_eq!(prefix_help("Lac_arm"), "call it `Arm`");
        assert_eq!(
            prefix_help("Lac"),
            "choose a name whose snake_case form does not start with `lac`"
        );
        assert_eq!(
            prefix_help("LacOption"),
            "choose a name whose snake_case form does not start with `lac`"
        );
    }

    #[test]
    fn mangling_appends_underscores_until_free() {
        let none = |_: &str| false;
        assert_eq!(mangled("v", &none).as_deref(), Some("v"));
        assert_eq!(mangled("int", &none).as_deref(), Some("int_"));
        assert_eq!(mangled("Some", &none).as_deref(), Some("Some_"));
        let used = |n: &str| n == "k" || n == "k_";
        assert_eq!(mangled("k", &used).as_deref(), Some("k__"));
        assert_eq!(mangled("𝑥", &none), None);
        // A prefix C reserves stays reserved however many `_` follow.
        assert_eq!(mangled("_Bool", &none), None);
        assert_eq!(mangled("lac_v", &none), None);
    }
}
