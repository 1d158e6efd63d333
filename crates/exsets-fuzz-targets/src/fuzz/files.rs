//! The command line's examples and model files (`exsets_format`).

use std::path::Path;
use std::sync::OnceLock;

use arbitrary::{Result, Unstructured};
use exsets_core::{
    Example, ExampleSeq, LearnParams, LearnedSets, RegionRule, SelectError, SetModel, Synthesizer,
    learn_trajectory, rbf::RbfError, sets::Centres,
};
use exsets_format as format;
use glam::DVec2;
use serde_json::{Value, json};

use super::input::{file_text, finite, json_number, mutate};

/// Where the fuzzed files pretend to live: a directory that does not exist, so that every
/// image path (relative to it, `..` included) fails to open and nothing on disk is read.
const FAKE_DIR: &str = "/nonexistent-exsets-fuzz/dir";

/// A generated examples file: mostly well-formed, with sizes, dimensions, images, extra
/// fields, format and version varied.
fn examples_value(u: &mut Unstructured<'_>) -> Result<Value> {
    let n = u.int_in_range(0..=6)?;
    let dim = u.int_in_range(0..=3)?;
    let points = u.int_in_range(0..=4)?;
    let mut examples = Vec::with_capacity(n);
    for _ in 0..n {
        let d = if u.ratio(1, 10)? {
            u.int_in_range(0..=4)?
        } else {
            dim
        };
        let p = if u.ratio(1, 10)? {
            u.int_in_range(0..=5)?
        } else {
            points
        };
        let param = (0..d).map(|_| json_number(u)).collect::<Result<Vec<_>>>()?;
        let shape = (0..p)
            .map(|_| Ok(json!([json_number(u)?, json_number(u)?])))
            .collect::<Result<Vec<_>>>()?;
        let mut ex = json!({"param": param, "shape": shape});
        if u.ratio(1, 16)? {
            ex["image"] = json!(*u.choose(&["a.png", "../../dev/zero", "/etc/hostname", ""])?);
        }
        if u.ratio(1, 32)? {
            ex["extra"] = json!(1);
        }
        examples.push(ex);
    }
    let format = if u.ratio(1, 16)? {
        "exsets-model"
    } else {
        "exsets-examples"
    };
    let version = if u.ratio(1, 16)? { json!(2) } else { json!(1) };
    let mut value = json!({"format": format, "version": version, "examples": examples});
    for _ in 0..u.int_in_range(0..=1)? {
        mutate(u, &mut value)?;
    }
    Ok(value)
}

/// Loads `text` as an examples file; when it loads, saving it, loading the saved bytes and
/// saving again must give the same bytes.
fn check_examples(path: &Path, text: &str) {
    let Ok(file) = format::Load::new().examples_from_str(path, text) else {
        return;
    };
    let saved = resave_examples(&file.records, file.seq.parts());
    let again = match format::Load::new().examples_from_str(path, &saved) {
        Ok(f) => f,
        Err(e) => panic!("a saved examples file does not load: {e:#}\n{saved}"),
    };
    assert_eq!(
        saved,
        resave_examples(&again.records, again.seq.parts()),
        "save → load → save differs"
    );
}

fn resave_examples(records: &[format::ExampleRecord], parts: &[usize]) -> String {
    match format::examples_to_vec(records, parts).map(String::from_utf8) {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => panic!("saved examples are not UTF-8: {e}"),
        Err(e) => panic!("saving loaded examples failed: {e:#}"),
    }
}

/// [`super::Target::ExamplesFile`].
pub(crate) fn examples_file(u: &mut Unstructured<'_>) -> Result<()> {
    let path = Path::new(FAKE_DIR).join("examples.json");
    if let Some(text) = file_text(u, examples_value)? {
        check_examples(&path, &text);
    }
    Ok(())
}

/// Two small learned models (support regions with hull centres, convex hulls with all
/// members), serialized as the command line saves them: the starting points of mutation.
fn base_models() -> &'static [Value] {
    static MODELS: OnceLock<Vec<Value>> = OnceLock::new();
    MODELS.get_or_init(|| {
        // A 3-point figure that mirrors across x = 2.5, on a serpentine 6 × 5 trajectory.
        let mut examples = Vec::new();
        for i in 0..6 {
            for j in 0..5 {
                let j = if i % 2 == 0 { j } else { 4 - j };
                let (x, y) = (f64::from(i) + 0.01, f64::from(j));
                let flip = if x < 2.5 { 1.0 } else { -1.0 };
                let shape = (0..3)
                    .map(|k| {
                        let a = f64::from(k) * 2.1;
                        DVec2::new(x + flip * a.cos(), y + a.sin())
                    })
                    .collect();
                examples.push(Example::new(vec![x, y], shape));
            }
        }
        let Ok(seq) = ExampleSeq::new(examples) else {
            return Vec::new();
        };
        let records = format::records_of(&seq, None);
        [
            LearnParams::new(0.05),
            LearnParams::new(0.05)
                .with_validity(RegionRule::ConvexHull)
                .with_centres(Centres::AllMembers),
        ]
        .into_iter()
        .filter_map(|p| learn_trajectory(&seq, p).ok())
        .filter_map(|learned| format::model_to_vec(&records, seq.parts(), &learned).ok())
        .filter_map(|bytes| serde_json::from_slice(&bytes).ok())
        .collect()
    })
}

/// A generated model file: a base model with up to four mutations.
fn model_value(u: &mut Unstructured<'_>) -> Result<Value> {
    let mut value = u.choose(base_models())?.clone();
    for _ in 0..u.int_in_range(0..=4)? {
        mutate(u, &mut value)?;
    }
    Ok(value)
}

/// Queries for a model of dimension `dim`: each set's median, and arbitrary finite points.
fn queries(u: &mut Unstructured<'_>, learned: &LearnedSets, dim: usize) -> Result<Vec<Vec<f64>>> {
    let mut out: Vec<Vec<f64>> = learned
        .sets()
        .iter()
        .map(|s| s.median_param().to_vec())
        .collect();
    for _ in 0..u.int_in_range(0..=3)? {
        out.push((0..dim).map(|_| finite(u)).collect::<Result<_>>()?);
    }
    Ok(out)
}

/// A model that loaded answers every finite query of its dimension with a finite shape
/// (refusing only those beyond ±1e150, as [`SelectError::QueryTooLarge`], and those where the
/// network overflows, as `RbfError::NonFiniteOutput`).
fn check_answers(model: &SetModel, queries: &[Vec<f64>]) {
    for q in queries.iter().filter(|q| q.len() == model.param_dim()) {
        match model.synthesize(q) {
            Ok(out) => assert!(
                out.shape.iter().all(|p| p.is_finite()),
                "a loaded model gave a non-finite shape at {q:?}"
            ),
            Err(SelectError::Rbf(RbfError::NonFiniteOutput)) => {}
            Err(SelectError::QueryTooLarge { .. }) if q.iter().any(|v| v.abs() > 1e150) => {}
            Err(e) => panic!("a loaded model refused the finite query {q:?}: {e}"),
        }
    }
}

/// [`super::Target::ModelFile`].
pub(crate) fn model_file(u: &mut Unstructured<'_>) -> Result<()> {
    let path = Path::new(FAKE_DIR).join("model.json");
    let Some(text) = file_text(u, model_value)? else {
        return Ok(());
    };
    if let Ok(file) = format::Load::new().model_from_str(&path, &text) {
        let qs = queries(u, &file.learned, file.seq.param_dim())?;
        check_answers(&file.model, &qs);
        let records = format::records_of(&file.seq, None);
        let saved = resave_model(&records, file.seq.parts(), &file.learned);
        let again = match format::Load::new().model_from_str(&path, &saved) {
            Ok(f) => f,
            Err(e) => panic!("a saved model file does not load: {e:#}"),
        };
        assert_eq!(
            saved,
            resave_model(&records, again.seq.parts(), &again.learned),
            "save → load → save differs"
        );
    }
    // The library on its own: `LearnedSets` straight from serde and `SetModel::new`, without
    // the command line's checks, must refuse bad sets with an error, never panic.
    let Ok(value) = serde_json::from_str::<Value>(&text) else {
        return Ok(());
    };
    let Some(learned) = value
        .get("learned")
        .and_then(|l| serde_json::from_value::<LearnedSets>(l.clone()).ok())
    else {
        return Ok(());
    };
    let Some(seq) = value
        .get("examples")
        .and_then(|e| serde_json::from_value::<Vec<format::ExampleRecord>>(e.clone()).ok())
        .and_then(|records| {
            let examples = records
                .into_iter()
                .map(|r| {
                    Example::new(
                        r.param,
                        r.shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect(),
                    )
                })
                .collect();
            ExampleSeq::new(examples).ok()
        })
    else {
        return Ok(());
    };
    let _ = learned.report(&seq, 8);
    if let Ok(model) = SetModel::new(&seq, &learned) {
        let qs = queries(u, &learned, seq.param_dim())?;
        check_answers(&model, &qs);
    }
    Ok(())
}

fn resave_model(
    records: &[format::ExampleRecord],
    parts: &[usize],
    learned: &LearnedSets,
) -> String {
    match format::model_to_vec(records, parts, learned).map(String::from_utf8) {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => panic!("a saved model is not UTF-8: {e}"),
        Err(e) => panic!("saving a loaded model failed: {e:#}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutation_starts_from_models_that_load() {
        let models = base_models();
        assert_eq!(models.len(), 2);
        for m in models {
            let file = format::Load::new()
                .model_from_str(Path::new("m.json"), &m.to_string())
                .unwrap();
            assert!(
                file.learned.sets().len() >= 2,
                "{} sets",
                file.learned.sets().len()
            );
        }
    }
}
