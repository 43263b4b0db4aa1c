//! `lipgen generate` and `lipgen check`: the law in readable math, and the Rust or C99 code.

use std::path::{Path, PathBuf};

use lac_generator::Options;
use lac_generator::model::Real;

use crate::{Status, read_source};

/// `lipgen generate` (`write`) and `lipgen check`: the law, and the code unless checking.
pub fn generate(
    spec: &Path,
    output: Option<PathBuf>,
    write: bool,
    options: Options,
) -> Result<Status, String> {
    let source = read_source(spec)?;
    let generated = lac_generator::generate_with(&spec.display().to_string(), &source, options)
        .map_err(|d| d.to_string())?;
    // The law goes to standard error only when the code goes to standard output.
    let say = |text: String| {
        if write && output.is_none() {
            eprintln!("{text}")
        } else {
            println!("{text}")
        }
    };
    for w in lac_generator::warnings_str(&spec.display().to_string(), &source) {
        eprintln!("{w}");
    }
    say(format!("{}: `{}`", spec.display(), generated.name));
    for line in generated.law.lines() {
        say(format!("    {line}"));
    }
    if let Ok(c) = lac_generator::compile_str(&spec.display().to_string(), &source) {
        let derived = lac_generator::model::auto::listing(&c.model);
        if !derived.is_empty() {
            say(
                "    derived bounds (`lipgen bounds` proves them and measures their tightness):"
                    .into(),
            );
        }
        for (name, l) in derived {
            say(format!("      {name}: L = {l}"));
        }
        let refs: Vec<String> = lac_generator::model::reference_listing(&c.model)
            .into_iter()
            .map(|(name, v)| format!("{name}₀ = {v}"))
            .collect();
        if !refs.is_empty() {
            say(format!(
                "    reference point (the law compares f(x, θ) with f(x, θ₀), the estimates track θ − θ₀): {}",
                refs.join(", ")
            ));
        }
    }
    if !write {
        return Ok(Status::Success);
    }
    match output {
        None => print!("{}", generated.code),
        Some(path) => {
            write_output(&path, &path.with_extension("rs.tmp"), &generated.code)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(Status::Success)
}

/// Writes `text` to `path`. A regular file (or a path where nothing is yet) is written as `tmp`
/// next to it and renamed over it, so a failed run never leaves half a file; anything else —
/// `/dev/null`, a pipe, a terminal, a symbolic link — is written in place, since a rename would
/// replace the device, the pipe or the link itself with a regular file.
pub fn write_output(path: &Path, tmp: &Path, text: &str) -> Result<(), String> {
    let replaceable = match std::fs::symlink_metadata(path) {
        Ok(m) => m.file_type().is_file(),
        Err(_) => true,
    };
    if replaceable {
        // An error names the user's path, never the temporary file beside it.
        std::fs::write(tmp, text).map_err(|e| match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => format!(
                "{}: cannot write it: the directory {} does not exist",
                path.display(),
                dir.display()
            ),
            _ => format!("{}: {e}", path.display()),
        })?;
        std::fs::rename(tmp, path).map_err(|e| format!("{}: {e}", path.display()))
    } else {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// `lipgen generate --lang c`: the header and source (the header alone, `header_only`) into
/// directory `output` (each written next to its target, then renamed), or to standard output.
pub fn generate_c(
    spec: &Path,
    output: Option<PathBuf>,
    real: Option<String>,
    header_only: bool,
    fixed_tuning: bool,
) -> Result<Status, String> {
    let real = real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 });
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    // `-o firmware/ctrl.c` (or `.h`) names the pair: ctrl.h and ctrl.c in firmware/.
    let (output, named) = match output {
        Some(path) if path.extension().is_some_and(|e| e == "c" || e == "h") => {
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
            (Some(dir), stem)
        }
        other => (other, None),
    };
    let c = lac_generator::generate_c(
        &file,
        &source,
        Options {
            real,
            c_header_only: header_only,
            fixed_tuning,
            ..Options::default()
        },
        named.as_deref().unwrap_or(""),
    )
    .map_err(|d| d.to_string())?;
    let base = lac_generator::emit::c::file_base(&named.unwrap_or_else(|| {
        spec.file_stem()
            .map_or_else(|| "controller".into(), |s| s.to_string_lossy().into_owned())
    }));
    match output {
        None => {
            let files: Vec<String> = c
                .files()
                .iter()
                .map(|(ext, text)| format!("/* ---- {base}.{ext} ---- */\n{text}"))
                .collect();
            print!("{}", files.join("\n"));
        }
        Some(dir) => {
            // The law, as the Rust path prints it, before the files (on standard output, which
            // the code does not take here).
            let options = Options {
                real,
                fixed_tuning,
                ..Options::default()
            };
            if let Ok((name, law)) = lac_generator::law_str(&file, &source, options) {
                println!("{}: `{name}`", spec.display());
                for line in law.lines() {
                    println!("    {line}");
                }
            }
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            for (ext, text) in c.files() {
                let path = dir.join(format!("{base}.{ext}"));
                write_output(&path, &dir.join(format!("{base}.{ext}.tmp")), text)?;
                println!("wrote {}", path.display());
            }
        }
    }
    Ok(Status::Success)
}
