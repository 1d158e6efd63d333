//! One frame's content ([`Frame`]) and its textured arm, blended on the CPU for the GPU to warp.
//!
//! Each part's texture is the blend of the set's textures over its canonical frame, with the
//! part's mesh vertices on the synthesized contour. The blend leaves out the set's textures
//! whose weights cannot move a channel by more than [`BLEND_LEVELS`] together
//! ([`TermPruner`]): each stored channel is then within one level of the full blend's.

#[cfg(doc)]
use exsets_core::ImageModel;
use exsets_core::{
    SynthError, Synthesis,
    warp::{BlendWarper, PremulImage, TermPruner, TextureBlend},
};
use glam::DVec2;

use super::Images;
use crate::error::ViewerError;

/// One part of the textured arm of one frame: the set's texture blend and where the part's
/// mesh lands.
#[derive(Debug, Clone, PartialEq)]
pub struct PartTexture {
    /// The blend of the set's canonical textures of this part over its canonical frame
    /// ([`exsets_core::synth::ImagePart::mesh`]'s `frame()`), by [`BlendWarper::blend_into`].
    pub image: PremulImage,
    /// The part's canonical mesh vertices for the sets' contour, scene pixels.
    pub vertices: Vec<DVec2>,
}

/// The textured arm of one frame: one [`PartTexture`] per part of the figure
/// ([`ImageModel::parts`]), in draw order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameTexture {
    /// The parts, drawn first to last.
    pub parts: Vec<PartTexture>,
}

/// How armsim judges the arms of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmScore {
    /// Validity error of the sets' contour, in upper-arm lengths.
    pub error: f64,
    /// Whether the sets' contour is a physically valid arm.
    pub valid: bool,
    /// Validity error of the global network's contour, in upper-arm lengths.
    pub global_error: f64,
}

/// Everything shown for one query.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Counts the frames of this state, from 1: a new value means new content.
    pub serial: u64,
    /// The dragged point: the hand position for armsim's arm (pixels), the first two
    /// parameters for a figure of its own.
    pub hand: DVec2,
    /// The whole parameter asked: the dragged point, then the slice's coordinates.
    pub query: Vec<f64>,
    /// The example sets' answer (set, parameter used, clamping, contour).
    pub synthesis: Synthesis,
    /// The single global network's contour at the same query.
    pub global_shape: Vec<DVec2>,
    /// armsim's verdict on both arms; `None` for a figure of its own, which has no judge.
    pub score: Option<ArmScore>,
    /// The true arm's contour, when the figure is armsim's arm and the hand is reachable.
    pub truth: Option<Vec<DVec2>>,
    /// The textured arm, when the model has images.
    pub texture: Option<FrameTexture>,
}

/// How far, in levels of a channel, the textures a frame leaves out may move its blend.
const BLEND_LEVELS: f64 = 0.5;

/// Scratch of the texture blend, kept across frames.
#[derive(Debug, Default)]
pub(super) struct BlendScratch {
    textures: Vec<usize>,
    weights: Vec<f64>,
    pruner: TermPruner,
    warper: BlendWarper,
}

/// The sets' textured arm for `synthesis`: its texture blend (its set's weights at the
/// parameter used), then for each part the blend over its canonical frame and its mesh
/// vertices for the contour.
pub(super) fn textured_arm(
    images: &Images,
    synthesis: &Synthesis,
    scratch: &mut BlendScratch,
    out: &mut FrameTexture,
) -> Result<(), ViewerError> {
    let model = &images.model;
    if synthesis.set.is_none() {
        return Err(ViewerError::NoFrame);
    }
    model.texture_blend_into(synthesis, &mut scratch.textures, &mut scratch.weights)?;
    scratch
        .pruner
        .prune(&mut scratch.textures, &mut scratch.weights, BLEND_LEVELS);
    let parts = model.parts();
    out.parts.truncate(parts.len());
    while out.parts.len() < parts.len() {
        out.parts.push(PartTexture {
            image: PremulImage::new(1, 1).map_err(SynthError::from)?,
            vertices: Vec::new(),
        });
    }
    for (part, t) in parts.iter().zip(&mut out.parts) {
        let mesh = part.mesh();
        t.vertices.resize(mesh.vertex_count(), DVec2::ZERO);
        mesh.vertices_for_into(&synthesis.shape[part.points()], &mut t.vertices)
            .map_err(SynthError::from)?;
        let blend = TextureBlend::chosen(part.textures(), &scratch.textures, &scratch.weights);
        scratch
            .warper
            .blend_into(mesh, blend, &mut t.image)
            .map_err(SynthError::from)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LearnConfig;
    use crate::job::Progress;
    use crate::state::ViewerState;

    #[test]
    fn textured_frames_blend_the_sets_textures() {
        let config = LearnConfig {
            samples: 400,
            ..LearnConfig::default()
        };
        let mut v = ViewerState::build(&config, &Progress::default()).unwrap();
        let ex = &v.examples().examples()[50].param;
        v.drag_to(DVec2::new(ex[0], ex[1])).unwrap();
        let f = v.frame().unwrap();
        let texture = f.texture.as_ref().unwrap();
        let images = v.images().unwrap();
        // The arm's two parts, upper arm then forearm.
        assert_eq!(texture.parts.len(), 2);
        let (mut idx, mut w) = (Vec::new(), Vec::new());
        let s = &f.synthesis;
        images
            .texture_weights_into(s.set.unwrap(), &s.param_used, &mut idx, &mut w)
            .unwrap();
        let (mut kept, mut kept_w) = (idx.clone(), w.clone());
        TermPruner::new().prune(&mut kept, &mut kept_w, BLEND_LEVELS);
        // The frame leaves out most of the set's textures.
        assert!(
            kept.len() * 2 < idx.len(),
            "{} of {}",
            kept.len(),
            idx.len()
        );
        for (t, part) in texture.parts.iter().zip(images.parts()) {
            // Every texel is valid premultiplied RGBA, and the link is there.
            assert!(
                t.image
                    .pixels()
                    .iter()
                    .all(|p| p[..3].iter().all(|&c| c <= p[3]))
            );
            assert!(t.image.pixels().iter().filter(|p| p[3] == 255).count() > 500);
            // The mesh lands on the part's points of the synthesized contour.
            let contour = part.mesh().contour_len();
            assert_eq!(&t.vertices[..contour], &f.synthesis.shape[part.points()]);
            // The texture is the set's blend at the parameter used, of the textures that
            // matter, and within one level of the whole set's (the blend itself, single
            // textures and clamped extrapolation, is tested in exsets-core's warp::blend).
            let blend = |idx: &[usize], w: &[f64]| {
                let mut image = PremulImage::new(1, 1).unwrap();
                let terms = TextureBlend::chosen(part.textures(), idx, w);
                BlendWarper::new()
                    .blend_into(part.mesh(), terms, &mut image)
                    .unwrap();
                image
            };
            assert_eq!(t.image, blend(&kept, &kept_w));
            let whole = blend(&idx, &w);
            let worst = t
                .image
                .pixels()
                .as_flattened()
                .iter()
                .zip(whole.pixels().as_flattened())
                .map(|(&a, &b)| a.abs_diff(b))
                .max();
            assert!(worst <= Some(1), "{worst:?}");
        }
    }
}
