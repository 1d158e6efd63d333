//! Unit tests of the formats.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::*;
use crate::examples::to_seq;
use crate::images::ImageFiles as Checked;
use crate::png::encode_png_rows;
use crate::unfinished::{Leftover, remove_all, unfinished_list};
use crate::write::check_readable_size;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const GOOD: &str = r#"{"format":"exsets-examples","version":1,"examples":[
    {"param":[0,0],"shape":[[0,0],[1,1]]},{"param":[1,0],"shape":[[1,0],[2,1]]}]}"#;

/// A repeated key is an error, at any depth, not a silent "last one wins".
#[test]
fn a_repeated_key_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let top = GOOD.replacen(r#""version":1"#, r#""version":1,"version":1"#, 1);
    let inner = GOOD.replacen(r#""param":[0,0]"#, r#""param":[0,0],"param":[5,5]"#, 1);
    // Above the records the JSON is refused; in a record, the record is, by its index.
    for (name, text, needle) in [
        ("top.json", top, "not valid JSON: duplicate key \"version\""),
        ("inner.json", inner, "examples[0]: duplicate field `param`"),
    ] {
        let p = write(dir.path(), name, &text);
        let err = Load::new().examples(&p).unwrap_err().to_string();
        assert!(err.contains(name) && err.contains(needle), "{err}");
    }
    // In a field read past, too.
    let ignored = GOOD.replacen(r#""version":1"#, r#""version":1,"x":{"a":1,"a":2}"#, 1);
    let err = Load::new()
        .examples_from_str(Path::new("x.json"), &ignored)
        .unwrap_err();
    assert!(matches!(*err.kind, FormatErrorKind::Json(_)), "{err}");
    assert!(err.to_string().contains("duplicate key \"a\""), "{err}");
    // Without repeats the same text loads.
    assert!(
        Load::new()
            .examples(&write(dir.path(), "good.json", GOOD))
            .is_ok()
    );
}

/// Two-point examples at parameters `(i, 0)`, example `i` naming the image `names[i]`.
fn imaged_records(names: &[&str]) -> Vec<ExampleRecord> {
    names
        .iter()
        .enumerate()
        .map(|(i, name)| ExampleRecord {
            param: vec![i as f64, 0.0],
            shape: vec![[0.0, 0.0], [1.0, 1.0]],
            image: Some((*name).to_owned()),
        })
        .collect()
}

/// Images are budgeted over the whole file, from their headers, before decoding.
#[test]
fn the_images_of_a_file_share_one_pixel_budget() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["a.png", "b.png"] {
        save_png(&dir.path().join(name), &RgbaImage::new(8, 8)).unwrap();
    }
    let records = imaged_records(&["a.png", "b.png"]);
    let path = dir.path().join("ex.json");
    let within = |image_pixels| {
        Checked::check(&path, &records, Limits { image_pixels })
            .and_then(|images| to_seq(&path, &records, None, Some(&images)))
    };
    assert!(within(128).is_ok());
    let err = format!("{:#}", within(100).unwrap_err());
    assert!(
        err.contains("examples[1].image")
            && err.contains("128 pixels")
            && err.contains("limit of 100"),
        "{err}"
    );
}

/// The budget is checked from every image's header before any image is decoded: a file whose
/// first image cannot be decoded (its header is whole, its pixels cut off) but whose third
/// is over the budget is refused for the budget, at the third. Under the budget, the first
/// image's decoding is what fails.
#[test]
fn the_pixel_budget_is_checked_from_headers_before_any_decoding() {
    let dir = tempfile::tempdir().unwrap();
    let names = ["cut.png", "b.png", "c.png"];
    for name in names {
        save_png(&dir.path().join(name), &RgbaImage::new(8, 8)).unwrap();
    }
    // Cut two bytes into its pixel data: the size is declared, the pixels are not there.
    let whole = std::fs::read(dir.path().join("cut.png")).unwrap();
    let idat = whole.windows(4).position(|w| w == b"IDAT").unwrap();
    std::fs::write(dir.path().join("cut.png"), &whole[..idat + 6]).unwrap();
    let records = imaged_records(&names);
    let path = dir.path().join("ex.json");
    let within = |image_pixels| {
        Checked::check(&path, &records, Limits { image_pixels })
            .and_then(|images| to_seq(&path, &records, None, Some(&images)))
    };
    let e = within(150).unwrap_err();
    assert_eq!((e.field, e.index), (Some("examples.image"), Some(2)), "{e}");
    assert!(e.to_string().contains("192 pixels"), "{e}");
    let e = within(192).unwrap_err();
    assert_eq!(e.index, Some(0), "{e}");
    assert!(
        matches!(
            &*e.kind,
            FormatErrorKind::Image {
                problem: ImageProblem::Decode(_),
                ..
            }
        ),
        "{e}"
    );
}

/// Deferred images are checked at load and decoded one at a time, within the same budget
/// over the ones decoded.
#[test]
fn deferred_images_are_checked_at_load_and_decoded_on_demand() {
    let dir = tempfile::tempdir().unwrap();
    let image = RgbaImage::from_pixel(8, 8, image::Rgba([10, 20, 30, 255]));
    for name in ["a.png", "b.png"] {
        save_png(&dir.path().join(name), &image).unwrap();
    }
    let records: Vec<ExampleRecord> = ["a.png", "b.png"]
        .iter()
        .enumerate()
        .map(|(i, name)| ExampleRecord {
            param: vec![i as f64, 0.0],
            shape: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0]],
            image: Some((*name).to_owned()),
        })
        .collect();
    let path = dir.path().join("ex.json");
    save_examples(&path, &records, &[3]).unwrap();
    // The images' headers against the budget, at load.
    let e = Load::new()
        .limits(Limits { image_pixels: 100 })
        .defer_images()
        .examples(&path)
        .unwrap_err();
    assert_eq!((e.field, e.index), (Some("examples.image"), Some(1)));
    assert!(e.to_string().contains("128 pixels"), "{e}");
    let file = Load::new()
        .limits(Limits { image_pixels: 128 })
        .defer_images()
        .examples(&path)
        .unwrap();
    let images = &file.images;
    assert!(file.seq.image_size().is_none());
    assert_eq!(images.len(), 2);
    assert_eq!(images.load(1).unwrap(), image);
    assert_eq!(images.load(0).unwrap(), image);
    // The budget counts what was decoded too: an image decoded again is past it.
    let e = images.load(0).unwrap_err();
    assert_eq!((e.field, e.index), (Some("examples.image"), Some(0)));
    assert!(e.to_string().contains("192 pixels"), "{e}");
    assert!(matches!(
        *images.load(2).unwrap_err().kind,
        FormatErrorKind::Missing
    ));
    // A missing image is refused at load, not when it is first asked for.
    std::fs::remove_file(dir.path().join("a.png")).unwrap();
    let e = Load::new().defer_images().examples(&path).unwrap_err();
    assert_eq!((e.field, e.index), (Some("examples.image"), Some(0)));
}

/// A device, a FIFO or a directory is refused before it is opened (a FIFO's open would
/// wait for a writer for ever), and so is an image path that leaves the file's directory.
#[test]
fn only_regular_files_are_read() {
    let err = format!("{:#}", read_text(Path::new("/dev/zero")).unwrap_err());
    assert!(
        err.contains("/dev/zero") && err.contains("not a regular file"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let err = format!("{:#}", read_text(dir.path()).unwrap_err());
    assert!(err.contains("a directory"), "{err}");
    #[cfg(unix)]
    {
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let err = format!("{:#}", read_text(&fifo).unwrap_err());
            assert!(err.contains("not a regular file"), "{err}");
        }
    }
    let up = r#"{"format":"exsets-examples","version":1,"examples":[
        {"param":[0,0],"shape":[[0,0],[1,1]],"image":"../x.png"},
        {"param":[1,0],"shape":[[1,0],[2,1]],"image":"../x.png"}]}"#;
    let p = write(dir.path(), "up.json", up);
    let err = format!("{:#}", Load::new().examples(&p).unwrap_err());
    assert!(
        err.contains("examples[0].image") && err.contains("inside the file's directory"),
        "{err}"
    );
}

#[test]
fn a_good_file_loads_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "a.json", GOOD);
    let f = Load::new().examples(&p).unwrap();
    assert_eq!(f.seq.len(), 2);
    let q = dir.path().join("b.json");
    save_examples(&q, &f.records, f.seq.parts()).unwrap();
    let g = Load::new().examples(&q).unwrap();
    assert_eq!(g.records, f.records);
    // One part: written as version 1, byte for byte what older programs read.
    assert!(
        std::fs::read_to_string(&q)
            .unwrap()
            .contains("\"version\":1,")
    );
}

#[test]
fn parts_need_version_2_and_add_up_to_the_shape() {
    let dir = tempfile::tempdir().unwrap();
    let four = r#"{"format":"exsets-examples","version":2,"parts":[3,3],"examples":[
        {"param":[0,0],"shape":[[0,0],[1,0],[0,1],[5,5],[6,5],[5,6]]},
        {"param":[1,0],"shape":[[1,0],[2,0],[1,1],[6,5],[7,5],[6,6]]}]}"#;
    let p = write(dir.path(), "parts.json", four);
    let f = Load::new().examples(&p).unwrap();
    assert_eq!(f.seq.parts(), [3, 3]);
    let bytes = examples_to_vec(&f.records, f.seq.parts()).unwrap();
    let text = std::str::from_utf8(&bytes).unwrap();
    assert!(text.starts_with(r#"{"format":"exsets-examples","version":2,"parts":[3,3],"#));
    let again = Load::new().examples_from_str(&p, text).unwrap();
    assert_eq!(again.seq, f.seq);
    for (text, needle) in [
        (
            four.replace("\"version\":2", "\"version\":1"),
            "`parts` needs version 2",
        ),
        (four.replace("[3,3]", "[3,4]"), "parts hold 7 points in all"),
        (four.replace("[3,3]", "[4,2]"), "parts[1] has 2 points"),
        (four.replace("[3,3]", "[]"), "`parts` has 0 entries"),
        (four.replace("[3,3]", "[3,-3]"), "`parts` must be an array"),
    ] {
        let p = write(dir.path(), "bad.json", &text);
        let msg = format!("{:#}", Load::new().examples(&p).unwrap_err());
        assert!(msg.contains(needle), "{needle:?} not in {msg:?}");
        assert!(msg.contains("bad.json"), "{msg}");
    }
}

/// Regression (fuzz target `examples_file`): serde_json's default float parser read this
/// value one ulp off, so a saved file did not load back to the values saved.
#[test]
fn numbers_load_back_exactly() {
    let v = -2.380_607_778_672_297_4e-258;
    let records = vec![ExampleRecord {
        param: vec![v, 1.0],
        shape: vec![[v, 0.1]],
        image: None,
    }];
    let bytes = examples_to_vec(&records, &[1]).unwrap();
    let text = std::str::from_utf8(&bytes).unwrap();
    let f = Load::new()
        .examples_from_str(Path::new("a.json"), text)
        .unwrap();
    assert_eq!(f.records[0].param[0].to_bits(), v.to_bits());
    assert_eq!(examples_to_vec(&f.records, f.seq.parts()).unwrap(), bytes);
}

#[test]
fn errors_name_the_field_and_index() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (GOOD.replace("\"version\":1", "\"version\":3"), "version"),
        (GOOD.replace("exsets-examples", "exsets-model"), "format"),
        // serde_json refuses an overflowing number itself, with line and column.
        (
            GOOD.replace("[1,0],\"shape\"", "[1e999,0],\"shape\""),
            "number out of range at line 2",
        ),
        (
            GOOD.replace("[1,0],\"shape\"", "[1,0,3],\"shape\""),
            "examples[1].param",
        ),
        (
            GOOD.replace("[[1,0],[2,1]]", "[[1,0]]"),
            "examples[1].shape",
        ),
        (GOOD[..40].to_owned(), "not valid JSON"),
    ];
    for (text, needle) in cases {
        let p = write(dir.path(), "bad.json", &text);
        let msg = format!("{:#}", Load::new().examples(&p).unwrap_err());
        assert!(msg.contains(needle), "{needle:?} not in {msg:?}");
        assert!(msg.contains("bad.json"), "{msg}");
    }
}

#[test]
fn an_oversized_file_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("huge.json");
    // Sparse: no disk is used.
    std::fs::File::create(&p)
        .unwrap()
        .set_len(MAX_FILE_BYTES + 1)
        .unwrap();
    let msg = format!("{:#}", Load::new().examples(&p).unwrap_err());
    assert!(
        msg.contains("more than the limit") && msg.contains("huge.json"),
        "{msg}"
    );
}

/// The registry's paths under `dir`, sorted.
fn registered_under(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = unfinished_list()
        .iter()
        .map(|l| l.path().to_path_buf())
        .filter(|p| p.starts_with(dir))
        .collect();
    v.sort();
    v
}

#[test]
fn unfinished_outputs_are_registered_until_done_and_removed_by_kind() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (tree, done) = (d.join("images.tmp"), d.join("done"));
    std::fs::create_dir(&tree).unwrap();
    std::fs::write(tree.join("000000.png"), b"x").unwrap();
    std::fs::create_dir(&done).unwrap();
    let guard = unfinished(tree.clone());
    // A guard that dropped: its output was finished.
    drop(unfinished(done.clone()));
    // Staged outputs: a temporary file in a folder made for it, and one beside a file of
    // someone else's, in a folder that was there.
    let mut outputs = Outputs::new();
    outputs.create_dir_all(&d.join("made/deeper")).unwrap();
    outputs
        .save_png(&d.join("made/deeper/a.png"), &RgbaImage::new(2, 2))
        .unwrap();
    std::fs::write(d.join("theirs.png"), b"theirs").unwrap();
    outputs
        .save_png(&d.join("theirs.png"), &RgbaImage::new(2, 2))
        .unwrap();
    let listed = registered_under(d);
    assert_eq!(listed.len(), 5, "{listed:?}");
    assert!(listed.contains(&tree) && listed.contains(&d.join("made/deeper")));
    // What the interrupt handler does with the list (the global one is other tests' too).
    let mut mine: Vec<Leftover> = Vec::new();
    {
        let mut list = unfinished_list();
        let mut k = 0;
        while k < list.len() {
            if list[k].path().starts_with(d) {
                mine.push(list.remove(k));
            } else {
                k += 1;
            }
        }
    }
    remove_all(&mut mine);
    let left: Vec<String> = walk(d);
    assert_eq!(left, vec!["done".to_owned(), "theirs.png".to_owned()]);
    assert_eq!(std::fs::read(d.join("theirs.png")).unwrap(), b"theirs");
    drop((guard, outputs));
    assert!(registered_under(d).is_empty());
}

/// Every path under `dir`, relative and sorted.
fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
            if p.is_dir() && !p.is_symlink() {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Outputs appear only at the commit, all together; dropped uncommitted they leave every
/// file as it was and remove the folders they made.
#[test]
fn outputs_appear_at_the_commit_and_a_dropped_run_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("image_0000.png"), b"earlier run").unwrap();
    let mut outputs = Outputs::new();
    outputs.create_dir_all(&d.join("png")).unwrap();
    outputs
        .save_png(&d.join("image_0000.png"), &RgbaImage::new(2, 2))
        .unwrap();
    outputs
        .save_png(&d.join("png/query_0000.png"), &RgbaImage::new(2, 2))
        .unwrap();
    assert!(!d.join("png/query_0000.png").exists());
    drop(outputs);
    assert_eq!(walk(d), vec!["image_0000.png".to_owned()]);
    assert_eq!(
        std::fs::read(d.join("image_0000.png")).unwrap(),
        b"earlier run"
    );

    let mut outputs = Outputs::new();
    outputs.create_dir_all(&d.join("png")).unwrap();
    outputs
        .save_png(&d.join("image_0000.png"), &RgbaImage::new(2, 2))
        .unwrap();
    outputs
        .save_value(&d.join("png/out.json"), &[1, 2])
        .unwrap();
    outputs.commit().unwrap();
    assert_eq!(
        walk(d),
        vec![
            "image_0000.png".to_owned(),
            "png".to_owned(),
            "png/out.json".to_owned()
        ]
    );
    assert!(
        std::fs::read(d.join("image_0000.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert_eq!(std::fs::read(d.join("png/out.json")).unwrap(), b"[1,2]\n");
    assert!(registered_under(d).is_empty());
}

/// No output is written through a symbolic link or replaces one, whether the link points at
/// a file, at nothing, or at a folder; the file it names is untouched.
#[cfg(unix)]
#[test]
fn outputs_never_write_through_or_replace_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("victim")).unwrap();
    std::fs::write(d.join("victim/file.txt"), b"keep").unwrap();
    for (link, to) in [
        ("file.png", "victim/file.txt"),
        ("dangling.png", "victim/none.txt"),
        ("folder.png", "victim"),
    ] {
        std::os::unix::fs::symlink(d.join(to), d.join(link)).unwrap();
        let at = d.join(link);
        let e = check_output(&at).unwrap_err();
        assert!(matches!(*e.kind, FormatErrorKind::Symlink), "{e}");
        assert!(e.to_string().contains("symbolic link"), "{e}");
        let e = save_png(&at, &RgbaImage::new(1, 1)).unwrap_err();
        assert!(matches!(*e.kind, FormatErrorKind::Symlink), "{e}");
        // A link that appears after the check is refused at the commit, and removes nothing.
        let late = d.join(format!("late-{link}"));
        let mut outputs = Outputs::new();
        outputs.save_png(&late, &RgbaImage::new(1, 1)).unwrap();
        std::os::unix::fs::symlink(d.join(to), &late).unwrap();
        let e = outputs.commit().unwrap_err();
        assert!(matches!(*e.kind, FormatErrorKind::Symlink), "{e}");
        assert!(std::fs::symlink_metadata(&late).unwrap().is_symlink());
    }
    assert_eq!(std::fs::read(d.join("victim/file.txt")).unwrap(), b"keep");
    assert!(!d.join("victim/none.txt").exists());
    assert_eq!(walk(&d.join("victim")), vec!["file.txt".to_owned()]);
    assert!(walk(d).iter().all(|n| !n.contains(".exsets-")));
}

/// A replaced file keeps its permissions; a new one gets the ordinary 0644 (under the
/// umask).
#[cfg(unix)]
#[test]
fn a_replaced_output_keeps_its_mode() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("secret.json");
    std::fs::write(&p, b"{}").unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
    save_value(&p, &[1]).unwrap();
    let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert_eq!(std::fs::read(&p).unwrap(), b"[1]\n");
    let fresh = dir.path().join("fresh.json");
    save_value(&fresh, &[1]).unwrap();
    let mode = std::fs::metadata(&fresh).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode & !0o022, 0o644 & !0o022);
}

#[test]
fn a_failed_write_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("out.json");
    let r = write_atomic(&p, |w| {
        w.write_all(b"partial")?;
        Err(std::io::Error::other("boom"))
    });
    let e = r.unwrap_err();
    assert!(matches!(&*e.kind, FormatErrorKind::Write(io) if io.to_string() == "boom"));
    assert_eq!(
        e.to_string(),
        format!("{}: cannot write: boom", p.display())
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn csv_queries_accept_a_header_and_check_dimensions() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "q.csv", "x,y\n1,2\n\n3,4\n");
    assert_eq!(
        load_queries_csv(&p, 2).unwrap(),
        vec![vec![1.0, 2.0], vec![3.0, 4.0]]
    );
    let e = load_queries_csv(&p, 3).unwrap_err();
    assert_eq!((e.field, e.index), (Some("line"), Some(2)));
    assert!(matches!(
        *e.kind,
        FormatErrorKind::QueryDimension {
            found: 2,
            expected: 3
        }
    ));
    assert_eq!(
        e.reason(),
        "line 2 has dimension 2, the model's parameters have 3"
    );
}

/// An array over the limit is refused at the entry past it, whatever follows; exactly the
/// limit is allowed.
#[test]
fn arrays_past_the_limit_are_refused_at_the_entry_past_it() {
    let file = |n: usize, tail: &str| {
        let mut text = String::from(r#"{"format":"exsets-queries","version":1,"queries":["#);
        text.push_str(&vec!["[0]"; n].join(","));
        text.push_str(tail);
        text
    };
    let p = Path::new("q.json");
    assert_eq!(
        queries_from_json_str(p, &file(MAX_EXAMPLES, "]}"), 1)
            .unwrap()
            .len(),
        MAX_EXAMPLES
    );
    // The entry past the limit is refused before the truncated rest is read.
    let e = queries_from_json_str(p, &file(MAX_EXAMPLES + 1, ",[0"), 1).unwrap_err();
    assert_eq!(e.field, Some("queries"));
    assert!(matches!(
        *e.kind,
        FormatErrorKind::TooMany {
            limit: MAX_EXAMPLES
        }
    ));
}

/// Fields a loader does not use are read past, not kept; what it needs is still checked.
#[test]
fn unknown_fields_are_read_past() {
    let junk = format!(r#""junk":[{}],"#, vec!["{\"a\":[1,2]}"; 1000].join(","));
    let text = GOOD.replacen(r#""examples""#, &format!(r#"{junk}"examples""#), 1);
    let file = Load::new()
        .examples_from_str(Path::new("x.json"), &text)
        .unwrap();
    assert_eq!(file.seq.len(), 2);
    let e = Load::new()
        .examples_from_str(Path::new("x.json"), r#"[{"format":"exsets-examples"}]"#)
        .unwrap_err();
    assert!(matches!(*e.kind, FormatErrorKind::NotAnObject), "{e}");
    assert_eq!(e.to_string(), "x.json: top level must be a JSON object");
}

/// A UTF-8 byte-order mark, as some editors write at the start of a file, is read past in
/// JSON and CSV alike; one anywhere else is still an error.
#[test]
fn a_byte_order_mark_is_read_past() {
    let dir = tempfile::tempdir().unwrap();
    let json = write(dir.path(), "bom.json", &format!("\u{feff}{GOOD}"));
    assert_eq!(Load::new().examples(&json).unwrap().seq.len(), 2);
    let csv = write(dir.path(), "bom.csv", "\u{feff}x,y\n1,2\n");
    assert_eq!(load_queries_csv(&csv, 2).unwrap(), vec![vec![1.0, 2.0]]);
    let inner = write(dir.path(), "inner.csv", "x,y\n\u{feff}1,2\n");
    assert!(load_queries_csv(&inner, 2).is_err());
}

/// A writer never writes a file its reader refuses: one past the reader's size limit is
/// refused before anything is written.
#[test]
fn an_output_past_the_readers_size_limit_is_refused() {
    let p = Path::new("big.json");
    assert!(check_readable_size(p, &[b' '; 16]).is_ok());
    // Only the length is looked at; a sparse stand-in for a file of that length.
    let over = vec![0_u8; usize::try_from(MAX_FILE_BYTES).unwrap() + 1];
    let e = check_readable_size(p, &over).unwrap_err();
    assert!(
        matches!(*e.kind, FormatErrorKind::WouldBeTooLarge { bytes, limit: MAX_FILE_BYTES } if bytes == MAX_FILE_BYTES + 1),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("big.json: would be 1073741825 bytes"),
        "{e}"
    );
}

/// A JSON loader refuses an input whose first character cannot start a JSON object as soon
/// as it reads it: a file whose size alone is within the cap, but whose first bytes are
/// plain text, is refused without the rest being read (a 1 GiB sparse file, here).
#[test]
fn a_json_loader_refuses_at_the_first_byte_that_cannot_start_an_object() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("yes.json");
    {
        let mut f = std::fs::File::create(&p).unwrap();
        std::io::Write::write_all(&mut f, b"\xef\xbb\xbf \n y\ny\ny\n").unwrap();
        // Sparse: its length is at the cap, its bytes past the first are never read.
        f.set_len(MAX_FILE_BYTES).unwrap();
    }
    let e = Load::new().examples(&p).unwrap_err();
    assert!(matches!(*e.kind, FormatErrorKind::NotAnObject), "{e}");
    let e = load_queries_json(&p, 2).unwrap_err();
    assert!(matches!(*e.kind, FormatErrorKind::NotAnObject), "{e}");
    // White space and a byte-order mark before the object are fine.
    let ok = write(dir.path(), "ok.json", &format!("\u{feff}\n\n  {GOOD}"));
    assert_eq!(Load::new().examples(&ok).unwrap().seq.len(), 2);
}

/// A PNG written a row at a time decodes to the pixels given, as one written whole does.
#[test]
fn a_png_written_by_rows_holds_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let image = RgbaImage::from_fn(13, 5, |x, y| {
        image::Rgba([
            (x * 19) as u8,
            (y * 50) as u8,
            (x * y) as u8,
            (255 - x * 7) as u8,
        ])
    });
    let (whole, rows) = (dir.path().join("whole.png"), dir.path().join("rows.png"));
    save_png(&whole, &image).unwrap();
    let mut outputs = Outputs::new();
    outputs
        .save_png_rows(&rows, image.dimensions(), |y, row| {
            for (x, px) in row.chunks_exact_mut(4).enumerate() {
                px.copy_from_slice(&image.get_pixel(x as u32, y).0);
            }
        })
        .unwrap();
    outputs.commit().unwrap();
    // And streamed a row at a time, as an image past the whole-encoding size is.
    let streamed = dir.path().join("streamed.png");
    let mut bytes = Vec::new();
    let mut fill = |y: u32, row: &mut [u8]| {
        for (x, px) in row.chunks_exact_mut(4).enumerate() {
            px.copy_from_slice(&image.get_pixel(x as u32, y).0);
        }
    };
    encode_png_rows(&mut bytes, image.dimensions(), &mut fill, 0).unwrap();
    std::fs::write(&streamed, bytes).unwrap();
    for p in [&whole, &rows, &streamed] {
        assert_eq!(image::open(p).unwrap().to_rgba8(), image, "{}", p.display());
    }
}

/// A folder of outputs is made where nothing is; a file or a link in the way is refused,
/// named, and left as it is.
#[test]
fn an_output_folder_is_not_made_over_a_file_or_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("file"), b"keep").unwrap();
    let e = Outputs::new()
        .create_dir_all(&d.join("file/sub"))
        .unwrap_err();
    assert_eq!(e.path, d.join("file"));
    assert!(
        e.to_string().contains("is a file where a folder goes"),
        "{e}"
    );
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(d.join("nowhere"), d.join("link")).unwrap();
        let e = Outputs::new()
            .create_dir_all(&d.join("link/sub"))
            .unwrap_err();
        assert!(matches!(*e.kind, FormatErrorKind::Symlink), "{e}");
        assert!(!d.join("nowhere").exists());
    }
    assert_eq!(std::fs::read(d.join("file")).unwrap(), b"keep");
}

/// A commit whose third rename fails puts back the file the first replaced (with its mode)
/// and removes the one the second added: the outputs appear all together or not at all, and
/// nothing of the commit is left in the folder.
#[cfg(unix)]
#[test]
fn a_commit_that_fails_halfway_puts_everything_back() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (a, b, c) = (d.join("a.json"), d.join("b.json"), d.join("c.json"));
    std::fs::write(&a, b"old a").unwrap();
    std::fs::set_permissions(&a, std::fs::Permissions::from_mode(0o600)).unwrap();
    let mut outputs = Outputs::new();
    outputs.save_bytes(&a, b"new a").unwrap();
    outputs.save_bytes(&b, b"new b").unwrap();
    outputs.save_bytes(&c, b"new c").unwrap();
    // Something removes the third staged file before the commit renames it.
    let staged_c = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| std::fs::read(p).is_ok_and(|bytes| bytes == b"new c"))
        .unwrap();
    std::fs::remove_file(staged_c).unwrap();
    let e = outputs.commit().unwrap_err();
    assert!(e.to_string().starts_with(&c.display().to_string()), "{e}");
    assert_eq!(std::fs::read(&a).unwrap(), b"old a");
    let mode = std::fs::metadata(&a).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert_eq!(walk(d), vec!["a.json".to_owned()]);
    // The same outputs commit when nothing is in the way, and leave nothing else.
    let mut outputs = Outputs::new();
    outputs.save_bytes(&a, b"new a").unwrap();
    outputs.save_bytes(&b, b"new b").unwrap();
    outputs.commit().unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), b"new a");
    assert_eq!(walk(d), vec!["a.json".to_owned(), "b.json".to_owned()]);
}

#[test]
fn sniff_tells_each_kind_from_its_format_field() {
    let dir = tempfile::tempdir().unwrap();
    let kind = |name: &str, text: &str| sniff(&write(dir.path(), name, text));
    assert_eq!(kind("e.json", GOOD).unwrap(), FileKind::Examples);
    let model = r#"{"format": "exsets-model", "version": 1, "examples": []}"#;
    assert_eq!(kind("m.json", model).unwrap(), FileKind::Model);
    // The format is found after other fields, and nothing past it is read (the rest is not
    // even JSON).
    let late = r#"  {"version": 1, "x": [1, {"a": 2}], "format": "exsets-queries" oops"#;
    assert_eq!(kind("q.json", late).unwrap(), FileKind::Queries);
    let other = r#"{"format": "something-else"}"#;
    assert_eq!(
        kind("o.json", other).unwrap(),
        FileKind::Other("something-else".to_owned())
    );
    assert_eq!(kind("q.csv", "x,y\n1,2\n").unwrap(), FileKind::Text);
    assert_eq!(
        kind("bom.csv", "\u{feff}  \n1,2\n").unwrap(),
        FileKind::Text
    );
    let e = kind("n.json", r#"{"version": 1}"#).unwrap_err();
    assert_eq!(e.field, Some("format"), "{e}");
    let e = kind("s.json", r#"{"version": 1, "x": [1,"#).unwrap_err();
    assert!(matches!(*e.kind, FormatErrorKind::Json(_)), "{e}");
    assert!(sniff(dir.path()).is_err());
}

#[test]
fn a_synthesis_file_written_before_answers_from_the_nearest_examples_reads_them_as_not() {
    let text = r#"{"format": "exsets-synthesis", "version": 1, "results": [{"query": [1.0, 2.0],
        "shape": [[0.0, 1.0]], "set": 0, "param_used": [1.0, 2.0], "clamped": false,
        "clamp_distance": 0.0, "bound": 0.5}]}"#;
    let back = synthesis_from_str(Path::new("old.json"), text).unwrap();
    assert_eq!(back.len(), 1);
    assert!(!back[0].from_nearest);
    assert_eq!(back[0].bound, Some(0.5));
}

#[test]
fn synthesis_and_external_files_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let record = |i: usize| SynthesisRecord {
        query: vec![i as f64, 1.0],
        shape: vec![[0.0, 1.0], [2.0, 3.5]],
        set: (i > 0).then_some(i),
        param_used: vec![i as f64, 1.0],
        clamped: i == 2,
        clamp_distance: 0.25,
        from_nearest: i == 1,
        bound: None,
        textures: vec![TextureWeight {
            example: i,
            weight: 1.0,
        }],
    };
    let path = dir.path().join("out.json");
    let mut outputs = Outputs::new();
    save_synthesis::<FormatError>(&mut outputs, &path, 3, |i| Ok(record(i))).unwrap();
    outputs.commit().unwrap();
    let back = load_synthesis(&path).unwrap();
    assert_eq!(back, (0..3).map(record).collect::<Vec<_>>());
    assert_eq!(sniff(&path).unwrap(), FileKind::Synthesis);
    let mut pretty = Vec::new();
    write_synthesis_pretty::<std::io::Error>(&mut pretty, 3, |i| Ok(record(i))).unwrap();
    let text = std::str::from_utf8(&pretty).unwrap();
    assert_eq!(synthesis_from_str(&path, text).unwrap(), back);
    // A result that fails stops the writing, and its error is the one returned.
    let mut outputs = Outputs::new();
    let e = save_synthesis(&mut outputs, &path, 3, |i| match i {
        1 => Err(FormatError::file(Path::new("q"), FormatErrorKind::NoQuery)),
        i => Ok(record(i)),
    })
    .unwrap_err();
    assert_eq!(e.to_string(), "q: no query");
    drop(outputs);
    assert_eq!(load_synthesis(&path).unwrap(), back);

    let methods = vec![ExternalMethod {
        name: "scipy".to_owned(),
        shapes: vec![vec![[1.0, 2.0]]],
        fit_time_s: Some(0.5),
    }];
    let ext = dir.path().join("ext.json");
    save_external(&ext, &methods).unwrap();
    assert_eq!(load_external(&ext).unwrap(), methods);
    assert_eq!(sniff(&ext).unwrap(), FileKind::External);
    let e = load_external(&path).unwrap_err();
    assert_eq!(e.field, Some("format"), "{e}");
}

#[test]
fn csv_errors_name_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let params = write(dir.path(), "p.csv", "x,y\n1,2\n\n3,4\n");
    let rows = load_params_csv(&params).unwrap();
    assert_eq!(rows.iter().map(|r| r.line).collect::<Vec<_>>(), [2, 4]);
    let bad = write(dir.path(), "bad.csv", "x,y\n1,2\n3,z\n");
    let e = load_params_csv(&bad).unwrap_err().to_string();
    assert!(
        e.ends_with("bad.csv: line 3 field 2 (z) is not a finite number"),
        "{e}"
    );
    let short = write(dir.path(), "short.csv", "1,2\n3\n");
    let e = load_params_csv(&short).unwrap_err().to_string();
    assert!(
        e.ends_with("short.csv: line 2: 1 fields, line 1 has 2"),
        "{e}"
    );
    let keys = write(dir.path(), "k.csv", "a_x,a_y,b_x,b_y\n1,2,3,4\n");
    let k = load_keypoints_csv(&keys).unwrap();
    assert_eq!(k.names, ["a", "b"]);
    assert_eq!(k.rows[0].points[1], glam::DVec2::new(3.0, 4.0));
    let odd = write(dir.path(), "odd.csv", "a_x,b_y\n1,2\n");
    let e = load_keypoints_csv(&odd).unwrap_err().to_string();
    assert!(
        e.ends_with("odd.csv: line 1 columns 1 and 2 (a_x, b_y) are not `<name>_x,<name>_y`"),
        "{e}"
    );
}
