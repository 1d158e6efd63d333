//! The bad-input matrix's library half: each row's input through the library, which must
//! return the typed error of the row, with the row's message.

use exsets_core::{LearnParams, learn_trajectory};
use exsets_format as format;

use crate::cases::{CASES, Fixture, base_seq, write_input};

#[test]
fn the_matrix_has_at_least_30_rows_with_both_halves_and_unique_names() {
    let both = CASES
        .iter()
        .filter(|c| c.lib.is_some() && c.cli.is_some())
        .count();
    assert!(both >= 30, "{both} rows with both halves");
    let mut names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
    names.sort_unstable();
    let before = names.len();
    names.dedup();
    assert_eq!(names.len(), before, "duplicate row names");
}

#[test]
fn the_library_refuses_every_bad_input_with_the_expected_typed_error() {
    let seq = base_seq();
    let records = format::records_of(&seq, None);
    let examples = String::from_utf8(format::examples_to_vec(&records, seq.parts()).expect("save"))
        .expect("utf-8");
    let learned = learn_trajectory(&seq, LearnParams::new(1.0)).expect("learn");
    let model =
        String::from_utf8(format::model_to_vec(&records, seq.parts(), &learned).expect("save"))
            .expect("utf-8");
    let mut failures = Vec::new();
    for case in CASES {
        let Some(lib) = &case.lib else { continue };
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("ex.json"), &examples).expect("write");
        std::fs::write(dir.path().join("model.json"), &model).expect("write");
        let input = write_input(case, dir.path(), &examples, &model);
        let fixture = Fixture {
            input,
            seq: seq.clone(),
        };
        match (lib.call)(&fixture) {
            Ok(()) => failures.push(format!("{}: accepted", case.name)),
            Err(e) => {
                let debug = format!("{e:?}");
                let message = e.to_string();
                if !debug.starts_with(lib.variant) {
                    failures.push(format!(
                        "{}: variant {debug:.160}, expected {}",
                        case.name, lib.variant
                    ));
                }
                for needle in lib.message {
                    if !message.contains(needle) {
                        failures.push(format!("{}: {needle:?} not in {message:?}", case.name));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
