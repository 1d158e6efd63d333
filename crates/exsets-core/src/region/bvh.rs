//! A bounding-volume hierarchy over items' axis-aligned boxes (crate-private), for the nearest
//! item to a query: the boundary primitives of a planar or 3-D region (edges or faces, and lone
//! points).
//!
//! The tree splits the items at the median of their boxes' centres along the longest axis of
//! those centres' spread, down to leaves of at most [`LEAF`] items. A search descends into
//! the nearer child first and skips every node whose box lies farther than the best so far,
//! so a query far from the items measures those facing it only, and one near them the few
//! around it.
//!
//! Exactness: a node's box is the exact union (componentwise minimum and maximum) of its
//! items' boxes, grown by a margin far above rounding error, and a box's squared distance
//! ([`box_dist2`]) is monotone in the box, so no node is skipped whose items' boxes a scan
//! would still have to look at, nor one holding an item whose computed nearest point strays
//! from its box by rounding.

/// Most items per leaf.
const LEAF: usize = 8;

/// The nodes' margin, relative to the largest coordinate of the items' boxes (rounding error
/// is ~1e-16 of it).
const MARGIN_REL: f64 = 1e-9;

/// An axis-aligned box in `D` dimensions, `[min, max]`.
pub(crate) type Aabb<const D: usize> = [[f64; D]; 2];

/// Squared distance from `q` to box `b` (0 inside).
#[inline]
pub(crate) fn box_dist2<const D: usize>(b: &Aabb<D>, q: [f64; D]) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        let d = (b[0][k] - q[k]).max(q[k] - b[1][k]).max(0.0);
        s += d * d;
    }
    s
}

/// A node: a leaf holds `items[first..first + count]`; an inner node (`count == 0`) has its
/// first child right after it and its second at `first`.
#[derive(Debug, Clone, PartialEq)]
struct Node<const D: usize> {
    bbox: Aabb<D>,
    first: usize,
    count: usize,
}

/// The hierarchy over items `0..n`, given by their boxes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Bvh<const D: usize> {
    /// Depth first, the root at 0; empty when there are no items.
    nodes: Vec<Node<D>>,
    /// The items in leaf order.
    items: Vec<usize>,
}

impl<const D: usize> Bvh<D> {
    /// The hierarchy over `boxes` (item `k` has box `boxes[k]`, finite).
    pub(crate) fn new(boxes: &[Aabb<D>]) -> Self {
        let size = boxes
            .iter()
            .flatten()
            .flatten()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let margin = MARGIN_REL * size;
        let mut items: Vec<usize> = (0..boxes.len()).collect();
        let centre = |k: usize| -> [f64; D] {
            let b = &boxes[k];
            std::array::from_fn(|a| 0.5 * (b[0][a] + b[1][a]))
        };
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF + 1);
        if !boxes.is_empty() {
            // (range of `items`, index of the parent whose second child this is)
            let mut todo = vec![(0..items.len(), None::<usize>)];
            while let Some((range, parent)) = todo.pop() {
                let index = nodes.len();
                if let Some(p) = parent {
                    let slot: &mut Node<D> = &mut nodes[p];
                    slot.first = index;
                }
                let part = &mut items[range.clone()];
                let mut bbox = [[f64::INFINITY; D], [f64::NEG_INFINITY; D]];
                let mut spread = [[f64::INFINITY; D], [f64::NEG_INFINITY; D]];
                for &k in part.iter() {
                    let (b, c) = (&boxes[k], centre(k));
                    for a in 0..D {
                        bbox[0][a] = bbox[0][a].min(b[0][a] - margin);
                        bbox[1][a] = bbox[1][a].max(b[1][a] + margin);
                        spread[0][a] = spread[0][a].min(c[a]);
                        spread[1][a] = spread[1][a].max(c[a]);
                    }
                }
                if part.len() <= LEAF {
                    nodes.push(Node {
                        bbox,
                        first: range.start,
                        count: part.len(),
                    });
                    continue;
                }
                let axis = (0..D)
                    .max_by(|&a, &b| {
                        (spread[1][a] - spread[0][a]).total_cmp(&(spread[1][b] - spread[0][b]))
                    })
                    .unwrap_or(0);
                let mid = part.len() / 2;
                part.select_nth_unstable_by(mid, |&i, &j| {
                    centre(i)[axis].total_cmp(&centre(j)[axis]).then(i.cmp(&j))
                });
                nodes.push(Node {
                    bbox,
                    first: 0,
                    count: 0,
                });
                let split = range.start + mid;
                // The first child is built next (right after its parent), the second after it.
                todo.push((split..range.end, Some(index)));
                todo.push((range.start..split, None));
            }
        }
        Self { nodes, items }
    }

    /// The items in leaf order: a search offers positions in this list, so a caller that
    /// stores its items' data in this order reads it sequentially.
    pub(crate) fn order(&self) -> &[usize] {
        &self.items
    }

    /// Offers `visit` every item whose box may lie within the limit, nearer subtrees first,
    /// by its position in [`Self::order`]; `visit(position)` returns the new squared limit
    /// (the best distance so far, or the old limit; a negative one ends the search).
    ///
    /// Every item whose box is within `limit2` as it stands when its subtree is reached is
    /// offered once; a subtree whose box lies farther is skipped. Items farther than the
    /// limit may be offered too, and `visit` must test them itself.
    #[inline]
    pub(crate) fn search(&self, q: [f64; D], mut limit2: f64, mut visit: impl FnMut(usize) -> f64) {
        let Some(root) = self.nodes.first() else {
            return;
        };
        let root_d2 = box_dist2(&root.bbox, q);
        if root_d2 > limit2 {
            return;
        }
        // At most one pending sibling per level: the median split halves the items at each
        // level, so a path has fewer than 64 inner nodes.
        let mut stack = [(0_usize, 0.0_f64); 64];
        let mut top = 0;
        let mut current = (0_usize, root_d2);
        loop {
            let (index, d2) = current;
            let node = &self.nodes[index];
            let mut descend = None;
            if d2 <= limit2 {
                if node.count > 0 {
                    for position in node.first..node.first + node.count {
                        limit2 = visit(position);
                        if limit2 < 0.0 {
                            return;
                        }
                    }
                } else {
                    descend = Some(index);
                }
            }
            if let Some(index) = descend {
                let (a, b) = (index + 1, node.first);
                let da = box_dist2(&self.nodes[a].bbox, q);
                let db = box_dist2(&self.nodes[b].bbox, q);
                let (near, far) = if db < da {
                    ((b, db), (a, da))
                } else {
                    ((a, da), (b, db))
                };
                if near.1 <= limit2 {
                    if far.1 <= limit2 {
                        stack[top] = far;
                        top += 1;
                    }
                    current = near;
                    continue;
                }
            }
            if top == 0 {
                return;
            }
            top -= 1;
            current = stack[top];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random boxes in 3-D, some degenerate (points).
    fn boxes(n: usize, seed: u64) -> Vec<Aabb<3>> {
        let mut rng = crate::rng::SplitMix64::new(seed);
        (0..n)
            .map(|i| {
                let lo: [f64; 3] = std::array::from_fn(|_| rng.uniform() * 10.0);
                let size = if i % 5 == 0 { 0.0 } else { rng.uniform() };
                [lo, lo.map(|v| v + size * rng.uniform())]
            })
            .collect()
    }

    #[test]
    fn every_item_within_the_limit_is_offered_once() {
        for n in [0, 1, 3, 4, 5, 17, 200, 1000] {
            let b = boxes(n, n as u64 + 1);
            let bvh = Bvh::new(&b);
            let mut items = bvh.items.clone();
            items.sort_unstable();
            assert_eq!(items, (0..n).collect::<Vec<_>>());
            let mut rng = crate::rng::SplitMix64::new(7);
            for _ in 0..50 {
                let q: [f64; 3] = std::array::from_fn(|_| rng.uniform() * 14.0 - 2.0);
                let limit2 = rng.uniform() * 20.0;
                let mut offered = vec![0; n];
                bvh.search(q, limit2, |position| {
                    offered[bvh.order()[position]] += 1;
                    limit2
                });
                for (k, bk) in b.iter().enumerate() {
                    assert!(offered[k] <= 1, "item {k} offered twice");
                    if box_dist2(bk, q) <= limit2 {
                        assert_eq!(offered[k], 1, "item {k} within the limit was skipped");
                    }
                }
                if n >= 200 {
                    // A tight limit prunes: not everything is offered.
                    assert!(offered.iter().sum::<usize>() < n, "no pruning at {q:?}");
                }
            }
        }
    }

    #[test]
    fn the_nearest_box_is_found_as_by_a_scan() {
        let b = boxes(500, 3);
        let bvh = Bvh::new(&b);
        let mut rng = crate::rng::SplitMix64::new(11);
        for _ in 0..200 {
            let q: [f64; 3] = std::array::from_fn(|_| rng.uniform() * 30.0 - 10.0);
            let mut best = (f64::INFINITY, usize::MAX);
            bvh.search(q, f64::INFINITY, |position| {
                let k = bvh.order()[position];
                let d2 = box_dist2(&b[k], q);
                if d2 < best.0 || (d2 == best.0 && k > best.1) {
                    best = (d2, k);
                }
                best.0
            });
            let scan = b
                .iter()
                .enumerate()
                .fold((f64::INFINITY, usize::MAX), |m, (k, bk)| {
                    let d2 = box_dist2(bk, q);
                    if d2 <= m.0 { (d2, k) } else { m }
                });
            assert_eq!(best, scan, "{q:?}");
        }
    }

    #[test]
    fn a_planar_hierarchy_works_alike() {
        let b: Vec<Aabb<2>> = (0..40)
            .map(|i| {
                let x = f64::from(i);
                [[x, 0.0], [x + 0.5, 1.0]]
            })
            .collect();
        let bvh = Bvh::new(&b);
        let mut offered = Vec::new();
        bvh.search([10.2, 0.5], 0.0, |position| {
            offered.push(bvh.order()[position]);
            0.0
        });
        // The leaf that holds item 10, and nothing else: its neighbours' boxes are farther.
        assert!(
            offered.contains(&10) && offered.len() <= LEAF,
            "{offered:?}"
        );
    }
}
