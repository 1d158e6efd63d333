//! Held-out scenes from recorded human motion: an arm of a public motion-capture recording
//! (`assets/mocap/`, two trials), drawn as the outlines of its two bones in a front and a side
//! view.
//!
//! The parameter is the wrist's position in centimetres, in the frame of the arm's clavicle:
//! `(x, z)`, the horizontal plane (the wrist's height is free, as a person's is), or
//! `(x, y, z)`. The shoulder stays put in that frame, so every pose is the recording's upper
//! arm and forearm, of the recording's own constant lengths. A synthesized figure is judged by
//! rebuilding the three joints from its two views: it is valid when both bones are within
//! [`LENGTH_TOLERANCE`] of their recorded lengths. No other truth is known between the
//! recorded frames, so these scenes report no bound calibration.

use anyhow::{Context, Result, bail, ensure};
use exsets_core::{Example, ExampleSeq, region::Hull};
use glam::{DVec2, DVec3};

use super::score::{Judge, Queries, Verdict, percentile};

/// A recorded trial's extract: per kept frame, each arm's shoulder, elbow and wrist (see
/// `scripts/mocap_extract.py`, which wrote it, and `assets/mocap/README.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Recording {
    /// The trial, as the database numbers it: `subject_trial`.
    pub(crate) trial: &'static str,
    text: &'static str,
}

/// CMU subject 141, trial 16: 299 frames.
pub(crate) const TRIAL_141_16: Recording = Recording {
    trial: "141_16",
    text: include_str!("../../../../assets/mocap/cmu_141_16_arms.csv"),
};

/// CMU subject 141, trial 30: 721 frames of the same person, a longer motion.
pub(crate) const TRIAL_141_30: Recording = Recording {
    trial: "141_30",
    text: include_str!("../../../../assets/mocap/cmu_141_30_arms.csv"),
};

/// Every recording the bench holds.
#[cfg(test)]
const RECORDINGS: [Recording; 2] = [TRIAL_141_16, TRIAL_141_30];

/// A figure is invalid when a bone rebuilt from its outlines is off its recorded length by
/// more than this fraction.
pub(crate) const LENGTH_TOLERANCE: f64 = 0.03;

/// The scenes' ε, centimetres: just below their validity threshold, the RMS change of the
/// contour when a bone is [`LENGTH_TOLERANCE`] longer (a test measures it over the frames).
pub(crate) const EPSILON_CM: f64 = 0.2;

/// A query is answered when the rebuilt wrist lies within this distance of it, centimetres.
const ANSWERED_CM: f64 = 1.0;

/// Points along each side of a bone's outline.
const SIDE_POINTS: usize = 8;

/// The bones' widths, centimetres: upper arm, forearm.
const WIDTHS: [f64; 2] = [10.0, 8.0];

/// Where the side view is drawn, beside the front view, centimetres along x.
const SIDE_VIEW_OFFSET: f64 = 100.0;

/// The columns of the arm the scenes use: the right, which reaches about; trial 16's left arm
/// stays within a few centimetres.
const ARM: &str = "right_";

/// One recorded pose: shoulder, elbow, wrist.
type Pose = [DVec3; 3];

/// An arm of the recording and the parameter it is asked by.
#[derive(Debug, Clone)]
pub(crate) struct Recorded {
    poses: Vec<Pose>,
    /// Upper arm and forearm, centimetres: the medians over the recording.
    lengths: [f64; 2],
    /// 2: the wrist's `(x, z)`; 3: `(x, y, z)`.
    dims: usize,
}

/// The views: front `(x, y)` looking along z, side `(z, y)` looking along x, drawn beside it.
const VIEWS: [View; 2] = [View::Front, View::Side];

#[derive(Debug, Clone, Copy)]
enum View {
    Front,
    Side,
}

impl View {
    fn project(self, p: DVec3) -> DVec2 {
        match self {
            Self::Front => DVec2::new(p.x, p.y),
            Self::Side => DVec2::new(p.z + SIDE_VIEW_OFFSET, p.y),
        }
    }

    /// The direction the view looks along.
    fn axis(self) -> DVec3 {
        match self {
            Self::Front => DVec3::Z,
            Self::Side => DVec3::X,
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    percentile(&v, 0.5)
}

/// Parses the extract's rows for the arm whose columns start with `prefix`.
fn poses(text: &str, prefix: &str) -> Result<Vec<Pose>> {
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().context("the recording is empty")?;
    let columns: Vec<&str> = header.split(',').collect();
    let first = columns
        .iter()
        .position(|c| c.starts_with(prefix))
        .context("the recording has no such arm")?;
    let mut out = Vec::new();
    for (i, line) in lines {
        let values: Vec<f64> = line
            .split(',')
            .map(str::parse)
            .collect::<Result<_, _>>()
            .with_context(|| format!("recording line {}", i + 1))?;
        ensure!(
            values.len() == columns.len() && values.iter().all(|v| v.is_finite()),
            "recording line {}: {} fields, {} expected",
            i + 1,
            values.len(),
            columns.len()
        );
        let p = |k: usize| DVec3::from_slice(&values[first + 3 * k..first + 3 * k + 3]);
        out.push([p(0), p(1), p(2)]);
    }
    Ok(out)
}

/// The outline of bone `a → b` of width `width` in `view`: one side from `a` to `b`, the
/// other back. Its width is the bone's width times the part of its length the view sees (a
/// flat band), so that the outline changes continuously as the bone turns towards the
/// viewer.
fn bone_outline(view: View, (a, b): (DVec3, DVec3), width: f64, out: &mut Vec<DVec2>) {
    let d = b - a;
    let across = d.cross(view.axis()) * (0.5 * width / d.length().max(1e-9));
    let (pa, pb) = (view.project(a), view.project(b));
    let n = view.project(a + across) - pa;
    let at = |i: usize| pa + (pb - pa) * (i as f64 / (SIDE_POINTS - 1) as f64);
    out.extend((0..SIDE_POINTS).map(|i| at(i) + n));
    out.extend((0..SIDE_POINTS).rev().map(|i| at(i) - n));
}

/// The figure's contour: per view, the upper arm's outline then the forearm's.
fn contour(pose: &Pose) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(4 * 2 * SIDE_POINTS);
    for view in VIEWS {
        bone_outline(view, (pose[0], pose[1]), WIDTHS[0], &mut out);
        bone_outline(view, (pose[1], pose[2]), WIDTHS[1], &mut out);
    }
    out
}

/// The bone ends an outline of [`bone_outline`] shows: the middles of its end rows.
fn bone_ends(outline: &[DVec2]) -> (DVec2, DVec2) {
    let k = SIDE_POINTS;
    (
        0.5 * (outline[0] + outline[2 * k - 1]),
        0.5 * (outline[k - 1] + outline[k]),
    )
}

/// The shoulder, elbow and wrist a contour shows, rebuilt from its two views: x from the
/// front, z from the side, y their mean.
fn rebuild(shape: &[DVec2]) -> Result<Pose> {
    let bone = 2 * SIDE_POINTS;
    ensure!(
        shape.len() == 4 * bone && shape.iter().all(|p| p.is_finite()),
        "a recorded-arm contour has {} finite points, {} expected",
        shape.len(),
        4 * bone
    );
    // Per view: shoulder, elbow (the mean of its two bones' ends), wrist.
    let joints = |first: usize| {
        let (s, e1) = bone_ends(&shape[first..first + bone]);
        let (e2, w) = bone_ends(&shape[first + bone..first + 2 * bone]);
        [s, 0.5 * (e1 + e2), w]
    };
    let (front, side) = (joints(0), joints(2 * bone));
    Ok(std::array::from_fn(|k| {
        DVec3::new(
            front[k].x,
            0.5 * (front[k].y + side[k].y),
            side[k].x - SIDE_VIEW_OFFSET,
        )
    }))
}

impl Recorded {
    /// The arm of `recording`, asked by the wrist's position in `dims` (2 or 3) coordinates.
    pub(crate) fn new(recording: Recording, dims: usize) -> Result<Self> {
        if !(dims == 2 || dims == 3) {
            bail!("a recorded arm has a 2-D or a 3-D parameter, not {dims}-D");
        }
        let poses =
            poses(recording.text, ARM).with_context(|| format!("recording {}", recording.trial))?;
        ensure!(poses.len() >= 8, "the recording has {} frames", poses.len());
        let bone = |k: usize| median(poses.iter().map(|p| p[k].distance(p[k + 1])).collect());
        Ok(Self {
            lengths: [bone(0), bone(1)],
            poses,
            dims,
        })
    }

    /// The parameter of a wrist position.
    fn param(&self, wrist: DVec3) -> Vec<f64> {
        if self.dims == 2 {
            vec![wrist.x, wrist.z]
        } else {
            vec![wrist.x, wrist.y, wrist.z]
        }
    }

    /// The recording's frames as examples, in recorded order (pauses and repeats included).
    pub(crate) fn examples(&self) -> Result<ExampleSeq> {
        let examples = self
            .poses
            .iter()
            .map(|p| Example::new(self.param(p[2]), contour(p)))
            .collect();
        Ok(ExampleSeq::new(examples)?.with_parts(vec![2 * SIDE_POINTS; 4])?)
    }

    /// The parameters of a grid (`side` per axis in 2-D, half that in 3-D) over the
    /// examples' box, widened by a tenth of its size on every side, where an arm of the
    /// recorded lengths can put its wrist; and which lie inside the examples' hull.
    pub(crate) fn queries(&self, seq: &ExampleSeq, side: usize) -> Result<Queries> {
        let points: Vec<&[f64]> = seq.examples().iter().map(|e| e.param.as_slice()).collect();
        let mut lo = vec![f64::INFINITY; self.dims];
        let mut hi = vec![f64::NEG_INFINITY; self.dims];
        for p in &points {
            for k in 0..self.dims {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        for k in 0..self.dims {
            let pad = 0.1 * (hi[k] - lo[k]);
            (lo[k], hi[k]) = (lo[k] - pad, hi[k] + pad);
        }
        let n = if self.dims == 2 { side } else { side / 2 }.max(2);
        let shoulder = self.param(self.poses[0][0]);
        let [upper, fore] = self.lengths;
        let reachable = |q: &[f64]| {
            let d = q.iter().zip(&shoulder).map(|(a, b)| (a - b).powi(2));
            let d = d.sum::<f64>().sqrt();
            // In 2-D the wrist's height is free: any horizontal distance up to full stretch.
            d <= upper + fore && (self.dims == 2 || d >= (upper - fore).abs())
        };
        let mut params = Vec::new();
        let total = n.pow(self.dims as u32);
        for i in 0..total {
            let mut rest = i;
            let q: Vec<f64> = (0..self.dims)
                .map(|k| {
                    let j = rest % n;
                    rest /= n;
                    lo[k] + (hi[k] - lo[k]) * j as f64 / (n - 1) as f64
                })
                .collect();
            if reachable(&q) {
                params.push(q);
            }
        }
        let hull = Hull::try_new(&points)?;
        let in_hull = params.iter().map(|q| hull.contains(q)).collect();
        Ok(Queries { params, in_hull })
    }
}

impl Judge for Recorded {
    /// Valid when both bones rebuilt from the two views are within [`LENGTH_TOLERANCE`] of
    /// their recorded lengths; the error reported is the larger relative length error, and
    /// the offset is the rebuilt wrist's distance from `q` in the parameter (centimetres).
    fn judge(&self, q: &[f64], shape: &[DVec2]) -> Result<Verdict> {
        let pose = rebuild(shape)?;
        let error = (0..2)
            .map(|k| (pose[k].distance(pose[k + 1]) / self.lengths[k] - 1.0).abs())
            .fold(0.0, f64::max);
        let off = self
            .param(pose[2])
            .iter()
            .zip(q)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        Ok(Verdict {
            valid: error <= LENGTH_TOLERANCE,
            rms_upper_arm: error,
            off_px: off,
        })
    }

    fn answered_within(&self) -> f64 {
        ANSWERED_CM
    }

    /// Unknown: between the recorded frames no true arm is known.
    fn true_error_px(&self, _p: &[f64], _shape: &[DVec2]) -> Result<Option<f64>> {
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The validity check against what it must tell apart: every recorded frame is a valid
    /// arm with its wrist where its parameter says, and blends of frames far apart in the
    /// recording, whose elbows differ, are not.
    #[test]
    fn recorded_frames_are_valid_and_blends_of_distant_frames_are_not() {
        for recording in RECORDINGS {
            let arm = Recorded::new(recording, 2).unwrap();
            let seq = arm.examples().unwrap();
            for e in seq.examples() {
                let v = arm.judge(&e.param, &e.shape).unwrap();
                assert!(
                    v.valid && v.rms_upper_arm < 1e-3 && v.off_px < 1e-6,
                    "{v:?}"
                );
            }
            // Pairs of frames whose elbows are far apart: their halfway blend shortens a bone.
            let poses = &arm.poses;
            let mut invalid = 0;
            let mut pairs = 0;
            for (i, a) in poses.iter().enumerate().step_by(7) {
                for b in poses.iter().skip(i + 1).step_by(11) {
                    if a[1].distance(b[1]) < arm.lengths[0] {
                        continue;
                    }
                    pairs += 1;
                    let (ca, cb) = (contour(a), contour(b));
                    let blend: Vec<DVec2> =
                        ca.iter().zip(&cb).map(|(p, q)| 0.5 * (*p + *q)).collect();
                    let q = arm.param(0.5 * (a[2] + b[2]));
                    invalid += usize::from(!arm.judge(&q, &blend).unwrap().valid);
                }
            }
            assert!(pairs > 20, "{}: {pairs}", recording.trial);
            assert_eq!(invalid, pairs, "{}", recording.trial);
        }
    }

    /// ε sits just below the validity threshold: the median, over the recorded frames, of
    /// the contour's RMS change when the forearm (the shorter bone) is 3 % longer.
    #[test]
    fn epsilon_is_just_below_the_validity_threshold() {
        for recording in RECORDINGS {
            let arm = Recorded::new(recording, 2).unwrap();
            let changes = arm
                .poses
                .iter()
                .map(|p| {
                    let longer = [p[0], p[1], p[1] + (p[2] - p[1]) * (1.0 + LENGTH_TOLERANCE)];
                    let (a, b) = (contour(p), contour(&longer));
                    let squares: f64 = a.iter().zip(&b).map(|(x, y)| x.distance_squared(*y)).sum();
                    (squares / a.len() as f64).sqrt()
                })
                .collect();
            let threshold = median(changes);
            assert!(
                (0.8 * threshold..threshold).contains(&EPSILON_CM),
                "{}: {threshold}",
                recording.trial
            );
        }
    }

    /// The default answers every query of the 2-D scene with a valid arm where it clamps,
    /// at a parameter its set vouches for within ε by its leave-outs (or at one of its
    /// centres), with a bound that says at least that.
    #[test]
    fn clamped_answers_are_vouched_for_and_valid() {
        use exsets_core::{LearnParams, SetModel, Synthesizer, learn_trajectory};
        for recording in RECORDINGS {
            let arm = Recorded::new(recording, 2).unwrap();
            let seq = arm.examples().unwrap();
            let learned = learn_trajectory(&seq, LearnParams::new(EPSILON_CM)).unwrap();
            let model = SetModel::new(&seq, &learned).unwrap();
            let queries = arm.queries(&seq, 24).unwrap();
            let mut clamped = 0;
            for q in &queries.params {
                let s = model.synthesize(q).unwrap();
                if !s.clamped {
                    continue;
                }
                clamped += 1;
                let set = s.set.unwrap();
                let vouched = model.leave_out_bound_at(set, &s.param_used);
                let at_centre = vouched <= model.bound(set).floor();
                assert!(vouched <= EPSILON_CM * (1.0 + 1e-9) || at_centre, "{s:?}");
                assert!(vouched <= s.bound.unwrap(), "{s:?}");
                assert!(model.region(set).contains(&s.param_used));
                assert!(arm.judge(q, &s.shape).unwrap().valid, "{q:?}");
            }
            let trial = recording.trial;
            assert!(clamped > queries.params.len() / 2, "{trial}: {clamped}");
        }
    }

    #[test]
    fn outlines_rebuild_the_pose_they_were_drawn_from() {
        let pose = [
            DVec3::new(-18.0, 0.0, 0.0),
            DVec3::new(-30.0, -24.0, 8.0),
            DVec3::new(-26.0, -40.0, 30.0),
        ];
        let back = rebuild(&contour(&pose)).unwrap();
        for (a, b) in pose.iter().zip(back) {
            assert!(a.distance(b) < 1e-12, "{a} {b}");
        }
        assert!(rebuild(&contour(&pose)[1..]).is_err());
    }

    #[test]
    fn queries_are_reachable_and_some_lie_outside_the_hull() {
        for (recording, dims) in RECORDINGS.into_iter().flat_map(|r| [(r, 2), (r, 3)]) {
            let arm = Recorded::new(recording, dims).unwrap();
            let seq = arm.examples().unwrap();
            let q = arm.queries(&seq, 20).unwrap();
            assert!(q.params.iter().all(|p| p.len() == dims));
            let inside = q.in_hull_count();
            assert!(
                inside > 0 && inside < q.params.len(),
                "{inside} of {}",
                q.params.len()
            );
        }
    }
}
