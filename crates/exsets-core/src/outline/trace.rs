//! [`trace`]: the outer boundary of a [`Mask`], by marching squares at a coverage level.

use glam::DVec2;

use super::{Mask, Outline, OutlineError};

/// The coverage level the boundary is traced at by default: halfway, which is exactly the
/// edge of a binary mask's pixels.
pub const LEVEL: f64 = 0.5;

/// The outline of one of the traced rings.
fn ring_outline(ring: &[contour::Pt]) -> Option<Outline> {
    let points: Vec<DVec2> = ring.iter().map(|c| DVec2::new(c.x, c.y)).collect();
    Outline::new(&points)
}

/// Where [`trace`] traces, and what it tolerates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceOptions {
    /// The coverage at which the boundary is traced, strictly between 0 and 1; [`LEVEL`] (½)
    /// by default. A binary mask gives the same outline at any level up to the interpolation
    /// (½ is its pixels' edge); for an antialiased matte, a low level (0.05, say) encloses its
    /// soft edge, where ½ cuts through it.
    pub level: f64,
    /// Regions and holes smaller than this many square pixels (specks a segmentation left)
    /// are ignored; 0 (the default) keeps every one.
    pub min_area: f64,
    /// Trace the outer boundary of a silhouette with holes (a pocket of background enclosed
    /// where a limb crosses the body) instead of refusing it. Off by default.
    pub fill_holes: bool,
}

impl Default for TraceOptions {
    /// Level ½, every region and hole counted, holes refused.
    fn default() -> Self {
        Self {
            level: LEVEL,
            min_area: 0.0,
            fill_holes: false,
        }
    }
}

/// The outer boundary of `mask` where its coverage crosses [`TraceOptions::level`], with
/// sub-pixel accuracy.
///
/// # Errors
/// [`OutlineError::Empty`], [`OutlineError::BelowMinArea`] when every region is below
/// [`TraceOptions::min_area`], [`OutlineError::Components`] for several regions,
/// [`OutlineError::Holes`] for a silhouette with holes (unless
/// [`TraceOptions::fill_holes`]), [`OutlineError::MinArea`], [`OutlineError::Level`].
pub fn trace(mask: &Mask, options: TraceOptions) -> Result<Outline, OutlineError> {
    let TraceOptions {
        level,
        min_area,
        fill_holes,
    } = options;
    if !(min_area.is_finite() && min_area >= 0.0) {
        return Err(OutlineError::MinArea(min_area));
    }
    if !(level > 0.0 && level < 1.0) {
        return Err(OutlineError::Level(level));
    }
    let builder = contour::ContourBuilder::new(mask.width as usize, mask.height as usize, true);
    // The builder's only errors are a grid of the wrong size, which `Mask` rules out, and
    // a ring it could not close; both leave nothing traced.
    let traced = builder
        .contours(&mask.coverage, &[level])
        .map_err(|_| OutlineError::Empty)?;
    let mut outer: Vec<Outline> = Vec::new();
    let mut holes = 0;
    // The largest region left out for its area, to tell an empty mask from one below it.
    let mut smaller = 0.0_f64;
    for polygon in traced.iter().flat_map(|c| c.geometry().0.iter()) {
        let Some(exterior) = ring_outline(&polygon.exterior().0) else {
            continue;
        };
        if exterior.area() < min_area {
            smaller = smaller.max(exterior.area());
            continue;
        }
        holes += polygon
            .interiors()
            .iter()
            .filter_map(|hole| ring_outline(&hole.0))
            .filter(|h| h.area() >= min_area)
            .count();
        outer.push(exterior);
    }
    match outer.len() {
        0 if smaller > 0.0 => Err(OutlineError::BelowMinArea {
            largest: smaller,
            min_area,
        }),
        0 => Err(OutlineError::Empty),
        1 if holes > 0 && !fill_holes => Err(OutlineError::Holes { count: holes }),
        1 => Ok(outer.remove(0)),
        count => Err(OutlineError::Components { count }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(min_area: f64) -> TraceOptions {
        TraceOptions {
            min_area,
            ..TraceOptions::default()
        }
    }

    /// A disc of `radius` about `centre`, with anti-aliased coverage (4 × 4 samples a pixel).
    fn disc(width: u32, height: u32, centre: DVec2, radius: f64) -> Mask {
        let coverage = (0..width * height)
            .map(|i| {
                let (x, y) = (f64::from(i % width), f64::from(i / width));
                let inside = (0..16)
                    .filter(|s| {
                        let p = DVec2::new(
                            x + (f64::from(s % 4) + 0.5) / 4.0,
                            y + (f64::from(s / 4) + 0.5) / 4.0,
                        );
                        p.distance(centre) <= radius
                    })
                    .count();
                inside as f64 / 16.0
            })
            .collect();
        Mask::new(width, height, coverage).unwrap()
    }

    fn rect(width: u32, height: u32, x: std::ops::Range<u32>, y: std::ops::Range<u32>) -> Mask {
        let coverage = (0..width * height)
            .map(|i| {
                f64::from(u8::from(
                    x.contains(&(i % width)) && y.contains(&(i / width)),
                ))
            })
            .collect();
        Mask::new(width, height, coverage).unwrap()
    }

    #[test]
    fn a_binary_rectangle_is_traced_on_its_pixel_edges() {
        let outline = trace(&rect(10, 8, 2..7, 3..5), opts(0.0)).unwrap();
        // Marching squares at ½ between 1 and 0 coverage cuts the pixel edge itself, but cuts
        // each corner pixel's corner diagonally.
        for p in outline.points() {
            let on_edge = (p.x - 2.0).abs() < 1e-9
                || (p.x - 7.0).abs() < 1e-9
                || (p.y - 3.0).abs() < 1e-9
                || (p.y - 5.0).abs() < 1e-9;
            assert!(on_edge, "{p} is on no edge of the rectangle");
        }
        assert!((outline.area() - (10.0 - 4.0 * 0.5 * 0.25)).abs() < 1e-9);
        assert!(outline.area() > 0.0);
    }

    #[test]
    fn an_anti_aliased_disc_is_traced_within_a_fifth_of_a_pixel() {
        let centre = DVec2::new(20.3, 17.8);
        let outline = trace(&disc(40, 36, centre, 11.4), opts(0.0)).unwrap();
        let mut sum = 0.0;
        for p in outline.points() {
            let err = (p.distance(centre) - 11.4).abs();
            assert!(err < 0.2, "{p}: {err} px off the circle");
            sum += err * err;
        }
        // Interpolating coverage linearly errs most where the edge is tangent to a row or a
        // column; the typical point is far closer.
        let rms = (sum / outline.points().len() as f64).sqrt();
        assert!(rms < 0.1, "{rms} px RMS");
        // A low level encloses the antialiased edge: about half a pixel farther out.
        let low = TraceOptions {
            level: 0.05,
            ..TraceOptions::default()
        };
        let outer = trace(&disc(40, 36, centre, 11.4), low).unwrap();
        let mean = |o: &Outline| {
            o.points().iter().map(|p| p.distance(centre)).sum::<f64>() / o.points().len() as f64
        };
        let grown = mean(&outer) - mean(&outline);
        assert!((0.3..0.8).contains(&grown), "{grown} px");
    }

    #[test]
    fn a_figure_touching_the_border_is_closed_along_it() {
        let outline = trace(&rect(6, 6, 0..6, 0..3), opts(0.0)).unwrap();
        // The image's edge is the figure's: the outline runs along it, cutting its corners.
        assert!(
            outline
                .points()
                .iter()
                .all(|p| (0.0..=6.0).contains(&p.x) && (0.0..=3.0).contains(&p.y))
        );
        assert!((outline.area() - 18.0).abs() < 0.6);
    }

    #[test]
    fn empty_split_and_holed_masks_are_refused() {
        assert_eq!(
            trace(&Mask::new(4, 4, vec![0.2; 16]).unwrap(), opts(0.0)),
            Err(OutlineError::Empty)
        );
        let mut two = rect(12, 6, 1..4, 1..4).coverage;
        two[2 * 12 + 8] = 1.0;
        let two = Mask::new(12, 6, two).unwrap();
        assert_eq!(
            trace(&two, opts(0.0)),
            Err(OutlineError::Components { count: 2 })
        );
        // The one-pixel speck is under a minimum area of 2 px².
        assert!(trace(&two, opts(2.0)).is_ok());
        // Every region under the minimum: not an empty mask, and said so.
        let e = trace(&two, opts(1e308)).unwrap_err();
        assert!(
            matches!(e, OutlineError::BelowMinArea { largest, min_area: 1e308 } if largest > 5.0),
            "{e:?}"
        );
        assert!(e.to_string().contains("below the minimum area"), "{e}");
        let mut ring = rect(9, 9, 1..8, 1..8).coverage;
        ring[4 * 9 + 4] = 0.0;
        let ring = Mask::new(9, 9, ring).unwrap();
        assert_eq!(
            trace(&ring, opts(0.0)),
            Err(OutlineError::Holes { count: 1 })
        );
        assert!(trace(&ring, opts(1.0)).is_ok());
        let filled = TraceOptions {
            fill_holes: true,
            ..TraceOptions::default()
        };
        assert!((trace(&ring, filled).unwrap().area() - 48.5).abs() < 1e-9);
        assert!(matches!(
            trace(&ring, opts(f64::NAN)),
            Err(OutlineError::MinArea(_))
        ));
        for level in [0.0, 1.0, f64::NAN] {
            let bad = TraceOptions {
                level,
                ..TraceOptions::default()
            };
            assert!(matches!(trace(&ring, bad), Err(OutlineError::Level(_))));
        }
    }
}
