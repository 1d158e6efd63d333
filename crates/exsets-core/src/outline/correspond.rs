//! [`correspond`]: the outlines of many frames resampled to `n` points each, in correspondence.

use glam::DVec2;

use super::{Outline, OutlineError};

/// The outlines of a sequence of frames resampled to `points` points each, in correspondence.
///
/// `anchors[f]` holds frame `f`'s anchors: points of the image (keypoints a pose estimator
/// gave, or one start point), each taken to the outline's point nearest it. Point 0 of every
/// frame is at anchor 0; the outline then runs clockwise, and each stretch between consecutive
/// anchors gets the same number of points in every frame — its share of `points` by its mean
/// relative length over the frames — spaced evenly by arc length within it. The anchors must
/// come in the same order along the outline in every frame.
///
/// # Errors
/// [`OutlineError::FrameCount`], [`OutlineError::AnchorCount`],
/// [`OutlineError::AnchorNotFinite`], [`OutlineError::TooFewPoints`],
/// [`OutlineError::AnchorsCoincide`], [`OutlineError::AnchorOrder`].
pub fn correspond(
    outlines: &[Outline],
    anchors: &[Vec<DVec2>],
    points: usize,
) -> Result<Vec<Vec<DVec2>>, OutlineError> {
    if outlines.is_empty() || outlines.len() != anchors.len() {
        return Err(OutlineError::FrameCount {
            outlines: outlines.len(),
            anchors: anchors.len(),
        });
    }
    let k = anchors[0].len();
    for (frame, a) in anchors.iter().enumerate() {
        if a.len() != k || k == 0 {
            return Err(OutlineError::AnchorCount {
                frame,
                found: a.len(),
                expected: k.max(1),
            });
        }
        if let Some(anchor) = a.iter().position(|p| !p.is_finite()) {
            return Err(OutlineError::AnchorNotFinite { frame, anchor });
        }
    }
    if points < k.max(3) {
        return Err(OutlineError::TooFewPoints { points, anchors: k });
    }
    // Per frame, the anchors' arc positions relative to anchor 0, in [0, L).
    let offsets: Vec<Vec<f64>> = outlines
        .iter()
        .zip(anchors)
        .map(|(outline, a)| {
            let s0 = outline.locate(a[0]);
            a.iter()
                .map(|&p| (outline.locate(p) - s0).rem_euclid(outline.length()))
                .collect()
        })
        .collect();
    let order_of = |offs: &[f64]| {
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&i, &j| offs[i].total_cmp(&offs[j]).then(i.cmp(&j)));
        order
    };
    let first = order_of(&offsets[0]);
    for (frame, offs) in offsets.iter().enumerate() {
        let order = order_of(offs);
        // Two anchors closer than a thousandth of a pixel are one point of the outline.
        if let Some(w) = order.windows(2).find(|w| offs[w[1]] - offs[w[0]] < 1e-3) {
            return Err(OutlineError::AnchorsCoincide {
                frame,
                first: w[0].min(w[1]),
                second: w[0].max(w[1]),
            });
        }
        if order != first {
            return Err(OutlineError::AnchorOrder {
                frame,
                order,
                first: first.clone(),
            });
        }
    }
    // Stretch j runs from the j-th anchor in outline order to the next (the last back to
    // anchor 0); its mean share of the outline over the frames sets its point count.
    let stretches = |f: usize| -> Vec<(f64, f64)> {
        let length = outlines[f].length();
        (0..k)
            .map(|j| {
                let start = offsets[f][first[j]];
                let end = if j + 1 < k {
                    offsets[f][first[j + 1]]
                } else {
                    length
                };
                (start, end - start)
            })
            .collect()
    };
    let mut share = vec![0.0; k];
    for (f, outline) in outlines.iter().enumerate() {
        for (j, (_, len)) in stretches(f).into_iter().enumerate() {
            share[j] += len / outline.length() / outlines.len() as f64;
        }
    }
    let counts = apportion(&share, points);
    Ok(outlines
        .iter()
        .enumerate()
        .map(|(f, outline)| {
            let s0 = outline.locate(anchors[f][0]);
            stretches(f)
                .into_iter()
                .zip(&counts)
                .flat_map(|((start, len), &c)| {
                    (0..c).map(move |i| outline.at(s0 + start + len * i as f64 / c as f64))
                })
                .collect()
        })
        .collect())
}

/// `total` items shared in proportion to `share` (summing to 1), each getting at least one,
/// by largest remainders.
fn apportion(share: &[f64], total: usize) -> Vec<usize> {
    let spare = (total - share.len()) as f64;
    let exact: Vec<f64> = share.iter().map(|s| 1.0 + s * spare).collect();
    let mut counts: Vec<usize> = exact.iter().map(|e| e.floor() as usize).collect();
    let mut left = total - counts.iter().sum::<usize>();
    let mut by_remainder: Vec<usize> = (0..share.len()).collect();
    by_remainder.sort_by(|&i, &j| {
        (exact[j] - exact[j].floor())
            .total_cmp(&(exact[i] - exact[i].floor()))
            .then(i.cmp(&j))
    });
    for &i in by_remainder.iter().cycle() {
        if left == 0 {
            break;
        }
        counts[i] += 1;
        left -= 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::outline::{Mask, TraceOptions, trace};

    #[test]
    fn anchors_keep_their_stretches_in_correspondence() {
        // A square outline whose top side moves: the anchors at two corners keep each
        // corner's point at the same index while the sides change length.
        let frame = |top: f64| {
            Outline::new(&[
                DVec2::new(0.0, 0.0),
                DVec2::new(top, 0.0),
                DVec2::new(4.0, 4.0),
                DVec2::new(0.0, 4.0),
            ])
            .unwrap()
        };
        let outlines = [frame(4.0), frame(8.0)];
        let anchors: Vec<Vec<DVec2>> = outlines
            .iter()
            .map(|o| vec![o.points()[0], o.points()[2]])
            .collect();
        let shapes = correspond(&outlines, &anchors, 20).unwrap();
        let corner = shapes[0]
            .iter()
            .position(|p| p.distance(outlines[0].points()[2]) < 1e-9)
            .expect("anchor 1 is a sample");
        for (shape, outline) in shapes.iter().zip(&outlines) {
            assert_eq!(shape.len(), 20);
            assert!(shape[0].distance(outline.points()[0]) < 1e-9);
            assert!(shape[corner].distance(outline.points()[2]) < 1e-9);
        }
    }

    #[test]
    fn bad_anchors_are_refused() {
        let o = Outline::new(&[
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(0.0, 4.0),
        ])
        .unwrap();
        let outlines = [o.clone(), o];
        let (a, b, c) = (DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(4.0, 4.0));
        assert!(matches!(
            correspond(&outlines, &[vec![a]], 8),
            Err(OutlineError::FrameCount { .. })
        ));
        assert!(matches!(
            correspond(&outlines, &[vec![a], vec![a, b]], 8),
            Err(OutlineError::AnchorCount { frame: 1, .. })
        ));
        assert!(matches!(
            correspond(&outlines, &[vec![a], vec![DVec2::NAN]], 8),
            Err(OutlineError::AnchorNotFinite { frame: 1, .. })
        ));
        assert!(matches!(
            correspond(&outlines, &[vec![a, b], vec![a, b]], 2),
            Err(OutlineError::TooFewPoints { .. })
        ));
        assert!(matches!(
            correspond(&outlines, &[vec![a, b], vec![a, a]], 8),
            Err(OutlineError::AnchorsCoincide { frame: 1, .. })
        ));
        assert!(matches!(
            correspond(&outlines, &[vec![a, b, c], vec![a, c, b]], 8),
            Err(OutlineError::AnchorOrder { frame: 1, .. })
        ));
    }

    /// The distance from `p` to the closed polyline `outline`.
    fn distance_to(outline: &Outline, p: DVec2) -> f64 {
        outline.at(outline.locate(p)).distance(p)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// Any mask traces to a closed outline inside the image, or is refused; anchors
        /// anywhere give points on the outline, or a refusal.
        #[test]
        fn any_mask_traces_or_is_refused_and_samples_lie_on_the_outline(
            (width, height, coverage) in (1u32..14, 1u32..12).prop_flat_map(|(w, h)| {
                (
                    Just(w),
                    Just(h),
                    prop::collection::vec(
                        prop_oneof![
                            Just(0.0),
                            Just(1.0),
                            0.0..=1.0f64,
                        ],
                        (w * h) as usize,
                    ),
                )
            }),
            anchors in prop::collection::vec(prop::array::uniform2(-2.0..16.0f64), 1..4),
            points in 3usize..40,
        ) {
            let mask = Mask::new(width, height, coverage).unwrap();
            let filled = TraceOptions { fill_holes: true, ..TraceOptions::default() };
            let strict = trace(&mask, TraceOptions::default());
            let outline = match (strict, trace(&mask, filled)) {
                (Ok(a), Ok(b)) => {
                    prop_assert_eq!(&a, &b);
                    a
                }
                (Err(OutlineError::Holes { .. }), Ok(b)) => b,
                (Err(e), Err(f)) => {
                    prop_assert_eq!(&e, &f);
                    prop_assert!(
                        matches!(e, OutlineError::Empty | OutlineError::Components { .. }),
                        "{:?}",
                        e
                    );
                    return Ok(());
                }
                (a, b) => {
                    prop_assert!(false, "{a:?} strict, {b:?} filled");
                    unreachable!()
                }
            };
            prop_assert!(outline.area() > 0.0 && outline.length() > 0.0);
            for p in outline.points() {
                prop_assert!(p.is_finite());
                prop_assert!((0.0..=f64::from(width)).contains(&p.x));
                prop_assert!((0.0..=f64::from(height)).contains(&p.y));
            }
            let anchors: Vec<DVec2> = anchors.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
            let outlines = [outline.clone(), outline.clone()];
            match correspond(&outlines, &[anchors.clone(), anchors.clone()], points) {
                Ok(shapes) => {
                    for shape in &shapes {
                        prop_assert_eq!(shape.len(), points);
                        for &p in shape {
                            prop_assert!(distance_to(&outline, p) < 1e-9);
                        }
                    }
                    prop_assert_eq!(&shapes[0], &shapes[1]);
                    prop_assert!(shapes[0][0].distance(outline.at(outline.locate(anchors[0]))) < 1e-9);
                }
                Err(e) => prop_assert!(
                    matches!(e, OutlineError::AnchorsCoincide { .. } | OutlineError::TooFewPoints { .. }),
                    "{e:?}"
                ),
            }
        }
    }

    #[test]
    fn shares_are_apportioned_exactly() {
        assert_eq!(apportion(&[0.5, 0.5], 10), vec![5, 5]);
        assert_eq!(apportion(&[0.0, 1.0], 5), vec![1, 4]);
        let c = apportion(&[0.3, 0.3, 0.4], 64);
        assert_eq!(c.iter().sum::<usize>(), 64);
    }
}
