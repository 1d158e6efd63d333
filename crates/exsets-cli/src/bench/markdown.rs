//! The benchmark report as Markdown tables.

use std::fmt::Write as _;

use super::scenes::Role;
use super::score::{ANSWERED_HAND_PX, MethodScore};
use super::{Report, SceneReport};
use crate::draw;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.digits$}"))
}

/// `text` safe in a table cell: control characters escaped as in error messages
/// ([`crate::printable`]), `|` backslashed. Method names can come from an external file.
fn cell(text: &str) -> String {
    crate::printable(text).replace('|', "\\|")
}

fn pct(v: f64) -> String {
    format!("{:.1}%", 100.0 * v)
}

/// The colour of method `name` in the scene's frontier plot, as `#rrggbb`.
fn colour_of(sc: &SceneReport, name: &str) -> String {
    let mut names: Vec<&str> = Vec::new();
    for m in sc.methods.iter().chain(&sc.sweep) {
        if !names.contains(&m.method.as_str()) {
            names.push(&m.method);
        }
    }
    let i = names.iter().position(|n| *n == name).unwrap_or(0);
    let [r, g, b, _] = draw::set_colour(i, 255);
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn methods_table(s: &mut String, sc: &SceneReport) {
    let _ = writeln!(
        s,
        "| method | answered in hull | invalid in hull | answered | valid, off | invalid | refused | val. err mean | p95 | endpoint mean (px) | p95 | unclamped | bound exceeded | bound median (px) | fit (ms) | query (µs) | sets |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for m in &sc.methods {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {:.4} | {:.4} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {} |",
            cell(&m.method),
            pct(m.answered_in_hull_fraction),
            pct(m.invalid_in_hull_fraction),
            pct(m.answered_fraction),
            pct(m.valid_off_fraction),
            pct(m.invalid_fraction),
            pct(m.refused_fraction),
            m.validity_error_mean,
            m.validity_error_p95,
            m.endpoint_error_mean_px,
            m.endpoint_error_p95_px,
            pct(m.coverage),
            m.bound_exceeded_fraction
                .map_or_else(|| "–".to_owned(), pct),
            opt(m.bound_median_px, 3),
            opt(m.fit_time_s.map(|t| t * 1e3), 1),
            opt(m.median_query_us, 1),
            m.sets.map_or_else(|| "–".to_owned(), |n| n.to_string()),
        );
    }
}

fn frontier_table(s: &mut String, sc: &SceneReport) {
    let _ = writeln!(
        s,
        "Frontier (`frontier_{}.png`: invalid up, answered in hull right; colour by method, \
         marker size by ε):\n\n| method | colour | ε | answered in hull | invalid | sets | fit (ms) |\n|---|---|---|---|---|---|---|",
        sc.name
    );
    let mut rows: Vec<&MethodScore> = sc.methods.iter().chain(&sc.sweep).collect();
    rows.sort_by(|a, b| {
        a.method.cmp(&b.method).then(
            a.epsilon
                .unwrap_or(0.0)
                .total_cmp(&b.epsilon.unwrap_or(0.0)),
        )
    });
    for m in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            cell(&m.method),
            colour_of(sc, &m.method),
            m.epsilon.map_or_else(|| "–".to_owned(), |e| e.to_string()),
            pct(m.answered_in_hull_fraction),
            pct(m.invalid_fraction),
            m.sets.map_or_else(|| "–".to_owned(), |n| n.to_string()),
            opt(m.fit_time_s.map(|t| t * 1e3), 1),
        );
    }
}

fn images_table(s: &mut String, sc: &SceneReport) {
    let Some(images) = &sc.images else {
        return;
    };
    let _ = writeln!(
        s,
        "Images (`images_{}.png`, one row per query: truth, sets (validated, ε = 1 px), global \
         RBF; canonical textures of {} texels per pixel). PSNR and SSIM over the window around \
         the true and the synthesized arm, each composited over the scene without arm:\n\n\
         | query | at | sets PSNR (dB) | sets SSIM | sets clamped | global PSNR (dB) | global SSIM |\n|---|---|---|---|---|---|---|",
        sc.name, images.texels_per_px
    );
    for row in &images.rows {
        let _ = writeln!(
            s,
            "| {} | ({:.1}, {:.1}) | {:.2} | {:.3} | {} | {:.2} | {:.3} |",
            row.kind.label(),
            row.query[0],
            row.query[1],
            row.sets.psnr_db,
            row.sets.ssim,
            if row.sets_clamped { "yes" } else { "no" },
            row.global.psnr_db,
            row.global.ssim,
        );
    }
}

/// The headline table: per scene, answered / invalid in the examples' hull for the global
/// RBF, the refusing global RBF and the default, the default over all queries, and how many
/// of its answers exceeded their bound. `bench` prints it at the end, and the report opens
/// with it.
pub(super) fn headline(r: &Report) -> String {
    let mut s = String::from(
        "| scene | examples | global RBF | global RBF refusing beyond 5 steps | **default** (sets, validated) | default, all queries | default: bound exceeded |\n|---|---|---|---|---|---|---|\n",
    );
    let pair = |a: f64, b: f64| format!("{:.1} % / {:.1} %", 100.0 * a, 100.0 * b);
    for sc in &r.scenes {
        let find = |name: &str| sc.methods.iter().find(|m| m.method == name);
        let in_hull = |m: Option<&MethodScore>| {
            m.map_or_else(
                || "–".to_owned(),
                |m| pair(m.answered_in_hull_fraction, m.invalid_in_hull_fraction),
            )
        };
        let default = find(super::DEFAULT_METHOD);
        let _ = writeln!(
            s,
            "| `{}`{} | {} | {} | {} | **{}** | {} | {} |",
            sc.name,
            if sc.role == Role::HeldOut {
                " (held out)"
            } else {
                ""
            },
            sc.examples,
            in_hull(find("global RBF")),
            in_hull(find(super::REFUSING_METHOD)),
            in_hull(default),
            default.map_or_else(
                || "–".to_owned(),
                |m| pair(m.answered_fraction, m.invalid_fraction)
            ),
            default
                .and_then(|m| m.bound_exceeded_fraction)
                .map_or_else(|| "–".to_owned(), |f| format!("{:.1} %", 100.0 * f)),
        );
    }
    s
}

pub(super) fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# exsets benchmark\n\nCommand: `{}`; rayon worker threads: {} (learning builds regions in \
         parallel, queries run on one); machine: {}.\n",
        r.command, r.threads, r.machine
    );
    let _ = writeln!(
        s,
        "A query is *answered* when the synthesized figure is valid and the hand of the nearest \
         valid arm lies within {ANSWERED_HAND_PX} px of it; *valid, off* when the figure is valid \
         but its hand is farther (clamped, or interpolated off); *invalid* otherwise; *refused* \
         when the method gives no figure (the global RBF that refuses queries farther than 5 \
         median steps between consecutive examples from every example). \"In hull\" \
         counts only the queries inside the examples' convex hull. Validity error: RMS distance \
         from the synthesized contour to the nearest valid arm, in upper-arm lengths (invalid \
         above {} or when it penetrates an obstacle). Endpoint error: distance from the query to \
         the hand of that nearest arm. Unclamped: queries answered without clamping or refusal \
         (the RBF baselines never clamp). Bound exceeded: of the answers with an error bound, those whose \
         true error (RMS distance to the true arm at the parameter used) is above it. Sets use ε = 1 px on the arm scenes, a linear kernel with an affine tail; the \
         support mode's max edge is 4 × the median step between consecutive examples.\n\n\
         The *recorded_arm* scenes are the right arm of two motion-capture recordings of one \
         person (CMU subject 141: trial 16, and trial 30 for the `recorded_arm_141_30` scenes; \
         `assets/mocap/`) drawn as its two bones' outlines in a front and a side view, asked \
         by the wrist's position in centimetres: there a figure is invalid when a \
         bone rebuilt from the two views is more than {}% off its recorded length, answered \
         when valid with its wrist within 1 cm, the validity error is the larger relative \
         length error, ε is {} cm (the contour's RMS change when a bone is that much longer is about 0.21 cm), and no bound calibration is reported (no truth is known \
         between the recorded frames).\n\n\
         Defaults were chosen on the *tuning* scenes only; the *held-out* scenes were scored \
         with those defaults and chose nothing.\n",
        armsim::VALIDITY_THRESHOLD_UPPER_ARM,
        100.0 * super::mocap::LENGTH_TOLERANCE,
        super::mocap::EPSILON_CM
    );
    let _ = writeln!(
        s,
        "Answered / invalid among the queries inside the examples' hull, at each scene's ε:\n\n{}",
        headline(r)
    );
    for role in [Role::Tuning, Role::HeldOut] {
        let title = match role {
            Role::Tuning => "Tuning scenes",
            Role::HeldOut => "Held-out scenes",
        };
        let _ = writeln!(s, "# {title}\n");
        for sc in r.scenes.iter().filter(|sc| sc.role == role) {
            let _ = writeln!(
                s,
                "## {} ({} examples, {} queries, {} inside the examples' hull, support max edge {:.1} px)\n",
                sc.name, sc.examples, sc.queries, sc.queries_in_hull, sc.support_max_edge_px
            );
            methods_table(&mut s, sc);
            let _ = writeln!(s);
            // The calibration figure is drawn only where a true figure is known.
            if sc
                .methods
                .iter()
                .any(|m| m.method == super::DEFAULT_METHOD && m.bound_exceeded_fraction.is_some())
            {
                let _ = writeln!(
                    s,
                    "Calibration (`calibration_{}.png`, sets, validated: each answer's error bound \
                 across, its true error up — the RMS distance to the true arm at the parameter \
                 used —, both in px on log axes from 0.001 to 100; red above the diagonal: the \
                 answers whose true error exceeds their bound).\n",
                    sc.name
                );
            }
            frontier_table(&mut s, sc);
            let _ = writeln!(s);
            if sc.images.is_some() {
                images_table(&mut s, sc);
                let _ = writeln!(s);
            }
        }
    }
    let _ = writeln!(
        s,
        "## Scaling of set learning (walks, ε = 1 px; paper: the paper preset's 2-D hand; rail: rail_walk_3d's 3-D parameter)\n\n| walk | examples | validity | learn (s) | sets |\n|---|---|---|---|---|"
    );
    for row in &r.scaling {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.3} | {} |",
            row.scene, row.examples, row.validity, row.learn_time_s, row.sets
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::Report;
    use super::super::report::ScalingRow;
    use super::*;

    #[test]
    fn scaling_rows_and_roles_are_written() {
        let r = Report {
            quick: true,
            command: "exsets bench --quick".to_owned(),
            scenes: Vec::new(),
            threads: 2,
            machine: "a test CPU, 2 logical CPUs".to_owned(),
            scaling: vec![ScalingRow {
                scene: "paper",
                examples: 10,
                validity: "validated".to_owned(),
                learn_time_s: 0.5,
                sets: 2,
            }],
        };
        let md = markdown(&r);
        assert!(md.contains("# Held-out scenes"), "{md}");
        assert_eq!(cell("a|b\u{1b}[31m\n"), "a\\|b\\u{1b}[31m\\u{a}");
        assert!(
            md.contains("| paper | 10 | validated | 0.500 | 2 |"),
            "{md}"
        );
        assert!(md.contains("rayon worker threads: 2"), "{md}");
    }

    /// The images table is a Markdown table: its header starts a line (text indented four
    /// spaces or more would be a code block).
    #[test]
    fn the_images_table_is_a_table() {
        use super::super::images::{ImageReport, ImageRow, Kind, Quality};
        let q = Quality {
            psnr_db: 30.0,
            ssim: 0.98,
        };
        let sc = SceneReport {
            name: "walk".to_owned(),
            role: Role::Tuning,
            examples: 1,
            queries: 1,
            queries_in_hull: 1,
            support_max_edge_px: 1.0,
            methods: Vec::new(),
            sweep: Vec::new(),
            images: Some(ImageReport {
                rows: vec![ImageRow {
                    kind: Kind::HeldOut,
                    query: [1.0, 2.0],
                    sets: q,
                    sets_clamped: false,
                    global: q,
                }],
                texels_per_px: 2,
            }),
        };
        let mut s = String::new();
        images_table(&mut s, &sc);
        let lines: Vec<&str> = s.lines().collect();
        assert!(lines[0].starts_with("Images (`images_walk.png`") && !lines[0].contains("  "));
        assert_eq!(lines[1], "");
        assert!(lines[2].starts_with("| query | at |"), "{s}");
        assert_eq!(lines[3], "|---|---|---|---|---|---|---|");
        assert_eq!(
            lines[4],
            "| held out | (1.0, 2.0) | 30.00 | 0.980 | no | 30.00 | 0.980 |"
        );
    }
}
