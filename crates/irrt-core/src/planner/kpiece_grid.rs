//! KPIECE's discretization (OMPL's `KPIECE1::Discretization` on a `GridB`):
//! a grid over a projection of the state, OMPL's default projections (SE(2):
//! x y; SE(3): x y z; R^n: its first two coordinates, or its one), 20 cells
//! a dimension of the bounds (`magic::PROJECTION_DIMENSION_SPLITS`). A cell
//! holds the tree's states that project into it, its coverage (their count),
//! its selections and its score; a cell with all its `2k` axis neighbours is
//! interior, the others exterior. Each side keeps a heap ordered by
//! importance, `score / ((neighbours + 1) · coverage · selections)`; a cell
//! whose importance or side changes is pushed again with a new version, and
//! older entries are skipped when they come to the top.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use crate::rng::Rng;
use crate::space::{Space, StateSpace};

/// OMPL's `magic::PROJECTION_DIMENSION_SPLITS`.
const SPLITS: f64 = 20.0;

struct Cell {
    /// Tree nodes whose states project here, oldest first.
    motions: Vec<u32>,
    coverage: f64,
    selections: f64,
    score: f64,
    /// The iteration that created it.
    iteration: u64,
    neighbors: u32,
    version: u32,
}

#[derive(Clone, Copy)]
struct Entry {
    importance: f64,
    cell: u32,
    version: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    /// Higher importance first; among equals the older cell (a total order,
    /// so that a seed gives one run).
    fn cmp(&self, other: &Self) -> Ordering {
        self.importance
            .total_cmp(&other.importance)
            .then(other.cell.cmp(&self.cell))
            .then(self.version.cmp(&other.version))
    }
}

pub(crate) struct Grid {
    dims: usize,
    low: [f64; 3],
    size: [f64; 3],
    index: HashMap<[i64; 3], u32>,
    cells: Vec<Cell>,
    exterior: BinaryHeap<Entry>,
    interior: BinaryHeap<Entry>,
    exterior_count: usize,
}

impl Grid {
    pub fn new(space: &Space) -> Grid {
        let b = space.bounds();
        let dims = match space {
            Space::RealVector(_) => b.len().min(2),
            Space::Se2(_) => 2,
            Space::Se3(_) => 3,
        };
        let (mut low, mut size) = ([0.0; 3], [1.0; 3]);
        for i in 0..dims {
            low[i] = b.low[i];
            let s = (b.high[i] - b.low[i]) / SPLITS;
            size[i] = if s > 0.0 && s.is_finite() { s } else { 1.0 };
        }
        Grid {
            dims,
            low,
            size,
            index: HashMap::new(),
            cells: Vec::new(),
            exterior: BinaryHeap::new(),
            interior: BinaryHeap::new(),
            exterior_count: 0,
        }
    }

    fn coord(&self, s: &[f64]) -> [i64; 3] {
        let mut c = [0i64; 3];
        for (i, ci) in c.iter_mut().enumerate().take(self.dims) {
            // Saturating float-to-int: a state on the upper bound or out of it
            // still gets a cell.
            *ci = ((s[i] - self.low[i]) / self.size[i]).floor() as i64;
        }
        c
    }

    fn interior(&self, c: u32) -> bool {
        self.cells[c as usize].neighbors as usize == 2 * self.dims
    }

    fn importance(&self, c: u32) -> f64 {
        let d = &self.cells[c as usize];
        d.score / ((f64::from(d.neighbors) + 1.0) * d.coverage * d.selections)
    }

    /// Files cell `c` again under its current importance and side, its older
    /// entries made stale.
    fn push(&mut self, c: u32) {
        let cell = &mut self.cells[c as usize];
        cell.version = cell.version.wrapping_add(1);
        self.file(c);
        if self.exterior.len() + self.interior.len() > 4 * self.cells.len() + 64 {
            self.rebuild();
        }
    }

    /// An entry for cell `c`, at its current version, on its side's heap.
    fn file(&mut self, c: u32) {
        let entry = Entry { importance: self.importance(c), cell: c, version: self.cells[c as usize].version };
        if self.interior(c) {
            self.interior.push(entry);
        } else {
            self.exterior.push(entry);
        }
    }

    /// Both heaps from the cells alone, dropping every stale entry.
    fn rebuild(&mut self) {
        self.exterior.clear();
        self.interior.clear();
        for c in 0..self.cells.len() as u32 {
            self.file(c);
        }
    }

    fn top(heap: &mut BinaryHeap<Entry>, cells: &[Cell]) -> Option<u32> {
        while let Some(e) = heap.peek() {
            if cells[e.cell as usize].version == e.version {
                return Some(e.cell);
            }
            heap.pop();
        }
        None
    }

    /// Adds tree node `id` (its state `s`, `to_goal` from the goal) at
    /// `iteration`; a new cell's score is `(1 + ln iteration) / (1 + to_goal)`.
    pub fn add_motion(&mut self, id: u32, s: &[f64], to_goal: f64, iteration: u64) {
        let coord = self.coord(s);
        if let Some(&c) = self.index.get(&coord) {
            let cell = &mut self.cells[c as usize];
            cell.motions.push(id);
            cell.coverage += 1.0;
            self.push(c);
            return;
        }
        let c = self.cells.len() as u32;
        let mut neighbors = Vec::with_capacity(2 * self.dims);
        for i in 0..self.dims {
            for step in [-1, 1] {
                let mut n = coord;
                n[i] += step;
                if let Some(&m) = self.index.get(&n) {
                    neighbors.push(m);
                }
            }
        }
        self.cells.push(Cell {
            motions: vec![id],
            coverage: 1.0,
            selections: 1.0,
            score: (1.0 + (iteration as f64).ln()) / (1.0 + to_goal),
            iteration,
            neighbors: neighbors.len() as u32,
            version: 0,
        });
        self.index.insert(coord, c);
        self.exterior_count += usize::from(!self.interior(c));
        for m in neighbors {
            self.cells[m as usize].neighbors += 1;
            if self.interior(m) {
                self.exterior_count -= 1;
            }
            self.push(m);
        }
        self.push(c);
    }

    /// The cell to expand and a tree node in it: an exterior cell with
    /// probability `max(border_fraction, share of exterior cells)`, the most
    /// important of its side; a node of it by OMPL's half-normal pick, which
    /// favours the newest. Counts the selection.
    pub fn select(&mut self, rng: &mut Rng, border_fraction: f64) -> Option<(u32, u32)> {
        let share = self.exterior_count as f64 / self.cells.len().max(1) as f64;
        let exterior = rng.uniform01() < border_fraction.max(share);
        let (first, second) =
            if exterior { (&mut self.exterior, &mut self.interior) } else { (&mut self.interior, &mut self.exterior) };
        let c = Self::top(first, &self.cells).or_else(|| Self::top(second, &self.cells))?;
        if self.cells[c as usize].score < f64::EPSILON {
            // Repeated failures drive scores to 0: lift them all, as OMPL does.
            for cell in &mut self.cells {
                cell.score += 1.0 + (cell.iteration as f64).ln();
            }
            self.rebuild();
        }
        let cell = &mut self.cells[c as usize];
        cell.selections += 1.0;
        let k = half_normal_index(rng, cell.motions.len());
        Some((c, cell.motions[k]))
    }

    /// Cell `c`'s expansion added a state: file it under its new selection count.
    pub fn expanded(&mut self, c: u32) {
        self.push(c);
    }

    /// Cell `c`'s expansion failed: its score is multiplied by `factor`.
    pub fn expansion_failed(&mut self, c: u32, factor: f64) {
        self.cells[c as usize].score *= factor;
        self.push(c);
    }

    #[cfg(test)]
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }
}

/// OMPL's `RNG::halfNormalInt(0, n - 1)` with focus 3: `n - |N(0, 1)| n / 3`,
/// floored and clamped to `[0, n - 1]`, so the last index (the newest node)
/// is the likeliest.
fn half_normal_index(rng: &mut Rng, n: usize) -> usize {
    let top = n as f64;
    let v = (top - rng.normal().abs() * top / 3.0).max(0.0);
    (v.floor() as usize).min(n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plus of five cells on SE(2)'s x y grid (cells 1 wide over [-10, 10]):
    /// the centre, added first, becomes interior once its four axis
    /// neighbours exist, and is never picked when exterior cells are asked for.
    #[test]
    fn interior_cells_are_those_with_every_axis_neighbour() {
        let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap_or_else(|e| panic!("{e}"));
        let mut g = Grid::new(&space);
        let at = |x: f64, y: f64| [x, y, 0.0];
        g.add_motion(0, &at(0.5, 0.5), 1.0, 1);
        assert_eq!((g.cell_count(), g.exterior_count), (1, 1));
        for (id, (x, y)) in [(1.5, 0.5), (-0.5, 0.5), (0.5, 1.5), (0.5, -0.5)].into_iter().enumerate() {
            g.add_motion(id as u32 + 1, &at(x, y), 1.0, 2);
        }
        // A second state in the centre cell makes no new cell.
        g.add_motion(5, &at(0.7, 0.2), 1.0, 3);
        assert_eq!((g.cell_count(), g.exterior_count), (5, 4));
        assert!(g.interior(0) && (1..5).all(|c| !g.interior(c)));
        let mut rng = Rng::seed_from_u64(1);
        for _ in 0..50 {
            let (c, node) = g.select(&mut rng, 1.0).unwrap_or_else(|| panic!("no cell"));
            assert!(c != 0 && node == c, "exterior cell {c}, node {node}");
            g.expanded(c);
        }
        // With no border preference, an exterior cell still with probability
        // 4/5, their share (OMPL's rule).
        let mut centre = 0;
        for _ in 0..1000 {
            let (c, node) = g.select(&mut rng, 0.0).unwrap_or_else(|| panic!("no cell"));
            if c == 0 {
                assert!(node == 0 || node == 5, "{node}");
                centre += 1;
            }
            g.expanded(c);
        }
        assert!((150..250).contains(&centre), "{centre}");
    }

    /// The half-normal pick stays in range and favours the newest node.
    #[test]
    fn half_normal_pick_favours_the_newest() {
        let mut rng = Rng::seed_from_u64(2);
        let mut counts = [0usize; 10];
        for _ in 0..10_000 {
            counts[half_normal_index(&mut rng, 10)] += 1;
        }
        assert!(counts.windows(2).all(|w| w[0] <= w[1] + 100), "{counts:?}");
        assert!(counts[9] > 2_000 && counts[0] < 100, "{counts:?}");
        assert_eq!(half_normal_index(&mut rng, 1), 0);
    }
}
