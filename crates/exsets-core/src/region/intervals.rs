//! The 1-D support region: a union of closed intervals (crate-private).

/// Disjoint closed intervals, ascending: consecutive sorted members with a gap `≤ max_edge`
/// share an interval; a member with no such neighbour is a zero-length interval.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Intervals {
    runs: Vec<[f64; 2]>,
}

impl Intervals {
    pub(crate) fn build(values: &[f64], max_edge: f64) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let mut runs: Vec<[f64; 2]> = Vec::new();
        for x in v {
            match runs.last_mut() {
                Some(r) if x - r[1] <= max_edge => r[1] = x,
                _ => runs.push([x, x]),
            }
        }
        Self { runs }
    }

    pub(crate) fn runs(&self) -> &[[f64; 2]] {
        &self.runs
    }

    /// Total length.
    pub(crate) fn length(&self) -> f64 {
        self.runs.iter().map(|r| r[1] - r[0]).sum()
    }

    /// Nearest point of the union to `x` and its distance (NaN gives NaN).
    pub(crate) fn nearest(&self, x: f64) -> (f64, f64) {
        // First run starting after x; the nearest is it or the one before.
        let i = self.runs.partition_point(|r| r[0] <= x);
        let mut best = (f64::NAN, f64::INFINITY);
        for r in self.runs[i.saturating_sub(1)..(i + 1).min(self.runs.len())].iter() {
            let c = x.clamp(r[0], r[1]);
            let d = (x - c).abs();
            if d < best.1 {
                best = (c, d);
            }
        }
        if x.is_nan() {
            (f64::NAN, f64::NAN)
        } else {
            best
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_runs() {
        let iv = Intervals::build(&[5.0, 0.0, 1.0, 2.0, 10.0, 11.5], 1.5);
        assert_eq!(iv.runs(), &[[0.0, 2.0], [5.0, 5.0], [10.0, 11.5]]);
        assert!((iv.length() - 3.5).abs() < 1e-12);
        assert_eq!(iv.nearest(1.5), (1.5, 0.0));
        assert_eq!(iv.nearest(3.0), (2.0, 1.0));
        assert_eq!(iv.nearest(4.0), (5.0, 1.0));
        assert_eq!(iv.nearest(-1.0), (0.0, 1.0));
        assert_eq!(iv.nearest(20.0), (11.5, 8.5));
        assert!(iv.nearest(f64::NAN).1.is_nan());
    }
}
