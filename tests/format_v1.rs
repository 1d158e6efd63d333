//! Files written before figures had parts (format version 1, one contour per example) load
//! and give the answers they gave (within the f32 rounding of the sets' coefficients; a
//! clamped answer may since have moved to where its set vouches for it): the
//! fixtures in `tests/fixtures/v1/` were written by
//! `exsets gen --samples 50 --seed 3`, `exsets fit` and `exsets synth --queries queries.csv`
//! of the last version-1 program (commit ec69ce3).

use std::path::{Path, PathBuf};

use exsets_core::Synthesizer;
use exsets_format as format;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/v1")
        .join(name)
}

#[test]
fn version_1_examples_load_as_one_part() {
    let file = format::Load::new()
        .examples(&fixture("examples.json"))
        .expect("a version 1 file");
    assert_eq!(file.seq.len(), 50);
    assert_eq!(file.seq.parts(), [file.seq.shape_len()]);
    // Saved again, a one-part figure is still version 1, byte for byte.
    let text = std::fs::read(fixture("examples.json")).expect("read");
    let again = format::examples_to_vec(&file.records, file.seq.parts()).expect("save");
    assert_eq!(again, text);
}

#[test]
fn a_version_1_model_gives_the_answers_it_gave() {
    let model = format::Load::new()
        .model(&fixture("model.json"))
        .expect("a version 1 model");
    let queries =
        format::load_queries_csv(&fixture("queries.csv"), model.seq.param_dim()).expect("queries");
    let text = std::fs::read_to_string(fixture("synthesis.json")).expect("read");
    let saved: serde_json::Value = serde_json::from_str(&text).expect("json");
    let results = saved["results"].as_array().expect("results");
    assert_eq!(results.len(), queries.len());
    // The same answers but for the rounding of each set's coefficients to f32, which moves
    // no coordinate by more than ε / 1000 (ε = 1 px here).
    let tolerance = 1e-3 * model.learned.params().epsilon;
    for (q, r) in queries.iter().zip(results) {
        let out = model.model.synthesize(q).expect("query");
        // The file predates error bounds: they are computed on load, one with every answer.
        let bound = out.bound.expect("a bound");
        assert!(bound.is_finite() && bound >= 0.0, "{q:?}: {bound}");
        assert_eq!(Some(out.set), r["set"].as_u64().map(|s| Some(s as usize)));
        if out.from_nearest {
            // Answered since from the network on the examples nearest the query, at the
            // query: only where the file's answer was clamped.
            assert_eq!(r["clamped"].as_bool(), Some(true), "{q:?}");
            assert!(!out.clamped && out.param_used == *q, "{q:?}");
            continue;
        }
        assert_eq!(Some(out.clamped), r["clamped"].as_bool());
        let shape = r["shape"].as_array().expect("shape");
        assert_eq!(shape.len(), out.shape.len());
        // A clamped answer the set did not vouch for within ε has moved since (towards the
        // set's nearest centre, SetModel's clamping): the leave-out part of its bound is at
        // most ε there.
        let saved_param: Vec<f64> = r["param_used"]
            .as_array()
            .expect("param_used")
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect();
        let moved = saved_param
            .iter()
            .zip(&out.param_used)
            .any(|(a, b)| (a - b).abs() > 1e-9);
        if moved {
            assert!(out.clamped, "{q:?}: only clamped answers move");
            let epsilon = model.learned.params().epsilon;
            let set = out.set.expect("a set");
            let vouched = model.model.leave_out_bound_at(set, &out.param_used);
            assert!(vouched <= epsilon * (1.0 + 1e-9), "{q:?}: {vouched}");
            assert!(vouched <= bound, "{q:?}: {vouched} > {bound}");
            continue;
        }
        for (p, s) in out.shape.iter().zip(shape) {
            let (x, y) = (s[0].as_f64().expect("x"), s[1].as_f64().expect("y"));
            assert!(
                (p.x - x).abs() <= tolerance && (p.y - y).abs() <= tolerance,
                "{q:?}: {p} vs ({x}, {y})"
            );
        }
    }
}
