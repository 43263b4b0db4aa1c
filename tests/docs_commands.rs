//! The documentation is a path a reader can walk: the README stays a door (at most 300 lines)
//! that links every document of `docs/`, every relative link of README.md and docs/*.md names a
//! file that exists (and a heading of it, when it names one), and every command of their `sh`
//! blocks is run by the test suite. [`COMMANDS`] lists each command with what runs it — a test
//! that must exist and name what the command names, `.ci/run`, or this file, which runs the cheap
//! `lipgen` ones itself — or, for a measurement the suite builds but does not run, the file it
//! builds. A command a document gains without a line here fails
//! `every_documented_command_is_run_by_the_suite`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What runs a documented command.
enum By {
    /// The test `test` of `file` runs it: the test exists, and `file` names each of `names`
    /// (the subcommand, the spec, the flags that matter), so that the link breaks when the test
    /// stops running what the document shows.
    Test {
        file: &'static str,
        test: &'static str,
        names: &'static [&'static str],
    },
    /// `.ci/run` runs it, as written.
    Ci,
    /// This file runs it (`the_cheap_commands_run_as_documented`): `lipgen` with its outputs
    /// redirected to a scratch directory; it must exit 0, and a `text` block right after the
    /// command's block must be in its output.
    Here,
    /// A measurement (a benchmark or a release-mode example: minutes, and figures of the machine
    /// it runs on). The suite builds `target` (`cargo test` builds the examples, `cargo clippy
    /// --all-targets` in `.ci/run` the benchmarks) but does not run it; `why` says what runs its
    /// substance instead.
    Built {
        target: &'static str,
        why: &'static str,
    },
    /// A heavier run of tests the suite runs at their default size (`LAC_HEAVY=1`) or an ignored
    /// test: `file` holds `test`, whose size or `#[ignore]` the command changes.
    Heavier {
        file: &'static str,
        test: &'static str,
    },
    /// A crate outside the workspace (its own lock file, so `cargo test --workspace` does not
    /// build it): `manifest` must exist.
    Outside {
        manifest: &'static str,
        why: &'static str,
    },
}

/// Every command of the documents' `sh` blocks: the document, the command (white space
/// collapsed, comments dropped, `cargo run --release --features cli --` written `lipgen`) and
/// what runs it.
const COMMANDS: &[(&str, &str, By)] = &[
    (
        "README.md",
        "lipgen run generated/specs/stribeck_53.lac -o target/stribeck_53.rs --plot target/shaft_53.svg",
        By::Test {
            file: "tests/lipgen.rs",
            test: "run_generates_verifies_simulates_and_plots",
            names: &[
                "\"run\"",
                "\"generated/specs/stribeck_53.lac\"",
                "\"-o\"",
                "\"--plot\"",
            ],
        },
    ),
    ("README.md", "cargo test --workspace", By::Ci),
    (
        "README.md",
        "cargo test -p motor-buildrs",
        By::Test {
            file: "examples/motor-buildrs/tests/closed_loop.rs",
            test: "error_enters_the_boundary_layer_and_estimates_move",
            names: &["use motor_buildrs::Shaft", "c.step("],
        },
    ),
    (
        "README.md",
        "lipgen init demo",
        By::Test {
            file: "tests/lipgen_init.rs",
            test: "the_new_crate_builds_runs_and_passes_its_tests",
            names: &["&[\"init\", \"demo\"]"],
        },
    ),
    (
        "README.md",
        "cd demo",
        By::Test {
            file: "tests/lipgen_init.rs",
            test: "the_new_crate_builds_runs_and_passes_its_tests",
            names: &["dir.join(\"demo\")"],
        },
    ),
    (
        "README.md",
        "cargo run",
        By::Test {
            file: "tests/lipgen_init.rs",
            test: "the_new_crate_builds_runs_and_passes_its_tests",
            names: &["cargo(&demo, &[\"run\""],
        },
    ),
    (
        "docs/guide.md",
        "lipgen simulate examples/tracking/joint.lac --csv target/joint.csv --plot target/joint.svg",
        By::Test {
            file: "tests/tracking.rs",
            test: "the_csv_has_the_plant_the_reference_and_the_tracking_error",
            names: &[
                "\"simulate\"",
                "\"examples/tracking/joint.lac\"",
                "\"--csv\"",
                "\"--plot\"",
            ],
        },
    ),
    // The quick check: `build.rs` proves and generates, the test runs the closed loop.
    (
        "docs/guide.md",
        "cargo test -p motor-buildrs",
        By::Test {
            file: "examples/motor-buildrs/tests/closed_loop.rs",
            test: "error_enters_the_boundary_layer_and_estimates_move",
            names: &["use motor_buildrs::Shaft", "c.step("],
        },
    ),
    (
        "docs/guide.md",
        "cargo test -p lac-verify --test derived_bounds -- --nocapture",
        By::Test {
            file: "verify/tests/derived_bounds.rs",
            test: "the_examples_derive_tight_proved_bounds",
            names: &["println!"],
        },
    ),
    (
        "docs/guide.md",
        "lipgen generate specs/shaft.lac -o src/shaft.rs --runtime ::lipschitz_ac::runtime",
        By::Test {
            file: "tests/lipgen_runtime.rs",
            test: "the_runtime_path_replaces_lac_runtime_and_nothing_else",
            names: &["\"generate\"", "\"--runtime\", \"::lipschitz_ac::runtime\""],
        },
    ),
    // `lipgen verify --dt` runs `lac_verify::simulate::sampled::check`, which this test calls
    // on the same spec at the same periods (a minute in a debug build through `lipgen`).
    (
        "docs/guide.md",
        "lipgen verify generated/specs/arm2_95.lac --dt 0.001",
        By::Test {
            file: "verify/tests/sampled.rs",
            test: "the_arm_at_1_ms_and_2_ms_fails_and_the_suggested_eps_passes",
            names: &["arm2_95.lac", "for dt in [1e-3, 2e-3]", "sampled::check"],
        },
    ),
    (
        "docs/guide.md",
        "lipgen simulate generated/specs/arm2_95.lac --dt 0.001 --time 2 --plot docs/arm2_95_1ms.svg",
        By::Here,
    ),
    // 10⁶ samples each: the test runs the same loop through `lac_verify::simulate` (what
    // `lipgen simulate` calls), 10⁵ samples by default and 10⁶ with `LAC_HEAVY=1`.
    (
        "docs/guide.md",
        "lipgen simulate verify/tests/specs/shaft_sign_drift.lac --dt 0.002 --noise 0.02 --quantize 0.005 --time 2000 --plot docs/drift_free.svg",
        By::Test {
            file: "verify/tests/drift.rs",
            test: "projection_bounds_the_estimates_that_noise_makes_drift",
            names: &[
                "specs/shaft_sign_drift.lac",
                "noise: 0.02",
                "quantum: 0.005",
                "2e-3",
            ],
        },
    ),
    (
        "docs/guide.md",
        "lipgen simulate verify/tests/specs/shaft_sign_drift_ranged.lac --dt 0.002 --noise 0.02 --quantize 0.005 --time 2000 --plot docs/drift_ranged.svg",
        By::Test {
            file: "verify/tests/drift.rs",
            test: "projection_bounds_the_estimates_that_noise_makes_drift",
            names: &[
                "specs/shaft_sign_drift_ranged.lac",
                "noise: 0.02",
                "quantum: 0.005",
                "2e-3",
            ],
        },
    ),
    (
        "docs/paper.md",
        "lipgen run generated/specs/stribeck_53.lac -o target/stribeck_53.rs --plot docs/shaft_53.svg",
        By::Test {
            file: "tests/lipgen.rs",
            test: "run_generates_verifies_simulates_and_plots",
            names: &[
                "\"run\"",
                "\"generated/specs/stribeck_53.lac\"",
                "\"-o\"",
                "\"--plot\"",
            ],
        },
    ),
    (
        "docs/paper.md",
        "cargo run --release --example robot_2dof",
        By::Built {
            target: "examples/robot_2dof.rs",
            why: "40 s of three laws at 10 µs; verify/tests/robot.rs runs (95) on the same arm",
        },
    ),
    (
        "docs/paper.md",
        "cargo run --release --example robot_2dof -- docs",
        By::Built {
            target: "examples/robot_2dof.rs",
            why: "the same run, writing the figures into docs/",
        },
    ),
    (
        "docs/performance.md",
        "cargo bench -p lac-generated --bench step",
        By::Built {
            target: "generated/benches/step.rs",
            why: "a timing; generated/tests/ check the controller it times",
        },
    ),
    (
        "docs/performance.md",
        "cargo bench -p lac-peers --bench ratios --features std",
        By::Built {
            target: "generated/peers/benches/ratios.rs",
            why: "a timing; generated/peers/tests/agree.rs checks that the peers agree",
        },
    ),
    (
        "docs/performance.md",
        "cargo bench -p lac-peers --bench ratios",
        By::Built {
            target: "generated/peers/benches/ratios.rs",
            why: "a timing; generated/peers/tests/agree.rs checks that the peers agree",
        },
    ),
    (
        "docs/performance.md",
        "cargo bench -p lac-verify --bench verify -- prove/ --warm-up-time 1 --measurement-time 2",
        By::Built {
            target: "verify/benches/verify.rs",
            why: "a timing; verify/tests/generated_bounds.rs proves the same claims",
        },
    ),
    (
        "docs/performance.md",
        "cargo bench -p lac-verify --bench verify -- targets",
        By::Built {
            target: "verify/benches/verify.rs",
            why: "a timing; verify/tests/sampled.rs and tests/lipgen_verify_dt.rs check the verdicts it times",
        },
    ),
    (
        "docs/performance.md",
        "cargo run --release --manifest-path generated/scaling/Cargo.toml",
        By::Outside {
            manifest: "generated/scaling/Cargo.toml",
            why: "it builds seven robot controllers and times them: minutes, by hand",
        },
    ),
    (
        "docs/robots.md",
        "lipgen check generated/specs/arm2_95.lac",
        By::Here,
    ),
    (
        "docs/robots.md",
        "cargo bench -p lac-generated --bench robot",
        By::Built {
            target: "generated/benches/robot.rs",
            why: "a timing; tests/laws.rs checks the laws it times",
        },
    ),
    (
        "docs/robots.md",
        "cargo run --release --example robot_panda",
        By::Built {
            target: "examples/robot_panda.rs",
            why: "two 12 s runs of the Panda; verify/tests/panda.rs tracks with (95)",
        },
    ),
    (
        "docs/robots.md",
        "cargo run --release --example robot_panda -- docs",
        By::Built {
            target: "examples/robot_panda.rs",
            why: "the same run, writing the figure into docs/",
        },
    ),
    (
        "docs/robots.md",
        "cargo run --release --example robot_panda -- --payload 1.0",
        By::Built {
            target: "examples/robot_panda.rs",
            why: "verify/tests/plant.rs runs the Panda with the same 1 kg payload",
        },
    ),
    (
        "docs/soundness.md",
        "LAC_HEAVY=1 cargo test -p lac-verify --test campaign survey -- --nocapture",
        By::Heavier {
            file: "verify/tests/campaign.rs",
            test: "survey",
        },
    ),
    (
        "docs/soundness.md",
        "LAC_HEAVY=1 cargo test --release -p lac-verify",
        By::Heavier {
            file: "verify/src/lib.rs",
            test: "cases",
        },
    ),
    (
        "docs/soundness.md",
        "cargo test --test long_sum_compiles -- --ignored",
        By::Heavier {
            file: "tests/long_sum_compiles.rs",
            test: "a_ten_thousand_term_sum_compiles_and_runs",
        },
    ),
];

/// The README's length limit: a door, not the house.
const README_LINES: usize = 300;

/// The checkout.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md, by path from the checkout, in a fixed order.
fn documents() -> Vec<(String, String)> {
    let mut paths: Vec<String> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".md"))
        .map(|name| format!("docs/{name}"))
        .collect();
    paths.sort();
    paths.insert(0, "README.md".to_owned());
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(root().join(&p)).unwrap();
            (p, text)
        })
        .collect()
}

/// A fenced block: its language, the line after it closes (1-based), and its lines.
struct Block {
    lang: String,
    end: usize,
    lines: Vec<String>,
}

/// The fenced blocks of a Markdown text, indented ones (in list items) included.
fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        match open.take() {
            None if t.starts_with("```") => {
                open = Some(Block {
                    lang: t[3..].trim().to_owned(),
                    end: 0,
                    lines: Vec::new(),
                })
            }
            Some(mut b) if t == "```" => {
                b.end = i + 1;
                out.push(b);
            }
            Some(mut b) => {
                b.lines.push(t.to_owned());
                open = Some(b);
            }
            None => {}
        }
    }
    out
}

/// The commands of an `sh` block's lines: comments dropped, continuation lines joined, white
/// space collapsed, and the `lipgen` of the checkout written as `lipgen`.
fn commands(lines: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut pending = String::new();
    for line in lines {
        let code = line.find(" #").map_or(line.as_str(), |at| &line[..at]);
        let code = code.trim();
        if let Some(head) = code.strip_suffix('\\') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(code);
        let command = pending.split_whitespace().collect::<Vec<_>>().join(" ");
        pending.clear();
        if !command.is_empty() {
            out.push(normalized(&command));
        }
    }
    out
}

/// `cargo run --release --features cli -- X` is `lipgen X` (the README says so).
fn normalized(command: &str) -> String {
    match command.strip_prefix("cargo run --release --features cli -- ") {
        Some(rest) => format!("lipgen {rest}"),
        None => command.to_owned(),
    }
}

/// Every (document, command) of the documents' `sh` blocks.
fn documented() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (path, text) in documents() {
        for b in blocks(&text).into_iter().filter(|b| b.lang == "sh") {
            for c in commands(&b.lines) {
                out.push((path.clone(), c));
            }
        }
    }
    out
}

/// A repository file's text, or a panic naming it.
fn read(file: &str) -> String {
    std::fs::read_to_string(root().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Why `by` does not run `command`, if it does not.
fn unrun(command: &str, by: &By) -> Option<String> {
    match by {
        By::Test { file, test, names } => {
            let text = read(file);
            let missing: Vec<&&str> = names.iter().filter(|n| !text.contains(**n)).collect();
            if !text.contains(&format!("fn {test}(")) {
                Some(format!("{file} has no test `{test}`"))
            } else if !missing.is_empty() {
                Some(format!("{file} does not name {missing:?}"))
            } else {
                None
            }
        }
        By::Ci => (!read(".ci/run").contains(command)).then(|| "not in .ci/run".to_owned()),
        By::Here => (!command.starts_with("lipgen ")).then(|| "only lipgen runs here".to_owned()),
        By::Built { target, why } => {
            let ci = read(".ci/run");
            let name = Path::new(target).file_stem().unwrap().to_string_lossy();
            if !root().join(target).is_file() || why.is_empty() {
                Some(format!("{target} does not exist"))
            } else if !command.contains(&*name) {
                Some(format!("the command does not name `{name}`"))
            } else if !ci.contains("cargo clippy --workspace --all-targets") {
                Some(".ci/run no longer builds every target".to_owned())
            } else {
                None
            }
        }
        By::Heavier { file, test } => {
            let text = read(file);
            let marked = text.contains("LAC_HEAVY") || text.contains("#[ignore");
            (!text.contains(&format!("fn {test}(")) || !marked)
                .then(|| format!("{file} has no heavy or ignored `{test}`"))
        }
        By::Outside { manifest, why } => (!root().join(manifest).is_file() || why.is_empty())
            .then(|| format!("{manifest} does not exist")),
    }
}

#[test]
fn every_documented_command_is_run_by_the_suite() {
    let documented = documented();
    assert!(documented.len() > 20, "{documented:?}");
    let mut problems = Vec::new();
    for (doc, command) in &documented {
        match COMMANDS.iter().find(|(d, c, _)| d == doc && c == command) {
            None => problems.push(format!(
                "{doc}: `{command}` is run by no test: add the test, or a line to COMMANDS"
            )),
            Some((_, _, by)) => {
                if let Some(why) = unrun(command, by) {
                    problems.push(format!("{doc}: `{command}`: {why}"));
                }
            }
        }
    }
    for (doc, command, _) in COMMANDS {
        if !documented.iter().any(|(d, c)| d == doc && c == command) {
            problems.push(format!(
                "COMMANDS lists `{command}`, which {doc} no longer shows"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// A lint that must catch what it is for: a command that is in no table, a table line whose
/// test is gone, and a block's comments and continuation lines.
#[test]
fn the_command_check_catches_an_unlisted_command_and_a_missing_test() {
    let lines: Vec<String> = [
        "lipgen check a.lac   # comment",
        "cargo test \\",
        "  -p x",
        "",
    ]
    .map(str::to_owned)
    .to_vec();
    assert_eq!(commands(&lines), ["lipgen check a.lac", "cargo test -p x"]);
    assert_eq!(
        normalized("cargo run --release --features cli -- init demo"),
        "lipgen init demo"
    );
    assert!(!COMMANDS.iter().any(|(_, c, _)| *c == "lipgen check a.lac"));
    let gone = By::Test {
        file: "tests/lipgen.rs",
        test: "no_such_test",
        names: &[],
    };
    assert!(unrun("lipgen run x.lac", &gone).is_some());
    let unnamed = By::Test {
        file: "tests/lipgen.rs",
        test: "run_generates_verifies_simulates_and_plots",
        names: &["\"--no-such-flag\""],
    };
    assert!(unrun("lipgen run x.lac", &unnamed).is_some());
    assert!(unrun("cargo test --no-such-thing", &By::Ci).is_some());
}

/// The arguments of a documented `lipgen` command, its outputs moved into `dir`.
fn redirected(command: &str, dir: &Path) -> (Vec<String>, Vec<PathBuf>) {
    let mut args = Vec::new();
    let mut outputs = Vec::new();
    let mut words = command.split(' ').skip(1);
    while let Some(word) = words.next() {
        args.push(word.to_owned());
        if ["-o", "--plot", "--csv"].contains(&word) {
            let given = words.next().expect("an output path");
            let out = dir.join(Path::new(given).file_name().unwrap());
            args.push(out.display().to_string());
            outputs.push(out);
        }
    }
    (args, outputs)
}

/// The `text` block that follows the `sh` block showing `command` within a few lines, if any:
/// what the command prints.
fn shown_output(text: &str, command: &str) -> Option<Vec<String>> {
    let all = blocks(text);
    let at = all
        .iter()
        .position(|b| b.lang == "sh" && commands(&b.lines).iter().any(|c| c == command))?;
    let next = all.get(at + 1)?;
    let start = next.end - next.lines.len() - 1;
    (next.lang == "text" && start <= all[at].end + 4).then(|| next.lines.clone())
}

#[test]
fn the_cheap_commands_run_as_documented() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("docs-commands");
    std::fs::create_dir_all(&dir).unwrap();
    let docs = documents();
    let mut ran = 0;
    for (doc, command, by) in COMMANDS {
        if !matches!(by, By::Here) {
            continue;
        }
        let (args, outputs) = redirected(command, &dir);
        let out = Command::new(env!("CARGO_BIN_EXE_lipgen"))
            .args(&args)
            .current_dir(root())
            .output()
            .expect("lipgen runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{doc}: `{command}`:\n{stdout}\n{stderr}"
        );
        for file in outputs {
            assert!(
                file.is_file(),
                "{doc}: `{command}` wrote no {}",
                file.display()
            );
        }
        let text = &docs.iter().find(|(p, _)| p == doc).expect("the document").1;
        for line in shown_output(text, command).unwrap_or_default() {
            assert!(
                stdout.lines().any(|l| l.trim() == line),
                "{doc} shows `{line}` as the output of `{command}`, which prints\n{stdout}"
            );
        }
        ran += 1;
    }
    assert_eq!(ran, 2, "the commands marked Here");
}

#[test]
fn the_readme_is_a_door() {
    let readme = read("README.md");
    let lines = readme.lines().count();
    assert!(
        lines <= README_LINES,
        "README.md has {lines} lines, more than {README_LINES}: move the detail into docs/"
    );
    for (doc, _) in documents().iter().skip(1) {
        let link = format!("]({doc})");
        assert!(readme.contains(&link), "the README does not link {doc}");
    }
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_` kept, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown text's headings (outside fenced blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        if line.trim().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.insert(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// The targets of a Markdown text's links and images, outside fenced blocks and code spans.
fn links(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let prose: String = line.split('`').step_by(2).collect::<Vec<_>>().join("");
        let mut rest = prose.as_str();
        while let Some(at) = rest.find("](") {
            let tail = &rest[at + 2..];
            let end = tail.find(')').unwrap_or(tail.len());
            out.push(tail[..end].to_owned());
            rest = &tail[end..];
        }
    }
    out
}

/// Why a link of the document `doc` does not resolve, if it does not.
fn broken(doc: &str, target: &str) -> Option<String> {
    if target.starts_with("http://") || target.starts_with("https://") {
        return None;
    }
    let (file, heading) = target.split_once('#').unwrap_or((target, ""));
    let path = if file.is_empty() {
        root().join(doc)
    } else {
        root().join(doc).parent().unwrap().join(file)
    };
    if !path.exists() {
        return Some(format!("{doc}: `{target}`: no such file"));
    }
    let markdown = path.extension().is_some_and(|e| e == "md");
    if heading.is_empty() || !markdown {
        return None;
    }
    let text = std::fs::read_to_string(&path).unwrap();
    (!anchors(&text).contains(heading)).then(|| format!("{doc}: `{target}`: no such heading"))
}

#[test]
fn every_relative_link_resolves() {
    let mut problems = Vec::new();
    let mut count = 0;
    for (doc, text) in documents() {
        for target in links(&text) {
            count += 1;
            problems.extend(broken(&doc, &target));
        }
    }
    assert!(count > 40, "only {count} links found");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_link_check_catches_a_missing_file_and_heading() {
    assert_eq!(
        anchor(" The 2-DOF arm's simulations"),
        "the-2-dof-arms-simulations"
    );
    assert_eq!(
        anchor(" The controllers in `generated/`"),
        "the-controllers-in-generated"
    );
    assert_eq!(
        links("see [a](docs/a.md#x), `[b](no.md)` and ![c](c.svg)"),
        ["docs/a.md#x", "c.svg"]
    );
    assert!(broken("README.md", "docs/guide.md#three-ways-in").is_none());
    assert!(broken("README.md", "docs/no_such.md").is_some());
    assert!(broken("README.md", "docs/guide.md#no-such-heading").is_some());
    assert!(broken("docs/guide.md", "shaft_53.svg").is_none());
    assert!(broken("docs/guide.md", "docs/shaft_53.svg").is_some());
}
