//! Figures of their own in the viewer's state: the parameter plane, its slices above 2-D, and
//! an arm file in other units (no window; the window's tests are in `window.rs`).

mod common;

use exsets_viewer::{LearnConfig, Progress, ViewerError, ViewerState};
use glam::DVec2;

fn open_ellipses(dim: usize) -> ViewerState {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = common::ellipses_file(dir.path(), dim);
    let config = LearnConfig {
        images: false,
        ..LearnConfig::default()
    };
    ViewerState::open(&path, &config, &Progress::default()).expect("open")
}

#[test]
fn a_figure_of_its_own_opens_on_its_parameter_plane() {
    let mut v = open_ellipses(2);
    assert!(v.scene().is_none());
    assert_eq!(v.name(), "ellipses.json");
    assert_eq!(v.plane().bounds(0), Some([5.0, 12.0]));
    assert_eq!(v.plane().bounds(1), Some([3.0, 6.5]));
    assert!(v.slice().is_empty() && v.section(0).is_none());
    // Between the examples, the ellipse of the asked semi-axes, unclamped and unjudged.
    v.drag_to(DVec2::new(8.5, 4.25)).unwrap();
    let f = v.frame().unwrap();
    assert_eq!(f.query, [8.5, 4.25]);
    assert!(!f.synthesis.clamped && f.score.is_none() && f.truth.is_none());
    let right = f.synthesis.shape[0] - DVec2::new(100.0, 80.0);
    assert!((right - DVec2::new(34.0, 0.0)).length() < 0.1, "{right}");
    // Outside the examples, clamped into the plane's region.
    v.drag_to(DVec2::new(20.0, 4.0)).unwrap();
    assert!(v.frame().unwrap().synthesis.clamped);
    assert!(matches!(
        v.set_slice(2, 0.5),
        Err(ViewerError::NotSliceCoordinate { index: 2, dim: 2 })
    ));
    let (min, max) = v.figure_frame();
    assert!(min.x < 100.0 - 48.0 && max.x > 100.0 + 48.0, "{min} {max}");
    // A step of the keys is a hundredth of the shown range, up the plane for "up".
    let before = v.frame().unwrap().hand;
    v.nudge(DVec2::new(1.0, -1.0)).unwrap();
    let step = v.frame().unwrap().hand - before;
    assert!(
        (step.x - 0.077).abs() < 1e-9 && (step.y - 0.0385).abs() < 1e-9,
        "{step}"
    );
}

#[test]
fn a_three_dimensional_parameter_is_shown_as_a_slice() {
    let mut v = open_ellipses(3);
    assert!(v.scene().is_none());
    assert_eq!(v.slice(), [0.0]);
    assert_eq!(v.plane().bounds(2), Some([0.0, 0.6]));
    v.go_to(&[8.0, 4.0, 0.3]).unwrap();
    let f = v.frame().unwrap().clone();
    assert_eq!(
        (f.hand, f.query.as_slice()),
        (DVec2::new(8.0, 4.0), &[8.0, 4.0, 0.3][..])
    );
    assert_eq!(v.slice(), [0.3]);
    let set = f.synthesis.set.unwrap();
    // The set's section holds the unclamped query.
    let section = v.section(set).unwrap();
    let inside = |[a, b, c]: &[DVec2; 3]| {
        let q = f.hand;
        let d = |p: DVec2, r: DVec2| (r - p).perp_dot(q - p);
        let (x, y, z) = (d(*a, *b), d(*b, *c), d(*c, *a));
        (x >= 0.0 && y >= 0.0 && z >= 0.0) || (x <= 0.0 && y <= 0.0 && z <= 0.0)
    };
    assert!(!f.synthesis.clamped);
    assert!(section.region.iter().chain(&section.margin).any(inside));
    // Moving the slice keeps the dragged point and cuts the regions again.
    v.set_slice(2, 0.1).unwrap();
    let g = v.frame().unwrap();
    assert_eq!(g.query, [8.0, 4.0, 0.1]);
    assert_eq!(g.hand, f.hand);
    assert_ne!(g.synthesis.shape, f.synthesis.shape);
    // Bad queries leave the state as it was.
    let serial = g.serial;
    assert!(matches!(
        v.go_to(&[1.0, 2.0]),
        Err(ViewerError::QueryDimension {
            expected: 3,
            got: 2
        })
    ));
    assert!(matches!(
        v.set_slice(2, f64::INFINITY),
        Err(ViewerError::NonFiniteQuery { index: 2, .. })
    ));
    assert!(matches!(
        v.set_slice(1, 0.0),
        Err(ViewerError::NotSliceCoordinate { index: 1, dim: 3 })
    ));
    assert_eq!(v.frame().unwrap().serial, serial);
    assert_eq!(v.slice(), [0.1]);
}
