//! The benchmark report as Markdown tables.

use std::fmt::Write as _;

use super::Report;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.digits$}"))
}

pub(super) fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# exsets benchmark\n\nCommand: `{}`\n", r.command);
    let _ = writeln!(
        s,
        "Validity error: RMS distance from the synthesized contour to the nearest valid arm, in \
         upper-arm lengths (invalid above {} or when it penetrates an obstacle). Endpoint error: \
         distance from the query to the hand of that nearest arm (the clamping error). Coverage: \
         fraction of queries answered without clamping (the RBF baselines never clamp). Sets use \
         ε = 1 px, a linear kernel with an affine tail; the support mode's max edge is 4 × the \
         median step between consecutive examples.\n",
        armsim::VALIDITY_THRESHOLD_UPPER_ARM
    );
    for sc in &r.scenes {
        let _ = writeln!(
            s,
            "## {} ({} examples, {} queries, support max edge {:.1} px)\n",
            sc.name, sc.examples, sc.queries, sc.support_max_edge_px
        );
        let _ = writeln!(
            s,
            "| method | invalid | val. err mean | p95 | max | endpoint mean (px) | p95 | coverage | fit (ms) | query (µs) | sets |\n|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for m in &sc.methods {
            let _ = writeln!(
                s,
                "| {} | {:.1}% | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {:.1}% | {} | {} | {} |",
                m.method,
                100.0 * m.invalid_fraction,
                m.validity_error_mean,
                m.validity_error_p95,
                m.validity_error_max,
                m.endpoint_error_mean_px,
                m.endpoint_error_p95_px,
                100.0 * m.coverage,
                opt(m.fit_time_s.map(|t| t * 1e3), 1),
                opt(m.median_query_us, 1),
                m.sets.map_or_else(|| "–".to_owned(), |n| n.to_string()),
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "## ε and validity mode (paper preset, walk)\n\n| ε (px) | validity | invalid | coverage | endpoint mean (px) | sets | fit (s) |\n|---|---|---|---|---|---|---|"
    );
    for row in &r.sweep {
        let _ = writeln!(
            s,
            "| {} | {} | {:.1}% | {:.1}% | {:.2} | {} | {:.3} |",
            row.epsilon,
            row.validity,
            100.0 * row.invalid_fraction,
            100.0 * row.coverage,
            row.endpoint_error_mean_px,
            row.sets,
            row.fit_time_s
        );
    }
    let best = r
        .sweep
        .iter()
        .filter(|row| row.coverage >= 0.5)
        .min_by(|a, b| a.invalid_fraction.total_cmp(&b.invalid_fraction));
    let lowest = r
        .sweep
        .iter()
        .min_by(|a, b| a.invalid_fraction.total_cmp(&b.invalid_fraction));
    if let Some(b) = lowest {
        let _ = writeln!(
            s,
            "\nLowest invalid fraction: ε = {}, {} ({:.1}% invalid, {:.1}% coverage).",
            b.epsilon,
            b.validity,
            100.0 * b.invalid_fraction,
            100.0 * b.coverage
        );
    }
    match best {
        Some(b) => {
            let _ = writeln!(
                s,
                "Lowest invalid fraction with coverage ≥ 50%: ε = {}, {} ({:.1}% invalid, {:.1}% coverage).",
                b.epsilon,
                b.validity,
                100.0 * b.invalid_fraction,
                100.0 * b.coverage
            );
        }
        None => {
            let _ = writeln!(s, "No configuration reaches 50% coverage.");
        }
    }
    let _ = writeln!(
        s,
        "\n## Scaling of set learning (paper preset, walk, ε = 1 px, convex hull)\n\n| examples | learn (s) | sets |\n|---|---|---|"
    );
    for row in &r.scaling {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {} |",
            row.examples, row.learn_time_s, row.sets
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::{Report, ScalingRow, SweepRow};
    use super::*;

    #[test]
    fn the_best_row_respects_the_coverage_floor() {
        let row = |epsilon, invalid_fraction, coverage| SweepRow {
            epsilon,
            validity: "support".to_owned(),
            invalid_fraction,
            coverage,
            endpoint_error_mean_px: 1.0,
            sets: 3,
            fit_time_s: 0.1,
        };
        let r = Report {
            quick: true,
            command: "exsets bench --quick".to_owned(),
            scenes: Vec::new(),
            sweep: vec![row(0.5, 0.01, 0.2), row(1.0, 0.1, 0.6)],
            scaling: vec![ScalingRow {
                examples: 10,
                learn_time_s: 0.5,
                sets: 2,
            }],
        };
        let md = markdown(&r);
        assert!(md.contains("Lowest invalid fraction: ε = 0.5"), "{md}");
        assert!(md.contains("coverage ≥ 50%: ε = 1,"), "{md}");
        assert!(md.contains("| 10 | 0.500 | 2 |"), "{md}");
    }
}
