//! The bad-input matrix (`cases.rs`), both halves in one test target. `library.rs`: each
//! row's input through the library, which must return the row's typed error and message.
//! Here, the command-line half: each row's input through the built `exsets` binary, which must
//! exit with the row's code, name what is wrong on standard error, and leave no output behind
//! — neither a new file nor a temporary, and an existing output file keeps its content. The
//! matrix lives in this package because Cargo gives the binary's path (`CARGO_BIN_EXE_exsets`)
//! to a package's own integration tests only (see the matrix's docs).

mod cases;
mod library;

use std::path::Path;
use std::process::Command;

use exsets_format as format;

use cases::{CASES, base_seq, write_input};

/// Everything in `dir` that the case did not put there itself.
fn leftovers(dir: &Path, expected: &[&str]) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| !expected.contains(&n.as_str()))
        .collect();
    names.sort();
    names
}

#[test]
fn the_command_line_refuses_every_bad_input_and_writes_nothing() {
    let base = tempfile::tempdir().expect("tempdir");
    let records = format::records_of(&base_seq(), None);
    let examples =
        String::from_utf8(format::examples_to_vec(&records, base_seq().parts()).expect("save"))
            .expect("utf-8");
    std::fs::write(base.path().join("ex.json"), &examples).expect("write");
    let fit = Command::new(env!("CARGO_BIN_EXE_exsets"))
        .args(["fit", "ex.json", "--out", "model.json"])
        .current_dir(base.path())
        .output()
        .expect("run exsets");
    assert!(
        fit.status.success(),
        "{}",
        String::from_utf8_lossy(&fit.stderr)
    );
    let model = std::fs::read_to_string(base.path().join("model.json")).expect("model");

    let mut failures = Vec::new();
    let mut rows = 0;
    for case in CASES {
        let Some(cli) = &case.cli else { continue };
        rows += 1;
        // Twice: without an output file, and with one whose content must survive.
        for previous in [None, Some("previous content\n")] {
            let dir = tempfile::tempdir().expect("tempdir");
            let d = dir.path();
            std::fs::write(d.join("ex.json"), &examples).expect("write");
            std::fs::write(d.join("model.json"), &model).expect("write");
            write_input(case, d, &examples, &model);
            if let Some(text) = previous {
                std::fs::write(d.join("out.json"), text).expect("write");
            }
            let before = leftovers(d, &[]);
            let out = Command::new(env!("CARGO_BIN_EXE_exsets"))
                .args(cli.args)
                .current_dir(d)
                .output()
                .expect("run exsets");
            let stderr = String::from_utf8_lossy(&out.stderr);
            let name = case.name;
            if out.status.code() != Some(cli.code) {
                failures.push(format!(
                    "{name}: exit {:?}, expected {}: {stderr}",
                    out.status.code(),
                    cli.code
                ));
            }
            for needle in cli.stderr {
                if !stderr.contains(needle) {
                    failures.push(format!("{name}: {needle:?} not in stderr {stderr:?}"));
                }
            }
            let before: Vec<&str> = before.iter().map(String::as_str).collect();
            let extra = leftovers(d, &before);
            if !extra.is_empty() {
                failures.push(format!("{name}: left {extra:?} behind"));
            }
            if let Some(text) = previous
                && std::fs::read_to_string(d.join("out.json")).ok().as_deref() != Some(text)
            {
                failures.push(format!("{name}: the existing output file was changed"));
            }
        }
    }
    assert!(rows >= 30, "{rows} command-line rows");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
