//! The bad-input matrix: one row per case — its name, the input, and the error expected from
//! the library and from the command line.
//!
//! Two halves run it, in one test target of the command line's package. `library.rs` runs the
//! library half: the same input through the library path the command line takes
//! (`exsets_format`, then `exsets-core`), and checks the typed error variant and its message.
//! `main.rs` runs the command-line half through the `exsets` binary: Cargo builds a package's
//! binary for that package's own integration tests only and tells them where it is
//! (`CARGO_BIN_EXE_exsets`), so the binary is always fresh and of the profile under test.
//!
//! Every input is written to `in.json` (or the row's own file name) in a scratch directory
//! that also holds the base files `ex.json` (a 200-sample walk through the paper's scene, as
//! `exsets gen --samples 200` writes it) and `model.json` (its fitted model).
use std::path::{Path, PathBuf};

use armsim::{Preset, WalkSpec};
use exsets_core::{
    DataError, Example, ExampleSeq, LearnParams, LearnedSets, RegionRule, SelectError, SetError,
    SetModel, Synthesizer, learn_trajectory,
    rbf::{Kernel, Rbf, RbfError, RbfParams, Tail},
    region::{Hull, RegionError, SupportRegion},
    sets::{Centres, Seeds},
    warp::{CanonicalMesh, MeshOptions, WarpError},
};
use exsets_format as format;
use glam::DVec2;
use image::RgbaImage;
use serde_json::{Value, json};

/// A library error, by crate domain; `File` is the format crate's, used only when no typed
/// error of the core is behind it. Its `Debug` form is `File(field, index, kind)`, so a row
/// names the field, the index and the kind it expects.
pub(crate) enum Typed {
    Data(DataError),
    Rbf(RbfError),
    Hull(RegionError),
    Set(SetError),
    Select(SelectError),
    Warp(WarpError),
    File(format::FormatError),
}

impl std::fmt::Debug for Typed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Data(e) => write!(f, "Data({e:?})"),
            Self::Rbf(e) => write!(f, "Rbf({e:?})"),
            Self::Hull(e) => write!(f, "Hull({e:?})"),
            Self::Set(e) => write!(f, "Set({e:?})"),
            Self::Select(e) => write!(f, "Select({e:?})"),
            Self::Warp(e) => write!(f, "Warp({e:?})"),
            Self::File(e) => write!(f, "File({:?}, {:?}, {:?})", e.field, e.index, e.kind),
        }
    }
}

impl std::fmt::Display for Typed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Data(e) => e.fmt(f),
            Self::Rbf(e) => e.fmt(f),
            Self::Hull(e) => e.fmt(f),
            Self::Set(e) => e.fmt(f),
            Self::Select(e) => e.fmt(f),
            Self::Warp(e) => e.fmt(f),
            Self::File(e) => e.fmt(f),
        }
    }
}

macro_rules! typed_from {
    ($($variant:ident($ty:ty)),*) => {$(
        impl From<$ty> for Typed {
            fn from(e: $ty) -> Self {
                Self::$variant(e)
            }
        }
    )*};
}
typed_from!(
    Data(DataError),
    Rbf(RbfError),
    Hull(RegionError),
    Set(SetError),
    Select(SelectError),
    Warp(WarpError)
);

impl From<format::FormatError> for Typed {
    /// The core's typed error behind the format's, if there is one.
    fn from(e: format::FormatError) -> Self {
        match &*e.kind {
            format::FormatErrorKind::Data(t) => Self::Data(t.clone()),
            format::FormatErrorKind::Select(t) => Self::Select(t.clone()),
            _ => Self::File(e),
        }
    }
}

/// What a row's input file holds.
pub(crate) enum Input {
    /// No input file: the arguments alone are wrong.
    Args,
    /// The base examples file, edited as JSON.
    Examples(fn(&mut Value)),
    /// The base examples file, edited as text.
    ExamplesText(fn(&str) -> String),
    /// The base model file, edited as JSON.
    Model(fn(&mut Value)),
    /// These bytes.
    Bytes(&'static [u8]),
    /// A sparse file of this many bytes.
    Sparse(u64),
    /// A directory.
    Directory,
    /// Nothing at all: the file named does not exist.
    Missing,
}

/// The library half of a row.
pub(crate) struct Lib {
    /// The library call; it gets the scratch directory's input file and base examples.
    pub call: fn(&Fixture) -> Result<(), Typed>,
    /// How the error's `Debug` form starts: its domain and variant, e.g. `"Data(NonFinite"`.
    pub variant: &'static str,
    /// Fragments its message must contain.
    pub message: &'static [&'static str],
}

/// The command-line half of a row. `out.json` in `args` is the output file checked for.
pub(crate) struct Cli {
    /// Arguments; `in.json` (or [`Case::file`]) is the input, `ex.json` / `model.json` the
    /// base files.
    pub args: &'static [&'static str],
    /// Exit code (1: a refused input; 2: a usage error found by the argument parser).
    pub code: i32,
    /// Fragments standard error must contain.
    pub stderr: &'static [&'static str],
}

/// One row of the matrix.
pub(crate) struct Case {
    /// The row's name.
    pub name: &'static str,
    /// The input file's name in the scratch directory.
    pub file: &'static str,
    /// What the input file holds.
    pub input: Input,
    /// The library's expected error, when the library can be given this input.
    pub lib: Option<Lib>,
    /// The command line's expected failure, when it can be given this input.
    pub cli: Option<Cli>,
}

/// What a library call gets.
pub(crate) struct Fixture {
    /// The row's input file.
    pub input: PathBuf,
    /// The base examples.
    pub seq: ExampleSeq,
}

/// The base examples: what `exsets gen --samples 200` generates.
pub(crate) fn base_seq() -> ExampleSeq {
    Preset::Paper
        .scene()
        .random_walk(&WalkSpec {
            samples: 200,
            seed: 1,
            ..WalkSpec::default()
        })
        .expect("walk")
        .seq
}

/// Writes `case`'s input into `dir` from the base files' text, and returns its path.
pub(crate) fn write_input(case: &Case, dir: &Path, examples: &str, model: &str) -> PathBuf {
    let path = dir.join(case.file);
    let edited = |text: &str, edit: fn(&mut Value)| {
        let mut v: Value = serde_json::from_str(text).expect("base file");
        edit(&mut v);
        v.to_string()
    };
    match &case.input {
        Input::Args | Input::Missing => {}
        Input::Examples(edit) => std::fs::write(&path, edited(examples, *edit)).expect("write"),
        Input::ExamplesText(edit) => std::fs::write(&path, edit(examples)).expect("write"),
        Input::Model(edit) => std::fs::write(&path, edited(model, *edit)).expect("write"),
        Input::Bytes(b) => std::fs::write(&path, b).expect("write"),
        Input::Sparse(len) => std::fs::File::create(&path)
            .and_then(|f| f.set_len(*len))
            .expect("sparse file"),
        Input::Directory => std::fs::create_dir(&path).expect("mkdir"),
    }
    path
}

/// Loads the row's input as an examples file.
fn load_examples(f: &Fixture) -> Result<(), Typed> {
    format::Load::new().examples(&f.input)?;
    Ok(())
}

/// Loads the row's input as a model file.
fn load_model(f: &Fixture) -> Result<(), Typed> {
    format::Load::new().model(&f.input)?;
    Ok(())
}

/// Loads the row's input as an examples file and learns with `params`.
fn learn_with(f: &Fixture, params: LearnParams) -> Result<(), Typed> {
    let file = format::Load::new().examples(&f.input)?;
    let learned = learn_trajectory(&file.seq, params)?;
    SetModel::new(&file.seq, &learned)?;
    Ok(())
}

/// The row's model file straight into the core, without the format code's checks: its
/// examples into [`ExampleSeq::new`], `learned` through serde into [`SetModel::new`].
fn core_model(f: &Fixture) -> Result<(), Typed> {
    let text = std::fs::read_to_string(&f.input).expect("read");
    let v: Value = serde_json::from_str(&text).expect("json");
    let records: Vec<format::ExampleRecord> =
        serde_json::from_value(v["examples"].clone()).expect("records");
    let seq = ExampleSeq::new(
        records
            .into_iter()
            .map(|r| {
                Example::new(
                    r.param,
                    r.shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect(),
                )
            })
            .collect(),
    )?;
    let learned: LearnedSets = serde_json::from_value(v["learned"].clone()).expect("learned");
    SetModel::new(&seq, &learned)?;
    Ok(())
}

/// A query on the base model.
fn query(f: &Fixture, q: &[f64]) -> Result<(), Typed> {
    let learned = learn_trajectory(&f.seq, LearnParams::new(1.0))?;
    SetModel::new(&f.seq, &learned)?.synthesize(q)?;
    Ok(())
}

fn ex(param: &[f64]) -> Example {
    Example::new(param.to_vec(), vec![DVec2::ZERO, DVec2::ONE])
}

// The library-only rows' calls: inputs no file can hold.

fn example_param_not_finite(_: &Fixture) -> Result<(), Typed> {
    ExampleSeq::new(vec![ex(&[0.0, 0.0]), ex(&[f64::INFINITY, 0.0])])?;
    Ok(())
}

fn example_images_of_two_sizes(_: &Fixture) -> Result<(), Typed> {
    let a = ex(&[0.0]).with_image(RgbaImage::new(2, 2));
    let b = ex(&[1.0]).with_image(RgbaImage::new(3, 2));
    ExampleSeq::new(vec![a, b])?;
    Ok(())
}

fn rbf_centre_not_finite(_: &Fixture) -> Result<(), Typed> {
    Rbf::fit(
        &RbfParams::new(Kernel::Linear),
        &[[0.0, 0.0], [f64::NAN, 1.0]],
        &[[1.0], [2.0]],
    )?;
    Ok(())
}

fn rbf_affine_tail_on_collinear_centres(_: &Fixture) -> Result<(), Typed> {
    let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
    Rbf::fit(
        &params,
        &[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]],
        &[[1.0], [2.0], [3.0]],
    )?;
    Ok(())
}

fn rbf_gaussian_shape_zero(_: &Fixture) -> Result<(), Typed> {
    Rbf::fit(
        &RbfParams::new(Kernel::Gaussian { epsilon: 0.0 }),
        &[[0.0], [1.0]],
        &[[1.0], [2.0]],
    )?;
    Ok(())
}

fn hull_points_of_two_dimensions(_: &Fixture) -> Result<(), Typed> {
    Hull::try_new(&[vec![0.0, 0.0], vec![1.0]])?;
    Ok(())
}

fn support_max_edge_zero(_: &Fixture) -> Result<(), Typed> {
    SupportRegion::try_new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 0.0)?;
    Ok(())
}

fn mesh_contour_self_intersecting(_: &Fixture) -> Result<(), Typed> {
    // Edges 0 and 2 cross; the signed area is -25, not 0.
    let crossed = [
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 10.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(0.0, 5.0),
    ];
    CanonicalMesh::new(&crossed, MeshOptions::default())?;
    Ok(())
}

fn mesh_contour_of_two_points(_: &Fixture) -> Result<(), Typed> {
    CanonicalMesh::new(&[DVec2::ZERO, DVec2::ONE], MeshOptions::default())?;
    Ok(())
}

/// Examples-file arguments: fit the input.
const FIT: &[&str] = &["fit", "in.json", "--out", "out.json"];
/// Model-file arguments: one query on the input.
const SYNTH: &[&str] = &["synth", "in.json", "--at", "150,150", "--out", "out.json"];

/// Each example's `image` set to `path`.
fn images(v: &mut Value, path: &str) {
    for e in v["examples"].as_array_mut().expect("examples") {
        e["image"] = json!(path);
    }
}

/// The rows.
#[rustfmt::skip]
pub(crate) const CASES: &[Case] = &[
    // ---- examples files (`exsets fit`; the library: `format::Load::examples`) ----
    Case {
        name: "examples_truncated",
        file: "in.json",
        input: Input::ExamplesText(|t| t[..t.len() / 2].to_owned()),
        lib: Some(Lib { call: load_examples, variant: "File(None, None, Json(", message: &["in.json: not valid JSON", "EOF while parsing"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: not valid JSON", "EOF while parsing"] }),
    },
    Case {
        name: "examples_not_utf8",
        file: "in.json",
        input: Input::Bytes(b"{\"format\": \"\xff\xfe\"}"),
        lib: Some(Lib { call: load_examples, variant: "File(None, None, NotUtf8(", message: &["in.json: cannot read", "UTF-8"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: cannot read", "UTF-8"] }),
    },
    Case {
        name: "examples_top_level_array",
        file: "in.json",
        input: Input::Bytes(b"[1, 2]"),
        lib: Some(Lib { call: load_examples, variant: "File(None, None, NotAnObject)", message: &["top level must be a JSON object"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: top level must be a JSON object"] }),
    },
    Case {
        name: "examples_param_beyond_what_learning_can_use",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][5]["param"][1] = json!(1e308)),
        lib: Some(Lib { call: load_examples, variant: "Data(ParamTooLarge { index: 5, component: 1, value: 1e308, limit: 1e150 })", message: &["example 5: param[1] is 1e308, beyond ±1e150"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `examples`: example 5: param[1] is 1e308, beyond ±1e150"] }),
    },
    Case {
        name: "examples_contour_beyond_what_learning_can_square",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][2]["shape"][1][0] = json!(-1e170)),
        lib: Some(Lib { call: load_examples, variant: "Data(ShapeTooLarge { index: 2, component: 2, value: -1e170, limit: 1e150 })", message: &["example 2: shape[2] is -1e170, beyond ±1e150"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `examples`: example 2: shape[2] is -1e170, beyond ±1e150"] }),
    },
    Case {
        name: "examples_wrong_format",
        file: "in.json",
        input: Input::Examples(|v| v["format"] = json!("exsets-model")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"format\"), None, WrongFormat { found: \"exsets-model\", expected: \"exsets-examples\" })", message: &["field `format` is \"exsets-model\", expected \"exsets-examples\""] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `format` is \"exsets-model\", expected \"exsets-examples\""] }),
    },
    Case {
        name: "examples_version_3",
        file: "in.json",
        input: Input::Examples(|v| v["version"] = json!(3)),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"version\"), None, Version { found: 3, newest: 2 })", message: &["field `version` is 3, this program reads versions 1 to 2"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `version` is 3, this program reads versions 1 to 2"] }),
    },
    Case {
        name: "examples_parts_in_version_1",
        file: "in.json",
        input: Input::Examples(|v| v["version"] = json!(1)),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"parts\"), None, PartsVersion { needs: 2, version: 1 })", message: &["field `parts` needs version 2, the file says version 1"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `parts` needs version 2, the file says version 1"] }),
    },
    Case {
        name: "examples_parts_do_not_add_up",
        file: "in.json",
        input: Input::Examples(|v| v["parts"] = json!([34, 31])),
        lib: Some(Lib { call: load_examples, variant: "Data(PartTotal", message: &["parts hold 65 points in all, the shapes have 64"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `parts`", "parts hold 65 points in all, the shapes have 64"] }),
    },
    Case {
        name: "examples_part_too_small",
        file: "in.json",
        input: Input::Examples(|v| v["parts"] = json!([62, 2])),
        lib: Some(Lib { call: load_examples, variant: "Data(PartTooSmall", message: &["parts[1] has 2 points, a part needs at least 3"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `parts`", "parts[1] has 2 points, a part needs at least 3"] }),
    },
    Case {
        name: "examples_version_missing",
        file: "in.json",
        input: Input::Examples(|v| drop(v.as_object_mut().expect("object").remove("version"))),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"version\"), None, NotAnInteger)", message: &["field `version` missing"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `version` missing"] }),
    },
    Case {
        name: "examples_field_missing",
        file: "in.json",
        input: Input::Examples(|v| drop(v.as_object_mut().expect("object").remove("examples"))),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), None, NotAnArray)", message: &["field `examples` missing or not an array"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `examples` missing or not an array"] }),
    },
    Case {
        name: "examples_empty",
        file: "in.json",
        input: Input::Examples(|v| v["examples"] = json!([])),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), None, Empty)", message: &["field `examples` is empty"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: field `examples` is empty"] }),
    },
    Case {
        name: "param_empty",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][3]["param"] = json!([])),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.param\"), Some(3), Components { found: 0, max: 1024 })", message: &["examples[3].param has 0 components, expected 1..=1024"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[3].param has 0 components"] }),
    },
    Case {
        name: "param_dimension_differs",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][2]["param"] = json!([1.0, 2.0, 3.0])),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.param\"), Some(2), DimensionMismatch { found: 3, first: 2 })", message: &["examples[2].param has dimension 3, examples[0] has 2"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[2].param has dimension 3, examples[0] has 2"] }),
    },
    Case {
        name: "shape_empty",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][0]["shape"] = json!([])),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.shape\"), Some(0), Count { what: \"points\", found: 0,", message: &["examples[0].shape has 0 points"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0].shape has 0 points"] }),
    },
    Case {
        name: "shape_point_count_differs",
        file: "in.json",
        input: Input::Examples(|v| { drop(v["examples"][4]["shape"] .as_array_mut() .expect("shape") .pop(),) }),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.shape\"), Some(4), PointsMismatch { found: 63, first: 64 })", message: &["examples[4].shape has 63 points, examples[0] has 64"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[4].shape has 63 points, examples[0] has 64"] }),
    },
    Case {
        name: "param_overflows",
        file: "in.json",
        input: Input::ExamplesText(|t| t.replacen("\"param\":[", "\"param\":[1e999,", 1)),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), Some(0), Json(", message: &["examples[0]: not valid JSON", "number out of range at line 1"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0]: not valid JSON", "number out of range"] }),
    },
    Case {
        name: "shape_point_of_three",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][0]["shape"][0] = json!([1.0, 2.0, 3.0])),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), Some(0), Record(", message: &["examples[0]", "invalid length 3"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0]", "invalid length 3"] }),
    },
    Case {
        name: "param_not_a_number",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][5]["param"][0] = json!("a")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), Some(5), Record(", message: &["examples[5]", "invalid type: string \"a\""] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[5]", "invalid type: string \"a\""] }),
    },
    Case {
        name: "example_unknown_field",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][0]["colour"] = json!("red")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples\"), Some(0), Record(", message: &["examples[0]", "unknown field `colour`"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0]", "unknown field `colour`"] }),
    },
    Case {
        name: "image_on_one_example_only",
        file: "in.json",
        input: Input::Examples(|v| v["examples"][1]["image"] = json!("a.png")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.image\"), Some(1), ImagesMixed)", message: &["examples[1].image: either every example names an image or none does"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[1].image: either every example names an image or none does"] }),
    },
    Case {
        name: "image_missing",
        file: "in.json",
        input: Input::Examples(|v| images(v, "nope.png")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.image\"), Some(0), Image {", message: &["examples[0].image", "nope.png", "No such file"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0].image", "nope.png", "No such file"] }),
    },
    Case {
        name: "image_path_leaves_the_directory",
        file: "in.json",
        input: Input::Examples(|v| images(v, "../ex.json")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.image\"), Some(0), ImageEscapes(\"../ex.json\"))", message: &["examples[0].image \"../ex.json\" must stay inside the file's directory"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0].image \"../ex.json\" must stay inside the file's directory"] }),
    },
    Case {
        name: "examples_repeated_key",
        file: "in.json",
        input: Input::ExamplesText(|t| t.replacen("\"version\":2", "\"version\":2,\"version\":2", 1)),
        lib: Some(Lib { call: load_examples, variant: "File(None, None, Json(", message: &["in.json: not valid JSON", "duplicate key \"version\""] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: not valid JSON", "duplicate key \"version\""] }),
    },
    Case {
        name: "image_path_absolute",
        file: "in.json",
        input: Input::Examples(|v| images(v, "/etc/hostname")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.image\"), Some(0), ImageAbsolute(\"/etc/hostname\"))", message: &["examples[0].image \"/etc/hostname\" must be a path relative to the file"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0].image \"/etc/hostname\" must be a path relative to the file"] }),
    },
    Case {
        name: "image_not_an_image",
        file: "in.json",
        input: Input::Examples(|v| images(v, "in.json")),
        lib: Some(Lib { call: load_examples, variant: "File(Some(\"examples.image\"), Some(0), Image {", message: &["examples[0].image", "in.json", "not recognized as an image format"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: examples[0].image", "not recognized as an image format"] }),
    },
    Case {
        name: "examples_file_missing",
        file: "missing.json",
        input: Input::Missing,
        lib: Some(Lib { call: load_examples, variant: "File(None, None, Open(", message: &["missing.json: cannot open", "No such file"] }),
        cli: Some(Cli { args: &["fit", "missing.json", "--out", "out.json"], code: 1, stderr: &["missing.json: cannot open", "No such file"] }),
    },
    Case {
        name: "examples_file_oversized",
        file: "in.json",
        input: Input::Sparse((1 << 30) + 1),
        lib: Some(Lib { call: load_examples, variant: "File(None, None, TooLarge { bytes: 1073741825, limit: 1073741824 })", message: &["in.json: file is 1073741825 bytes, more than the limit of 1073741824"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: file is 1073741825 bytes, more than the limit"] }),
    },
    Case {
        name: "examples_file_is_a_directory",
        file: "in.json",
        input: Input::Directory,
        lib: Some(Lib { call: load_examples, variant: "File(None, None, NotAFile(\"a directory\"))", message: &["in.json: is a directory; give a file"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: is a directory; give a file"] }),
    },
    // ---- learning (`exsets fit`; the library: `learn_trajectory`, `SetModel::new`) ----
    Case {
        name: "too_few_examples",
        file: "in.json",
        input: Input::Examples(|v| v["examples"].as_array_mut().expect("examples").truncate(3)),
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1.0)), variant: "Set(TooFewExamples { needed: 4, found: 3 })", message: &["too few examples: a set with an interior needs at least 4, got 3"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: learning failed", "needs at least 4, got 3"] }),
    },
    Case {
        name: "param_of_more_components_than_learning_takes",
        file: "in.json",
        // Each example's hand position, then seven more components: 9-D.
        input: Input::Examples(|v| {
            for e in v["examples"].as_array_mut().expect("examples") {
                let param = e["param"].as_array_mut().expect("param");
                let x = param[0].as_f64().expect("x");
                param.extend((1..=7).map(|k| json!(x * f64::from(k))));
            }
        }),
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1.0)), variant: "Set(ParamDimension { found: 9, max: 8 })", message: &["the parameters have 9 components; learning takes at most 8"] }),
        cli: Some(Cli { args: FIT, code: 1, stderr: &["in.json: learning failed", "the parameters have 9 components; learning takes at most 8"] }),
    },
    Case {
        name: "epsilon_zero",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(0.0)), variant: "Set(Epsilon(0.0))", message: &["epsilon must be finite and > 0, got 0"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--epsilon", "0"], code: 1, stderr: &["--epsilon must be a positive number, got 0"] }),
    },
    Case {
        name: "epsilon_nan",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(f64::NAN)), variant: "Set(Epsilon(NaN))", message: &["epsilon must be finite and > 0, got NaN"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--epsilon", "NaN"], code: 1, stderr: &["--epsilon must be a positive number, got NaN"] }),
    },
    Case {
        name: "epsilon_not_a_number",
        file: "ex.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--epsilon", "abc"], code: 2, stderr: &["invalid value 'abc' for '--epsilon"] }),
    },
    Case {
        name: "seeds_zero",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1.0).with_seeds(Seeds::Count(0))), variant: "Set(Seeds { what: \"count\" })", message: &["seeds: count must be at least 1, got 0"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--seeds", "0"], code: 1, stderr: &["--seeds must be at least 1"] }),
    },
    Case {
        name: "seed_spacing_zero",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1.0).with_seeds(Seeds::Every(0))), variant: "Set(Seeds { what: \"spacing\" })", message: &["seeds: spacing must be at least 1, got 0"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--seed-every", "0"], code: 1, stderr: &["--seed-every must be at least 1"] }),
    },
    Case {
        name: "max_edge_negative",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| { learn_with(f, LearnParams::new(1.0).with_validity(RegionRule::Support { max_edge: -1.0 }),) }, variant: "Set(MaxEdge(-1.0))", message: &["max_edge / step_multiple must be finite and > 0, got -1"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--validity", "support", "--max-edge=-1"], code: 1, stderr: &["--max-edge must be a positive number, got -1"] }),
    },
    Case {
        name: "all_centres_with_validated_regions",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1.0).with_centres(Centres::AllMembers)), variant: "Set(CentresWithValidated { rule: Validated })", message: &["centres: AllMembers applies to convex-hull and support regions only"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--centres", "all"], code: 1, stderr: &["--centres all needs --validity convex-hull or support"] }),
    },
    Case {
        name: "max_edge_without_support",
        file: "ex.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--max-edge", "12"], code: 1, stderr: &["--max-edge applies to --validity support only", "the validity is validated"] }),
    },
    Case {
        name: "epsilon_too_small_for_any_set",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| learn_with(f, LearnParams::new(1e-9)), variant: "Select(NoSets)", message: &["the model has no example set"] }),
        cli: Some(Cli { args: &["fit", "ex.json", "--out", "out.json", "--epsilon", "1e-9"], code: 1, stderr: &["ex.json: no example set could be formed", "try a larger --epsilon"] }),
    },
    // ---- model files (`exsets synth`; the library: `format::Load::model`, the core alone) ----
    Case {
        name: "model_is_an_examples_file",
        file: "in.json",
        input: Input::Examples(|_| {}),
        lib: Some(Lib { call: load_model, variant: "File(Some(\"format\"), None, WrongFormat { found: \"exsets-examples\", expected: \"exsets-model\" })", message: &["field `format` is \"exsets-examples\", expected \"exsets-model\""] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `format` is \"exsets-examples\", expected \"exsets-model\""] }),
    },
    Case {
        name: "model_version_0",
        file: "in.json",
        input: Input::Model(|v| v["version"] = json!(0)),
        lib: Some(Lib { call: load_model, variant: "File(Some(\"version\"), None, Version { found: 0, newest: 2 })", message: &["field `version` is 0"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `version` is 0"] }),
    },
    Case {
        name: "model_learned_missing",
        file: "in.json",
        input: Input::Model(|v| drop(v.as_object_mut().expect("object").remove("learned"))),
        lib: Some(Lib { call: load_model, variant: "File(Some(\"learned\"), None, Missing)", message: &["field `learned` missing"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned` missing"] }),
    },
    Case {
        name: "model_region_unknown",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"][0]["region"] = json!({"Nope": 1})),
        lib: Some(Lib { call: load_model, variant: "File(Some(\"learned\"), None, Learned(", message: &["field `learned`", "unknown variant `Nope`"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "unknown variant `Nope`"] }),
    },
    Case {
        name: "model_params_invalid",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["params"]["epsilon"] = json!(-1.0)),
        lib: Some(Lib { call: core_model, variant: "Select(Params(Epsilon(-1.0)))", message: &["epsilon must be finite and > 0, got -1"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "epsilon must be finite and > 0, got -1"] }),
    },
    Case {
        name: "model_kernel_shape_overflows",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["params"]["rbf"]["kernel"] = json!({"Multiquadric": {"epsilon": 1e160}})),
        lib: Some(Lib { call: core_model, variant: "Select(Rbf(NonFiniteFit", message: &["the fitted coefficients are not finite"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json", "the fitted coefficients are not finite"] }),
    },
    Case {
        name: "model_sets_empty",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"] = json!([])),
        lib: Some(Lib { call: core_model, variant: "Select(NoSets)", message: &["the model has no example set"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "the model has no example set"] }),
    },
    Case {
        name: "model_fewer_examples",
        file: "in.json",
        input: Input::Model(|v| v["examples"].as_array_mut().expect("examples").truncate(50)),
        lib: Some(Lib { call: core_model, variant: "Select(ExampleCount", message: &["learned from", "examples, but 50 were given"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "examples, but 50 were given"] }),
    },
    Case {
        name: "model_member_not_an_example",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"][0]["members"][0] = json!(100_000)),
        lib: Some(Lib { call: core_model, variant: "Select(MemberIndex { set: 0, index: 100000", message: &["set 0 names example 100000"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "set 0 names example 100000"] }),
    },
    Case {
        name: "model_hull_member_not_an_example",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"][0]["hull_members"][0] = json!(100_000)),
        lib: Some(Lib { call: core_model, variant: "Select(MemberIndex { set: 0, index: 100000", message: &["set 0 names example 100000"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "set 0 names example 100000"] }),
    },
    Case {
        name: "model_adjacent_set_missing",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["adjacency"][0] = json!([99])),
        lib: Some(Lib { call: core_model, variant: "Select(AdjacentIndex { set: 0, adjacent: 99", message: &["set 0 is adjacent to set 99"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "set 0 is adjacent to set 99"] }),
    },
    Case {
        name: "model_hull_member_not_a_member",
        file: "in.json",
        input: Input::Model(|v| {
            // An example that is no member of set 0: the one after its last member.
            let last = v["learned"]["sets"][0]["members"]
                .as_array()
                .and_then(|m| m.last())
                .and_then(Value::as_u64)
                .expect("members");
            v["learned"]["sets"][0]["hull_members"] = json!([last + 1]);
        }),
        lib: Some(Lib { call: core_model, variant: "Select(SetInconsistent { set: 0, field: \"hull_members\"", message: &["set 0: hull_members are not a non-empty subset of members"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "set 0: hull_members are not a non-empty subset of members"] }),
    },
    Case {
        name: "model_region_tolerance_huge",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"][0]["region"]["Support"]["tolerance"] = json!({"Absolute": 1e300})),
        lib: Some(Lib { call: core_model, variant: "Select(SetInconsistent { set: 0, field: \"region.tolerance\"", message: &["set 0: region.tolerance is not below 1e-6 of the examples' parameter extent"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "region.tolerance is not below"] }),
    },
    Case {
        name: "model_region_of_other_points",
        file: "in.json",
        input: Input::Model(|v| {
            let p = &mut v["learned"]["sets"][0]["region"]["Support"]["points"][0];
            p[0] = json!(p[0].as_f64().expect("coordinate") + 5.0);
        }),
        lib: Some(Lib { call: core_model, variant: "Select(SetInconsistent { set: 0, field: \"region\"", message: &["set 0: region is not built from the parameters of the set's examples"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "region is not built from"] }),
    },
    Case {
        name: "model_margin_beyond_the_examples",
        file: "in.json",
        input: Input::Model(|v| {
            // A margin point far outside the examples would make the set answer there.
            let sets = v["learned"]["sets"].as_array_mut().expect("sets");
            let set = sets.iter_mut().find(|s| s.get("margin").is_some()).expect("a set with a margin");
            set["margin"]["points"][0][0] = json!(1e6);
        }),
        lib: Some(Lib { call: core_model, variant: "Select(SetInconsistent { set: 0, field: \"margin\"", message: &["margin has a point outside the examples' parameter bounds"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "margin has a point outside the examples' parameter bounds"] }),
    },
    Case {
        name: "model_adjacency_self_loop",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["adjacency"][0] = json!([0])),
        lib: Some(Lib { call: core_model, variant: "Select(SetInconsistent { set: 0, field: \"adjacency\"", message: &["set 0: adjacency is not ascending, or names the set itself"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "names the set itself"] }),
    },
    Case {
        name: "model_median_of_other_dimension",
        file: "in.json",
        input: Input::Model(|v| v["learned"]["sets"][0]["median_param"] = json!([1.0, 2.0, 3.0])),
        lib: Some(Lib { call: core_model, variant: "Select(SetDimension { set: 0", message: &["set 0 has dimension 3"] }),
        cli: Some(Cli { args: SYNTH, code: 1, stderr: &["in.json: field `learned`", "set 0 has dimension 3"] }),
    },
    // ---- queries (`exsets synth model.json`; the library: `SetModel::synthesize`) ----
    Case {
        name: "query_wrong_dimension",
        file: "model.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| query(f, &[1.0, 2.0, 3.0]), variant: "Select(QueryDimension { expected: 2, found: 3 })", message: &["query has dimension 3, the model's parameters have 2"] }),
        cli: Some(Cli { args: &["synth", "model.json", "--at", "1,2,3", "--out", "out.json"], code: 1, stderr: &["query 0 has dimension 3, the model's parameters have 2"] }),
    },
    Case {
        name: "query_not_finite",
        file: "model.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| query(f, &[f64::NAN, 1.0]), variant: "Select(QueryNonFinite { component: 0", message: &["query[0] is not finite (NaN)"] }),
        cli: Some(Cli { args: &["synth", "model.json", "--at", "NaN,1", "--out", "out.json"], code: 1, stderr: &["query 0[0] is not finite (NaN)"] }),
    },
    Case {
        name: "query_too_large",
        file: "model.json",
        input: Input::Args,
        lib: Some(Lib { call: |f| query(f, &[1e200, 1.0]), variant: "Select(QueryTooLarge { component: 0", message: &["query[0] = 1e200 is beyond ±1e150"] }),
        cli: Some(Cli { args: &["synth", "model.json", "--at", "1e200,1", "--out", "out.json"], code: 1, stderr: &["query[0] = 1e200 is beyond ±1e150"] }),
    },
    Case {
        name: "query_not_numbers",
        file: "model.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--at", "1,x", "--out", "out.json"], code: 1, stderr: &["--at \"1,x\" (query 0): not comma-separated numbers"] }),
    },
    Case {
        name: "no_query",
        file: "model.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--out", "out.json"], code: 1, stderr: &["no query: give --at X,Y or --queries FILE"] }),
    },
    Case {
        name: "queries_csv_wrong_dimension",
        file: "in.csv",
        input: Input::Bytes(b"x,y\n1,2\n3\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 3 has dimension 1, the model's parameters have 2"] }),
    },
    Case {
        name: "queries_csv_not_a_number",
        file: "in.csv",
        input: Input::Bytes(b"x,y\n1,2\nfoo,3\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 3: invalid float literal"] }),
    },
    Case {
        name: "queries_csv_first_line_a_mistyped_query",
        file: "in.csv",
        input: Input::Bytes(b"170,120x\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1: invalid float literal", "a header line holds no number"] }),
    },
    Case {
        name: "queries_csv_first_line_space_separated",
        file: "in.csv",
        input: Input::Bytes(b"150 190\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1 holds numbers separated by ' '; the fields of a CSV line are separated by commas"] }),
    },
    Case {
        name: "queries_csv_first_line_semicolons",
        file: "in.csv",
        input: Input::Bytes(b"150;190\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1 holds numbers separated by ';'"] }),
    },
    Case {
        name: "queries_csv_first_line_tabs",
        file: "in.csv",
        input: Input::Bytes(b"150\t190\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1 holds numbers separated by '\\t'"] }),
    },
    Case {
        name: "queries_csv_first_line_letters_for_digits",
        file: "in.csv",
        input: Input::Bytes(b"l50,l90\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1 field 1 (\"l50\") reads as a number with a letter typed for a digit"] }),
    },
    Case {
        name: "queries_csv_header_not_names",
        file: "in.csv",
        input: Input::Bytes(b"x,(y)\n1,2\n"),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.csv", "--out", "out.json"], code: 1, stderr: &["in.csv: line 1 field 2 (\"(y)\") is neither a number nor a name"] }),
    },
    Case {
        name: "inspect_area_samples_unbounded",
        file: "in.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["inspect", "model.json", "--area-samples", "18446744073709551615"], code: 1, stderr: &["--area-samples must be at most 4096"] }),
    },
    Case {
        name: "queries_json_wrong_format",
        file: "in.json",
        input: Input::Bytes(br#"{"format": "exsets-examples", "version": 1, "queries": [[1, 2]]}"#),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.json", "--out", "out.json"], code: 1, stderr: &["in.json: field `format` is \"exsets-examples\", expected \"exsets-queries\""] }),
    },
    Case {
        name: "queries_json_empty",
        file: "in.json",
        input: Input::Bytes(br#"{"format": "exsets-queries", "version": 1, "queries": []}"#),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.json", "--out", "out.json"], code: 1, stderr: &["in.json: field `queries` is empty"] }),
    },
    Case {
        name: "queries_json_wrong_dimension",
        file: "in.json",
        input: Input::Bytes(br#"{"format": "exsets-queries", "version": 1, "queries": [[1, 2], [1, 2, 3]]}"#,),
        lib: None,
        cli: Some(Cli { args: &["synth", "model.json", "--queries", "in.json", "--out", "out.json"], code: 1, stderr: &["in.json: queries[1] has dimension 3, the model's parameters have 2"] }),
    },
    Case {
        name: "gen_zero_samples",
        file: "ex.json",
        input: Input::Args,
        lib: None,
        cli: Some(Cli { args: &["gen", "--samples", "0", "--out", "out.json"], code: 1, stderr: &["--samples must be in 1..=1000000"] }),
    },
    // ---- the library alone: inputs the files cannot hold ----
    Case {
        name: "example_param_not_finite",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: example_param_not_finite, variant: "Data(NonFinite { index: 1, field: \"param\", component: 0", message: &["example 1: param[0] is not finite (inf)"] }),
        cli: None,
    },
    Case {
        name: "example_images_of_two_sizes",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: example_images_of_two_sizes, variant: "Data(ImageSize { index: 1", message: &["example 1: image is (3, 2) pixels, expected (2, 2)"] }),
        cli: None,
    },
    Case {
        name: "rbf_centre_not_finite",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: rbf_centre_not_finite, variant: "Rbf(NonFinite { field: \"centres\", index: 1, component: 0", message: &["centres[1][0] is not finite (NaN)"] }),
        cli: None,
    },
    Case {
        name: "rbf_affine_tail_on_collinear_centres",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: rbf_affine_tail_on_collinear_centres, variant: "Rbf(TailRankDeficient", message: &["Affine tail is not determined by these centres"] }),
        cli: None,
    },
    Case {
        name: "rbf_gaussian_shape_zero",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: rbf_gaussian_shape_zero, variant: "Rbf(InvalidShape", message: &["shape parameter epsilon must be positive and finite, got 0"] }),
        cli: None,
    },
    Case {
        name: "hull_points_of_two_dimensions",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: hull_points_of_two_dimensions, variant: "Hull(DimensionMismatch { index: 1, expected: 2, found: 1 })", message: &["point 1: has dimension 1, expected 2"] }),
        cli: None,
    },
    Case {
        name: "support_max_edge_zero",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: support_max_edge_zero, variant: "Hull(InvalidMaxEdge", message: &["max_edge must be positive and finite, got 0"] }),
        cli: None,
    },
    Case {
        name: "mesh_contour_self_intersecting",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: mesh_contour_self_intersecting, variant: "Warp(SelfIntersection", message: &["intersect; the contour must be a simple polygon"] }),
        cli: None,
    },
    Case {
        name: "mesh_contour_of_two_points",
        file: "ex.json",
        input: Input::Args,
        lib: Some(Lib { call: mesh_contour_of_two_points, variant: "Warp(TooFewPoints { found: 2 })", message: &["the contour has 2 points; a polygon needs at least 3"] }),
        cli: None,
    },
];
