//! The viewer's colours and stroke widths, in one place.

use egui::Color32;

/// Canvas background (the scene's empty space).
pub(crate) const BACKGROUND: Color32 = Color32::from_rgb(24, 26, 30);
/// Obstacles.
pub(crate) const OBSTACLE: Color32 = Color32::from_rgb(92, 96, 108);
/// The examples' hand positions.
pub(crate) const EXAMPLE: Color32 = Color32::from_rgba_unmultiplied_const(200, 200, 210, 110);
/// Every set's valid region, faint.
pub(crate) const REGION: Color32 = Color32::from_rgba_unmultiplied_const(90, 140, 220, 18);
/// The active set's valid region.
pub(crate) const ACTIVE_REGION: Color32 = Color32::from_rgba_unmultiplied_const(255, 190, 60, 70);
/// The active set's region outline and members.
pub(crate) const ACTIVE_EDGE: Color32 = Color32::from_rgb(255, 190, 60);
/// Adjacency lines between sets' median parameters.
pub(crate) const ADJACENCY: Color32 = Color32::from_rgba_unmultiplied_const(120, 220, 160, 90);
/// The example sets' synthesized arm, filled.
pub(crate) const SYNTH_FILL: Color32 = Color32::from_rgba_unmultiplied_const(235, 110, 90, 170);
/// The example sets' synthesized arm, outline.
pub(crate) const SYNTH_EDGE: Color32 = Color32::from_rgb(250, 140, 120);
/// The true arm's outline.
pub(crate) const TRUTH: Color32 = Color32::from_rgb(240, 240, 240);
/// What a canvas is for, in its corner.
pub(crate) const HINT: Color32 = Color32::from_rgba_unmultiplied_const(200, 200, 210, 150);
/// The single global RBF network's outline.
pub(crate) const GLOBAL: Color32 = Color32::from_rgb(170, 110, 240);
/// The dragged hand and, when clamped, the line to the parameter used.
pub(crate) const HAND: Color32 = Color32::from_rgb(255, 255, 255);
/// The clamped parameter actually used.
pub(crate) const CLAMPED: Color32 = Color32::from_rgb(255, 80, 80);
/// An invalid (colliding or broken) arm in the side panel.
pub(crate) const INVALID_TEXT: Color32 = Color32::from_rgb(255, 110, 110);

/// The parameter plane's frame and ticks.
pub(crate) const AXIS: Color32 = Color32::from_rgb(110, 114, 126);
/// The parameter plane's tick values and axis names.
pub(crate) const AXIS_TEXT: Color32 = Color32::from_rgb(170, 174, 186);
/// The figure pane's frame: the examples' images, or the bounds of their contours.
pub(crate) const FIGURE_FRAME: Color32 = Color32::from_rgb(40, 43, 50);

/// Outline width, points.
pub(crate) const OUTLINE_WIDTH: f32 = 1.5;
/// Example dot radius, points.
pub(crate) const EXAMPLE_RADIUS: f32 = 1.2;
/// Dot radius for a region without area (segments or points), points.
pub(crate) const DEGENERATE_RADIUS: f32 = 2.0;

/// The bound layer's colour for a bound of `ratio` times ε: green at ε / 4 and below, through
/// yellow at ε, to red from 4 ε (the ramp is linear in the logarithm), translucent.
pub(crate) fn bound_colour(ratio: f64) -> Color32 {
    // 0 at ε / 4, ½ at ε, 1 at 4 ε.
    let t = if ratio > 0.0 {
        ((ratio.log2() + 2.0) / 4.0).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (green, yellow, red) = (
        [60.0, 190.0, 90.0],
        [235.0, 205.0, 60.0],
        [225.0, 60.0, 50.0],
    );
    let (from, to, s) = if t < 0.5 {
        (green, yellow, 2.0 * t)
    } else {
        (yellow, red, 2.0 * t - 1.0)
    };
    let c = |k: usize| (from[k] + (to[k] - from[k]) * s).round() as u8;
    Color32::from_rgba_unmultiplied(c(0), c(1), c(2), 110)
}
