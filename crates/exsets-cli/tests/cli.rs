//! End to end through the built `exsets` binary: gen → fit → synth → inspect, bad inputs, and
//! the quick benchmark.

mod common;

use std::process::Command;

use common::{fails, fitted, fitted_with_images, ok, read_json, write_frames};
use serde_json::Value;

/// The regression: the generator's own walk for seed 630 repeats a hand position, and `fit`
/// refused it (`DuplicateParam`). Now the repeat is merged and said.
#[test]
fn a_walk_that_repeats_a_hand_position_fits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    ok(
        &[
            "gen",
            "--samples",
            "250",
            "--seed",
            "630",
            "--out",
            "ex.json",
        ],
        d,
    );
    ok(
        &["fit", "ex.json", "--out", "model.json", "--epsilon", "1"],
        d,
    );
    let out = ok(&["inspect", "model.json", "--json"], d);
    let report: Value = serde_json::from_slice(&out.stdout).expect("json");
    let merged = &report["diagnostics"]["duplicates_merged"];
    assert!(merged.as_u64().is_some_and(|m| m > 0), "{report}");
}

/// `-` reads the input from standard input, under the same checks and size cap.
#[test]
fn a_dash_reads_standard_input() {
    let (dir, ex, _) = fitted();
    let d = dir.path();
    let fit = |input: std::fs::File| {
        Command::new(env!("CARGO_BIN_EXE_exsets"))
            .args(["fit", "-", "--epsilon", "1", "--out", "piped.json"])
            .current_dir(d)
            .stdin(input)
            .output()
            .expect("run exsets")
    };
    let out = fit(std::fs::File::open(&ex).expect("open"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The same model as from the file.
    assert_eq!(
        read_json(&d.join("piped.json")),
        read_json(&d.join("model.json"))
    );
    std::fs::write(d.join("bad.json"), "{\"format\": 1}").expect("write");
    let out = fit(std::fs::File::open(d.join("bad.json")).expect("open"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("-: field `format` missing or not a string"),
        "{err}"
    );
}

/// A missing `--score-external` file fails at once, before the bench writes anything.
#[test]
fn a_missing_external_file_fails_before_the_bench_runs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let err = fails(
        &[
            "bench",
            "--quick",
            "--out",
            "b",
            "--score-external",
            "missing.json",
        ],
        d,
    );
    assert!(
        err.contains("missing.json") && err.contains("--score-external"),
        "{err}"
    );
    assert!(!d.join("b/report.md").exists() && !d.join("b/examples.json").exists());
}

#[test]
fn gen_fit_synth_inspect_round_trip() {
    let (dir, ex, model) = fitted();
    let d = dir.path();
    let examples = read_json(&ex);
    assert_eq!(examples["format"], "exsets-examples");
    // armsim's arm is two parts: version 2, with the parts' point counts.
    assert_eq!(examples["version"], 2);
    assert_eq!(examples["parts"], serde_json::json!([34, 30]));
    let n = examples["examples"].as_array().expect("array").len();
    assert!(n > 250 && n <= 300, "{n} examples");
    let m = read_json(&model);
    assert_eq!(m["format"], "exsets-model");
    assert_eq!(
        (&m["version"], &m["parts"]),
        (&examples["version"], &examples["parts"])
    );
    assert_eq!(m["examples"].as_array().expect("array").len(), n);

    // A query on the trajectory is answered without clamping and close to the truth.
    let first = &examples["examples"][10];
    let (x, y) = (
        first["param"][0].as_f64().expect("x"),
        first["param"][1].as_f64().expect("y"),
    );
    let at = format!("{x},{y}");
    std::fs::write(d.join("q.csv"), "x,y\n200,40\n").expect("write csv");
    ok(
        &[
            "synth",
            "model.json",
            "--at",
            &at,
            "--queries",
            "q.csv",
            "--out",
            "out.json",
            "--png",
            "png",
        ],
        d,
    );
    let out = read_json(&d.join("out.json"));
    let results = out["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    let r0 = &results[0];
    assert_eq!(r0["shape"].as_array().expect("shape").len(), 64);
    assert_eq!(r0["clamped"], false);
    assert!(r0["set"].is_u64());
    let shape0 = &first["shape"];
    let rms = (0..64)
        .map(|k| {
            let dx = r0["shape"][k][0].as_f64().expect("x") - shape0[k][0].as_f64().expect("x");
            let dy = r0["shape"][k][1].as_f64().expect("y") - shape0[k][1].as_f64().expect("y");
            dx * dx + dy * dy
        })
        .sum::<f64>()
        .sqrt()
        / 8.0;
    assert!(rms < 1.0, "rms {rms} px at a training example");
    // At a training example the answer's error bound is its set's floor: tiny.
    let bound = |r: &Value| r["bound"].as_f64().expect("every answer has a bound");
    assert!((0.0..1e-3).contains(&bound(r0)), "{r0}");
    // (200, 40) is far off the walk: clamped, with its distance reported.
    assert_eq!(results[1]["clamped"], true);
    assert!(results[1]["clamp_distance"].as_f64().expect("distance") > 0.0);
    assert!(bound(&results[1]).is_finite() && bound(&results[1]) >= 0.0);
    assert!(d.join("png/query_0000.png").is_file() && d.join("png/query_0001.png").is_file());

    let text = ok(&["inspect", "model.json"], d);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("sets:") && text.contains("compression") && text.contains("error bound:"),
        "{text}"
    );
    let json = ok(
        &["inspect", "model.json", "--json", "--area-samples", "50"],
        d,
    );
    let report: Value = serde_json::from_slice(&json.stdout).expect("json");
    assert_eq!(report["report"]["examples"].as_u64(), Some(n as u64));
    assert!(
        report["report"]["compression"]
            .as_f64()
            .expect("compression")
            < 1.0
    );
    let sets = m["learned"]["sets"].as_array().expect("sets").len();
    assert_eq!(
        report["report"]["sets"].as_array().expect("sets").len(),
        sets
    );
    // One bound per set, each estimated one way or the other.
    let bounds = report["bounds"].as_array().expect("bounds");
    assert_eq!(bounds.len(), sets);
    for b in bounds {
        assert!(
            b["estimate"] == "leave_one_out" || b["estimate"] == "cautious",
            "{b}"
        );
        assert!(b["floor"].as_f64().expect("floor") >= 0.0, "{b}");
        assert_eq!(b["power"].as_f64(), Some(0.5), "{b}");
    }
}

#[test]
fn gen_with_images_writes_pngs_the_fit_loads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    ok(
        &["gen", "--samples", "20", "--images", "--out", "img.json"],
        d,
    );
    let ex = read_json(&d.join("img.json"));
    let rel = ex["examples"][0]["image"].as_str().expect("image path");
    assert!(d.join(rel).is_file(), "{rel}");
    // Twenty 256² images are 1.3 M pixels: a lower budget refuses them and says how to raise it.
    let err = fails(
        &[
            "fit",
            "img.json",
            "--out",
            "m.json",
            "--max-image-pixels",
            "200000",
        ],
        d,
    );
    assert!(
        err.contains("img.json")
            && err.contains("limit of 200000")
            && err.contains("--max-image-pixels"),
        "{err}"
    );
    assert!(!d.join("m.json").exists());
    let err = fails(
        &[
            "fit",
            "img.json",
            "--out",
            "m.json",
            "--max-image-pixels",
            "0",
        ],
        d,
    );
    assert!(err.contains("--max-image-pixels"), "{err}");
    // Missing image: a clear error naming the example, and no model written.
    std::fs::remove_file(d.join(rel)).expect("rm");
    let err = fails(&["fit", "img.json", "--out", "m.json"], d);
    assert!(
        err.contains("examples[0].image") && err.contains("img.json"),
        "{err}"
    );
    assert!(!d.join("m.json").exists());
}

/// Runs of other settings write their images to folders of their own, so an examples file is
/// never paired with another run's images; a run of the same settings reuses its folder.
#[test]
fn each_gen_run_names_its_own_image_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let folder = |seed: &str| {
        ok(
            &[
                "gen",
                "--samples",
                "12",
                "--seed",
                seed,
                "--images",
                "--out",
                "img.json",
            ],
            d,
        );
        let ex = read_json(&d.join("img.json"));
        let rel = ex["examples"][0]["image"]
            .as_str()
            .expect("image path")
            .to_owned();
        rel.split('/').next().expect("a folder").to_owned()
    };
    let (a, b, again) = (folder("1"), folder("2"), folder("1"));
    assert_ne!(a, b);
    assert_eq!(a, again);
    assert!(a.starts_with("img_images-"), "{a}");
    let mut names: Vec<String> = std::fs::read_dir(d)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // Both folders, complete, and no temporary folder left behind.
    assert_eq!(names.len(), 3, "{names:?}");
    for f in [&a, &b] {
        assert_eq!(std::fs::read_dir(d.join(f)).expect("folder").count(), 12);
    }
}

#[test]
fn support_mode_fits_with_the_default_max_edge() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    ok(&["gen", "--samples", "300", "--out", "ex.json"], d);
    ok(
        &["fit", "ex.json", "--out", "m.json", "--validity", "support"],
        d,
    );
    let m = read_json(&d.join("m.json"));
    let edge = m["learned"]["params"]["validity"]["Support"]["max_edge"]
        .as_f64()
        .expect("max edge");
    assert!(edge > 4.0 && edge < 40.0, "{edge}");
}

#[test]
fn bad_inputs_fail_clearly_and_write_nothing() {
    let (dir, ex, _) = fitted();
    let d = dir.path();
    let text = std::fs::read_to_string(&ex).expect("read");
    let cases = [
        (
            "truncated.json",
            text[..text.len() / 2].to_owned(),
            "not valid JSON",
        ),
        (
            "version.json",
            text.replacen("\"version\":2", "\"version\":7", 1),
            "version",
        ),
        (
            "inf.json",
            text.replacen("\"param\":[", "\"param\":[1e999,", 1),
            "number out of range",
        ),
    ];
    for (name, body, needle) in cases {
        std::fs::write(d.join(name), body).expect("write");
        let err = fails(&["fit", name, "--out", "never.json"], d);
        assert!(err.contains(needle) && err.contains(name), "{name}: {err}");
        assert!(!d.join("never.json").exists(), "{name} left an output");
    }
    // A query of the wrong dimension, from --at and from a file.
    let err = fails(
        &[
            "synth",
            "model.json",
            "--at",
            "1,2,3",
            "--out",
            "never.json",
        ],
        d,
    );
    assert!(err.contains("dimension 3"), "{err}");
    std::fs::write(d.join("q.csv"), "1,2\n3\n").expect("write");
    let err = fails(
        &[
            "synth",
            "model.json",
            "--queries",
            "q.csv",
            "--out",
            "never.json",
        ],
        d,
    );
    assert!(
        err.contains("line 2") && err.contains("dimension 1"),
        "{err}"
    );
    assert!(!d.join("never.json").exists());
    // A model file whose sets name examples it does not have.
    let model = std::fs::read_to_string(d.join("model.json")).expect("read");
    let v: Value = serde_json::from_str(&model).expect("json");
    let mut cut = v.clone();
    cut["examples"].as_array_mut().expect("array").truncate(50);
    std::fs::write(d.join("cut.json"), cut.to_string()).expect("write");
    let err = fails(&["synth", "cut.json", "--at", "150,150"], d);
    assert!(
        err.contains("cut.json") && err.contains("examples"),
        "{err}"
    );
    // An examples file given where a model is expected.
    let err = fails(&["inspect", "ex.json"], d);
    assert!(err.contains("format"), "{err}");
}

#[test]
fn quick_bench_writes_every_output() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    ok(&["bench", "--quick", "--out", "b"], d);
    for f in [
        "report.md",
        "report.json",
        "examples.json",
        "queries.json",
        "fig1_paper_walk.png",
        "validity_paper_walk.png",
        "fig1_cluttered_walk.png",
        "validity_paper_lissajous.png",
    ] {
        assert!(d.join("b").join(f).is_file(), "{f} missing");
    }
    for name in [
        "paper_walk",
        "cluttered_sparse_walk",
        "long_arm_walk",
        "rail_walk_3d",
    ] {
        for kind in ["frontier", "calibration"] {
            let f = format!("{kind}_{name}.png");
            assert!(d.join("b").join(&f).is_file(), "{f} missing");
        }
    }
    // The 3-D scene has no hand-plane panels or maps.
    assert!(!d.join("b/fig1_rail_walk_3d.png").exists());
    // A quick run textures the first scene only.
    assert!(d.join("b/images_paper_walk.png").is_file());
    assert!(!d.join("b/images_cluttered_walk.png").exists());
    let report = read_json(&d.join("b/report.json"));
    let scenes = report["scenes"].as_array().expect("scenes");
    assert_eq!(scenes.len(), 14);
    let held_out = scenes.iter().filter(|s| s["role"] == "held_out").count();
    assert_eq!(held_out, 11);
    // The recorded arm knows no truth between its frames: a frontier, no calibration.
    for name in [
        "recorded_arm",
        "recorded_arm_3d",
        "recorded_arm_141_30",
        "recorded_arm_141_30_3d",
    ] {
        let scene = scenes
            .iter()
            .find(|s| s["name"] == name)
            .expect("a recorded scene");
        assert!(scene["queries_in_hull"].as_u64().expect("count") > 0);
        assert!(d.join(format!("b/frontier_{name}.png")).is_file());
        assert!(!d.join(format!("b/calibration_{name}.png")).exists());
        let methods = scene["methods"].as_array().expect("methods");
        assert!(
            methods
                .iter()
                .all(|m| m["bound_exceeded_fraction"].is_null())
        );
    }
    let rail = scenes
        .iter()
        .find(|s| s["name"] == "rail_walk_3d")
        .expect("the 3-D scene");
    assert!(rail["queries_in_hull"].as_u64().expect("count") > 0);
    // Its learning time is in the scaling table.
    let rails = report["scaling"]
        .as_array()
        .expect("scaling")
        .iter()
        .filter(|r| r["scene"] == "rail")
        .count();
    assert_eq!(rails, 2);
    let methods = scenes[0]["methods"].as_array().expect("methods");
    assert_eq!(methods.len(), 7);
    let field = |name: &str, f: &str| {
        methods
            .iter()
            .find(|m| m["method"] == name)
            .unwrap_or_else(|| panic!("no method {name}: {methods:?}"))[f]
            .as_f64()
            .expect("fraction")
    };
    // The sets are more often valid than the global network; the validated regions reach
    // further than the support regions that follow one pass, and their margins further still.
    assert!(
        field("sets, validated", "invalid_fraction") < field("global RBF", "invalid_fraction"),
        "{methods:?}"
    );
    // The sets' answers carry bounds, scored against the truth; the baselines' carry none.
    let exceeded = field("sets, validated", "bound_exceeded_fraction");
    assert!((0.0..=0.05).contains(&exceeded), "{methods:?}");
    assert!(
        field("sets, validated", "bound_median_px") > 0.0,
        "{methods:?}"
    );
    let global = methods
        .iter()
        .find(|m| m["method"] == "global RBF")
        .expect("global");
    assert!(global["bound_exceeded_fraction"].is_null(), "{global:?}");
    // The global network that refuses far queries refuses some, and draws fewer impossible
    // arms than the one that answers all.
    let refusing = "global RBF, refusing beyond 5 steps";
    assert!(field(refusing, "refused_fraction") > 0.0, "{methods:?}");
    assert_eq!(field("global RBF", "refused_fraction"), 0.0);
    assert!(
        field(refusing, "invalid_fraction") < field("global RBF", "invalid_fraction"),
        "{methods:?}"
    );
    let reach = |name: &str| field(name, "answered_in_hull_fraction");
    assert!(
        reach("sets, validated, no margin") > reach("sets, support"),
        "{methods:?}"
    );
    assert!(
        reach("sets, validated") > reach("sets, validated, no margin"),
        "{methods:?}"
    );
    let md = std::fs::read_to_string(d.join("b/report.md")).expect("md");
    assert!(
        md.contains("| global RBF |") && md.contains("Scaling") && md.contains("# Held-out"),
        "{md}"
    );
    // One scene alone, and a scene that does not exist.
    ok(
        &[
            "bench",
            "--quick",
            "--out",
            "one",
            "--scene",
            "long_arm_walk",
        ],
        d,
    );
    let one = read_json(&d.join("one/report.json"));
    assert_eq!(one["scenes"].as_array().expect("scenes").len(), 1);
    assert!(one["scaling"].as_array().expect("scaling").is_empty());
    let err = fails(&["bench", "--quick", "--out", "x", "--scene", "moon"], d);
    assert!(err.contains("--scene \"moon\": no such scene"), "{err}");
}

/// `synth --images`: the image of each query from a model fitted on rendered examples, over
/// the chosen background, with the blended examples and their weights in the results.
#[test]
fn synth_writes_images_and_says_what_it_blended() {
    let dir = fitted_with_images("200");
    let d = dir.path();
    let examples = read_json(&d.join("ex.json"));
    let n = examples["examples"].as_array().expect("array").len();
    let first = &examples["examples"][20]["param"];
    let at = format!("{},{}", first[0], first[1]);
    ok(
        &[
            "synth",
            "model.json",
            "--at",
            &at,
            "--at",
            "250,10",
            "--images",
            "img",
            "--background",
            "#20242c",
            "--out",
            "out.json",
        ],
        d,
    );
    let out = read_json(&d.join("out.json"));
    for (k, r) in out["results"]
        .as_array()
        .expect("results")
        .iter()
        .enumerate()
    {
        let image = image::open(d.join(format!("img/image_{k:04}.png")))
            .expect("an image per query")
            .to_rgba8();
        assert_eq!(image.dimensions(), (256, 256));
        // Opaque everywhere, the background in the corner, the figure somewhere.
        assert!(image.pixels().all(|p| p[3] == 255));
        assert_eq!(image.get_pixel(0, 0).0, [0x20, 0x24, 0x2c, 255]);
        assert!(image.pixels().any(|p| p.0 != [0x20, 0x24, 0x2c, 255]));
        let textures = r["textures"].as_array().expect("textures");
        assert!(!textures.is_empty());
        let sum: f64 = textures
            .iter()
            .map(|t| t["weight"].as_f64().expect("w"))
            .sum();
        assert!((sum - 1.0).abs() < 1e-6, "weights sum to {sum}");
        assert!(
            textures
                .iter()
                .all(|t| t["example"].as_u64().is_some_and(|e| (e as usize) < n))
        );
    }
    // --size: twice the examples' size, the figure scaled with it.
    ok(
        &[
            "synth",
            "model.json",
            "--at",
            &at,
            "--images",
            "big",
            "--size",
            "512x512",
            "--out",
            "big.json",
        ],
        d,
    );
    let small = image::open(d.join("img/image_0000.png"))
        .expect("png")
        .to_rgba8();
    let big = image::open(d.join("big/image_0000.png"))
        .expect("png")
        .to_rgba8();
    assert_eq!(big.dimensions(), (512, 512));
    let figure = |img: &image::RgbaImage, bg: [u8; 4]| {
        img.pixels().filter(|p| p.0 != bg && p[3] > 0).count()
    };
    let ratio = figure(&big, [0, 0, 0, 0]) as f64 / figure(&small, [0x20, 0x24, 0x2c, 255]) as f64;
    assert!(
        (ratio - 4.0).abs() < 0.4,
        "the figure covers {ratio} times the pixels"
    );
    for bad in ["0x10", "10", "axb", "20000x10"] {
        let err = fails(
            &[
                "synth",
                "model.json",
                "--at",
                &at,
                "--images",
                "x",
                "--size",
                bad,
            ],
            d,
        );
        assert!(
            err.contains("--size") && err.contains("WxH"),
            "{bad}: {err}"
        );
    }
    let err = fails(&["synth", "model.json", "--at", &at, "--size", "64x64"], d);
    assert!(err.contains("--size") && err.contains("--images"), "{err}");

    // Without images in the model, --images says what is missing; nothing is written.
    ok(&["gen", "--samples", "200", "--out", "bare.json"], d);
    ok(&["fit", "bare.json", "--out", "bare-model.json"], d);
    let err = fails(
        &[
            "synth",
            "bare-model.json",
            "--at",
            &at,
            "--images",
            "none",
            "--out",
            "never.json",
        ],
        d,
    );
    assert!(
        err.contains("bare-model.json")
            && err.contains("--images needs a model whose examples have images"),
        "{err}"
    );
    assert!(!d.join("never.json").exists() && !d.join("none").exists());
    let err = fails(
        &["synth", "model.json", "--at", &at, "--background", "red"],
        d,
    );
    assert!(
        err.contains("--background") && err.contains("RRGGBB"),
        "{err}"
    );
}

/// The RMS distance, over `points`, to the silhouette of the arm in `pose` as its frame shows
/// it: the boundary of the union of its two links' capsules, at armsim's contour outset (its
/// true contours), cut by the frame's edge where the arm leaves the frame.
fn silhouette_rms(scene: &armsim::Scene, pose: &armsim::ArmPose, points: &[glam::DVec2]) -> f64 {
    let arm = scene.arm();
    let j = arm.forward(pose);
    let outset = armsim::CONTOUR_OUTSET_PX;
    let capsule = |p: glam::DVec2, a: glam::DVec2, b: glam::DVec2, r: f64| {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        p.distance(a + t * ab) - r - outset
    };
    let sum: f64 = points
        .iter()
        .map(|&p| {
            let (w, h) = scene.size();
            let frame = (-p.x)
                .max(p.x - f64::from(w))
                .max(-p.y)
                .max(p.y - f64::from(h));
            let d = capsule(p, j.shoulder, j.elbow, arm.upper_width() / 2.0)
                .min(capsule(p, j.elbow, j.hand, arm.fore_width() / 2.0))
                .max(frame);
            d * d
        })
        .sum();
    (sum / points.len() as f64).sqrt()
}

/// armsim stands in for a camera and a segmentation tool (`gen --frames`): `import` traces
/// the masks to contours within 1 px RMS of the true silhouettes, and the images synthesized
/// from the imported examples come within 1 dB of those synthesized from the true contours.
#[test]
fn imported_frames_and_masks_give_contours_and_images_close_to_the_truth() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let samples = 240;
    ok(
        &[
            "gen",
            "--samples",
            &samples.to_string(),
            "--images",
            "--frames",
            "af",
            "--out",
            "truth.json",
        ],
        d,
    );
    // Imports af/ with `flags` into `name`.json and fits it; returns what import said.
    let import = |flags: &[&str], name: &str| {
        let out_file = format!("{name}.json");
        let mut args = vec!["import", "af/frames", "--params", "af/params.csv"];
        args.extend(["--keypoints", "af/keypoints.csv", "--out", &out_file]);
        args.extend(flags);
        let said = String::from_utf8_lossy(&ok(&args, d).stderr).into_owned();
        let model = format!("{name}-model.json");
        ok(&["fit", &out_file, "--out", &model], d);
        said
    };
    let said = import(&["--masks", "af/masks", "--fill-holes"], "mine");
    let truth = exsets_format::Load::new()
        .examples(&d.join("truth.json"))
        .expect("truth");
    let mine = exsets_format::Load::new()
        .examples(&d.join("mine.json"))
        .expect("imported");
    assert!(
        said.contains(&format!(
            "kept {} of {} frames",
            truth.seq.len(),
            truth.seq.len()
        )),
        "{said}"
    );
    assert_eq!(mine.seq.shape_len(), 64);
    // The same walk, for the poses: gen's walk is deterministic.
    let scene = armsim::Preset::Paper.scene();
    let walk = scene
        .random_walk(&armsim::WalkSpec {
            samples,
            ..armsim::WalkSpec::default()
        })
        .expect("walk");
    assert_eq!(walk.poses.len(), mine.seq.len());
    let mut worst: f64 = 0.0;
    for (i, (ex, pose)) in mine.seq.examples().iter().zip(&walk.poses).enumerate() {
        let r = silhouette_rms(&scene, pose, &ex.shape);
        assert!(r < 1.0, "frame {i}: {r} px RMS");
        worst = worst.max(r);
    }
    println!("imported contours: worst frame {worst:.3} px RMS from the true silhouette");

    // Images at every 8th example's hand, from both models, against the arm drawn alone.
    ok(&["fit", "truth.json", "--out", "truth-model.json"], d);
    // The same frames with each link's own mask: a figure of two parts, as armsim's.
    let said = import(
        &["--masks", "af/masks-upper", "--masks", "af/masks-fore"],
        "parts",
    );
    assert!(said.contains("64 points in each of 2 parts"), "{said}");
    let parted = exsets_format::Load::new()
        .examples(&d.join("parts.json"))
        .expect("parts");
    assert_eq!(parted.seq.parts(), &[64, 64]);
    // Traced around the masks' antialiased edge, with the frames' own pixels as textures, as
    // armsim's examples are.
    let soft = [
        "--masks",
        "af/masks",
        "--fill-holes",
        "--level",
        "0.05",
        "--uncut",
    ];
    import(&soft, "soft");
    let bg = scene.spec().background;
    let background = format!("{:02x}{:02x}{:02x}", bg[0], bg[1], bg[2]);
    let picked: Vec<usize> = (0..mine.seq.len()).step_by(8).collect();
    let mut args = vec!["synth".to_owned(), String::new()];
    for &i in &picked {
        let p = &mine.seq.examples()[i].param;
        args.extend(["--at".to_owned(), format!("{},{}", p[0], p[1])]);
    }
    args.extend(["--background".to_owned(), background]);
    let mut mean = Vec::new();
    // The queries the true contours answer from the nearest examples' network (outside every
    // region): one part of no size has no such answers, so they are compared without them.
    let mut left_out = Vec::new();
    for which in ["truth", "mine", "parts", "soft"] {
        args[1] = format!("{which}-model.json");
        let mut run = args.clone();
        run.extend([
            "--images".to_owned(),
            format!("img-{which}"),
            "--out".to_owned(),
            format!("{which}-out.json"),
        ]);
        ok(&run.iter().map(String::as_str).collect::<Vec<_>>(), d);
        if which == "truth" {
            let answers =
                exsets_format::load_synthesis(&d.join("truth-out.json")).expect("truth's answers");
            left_out = (0..answers.len())
                .filter(|&k| answers[k].from_nearest)
                .collect();
        }
        let compared = picked.len() - left_out.len();
        let total: f64 = picked
            .iter()
            .enumerate()
            .filter(|(k, _)| !left_out.contains(k))
            .map(|(k, &i)| {
                let pose = &walk.poses[i];
                let cut = scene.render_cut_out(pose);
                let expected = image::RgbaImage::from_fn(cut.width(), cut.height(), |x, y| {
                    let p = cut.get_pixel(x, y);
                    let a = f64::from(p[3]) / 255.0;
                    let mix = |c: usize| {
                        (f64::from(p[c]) * a + f64::from(bg[c]) * (1.0 - a)).round() as u8
                    };
                    image::Rgba([mix(0), mix(1), mix(2), 255])
                });
                let image = image::open(d.join(format!("img-{which}/image_{k:04}.png")))
                    .expect("image")
                    .to_rgba8();
                let contour = scene.contour(pose);
                let window = armsim::Window::around(&[&contour], image.dimensions());
                armsim::psnr(&expected, &image, window).expect("psnr")
            })
            .sum();
        mean.push(total / compared as f64);
    }
    println!(
        "PSNR at {} examples' hands: {:.2} dB from the true contours; from the imported \
         silhouettes {:.2} dB, the imported links {:.2} dB, the silhouettes traced at level \
         0.05 with uncut frames {:.2} dB",
        picked.len() - left_out.len(),
        mean[0],
        mean[1],
        mean[2],
        mean[3]
    );
    // At level ½ the contour cuts through the masks' antialiased edge, and the cut-out frames'
    // soft alpha is resampled again at the mesh's edge: the figure's rim is lost. Traced
    // around the edge, with the frames as they are, the imported figure is within 1 dB.
    assert!(mean[3] >= mean[0] - 1.0, "{mean:?}");
    assert!(mean[1] > 20.0 && mean[2] > 20.0, "{mean:?}");
}

/// `import` names the file and the row of what it refuses, and leaves nothing behind.
#[test]
fn import_refuses_bad_frames_masks_and_rows_clearly() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    write_frames(d);
    let base = [
        "import",
        "af/frames",
        "--masks",
        "af/masks",
        "--params",
        "af/params.csv",
        "--out",
        "mine.json",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| (*s).to_owned()).collect()
    };
    let run_fails = |args: Vec<String>| {
        let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>(), d);
        let left: Vec<_> = std::fs::read_dir(d)
            .expect("list")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("mine") || n.starts_with(".mine"))
            .collect();
        assert!(left.is_empty(), "left behind: {left:?} ({err})");
        err
    };
    // A parameter row short.
    let params = std::fs::read_to_string(d.join("af/params.csv")).expect("params");
    let short: String = params.lines().take(12).map(|l| format!("{l}\n")).collect();
    std::fs::write(d.join("short.csv"), short).expect("write");
    let mut args = with(&[]);
    args[5] = "short.csv".to_owned();
    let err = run_fails(args);
    assert!(
        err.contains("short.csv") && err.contains("11 parameter rows for 12 frames"),
        "{err}"
    );
    // A field that is not a number.
    std::fs::write(d.join("bad.csv"), params.replacen("\n1", "\nx1", 1)).expect("write");
    let mut args = with(&[]);
    args[5] = "bad.csv".to_owned();
    let err = run_fails(args);
    assert!(
        err.contains("bad.csv: line 2 field") && err.contains("not a finite number"),
        "{err}"
    );
    // A keypoint outside its frame.
    let kp = std::fs::read_to_string(d.join("af/keypoints.csv")).expect("keypoints");
    let mut lines: Vec<String> = kp.lines().map(str::to_owned).collect();
    lines[4] = "-5,10,100,100".to_owned();
    std::fs::write(d.join("kp.csv"), lines.join("\n")).expect("write");
    let err = run_fails(with(&["--keypoints", "kp.csv"]));
    assert!(
        err.contains("kp.csv line 5") && err.contains("`shoulder`") && err.contains("outside"),
        "{err}"
    );
    // A mask of another size, then an empty mask (refused, or skipped with --skip-bad).
    let mask = d.join("af/masks/000003.png");
    image::GrayImage::new(10, 10).save(&mask).expect("save");
    let err = run_fails(with(&[]));
    assert!(
        err.contains("000003.png") && err.contains("the mask is 10×10"),
        "{err}"
    );
    image::GrayImage::new(256, 256).save(&mask).expect("save");
    let err = run_fails(with(&[]));
    // Named by the mask file, whose fault it is.
    assert!(
        err.contains("af/masks/000003.png (the mask of af/frames/000003.png)")
            && err.contains("empty")
            && err.contains("--skip-bad"),
        "{err}"
    );
    let out = ok(
        &with(&["--skip-bad"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        d,
    );
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("skipped af/frames/000003.png: af/masks/000003.png")
            && said.contains("kept 11 of 12 frames"),
        "{said}"
    );
    // An undecodable frame (after clearing what the run above wrote).
    for e in std::fs::read_dir(d).expect("list").filter_map(|e| e.ok()) {
        if e.file_name().to_string_lossy().starts_with("mine") {
            let p = e.path();
            if p.is_dir() {
                std::fs::remove_dir_all(p).expect("remove");
            } else {
                std::fs::remove_file(p).expect("remove");
            }
        }
    }
    std::fs::write(d.join("af/frames/000005.png"), b"not a png").expect("write");
    let err = run_fails(with(&["--skip-bad"]));
    assert!(err.contains("000005.png"), "{err}");
}

/// A reader that closes standard output early (`exsets inspect m.json | head -1`) ends the
/// command with a failure status and no message: nothing is wrong with the model.
#[cfg(unix)]
#[test]
fn a_closed_standard_output_ends_quietly() {
    let (dir, _, _) = fitted();
    let mut child = Command::new(env!("CARGO_BIN_EXE_exsets"))
        .args(["inspect", "model.json"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // Closed before the command writes a line.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}
