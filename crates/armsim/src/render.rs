//! Drawing the scene with tiny-skia: background, obstacles and the textured arm.

use std::sync::OnceLock;

use glam::DVec2;
use image::RgbaImage;
use tiny_skia::{
    Color, FillRule, FilterQuality, IntSize, Paint, Path, PathBuilder, Pattern, Pixmap, Rect,
    SpreadMode, Stroke, Transform,
};

use crate::arm::{ArmPose, Elbow};
use crate::obstacle::Obstacle;
use crate::scene::Scene;
use crate::texture::{SLEEVE_HEIGHT, SLEEVE_WIDTH, sleeve_texture};

/// The renderer's colours, straight RGBA.
mod palette {
    pub(super) const OBSTACLE_FILL: [u8; 4] = [88, 96, 112, 255];
    pub(super) const OBSTACLE_EDGE: [u8; 4] = [40, 44, 56, 255];
    pub(super) const ARM_EDGE: [u8; 4] = [30, 24, 20, 255];
    pub(super) const MAP_UP: [u8; 4] = [90, 150, 230, 56];
    pub(super) const MAP_DOWN: [u8; 4] = [235, 120, 60, 72];
    pub(super) const PATH: [u8; 4] = [20, 20, 20, 200];
}

/// Largest canvas side the renderer accepts (tiny-skia's limit is far above it).
pub const MAX_CANVAS_SIDE: u32 = 8192;

fn color(c: [u8; 4]) -> Color {
    Color::from_rgba8(c[0], c[1], c[2], c[3])
}

fn solid(c: [u8; 4]) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color(color(c));
    paint.anti_alias = true;
    paint
}

fn sleeve() -> &'static Pixmap {
    static SLEEVE: OnceLock<Pixmap> = OnceLock::new();
    SLEEVE.get_or_init(|| {
        // Opaque, so straight and premultiplied RGBA agree.
        let data = sleeve_texture().into_raw();
        match IntSize::from_wh(SLEEVE_WIDTH, SLEEVE_HEIGHT).and_then(|s| Pixmap::from_vec(data, s))
        {
            Some(p) => p,
            None => unreachable!("the sleeve texture has a fixed, valid size"),
        }
    })
}

/// A capsule around the segment (0,0)–(len,0) of radius `r`, in the link's frame.
fn capsule(len: f32, r: f32) -> Option<Path> {
    // Cubic approximation of a quarter circle.
    let k = 0.552_284_8 * r;
    let mut pb = PathBuilder::new();
    pb.move_to(0.0, -r);
    pb.line_to(len, -r);
    pb.cubic_to(len + k, -r, len + r, -k, len + r, 0.0);
    pb.cubic_to(len + r, k, len + k, r, len, r);
    pb.line_to(0.0, r);
    pb.cubic_to(-k, r, -r, k, -r, 0.0);
    pb.cubic_to(-r, -k, -k, -r, 0.0, -r);
    pb.close();
    pb.finish()
}

/// The transform from a link's frame (origin at `joint`, x along `angle_rad`) to the canvas.
fn link_transform(joint: DVec2, angle_rad: f64) -> Transform {
    let (s, c) = angle_rad.sin_cos();
    Transform::from_row(
        c as f32,
        s as f32,
        -s as f32,
        c as f32,
        joint.x as f32,
        joint.y as f32,
    )
}

impl Scene {
    /// A transparent pixmap of the scene's size.
    fn blank(&self) -> Pixmap {
        let (w, h) = self.size();
        match Pixmap::new(w, h) {
            Some(p) => p,
            None => unreachable!("scene canvases are validated to 1..={MAX_CANVAS_SIDE} px"),
        }
    }

    fn canvas(&self) -> Pixmap {
        let mut pixmap = self.blank();
        pixmap.fill(color(self.spec().background));
        pixmap
    }

    fn draw_obstacles(&self, pixmap: &mut Pixmap) {
        let fill = solid(palette::OBSTACLE_FILL);
        let edge = solid(palette::OBSTACLE_EDGE);
        let stroke = Stroke {
            width: 1.5,
            ..Stroke::default()
        };
        for obstacle in self.obstacles() {
            let (path, ts) = match *obstacle {
                Obstacle::Disc { center, radius } => (
                    PathBuilder::from_circle(center.x as f32, center.y as f32, radius as f32),
                    Transform::identity(),
                ),
                Obstacle::Rect {
                    center,
                    half_size,
                    angle_rad,
                } => (
                    Rect::from_xywh(
                        -half_size.x as f32,
                        -half_size.y as f32,
                        2.0 * half_size.x as f32,
                        2.0 * half_size.y as f32,
                    )
                    .map(PathBuilder::from_rect),
                    link_transform(center, angle_rad),
                ),
            };
            if let Some(path) = path {
                pixmap.fill_path(&path, &fill, FillRule::Winding, ts, None);
                pixmap.stroke_path(&path, &edge, &stroke, ts, None);
            }
        }
    }

    /// Draws the arm's links (`only`: that link alone, 0 the upper arm, 1 the forearm).
    fn draw_arm(&self, pixmap: &mut Pixmap, pose: &ArmPose, opacity: f32, only: Option<usize>) {
        let arm = self.arm();
        let joints = arm.forward(pose);
        let links = [
            (
                joints.shoulder,
                pose.shoulder_rad,
                arm.upper_len(),
                arm.upper_width(),
            ),
            (
                joints.elbow,
                pose.forearm_rad(),
                arm.fore_len(),
                arm.fore_width(),
            ),
        ];
        let mut edge_rgba = palette::ARM_EDGE;
        edge_rgba[3] = (f32::from(edge_rgba[3]) * opacity.clamp(0.0, 1.0)).round() as u8;
        let edge = solid(edge_rgba);
        let stroke = Stroke {
            width: 1.0,
            ..Stroke::default()
        };
        for (k, (joint, angle, len, width)) in links.into_iter().enumerate() {
            if only.is_some_and(|only| only != k) {
                continue;
            }
            let r = width / 2.0;
            let Some(path) = capsule(len as f32, r as f32) else {
                continue;
            };
            // Texture pixels -> link frame: x from -r to len + r, y from -r to r.
            let to_link = Transform::from_row(
                ((len + width) / f64::from(SLEEVE_WIDTH)) as f32,
                0.0,
                0.0,
                (width / f64::from(SLEEVE_HEIGHT)) as f32,
                -r as f32,
                -r as f32,
            );
            let paint = Paint {
                shader: Pattern::new(
                    sleeve().as_ref(),
                    SpreadMode::Pad,
                    FilterQuality::Bilinear,
                    opacity,
                    to_link,
                ),
                anti_alias: true,
                ..Paint::default()
            };
            let ts = link_transform(joint, angle);
            pixmap.fill_path(&path, &paint, FillRule::Winding, ts, None);
            pixmap.stroke_path(&path, &edge, &stroke, ts, None);
        }
    }

    /// The scene with the arm in `pose`: background, obstacles, then the arm (upper arm, then
    /// forearm on top), each link a capsule filled with the [sleeve
    /// texture](crate::sleeve_texture) under the link's rigid transform. Anti-aliased; straight
    /// RGBA; the same pixels on every run.
    #[must_use]
    pub fn render(&self, pose: &ArmPose) -> RgbaImage {
        self.render_poses(&[*pose], 1.0)
    }

    /// The arm alone in `pose`, drawn as in [`Scene::render`] on a transparent canvas: its
    /// alpha channel is the arm's silhouette, anti-aliased, as a segmentation would give it,
    /// and its colours are the arm's. Straight RGBA.
    #[must_use]
    pub fn render_cut_out(&self, pose: &ArmPose) -> RgbaImage {
        let mut pixmap = self.blank();
        self.draw_arm(&mut pixmap, pose, 1.0, None);
        to_image(pixmap)
    }

    /// Each link of the arm in `pose` drawn alone, as in [`Scene::render_cut_out`]: the upper
    /// arm, then the forearm, each whole where the other would cover it (the amodal masks of
    /// the arm's two parts, in draw order).
    #[must_use]
    pub fn render_link_cut_outs(&self, pose: &ArmPose) -> [RgbaImage; 2] {
        [0, 1].map(|link| {
            let mut pixmap = self.blank();
            self.draw_arm(&mut pixmap, pose, 1.0, Some(link));
            to_image(pixmap)
        })
    }

    /// Like [`Scene::render`] with several arms drawn in order, each at `opacity` (0..=1).
    #[must_use]
    pub fn render_poses(&self, poses: &[ArmPose], opacity: f32) -> RgbaImage {
        let mut pixmap = self.canvas();
        self.draw_obstacles(&mut pixmap);
        for pose in poses {
            self.draw_arm(&mut pixmap, pose, opacity, None);
        }
        to_image(pixmap)
    }

    /// An explanatory figure: the canvas tinted by the configuration at each hand position
    /// (blue elbow-up, orange elbow-down, untinted unreachable), the obstacles, the hand path
    /// `path` as a polyline, and the arms `poses` in order, slightly translucent.
    #[must_use]
    pub fn render_figure(&self, poses: &[ArmPose], path: &[DVec2]) -> RgbaImage {
        let mut pixmap = self.canvas();
        let (w, _) = self.size();
        let map = self.elbow_map();
        for (i, elbow) in map.iter().enumerate() {
            let Some(elbow) = elbow else { continue };
            let tint = match elbow {
                Elbow::Up => palette::MAP_UP,
                Elbow::Down => palette::MAP_DOWN,
            };
            let (x, y) = ((i as u32 % w) as f32, (i as u32 / w) as f32);
            if let Some(rect) = Rect::from_xywh(x, y, 1.0, 1.0) {
                let mut paint = solid(tint);
                paint.anti_alias = false;
                pixmap.fill_rect(rect, &paint, Transform::identity(), None);
            }
        }
        self.draw_obstacles(&mut pixmap);
        let mut pb = PathBuilder::new();
        for (i, p) in path.iter().enumerate() {
            if i == 0 {
                pb.move_to(p.x as f32, p.y as f32);
            } else {
                pb.line_to(p.x as f32, p.y as f32);
            }
        }
        if let Some(line) = pb.finish() {
            let stroke = Stroke {
                width: 1.0,
                ..Stroke::default()
            };
            pixmap.stroke_path(
                &line,
                &solid(palette::PATH),
                &stroke,
                Transform::identity(),
                None,
            );
        }
        for pose in poses {
            self.draw_arm(&mut pixmap, pose, 0.8, None);
        }
        to_image(pixmap)
    }
}

fn to_image(pixmap: Pixmap) -> RgbaImage {
    let (w, h) = (pixmap.width(), pixmap.height());
    // An opaque canvas (the scenes' own) is its straight colours already.
    let data = if exsets_core::warp::rgba_opaque(pixmap.data()) {
        pixmap.take()
    } else {
        pixmap.take_demultiplied()
    };
    match RgbaImage::from_raw(w, h, data) {
        Some(img) => img,
        None => unreachable!("a pixmap holds exactly width * height * 4 bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;

    #[test]
    fn rendering_is_deterministic_and_draws_the_arm_where_it_is() {
        let scene = Preset::Paper.scene();
        let hand = DVec2::new(170.0, 150.0);
        let c = scene.configure(hand).unwrap();
        let a = scene.render(&c.pose);
        let b = scene.render(&c.pose);
        assert_eq!(a, b);
        assert_eq!(a.dimensions(), (256, 256));
        let bg = scene.spec().background;
        // Far corner: background. Middle of the forearm: not background.
        assert_eq!(a.get_pixel(2, 2).0, bg);
        let j = scene.arm().forward(&c.pose);
        let mid = (j.elbow + j.hand) / 2.0;
        assert_ne!(a.get_pixel(mid.x as u32, mid.y as u32).0, bg);
        // The obstacle's centre is drawn in its colour.
        assert_eq!(a.get_pixel(130, 92).0, palette::OBSTACLE_FILL);
        // Anti-aliasing: some pixels are strictly between background and arm.
        let distinct: std::collections::BTreeSet<[u8; 4]> = a.pixels().map(|p| p.0).collect();
        assert!(distinct.len() > 200, "{}", distinct.len());
    }

    #[test]
    fn a_cut_out_is_the_arm_of_the_render_over_nothing() {
        let scene = Preset::Paper.scene();
        let c = scene.configure(DVec2::new(170.0, 150.0)).unwrap();
        let (cut, full) = (scene.render_cut_out(&c.pose), scene.render(&c.pose));
        assert_eq!(cut.get_pixel(2, 2)[3], 0);
        // Where the arm is opaque, the cut-out is the render's pixel.
        let opaque: Vec<(u32, u32)> = cut
            .enumerate_pixels()
            .filter(|(_, _, p)| p[3] == 255)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert!(opaque.len() > 500, "{}", opaque.len());
        assert!(
            opaque
                .iter()
                .all(|&(x, y)| cut.get_pixel(x, y) == full.get_pixel(x, y))
        );
        // The obstacle is not drawn.
        assert_eq!(cut.get_pixel(130, 92)[3], 0);
        // Each link alone: the links' pixels together are the arm's.
        let [upper, fore] = scene.render_link_cut_outs(&c.pose);
        let j = scene.arm().forward(&c.pose);
        let at = |img: &RgbaImage, p: DVec2| img.get_pixel(p.x as u32, p.y as u32)[3];
        let (mid_upper, mid_fore) = ((j.shoulder + j.elbow) / 2.0, (j.elbow + j.hand) / 2.0);
        assert_eq!((at(&upper, mid_upper), at(&upper, mid_fore)), (255, 0));
        assert_eq!((at(&fore, mid_upper), at(&fore, mid_fore)), (0, 255));
        for (x, y, p) in cut.enumerate_pixels() {
            let covered = p[3] > 0;
            assert_eq!(
                covered,
                upper.get_pixel(x, y)[3] > 0 || fore.get_pixel(x, y)[3] > 0
            );
        }
    }

    #[test]
    fn texture_follows_the_link() {
        // Render a horizontal forearm; the texture's warm end is at the elbow.
        let scene = Preset::Free.scene();
        let img = scene.render(&ArmPose::new(0.0, 0.0));
        let base = scene.arm().base();
        let y = base.y as u32;
        let near_elbow = img.get_pixel((base.x + 70.0 + 10.0) as u32, y).0;
        let near_hand = img.get_pixel((base.x + 70.0 + 50.0) as u32, y).0;
        assert!(near_elbow[0] > near_hand[0], "{near_elbow:?} {near_hand:?}");
        assert!(near_elbow[2] < near_hand[2], "{near_elbow:?} {near_hand:?}");
    }
}
