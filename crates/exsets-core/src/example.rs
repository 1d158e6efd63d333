//! The data every part of exsets shares: one example, and an ordered sequence of them.

use glam::DVec2;
use image::RgbaImage;
use serde::{Deserialize, Serialize};

/// Errors in caller-supplied examples.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The sequence holds no example.
    #[error("an example sequence needs at least one example, got none")]
    Empty,
    /// A parameter vector has no component.
    #[error("example {index}: the parameter vector is empty (dimension must be at least 1)")]
    EmptyParam {
        /// Index of the example at fault.
        index: usize,
    },
    /// A shape has no point.
    #[error("example {index}: the shape has no point")]
    EmptyShape {
        /// Index of the example at fault.
        index: usize,
    },
    /// A parameter vector's length differs from the first example's.
    #[error("example {index}: parameter has dimension {found}, expected {expected} (as example 0)")]
    ParamDimension {
        /// Index of the example at fault.
        index: usize,
        /// Dimension of example 0.
        expected: usize,
        /// Dimension found.
        found: usize,
    },
    /// A shape's point count differs from the first example's.
    #[error("example {index}: shape has {found} points, expected {expected} (as example 0)")]
    ShapeLength {
        /// Index of the example at fault.
        index: usize,
        /// Point count of example 0.
        expected: usize,
        /// Point count found.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("example {index}: {field}[{component}] is not finite ({value})")]
    NonFinite {
        /// Index of the example at fault.
        index: usize,
        /// `"param"` or `"shape"`.
        field: &'static str,
        /// Component index inside the field (for shapes, `2 * point + axis`).
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// A parameter component is beyond ±[`ExampleSeq::MAX_PARAM_MAGNITUDE`], where the
    /// regions' geometry would overflow.
    #[error("example {index}: param[{component}] is {value:e}, beyond ±{limit:e}")]
    ParamTooLarge {
        /// Index of the example at fault.
        index: usize,
        /// Component index inside the parameter.
        component: usize,
        /// The offending value.
        value: f64,
        /// The limit ([`ExampleSeq::MAX_PARAM_MAGNITUDE`]).
        limit: f64,
    },
    /// A contour coordinate is beyond ±[`ExampleSeq::MAX_SHAPE_MAGNITUDE`], where the squared
    /// differences between contours, summed over their points, would overflow.
    #[error("example {index}: shape[{component}] is {value:e}, beyond ±{limit:e}")]
    ShapeTooLarge {
        /// Index of the example at fault.
        index: usize,
        /// Component index inside the shape (`2 * point + axis`).
        component: usize,
        /// The offending value.
        value: f64,
        /// The limit ([`ExampleSeq::MAX_SHAPE_MAGNITUDE`]).
        limit: f64,
    },
    /// Some examples carry an image and others do not.
    #[error("example {index}: has {} image but example 0 {}", if *.has_image { "an" } else { "no" }, if *.has_image { "has none" } else { "has one" })]
    ImagePresence {
        /// Index of the example at fault.
        index: usize,
        /// Whether example `index` has an image.
        has_image: bool,
    },
    /// An image's size differs from the first example's.
    #[error("example {index}: image is {found:?} pixels, expected {expected:?} (as example 0)")]
    ImageSize {
        /// Index of the example at fault.
        index: usize,
        /// `(width, height)` of example 0's image.
        expected: (u32, u32),
        /// `(width, height)` found.
        found: (u32, u32),
    },
    /// An image has zero width or height.
    #[error("example {index}: image has zero size {found:?}")]
    EmptyImage {
        /// Index of the example at fault.
        index: usize,
        /// `(width, height)` found.
        found: (u32, u32),
    },
    /// The parts' point counts do not add up to the shape's.
    #[error("parts hold {found} points in all, the shapes have {expected}")]
    PartTotal {
        /// Points per shape.
        expected: usize,
        /// Sum of the parts' point counts.
        found: usize,
    },
    /// A part has fewer than [`ExampleSeq::MIN_PART_POINTS`] points.
    #[error("parts[{part}] has {found} points, a part needs at least {MIN_PART_POINTS}")]
    PartTooSmall {
        /// Index of the part at fault.
        part: usize,
        /// Its point count.
        found: usize,
    },
}

/// The fewest points a part of a shape may have: a closed contour needs three.
const MIN_PART_POINTS: usize = 3;

/// One example: where it is in parameter space, what it looks like.
///
/// * `param` — the example's parameter `x` (for the arm: the hand position), any dimension ≥ 1.
/// * `shape` — its contour as ordered 2-D points in image pixels. Point `k` of every example
///   is the same physical point, which gives the dense correspondence between examples. A
///   figure made of parts (an arm's upper arm and forearm) concatenates the parts' closed
///   contours in draw order; [`ExampleSeq::with_parts`] says where each part starts.
/// * `image` — optionally, its picture (straight-alpha RGBA).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// Parameter vector `x`.
    pub param: Vec<f64>,
    /// Ordered contour points, in pixels.
    pub shape: Vec<DVec2>,
    /// The example's image, if any. Not serialized: file formats store images beside the data.
    #[serde(skip)]
    pub image: Option<RgbaImage>,
}

impl Example {
    /// An example without an image.
    #[must_use]
    pub fn new(param: Vec<f64>, shape: Vec<DVec2>) -> Self {
        Self {
            param,
            shape,
            image: None,
        }
    }

    /// Attaches an image.
    #[must_use]
    pub fn with_image(mut self, image: RgbaImage) -> Self {
        self.image = Some(image);
        self
    }

    /// The shape as a flat vector `[x0, y0, x1, y1, …]`: the appearance vector that
    /// RBF networks interpolate.
    #[must_use]
    pub fn shape_flat(&self) -> Vec<f64> {
        self.shape.iter().flat_map(|p| [p.x, p.y]).collect()
    }
}

/// An ordered, validated sequence of examples (a trajectory when the order is the order of
/// observation).
///
/// Every example has the same parameter dimension, the same number of shape points, finite
/// values, and either all or none carry images of one size. Duplicate parameters are allowed
/// here (real recordings have them); algorithms that cannot use them say so.
///
/// The shapes are made of one or more *parts*, closed contours concatenated in draw order
/// (one part unless [`Self::with_parts`] says otherwise). Learning, selection and validity
/// see the concatenated contour, so `ε` keeps its meaning; image synthesis meshes, textures
/// and warps each part on its own and composites them in order, so a link drawn over
/// another stays over it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExampleSeq {
    examples: Vec<Example>,
    /// Points per part, in draw order; they add up to the shape length.
    parts: Vec<usize>,
}

/// Parameters within this fraction of the diagonal of the parameters' bounding box of each
/// other are the same parameter (the relative tolerance [`crate::region::Tolerance`] uses by
/// default): learning merges them, and a step between them is a pause.
pub(crate) const SAME_PARAM_RELATIVE: f64 = 1e-9;

/// The distance within which two parameters are the same ([`SAME_PARAM_RELATIVE`]), for
/// parameters whose bounding box has `diagonal`: 0 where the diagonal overflowed.
pub(crate) fn same_param_distance(diagonal: f64) -> f64 {
    if diagonal.is_finite() {
        SAME_PARAM_RELATIVE * diagonal
    } else {
        0.0
    }
}

/// Distances between consecutive points of `params`, in order, pauses left out: steps no
/// longer than the distance within which learning takes two parameters for one
/// ([`same_param_distance`] of the parameters' box), as a figure held still or a recording's
/// repeated frame, rounded, gives.
fn moving_steps<'a>(params: impl Iterator<Item = &'a [f64]> + Clone) -> Vec<f64> {
    let dim = params.clone().next().map_or(0, <[f64]>::len);
    let (lo, hi) = crate::region::bbox_of(dim, params.clone());
    let (diagonal, _) = crate::region::box_scale(&lo, &hi);
    let same = same_param_distance(diagonal);
    let mut previous: Option<&[f64]> = None;
    let mut steps = Vec::new();
    for p in params {
        if let Some(q) = previous {
            let d = crate::region::dist2(p, q).sqrt();
            if d > same {
                steps.push(d);
            }
        }
        previous = Some(p);
    }
    steps
}

/// Median distance between consecutive points of `params`, pauses left out
/// ([`moving_steps`]); `None` for fewer than two points, or when every step is a pause.
pub(crate) fn moving_median<'a>(params: impl Iterator<Item = &'a [f64]> + Clone) -> Option<f64> {
    let mut steps = moving_steps(params);
    if steps.is_empty() {
        return None;
    }
    let mid = steps.len() / 2;
    Some(*steps.select_nth_unstable_by(mid, f64::total_cmp).1)
}

/// [`moving_median`], 1 where it has none; see [`ExampleSeq::median_step`].
pub(crate) fn median_step<'a>(params: impl Iterator<Item = &'a [f64]> + Clone) -> f64 {
    moving_median(params).unwrap_or(1.0)
}

impl ExampleSeq {
    /// The fewest points a part of a shape may have ([`Self::with_parts`]): a closed contour
    /// needs three.
    pub const MIN_PART_POINTS: usize = MIN_PART_POINTS;
    /// The largest parameter component, in magnitude: beyond it the squared distances of the
    /// regions' geometry would overflow.
    pub const MAX_PARAM_MAGNITUDE: f64 = crate::region::MAX_COORD;
    /// The largest contour coordinate, in magnitude: beyond it the squared differences between
    /// contours, which the sets' errors and bounds sum over the points, would overflow.
    pub const MAX_SHAPE_MAGNITUDE: f64 = 1e150;

    /// Validates and wraps `examples`.
    ///
    /// # Errors
    /// A [`DataError`] naming the first example and field at fault.
    pub fn new(examples: Vec<Example>) -> Result<Self, DataError> {
        let first = examples.first().ok_or(DataError::Empty)?;
        let dim = first.param.len();
        let points = first.shape.len();
        let image_size = first.image.as_ref().map(RgbaImage::dimensions);
        for (index, ex) in examples.iter().enumerate() {
            if ex.param.is_empty() {
                return Err(DataError::EmptyParam { index });
            }
            if ex.shape.is_empty() {
                return Err(DataError::EmptyShape { index });
            }
            if ex.param.len() != dim {
                return Err(DataError::ParamDimension {
                    index,
                    expected: dim,
                    found: ex.param.len(),
                });
            }
            if ex.shape.len() != points {
                return Err(DataError::ShapeLength {
                    index,
                    expected: points,
                    found: ex.shape.len(),
                });
            }
            if let Some((component, &value)) =
                ex.param.iter().enumerate().find(|(_, v)| !v.is_finite())
            {
                return Err(DataError::NonFinite {
                    index,
                    field: "param",
                    component,
                    value,
                });
            }
            if let Some((component, &value)) = ex
                .param
                .iter()
                .enumerate()
                .find(|(_, v)| v.abs() > Self::MAX_PARAM_MAGNITUDE)
            {
                return Err(DataError::ParamTooLarge {
                    index,
                    component,
                    value,
                    limit: Self::MAX_PARAM_MAGNITUDE,
                });
            }
            let shape_values = ex.shape.iter().flat_map(|p| [p.x, p.y]);
            if let Some((component, value)) = shape_values.enumerate().find(|(_, v)| !v.is_finite())
            {
                return Err(DataError::NonFinite {
                    index,
                    field: "shape",
                    component,
                    value,
                });
            }
            let mut shape_values = ex.shape.iter().flat_map(|p| [p.x, p.y]).enumerate();
            if let Some((component, value)) =
                shape_values.find(|(_, v)| v.abs() > Self::MAX_SHAPE_MAGNITUDE)
            {
                return Err(DataError::ShapeTooLarge {
                    index,
                    component,
                    value,
                    limit: Self::MAX_SHAPE_MAGNITUDE,
                });
            }
            match (image_size, ex.image.as_ref().map(RgbaImage::dimensions)) {
                (None, None) => {}
                (Some(expected), Some(found)) => {
                    if found.0 == 0 || found.1 == 0 {
                        return Err(DataError::EmptyImage { index, found });
                    }
                    if found != expected {
                        return Err(DataError::ImageSize {
                            index,
                            expected,
                            found,
                        });
                    }
                }
                (_, found) => {
                    return Err(DataError::ImagePresence {
                        index,
                        has_image: found.is_some(),
                    });
                }
            }
        }
        let parts = vec![points];
        Ok(Self { examples, parts })
    }

    /// The same examples with shapes made of parts of `points_per_part` points each, in draw
    /// order (the first part is drawn first, under the others).
    ///
    /// # Errors
    /// [`DataError::PartTotal`] when the counts do not add up to [`Self::shape_len`],
    /// [`DataError::PartTooSmall`] for a part of fewer than [`ExampleSeq::MIN_PART_POINTS`] points.
    pub fn with_parts(mut self, points_per_part: Vec<usize>) -> Result<Self, DataError> {
        if let Some((part, &found)) = points_per_part
            .iter()
            .enumerate()
            .find(|(_, n)| **n < MIN_PART_POINTS)
        {
            return Err(DataError::PartTooSmall { part, found });
        }
        let found = points_per_part
            .iter()
            .try_fold(0usize, |sum, &n| sum.checked_add(n))
            .unwrap_or(usize::MAX);
        if found != self.shape_len() {
            return Err(DataError::PartTotal {
                expected: self.shape_len(),
                found,
            });
        }
        self.parts = points_per_part;
        Ok(self)
    }

    /// Points per part, in draw order (one entry, the shape length, for a single contour).
    #[must_use]
    pub fn parts(&self) -> &[usize] {
        &self.parts
    }

    /// The range of shape points of each part, in draw order.
    pub fn part_ranges(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.parts.iter().scan(0, |start, &n| {
            let range = *start..*start + n;
            *start += n;
            Some(range)
        })
    }

    /// The examples, in order.
    #[must_use]
    pub fn examples(&self) -> &[Example] {
        &self.examples
    }

    /// Number of examples (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.examples.len()
    }

    /// Always `false`: a sequence holds at least one example.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.examples.is_empty()
    }

    /// Median parameter distance between consecutive examples, pauses (steps of at most
    /// 10⁻⁹ of the diagonal of the parameters' box, within which learning takes two
    /// parameters for one) left out: the trajectory's typical step, the unit of
    /// [`crate::RegionRule::SupportRelative`] and of the validated regions' reach. 1 when
    /// there is only one example or every step is a pause, so that a multiple of it is always a
    /// usable length.
    #[must_use]
    pub fn median_step(&self) -> f64 {
        median_step(self.examples.iter().map(|e| e.param.as_slice()))
    }

    /// Dimension `d` of every parameter vector.
    #[must_use]
    pub fn param_dim(&self) -> usize {
        self.examples[0].param.len()
    }

    /// Number of points of every shape.
    #[must_use]
    pub fn shape_len(&self) -> usize {
        self.examples[0].shape.len()
    }

    /// Size `(width, height)` of every image, or `None` when the examples carry none.
    #[must_use]
    pub fn image_size(&self) -> Option<(u32, u32)> {
        self.examples[0].image.as_ref().map(RgbaImage::dimensions)
    }

    /// Gives the examples back.
    #[must_use]
    pub fn into_examples(self) -> Vec<Example> {
        self.examples
    }
}

impl<'de> Deserialize<'de> for ExampleSeq {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        struct Raw {
            examples: Vec<Example>,
            #[serde(default)]
            parts: Option<Vec<usize>>,
        }
        let raw = Raw::deserialize(deserializer)?;
        let seq = Self::new(raw.examples).map_err(serde::de::Error::custom)?;
        match raw.parts {
            Some(parts) => seq.with_parts(parts).map_err(serde::de::Error::custom),
            None => Ok(seq),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ex(param: &[f64], n: usize) -> Example {
        Example::new(param.to_vec(), vec![DVec2::new(1.0, 2.0); n])
    }

    #[test]
    fn the_median_step_is_of_consecutive_examples_and_never_zero() {
        let seq = |params: &[[f64; 2]]| {
            ExampleSeq::new(params.iter().map(|p| ex(p, 3)).collect()).unwrap()
        };
        // Steps 5, 1, 3 (a 3-4-5 step first): the median is 3.
        let walk = seq(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0], [3.0, 8.0]]);
        assert_eq!(walk.median_step(), 3.0);
        // One example, or a figure that never moves: 1, a usable unit.
        assert_eq!(seq(&[[2.0, 2.0]]).median_step(), 1.0);
        assert_eq!(
            seq(&[[2.0, 2.0], [2.0, 2.0], [2.0, 2.0]]).median_step(),
            1.0
        );
        // A recording that pauses more often than it moves: the pauses are left out, so the
        // step is the motion's, not 0 (nor the fallback unit).
        let paused = [0.0, 0.0, 2.0, 2.0, 2.0, 4.0, 4.0, 6.0].map(|x| [x, 0.0]);
        assert_eq!(seq(&paused).median_step(), 2.0);
        // The same pauses as rounding leaves a repeated frame, up to a billionth of the
        // box's diagonal (6) off: pauses still. Farther off, they are motion.
        for (jitter, pause) in [(1e-15, true), (3e-9, true), (1.2e-8, false)] {
            let near = [
                0.0,
                jitter,
                2.0,
                2.0 + jitter,
                2.0 + 2.0 * jitter,
                4.0,
                4.0 + jitter,
                6.0,
            ];
            let step = seq(&near.map(|x| [x, 0.0])).median_step();
            if pause {
                assert!((step - 2.0).abs() <= 1e-6, "{jitter}: {step}");
            } else {
                assert!((step - jitter).abs() <= 1e-15, "{jitter}: {step}");
            }
        }
    }

    #[test]
    fn accepts_consistent_examples() {
        let seq = ExampleSeq::new(vec![ex(&[0.0, 1.0], 3), ex(&[1.0, 1.0], 3)]).unwrap();
        assert_eq!(seq.len(), 2);
        assert_eq!(seq.param_dim(), 2);
        assert_eq!(seq.shape_len(), 3);
        assert_eq!(seq.image_size(), None);
        assert_eq!(
            seq.examples()[0].shape_flat(),
            vec![1.0, 2.0, 1.0, 2.0, 1.0, 2.0]
        );
    }

    #[test]
    fn rejects_bad_examples_naming_the_field() {
        assert_eq!(ExampleSeq::new(vec![]), Err(DataError::Empty));
        assert_eq!(
            ExampleSeq::new(vec![ex(&[0.0, 1.0], 3), ex(&[1.0], 3)]),
            Err(DataError::ParamDimension {
                index: 1,
                expected: 2,
                found: 1
            })
        );
        assert_eq!(
            ExampleSeq::new(vec![ex(&[0.0], 3), ex(&[1.0], 4)]),
            Err(DataError::ShapeLength {
                index: 1,
                expected: 3,
                found: 4
            })
        );
        assert_eq!(
            ExampleSeq::new(vec![ex(&[], 3)]),
            Err(DataError::EmptyParam { index: 0 })
        );
        assert_eq!(
            ExampleSeq::new(vec![ex(&[0.0], 0)]),
            Err(DataError::EmptyShape { index: 0 })
        );
        let err = ExampleSeq::new(vec![ex(&[0.0], 2), ex(&[f64::NAN], 2)]).unwrap_err();
        assert!(matches!(
            err,
            DataError::NonFinite {
                index: 1,
                field: "param",
                component: 0,
                ..
            }
        ));
        let mut bad = ex(&[0.0], 2);
        bad.shape[1].y = f64::INFINITY;
        let err = ExampleSeq::new(vec![bad]).unwrap_err();
        assert!(matches!(
            err,
            DataError::NonFinite {
                index: 0,
                field: "shape",
                component: 3,
                ..
            }
        ));
        assert!(err.to_string().contains("shape[3]"), "{err}");
        // Finite, but beyond what the regions' geometry can square; the limit itself passes.
        let limit = ExampleSeq::MAX_PARAM_MAGNITUDE;
        assert!(ExampleSeq::new(vec![ex(&[0.0, -limit], 2)]).is_ok());
        let err = ExampleSeq::new(vec![ex(&[0.0, 0.0], 2), ex(&[1.0, 1e308], 2)]).unwrap_err();
        assert_eq!(
            err,
            DataError::ParamTooLarge {
                index: 1,
                component: 1,
                value: 1e308,
                limit
            }
        );
        assert_eq!(
            err.to_string(),
            "example 1: param[1] is 1e308, beyond ±1e150"
        );
        // So are the contours, whose squared differences the sets' errors sum.
        let limit = ExampleSeq::MAX_SHAPE_MAGNITUDE;
        let mut big = ex(&[1.0], 2);
        big.shape[0].x = -limit;
        assert!(ExampleSeq::new(vec![big.clone()]).is_ok());
        big.shape[1].y = 1e170;
        let err = ExampleSeq::new(vec![ex(&[0.0], 2), big]).unwrap_err();
        assert_eq!(
            err,
            DataError::ShapeTooLarge {
                index: 1,
                component: 3,
                value: 1e170,
                limit
            }
        );
        assert_eq!(
            err.to_string(),
            "example 1: shape[3] is 1e170, beyond ±1e150"
        );
    }

    #[test]
    fn images_must_agree() {
        let a = ex(&[0.0], 2).with_image(RgbaImage::new(4, 3));
        let b = ex(&[1.0], 2).with_image(RgbaImage::new(4, 4));
        assert_eq!(
            ExampleSeq::new(vec![a.clone(), b]),
            Err(DataError::ImageSize {
                index: 1,
                expected: (4, 3),
                found: (4, 4)
            })
        );
        assert_eq!(
            ExampleSeq::new(vec![a.clone(), ex(&[1.0], 2)]),
            Err(DataError::ImagePresence {
                index: 1,
                has_image: false
            })
        );
        let seq = ExampleSeq::new(vec![a.clone(), a]).unwrap();
        assert_eq!(seq.image_size(), Some((4, 3)));
    }

    #[test]
    fn deserializing_validates() {
        let ok: ExampleSeq =
            serde_json::from_str(r#"{"examples":[{"param":[1.0],"shape":[[0.0,1.0]]}]}"#).unwrap();
        assert_eq!(ok.examples()[0].shape[0], DVec2::new(0.0, 1.0));
        let bad = serde_json::from_str::<ExampleSeq>(
            r#"{"examples":[{"param":[1.0],"shape":[[0.0,1.0]]},{"param":[1.0,2.0],"shape":[[0.0,1.0]]}]}"#,
        );
        assert!(bad.unwrap_err().to_string().contains("example 1"));
        let parted: ExampleSeq = serde_json::from_str(
            r#"{"examples":[{"param":[1.0],"shape":[[0,0],[1,0],[0,1],[5,5],[6,5],[5,6],[6,6]]}],"parts":[3,4]}"#,
        )
        .unwrap();
        assert_eq!(parted.parts(), [3, 4]);
        let bad = serde_json::from_str::<ExampleSeq>(
            r#"{"examples":[{"param":[1.0],"shape":[[0,0],[1,0],[0,1]]}],"parts":[2,1]}"#,
        );
        assert!(bad.unwrap_err().to_string().contains("parts[0]"));
    }

    #[test]
    fn parts_split_the_shape_in_draw_order() {
        let seq = ExampleSeq::new(vec![ex(&[0.0], 10), ex(&[1.0], 10)]).unwrap();
        assert_eq!(seq.parts(), [10]);
        assert_eq!(seq.part_ranges().collect::<Vec<_>>(), vec![0..10]);
        let seq = seq.with_parts(vec![4, 6]).unwrap();
        assert_eq!(seq.part_ranges().collect::<Vec<_>>(), [0..4, 4..10]);
        let again = seq.clone().with_parts(vec![3, 3, 3]);
        assert_eq!(
            again,
            Err(DataError::PartTotal {
                expected: 10,
                found: 9
            })
        );
        assert_eq!(
            seq.clone().with_parts(vec![8, 2]),
            Err(DataError::PartTooSmall { part: 1, found: 2 })
        );
        assert_eq!(
            seq.with_parts(vec![usize::MAX, 11]),
            Err(DataError::PartTotal {
                expected: 10,
                found: usize::MAX
            })
        );
    }
}
