//! The output policy, through the built `exsets` binary: every command that writes (gen,
//! import, fit, synth, bench) never writes through a symbolic link, never replaces a file it
//! reads, and, failed or interrupted, leaves every file that was there as it was and removes
//! only what it created.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{fails, fitted, fitted_with_images, ok, read_json, write_frames};
use serde_json::Value;

/// Every file under `dir` with its bytes (links as `-> target`), sorted: a snapshot to
/// compare before and after a run.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("list") {
            let p = e.expect("entry").path();
            let meta = std::fs::symlink_metadata(&p).expect("meta");
            let rel = p.strip_prefix(dir).expect("under").to_path_buf();
            if meta.file_type().is_symlink() {
                let to = std::fs::read_link(&p).expect("link");
                out.push((rel, format!("-> {}", to.display()).into_bytes()));
            } else if meta.is_dir() {
                out.push((rel, b"/".to_vec()));
                stack.push(p);
            } else {
                out.push((rel, std::fs::read(&p).expect("read")));
            }
        }
    }
    out.sort();
    out
}

/// `--out` replaces a regular file only: a symbolic link is refused (and stays, and the file
/// it names too), as are a directory and a device.
#[cfg(unix)]
#[test]
fn out_never_writes_through_a_link_nor_replaces_a_device_or_directory() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).expect("mkdir");
    std::fs::write(d.join("real/model.json"), b"keep").expect("write");
    std::os::unix::fs::symlink("real/model.json", d.join("link.json")).expect("symlink");
    std::os::unix::fs::symlink("real/none.json", d.join("dangling.json")).expect("symlink");
    let before = snapshot(d);
    for target in ["link.json", "dangling.json"] {
        for args in [
            &["fit", "ex.json", "--out", target, "--epsilon", "1"][..],
            &["gen", "--samples", "12", "--out", target][..],
            &["synth", "model.json", "--at", "150,150", "--out", target][..],
        ] {
            let err = fails(args, d);
            assert!(
                err.contains(target) && err.contains("is a symbolic link"),
                "{args:?}: {err}"
            );
        }
    }
    let err = fails(
        &["fit", "ex.json", "--out", "/dev/null", "--epsilon", "1"],
        d,
    );
    assert!(
        err.contains("/dev/null") && err.contains("not a regular file"),
        "{err}"
    );
    let err = fails(&["fit", "ex.json", "--out", "real", "--epsilon", "1"], d);
    assert!(err.contains("real") && err.contains("directory"), "{err}");
    assert_eq!(snapshot(d), before);
}

/// The reproduction of the report: a link planted in `--images`' folder, pointing outside
/// it. Neither a failed, an interrupted nor a successful `synth` writes or deletes through
/// it; every command that writes a folder of outputs refuses such a link before any work.
#[cfg(unix)]
#[test]
fn links_in_an_output_folder_are_refused_before_any_work() {
    let dir = fitted_with_images("120");
    let d = dir.path();
    std::fs::create_dir_all(d.join("rep/img")).expect("mkdir");
    std::fs::create_dir_all(d.join("rep/victim")).expect("mkdir");
    std::fs::write(d.join("rep/victim/file.txt"), b"keep\n").expect("write");
    std::os::unix::fs::symlink("../victim/file.txt", d.join("rep/img/image_0000.png"))
        .expect("symlink");
    std::fs::create_dir_all(d.join("rep/png")).expect("mkdir");
    std::os::unix::fs::symlink("../victim/file.txt", d.join("rep/png/query_0001.png"))
        .expect("symlink");
    std::fs::create_dir_all(d.join("rep/bench")).expect("mkdir");
    std::os::unix::fs::symlink("../victim/file.txt", d.join("rep/bench/report.md"))
        .expect("symlink");
    let before = snapshot(d);
    let synth = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut args = vec!["synth", "model.json", "--at", "150,150", "--at", "160,150"];
        args.extend_from_slice(extra);
        args
    };
    for (args, link) in [
        (synth(&["--images", "rep/img"]), "rep/img/image_0000.png"),
        (
            synth(&["--images", "rep/img", "--out", "rep/s.json"]),
            "rep/img/image_0000.png",
        ),
        (synth(&["--png", "rep/png"]), "rep/png/query_0001.png"),
        (
            vec!["bench", "--quick", "--out", "rep/bench"],
            "rep/bench/report.md",
        ),
    ] {
        let err = fails(&args, d);
        assert!(
            err.contains(link) && err.contains("is a symbolic link"),
            "{args:?}: {err}"
        );
        assert_eq!(snapshot(d), before, "{args:?} changed the tree");
    }
}

/// Runs a `synth` whose second query fails (1e200 is beyond the parameters' limit) after the
/// first was answered and its picture made, with `extra` flags, and checks that the error
/// names the query.
fn synth_failing_at_the_second_query(d: &Path, extra: &[&str]) {
    let mut args = vec!["synth", "model.json", "--at", "150,150", "--at", "1e200,1"];
    args.extend_from_slice(extra);
    let err = fails(&args, d);
    assert!(err.contains("query 1") && err.contains("1e200"), "{err}");
}

/// A failed `synth` removes only what it created: images an earlier run left in the folder
/// stay as they were, and so does an earlier `--out`.
#[test]
fn a_failed_synth_keeps_the_files_that_were_there() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    std::fs::create_dir(d.join("png")).expect("mkdir");
    for name in ["png/query_0000.png", "png/query_0001.png", "out.json"] {
        std::fs::write(d.join(name), b"an earlier run").expect("write");
    }
    let before = snapshot(d);
    // The second query fails after the first was answered and its picture made.
    synth_failing_at_the_second_query(d, &["--png", "png", "--out", "out.json"]);
    assert_eq!(snapshot(d), before);
    // To standard output too.
    synth_failing_at_the_second_query(d, &["--png", "png"]);
    assert_eq!(snapshot(d), before);
    // A run that succeeds replaces them.
    ok(
        &[
            "synth",
            "model.json",
            "--at",
            "150,150",
            "--at",
            "151,150",
            "--png",
            "png",
            "--out",
            "out.json",
        ],
        d,
    );
    assert_eq!(read_json(&d.join("out.json"))["format"], "exsets-synthesis");
    for name in ["png/query_0000.png", "png/query_0001.png"] {
        assert!(image::open(d.join(name)).is_ok(), "{name} is not a PNG");
    }
}

/// A `synth` whose `--out` cannot be written fails before any work and leaves no PNG and no
/// folder; one that fails after writing leaves none either.
#[test]
fn a_failed_synth_leaves_no_outputs() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    let before = snapshot(d);
    let err = fails(
        &[
            "synth",
            "model.json",
            "--at",
            "150,150",
            "--png",
            "pngs",
            "--out",
            "missing/out.json",
        ],
        d,
    );
    assert!(
        err.contains("--out") && err.contains("does not exist"),
        "{err}"
    );
    assert_eq!(snapshot(d), before);
    synth_failing_at_the_second_query(d, &["--png", "more/deeper", "--out", "more.json"]);
    assert_eq!(snapshot(d), before);
}

/// No command replaces a file it reads, by its own name or another (a hard link): the
/// examples, the model, a frame, a mask, the parameters. The run fails before any work and
/// the input is unchanged.
#[test]
fn no_command_replaces_its_inputs() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    std::fs::hard_link(d.join("ex.json"), d.join("also-ex.json")).expect("hard link");
    write_frames(d);
    let before = snapshot(d);
    let import = |out: &str| -> Vec<String> {
        [
            "import",
            "af/frames",
            "--masks",
            "af/masks",
            "--params",
            "af/params.csv",
            "--out",
            out,
        ]
        .map(str::to_owned)
        .to_vec()
    };
    let runs: Vec<Vec<String>> = vec![
        ["fit", "ex.json", "--out", "ex.json"]
            .map(str::to_owned)
            .to_vec(),
        ["fit", "ex.json", "--out", "also-ex.json"]
            .map(str::to_owned)
            .to_vec(),
        ["fit", "./ex.json", "--out", "ex.json"]
            .map(str::to_owned)
            .to_vec(),
        [
            "synth",
            "model.json",
            "--at",
            "150,150",
            "--out",
            "model.json",
        ]
        .map(str::to_owned)
        .to_vec(),
        import("af/frames/000007.png"),
        import("af/masks/000003.png"),
        import("af/params.csv"),
    ];
    for args in runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let err = fails(&args, d);
        assert!(err.contains("is an input of this run"), "{args:?}: {err}");
        assert_eq!(snapshot(d), before, "{args:?} changed the tree");
    }
}

/// A replaced output keeps its permissions (a private model stays private).
#[cfg(unix)]
#[test]
fn a_replaced_output_keeps_its_mode() {
    use std::os::unix::fs::PermissionsExt as _;
    let (dir, _, _) = fitted();
    let d = dir.path();
    std::fs::set_permissions(d.join("model.json"), std::fs::Permissions::from_mode(0o600))
        .expect("chmod");
    ok(
        &["fit", "ex.json", "--out", "model.json", "--epsilon", "2"],
        d,
    );
    let meta = std::fs::metadata(d.join("model.json")).expect("meta");
    assert_eq!(meta.permissions().mode() & 0o777, 0o600);
    assert_eq!(read_json(&d.join("model.json"))["format"], "exsets-model");
}

/// A failed bench leaves no folder it made: a bad `--scene`, a missing external file.
#[test]
fn a_failed_bench_leaves_no_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    for extra in [
        &["--scene", "no_such_scene"][..],
        &["--score-external", "missing.json"][..],
    ] {
        let mut args = vec!["bench", "--quick", "--out", "b/out"];
        args.extend_from_slice(extra);
        fails(&args, d);
        assert!(snapshot(d).is_empty(), "{args:?} left {:?}", snapshot(d));
    }
}

/// A fitted model with images and, beside it, `q.csv`: enough queries that `synth` is still
/// making images when the test interrupts it, into `img/`.
#[cfg(unix)]
fn long_synth() -> tempfile::TempDir {
    let dir = fitted_with_images("150");
    let queries: String = (0..4000)
        .map(|i| format!("{},{}\n", 100 + i % 80, 100 + i / 80))
        .collect();
    std::fs::write(dir.path().join("q.csv"), queries).expect("write");
    std::fs::create_dir(dir.path().join("img")).expect("mkdir");
    dir
}

/// The `synth` arguments that answer `queries` into `img/` and `out.json`.
#[cfg(unix)]
fn synth_images(queries: &str) -> [&str; 8] {
    [
        "synth",
        "model.json",
        "--queries",
        queries,
        "--images",
        "img",
        "--out",
        "out.json",
    ]
}

/// Starts [`long_synth`]'s `synth` in `d` and returns once `staged()` counts three staged
/// images, with the run still going.
#[cfg(unix)]
fn synth_staging(d: &Path, staged: impl Fn() -> usize) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_exsets"))
        .args(synth_images("q.csv"))
        .current_dir(d)
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn");
    let started = std::time::Instant::now();
    while staged() < 3 {
        assert!(
            started.elapsed() < std::time::Duration::from_secs(120),
            "no image staged"
        );
        assert!(
            child.try_wait().expect("wait").is_none(),
            "synth ended early"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child
}

/// Interrupted while it makes images (Ctrl-C, SIGTERM), `synth` removes what it wrote — its
/// staged images and temporary files — and nothing else: images an earlier run left in the
/// folder stay as they were. It exits with 130, as a shell expects.
#[cfg(unix)]
#[test]
fn an_interrupted_synth_removes_only_what_it_wrote() {
    let dir = long_synth();
    let d = dir.path();
    for name in ["img/image_0000.png", "img/image_0001.png", "out.json"] {
        std::fs::write(d.join(name), b"an earlier run").expect("write");
    }
    let staged = || {
        std::fs::read_dir(d.join("img"))
            .expect("img")
            .filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().starts_with(".exsets-"))
            })
            .count()
    };
    for signal in ["-INT", "-TERM"] {
        let before = snapshot(d);
        let mut child = synth_staging(d, staged);
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let status = child.wait().expect("wait");
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        assert_eq!(snapshot(d), before, "{signal} changed the tree");
    }
}

/// Killed outright (SIGKILL, which no process can catch), `synth` leaves its staged images
/// behind; the next run that writes into the folder removes them, and only them.
#[cfg(target_os = "linux")]
#[test]
fn a_killed_runs_leftovers_are_removed_by_the_next_run() {
    let dir = long_synth();
    let d = dir.path();
    std::fs::write(d.join("q3.csv"), "150,150\n151,150\n152,150\n").expect("write");
    // Another program's file whose name only looks like a leftover, and a leftover of a run in
    // another PID namespace, which this run cannot judge.
    let foreign = [".exsets-notes.tmp", ".exsets-p1s2n3b0a1b2c3d-x.tmp"];
    for name in foreign {
        std::fs::write(d.join("img").join(name), b"keep").expect("write");
    }
    let leftovers = || -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(d.join("img"))
            .expect("img")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(".exsets-") && !foreign.contains(&n.as_str()))
            .collect();
        names.sort();
        names
    };
    let mut child = synth_staging(d, || leftovers().len());
    child.kill().expect("SIGKILL");
    child.wait().expect("wait");
    assert!(leftovers().len() >= 3, "{:?}", leftovers());
    ok(&synth_images("q3.csv"), d);
    assert_eq!(leftovers(), Vec::<String>::new());
    for name in foreign {
        assert_eq!(
            std::fs::read(d.join("img").join(name)).expect("kept"),
            b"keep"
        );
    }
    assert!(d.join("img/image_0002.png").is_file());
}

/// `--out -` is standard output for `synth`, and refused by the commands whose output is a
/// file (no file named `-` appears).
#[test]
fn out_dash_is_standard_output_or_refused() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    let out = ok(&["synth", "model.json", "--at", "150,150", "--out", "-"], d);
    let doc: Value = serde_json::from_slice(&out.stdout).expect("json on stdout");
    assert_eq!(doc["results"].as_array().map(Vec::len), Some(1));
    for args in [
        &["fit", "ex.json", "--out", "-"][..],
        &["gen", "--samples", "12", "--out", "-"][..],
    ] {
        let err = fails(args, d);
        assert!(err.contains("names standard output"), "{args:?}: {err}");
    }
    assert!(!d.join("-").exists());
}

/// A model written to another folder than its examples names their images from its own
/// folder, so that it loads; where its folder does not hold them (a model file names its
/// images inside its folder), `fit` says so before learning and writes nothing.
#[test]
fn a_model_in_another_folder_names_the_images_from_there() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    std::fs::create_dir_all(d.join("data")).expect("mkdir");
    std::fs::create_dir_all(d.join("o4/sub")).expect("mkdir");
    ok(
        &[
            "gen",
            "--samples",
            "60",
            "--images",
            "--out",
            "data/ex.json",
        ],
        d,
    );
    ok(&["fit", "data/ex.json", "--out", "m.json"], d);
    let image = read_json(&d.join("m.json"))["examples"][0]["image"].clone();
    assert!(
        image
            .as_str()
            .is_some_and(|p| p.starts_with("data/ex_images-")),
        "{image}"
    );
    ok(
        &["synth", "m.json", "--at", "150,150", "--images", "img"],
        d,
    );
    ok(&["inspect", "m.json"], d);
    let before = snapshot(d);
    let err = fails(&["fit", "data/ex.json", "--out", "o4/sub/m.json"], d);
    assert!(
        err.contains("o4/sub/m.json") && err.contains("outside the output's folder"),
        "{err}"
    );
    assert_eq!(snapshot(d), before);
}

/// A folder found where a run's image folder goes is reused only when it holds exactly that
/// run's images: one with junk in it, one image short, empty, or a link to an empty folder is
/// refused and left as it is (the examples file would name missing images).
#[test]
fn an_image_folder_in_the_way_is_refused_unless_complete() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let generate = ["gen", "--samples", "12", "--images", "--out", "ex.json"];
    ok(&generate, d);
    let image = read_json(&d.join("ex.json"))["examples"][0]["image"].clone();
    let folder = d.join(
        image
            .as_str()
            .and_then(|p| p.split('/').next())
            .expect("folder"),
    );
    // Complete: reused.
    ok(&generate, d);
    std::fs::write(folder.join("notes.txt"), b"junk").expect("write");
    let spoilt: [(&str, &dyn Fn()); 4] = [
        ("notes.txt", &|| {}),
        ("holds 11 images", &|| {
            std::fs::remove_file(folder.join("notes.txt")).expect("rm");
            std::fs::remove_file(folder.join("000004.png")).expect("rm");
        }),
        ("holds 0 images", &|| {
            std::fs::remove_dir_all(&folder).expect("rm");
            std::fs::create_dir(&folder).expect("mkdir");
        }),
        ("is a symbolic link", &|| {
            std::fs::remove_dir(&folder).expect("rm");
            std::fs::create_dir(d.join("empty")).expect("mkdir");
            #[cfg(unix)]
            std::os::unix::fs::symlink("empty", &folder).expect("symlink");
        }),
    ];
    for (needle, spoil) in spoilt {
        spoil();
        if cfg!(not(unix)) && needle.contains("link") {
            continue;
        }
        let before = snapshot(d);
        let err = fails(&generate, d);
        assert!(
            err.contains(needle) && err.contains("remove or rename it"),
            "{needle}: {err}"
        );
        assert_eq!(snapshot(d), before, "{needle}");
    }
}

/// Control characters in a path the user gave are escaped in every message, as in errors:
/// a file name cannot clear the terminal or forge a line.
#[test]
fn messages_escape_control_characters_of_paths() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let name = "a\u{1b}]0;PWNED\u{7}\u{1b}[2Jb.json";
    let out = ok(&["gen", "--samples", "12", "--out", name], d);
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains(r"a\u{1b}]0;PWNED\u{7}\u{1b}[2Jb.json"),
        "{said}"
    );
    assert!(!said.contains('\u{1b}'), "{said:?}");
}

/// A failed query is named by where it came from (the queries file and its index there, or
/// its `--at`), and a long value a user gave is not echoed whole.
#[test]
fn a_failed_query_names_its_file_and_long_values_are_cut() {
    let (dir, _, _) = fitted();
    let d = dir.path();
    std::fs::write(d.join("q.csv"), "x,y\n150,150\n160,150\n1e200,1\n").expect("write");
    let err = fails(
        &[
            "synth",
            "model.json",
            "--at",
            "150,150",
            "--queries",
            "q.csv",
        ],
        d,
    );
    assert!(
        err.contains("q.csv: query 2 (query 3 of the run)") && err.contains("1e200"),
        "{err}"
    );
    let long = format!("1{},2x", "0".repeat(300));
    let err = fails(&["synth", "model.json", "--at", &long], d);
    assert!(err.contains("not comma-separated numbers"), "{err}");
    assert!(err.len() < 200, "{err}");
}
