//! Growing a tree towards a target, in the two extension modes, and the
//! RRT-Connect iteration built on it (Kuffner & LaValle 2000; OMPL's
//! `RRTConnect::growTree`), shared by `RrtConnect` and the computer's share
//! of I-RRT-Connect (`interactive::planner`), so that both take the same
//! steps for the same seed.
//!
//! - `ExtendMode::Ompl`: OMPL's extension: steer by at most `range`, add the
//!   new state only if the whole motion is valid;
//! - `ExtendMode::ToObstacle`: walk the motion at the validation resolution
//!   (`extend::Extender`) and keep the last free state (I-RRT's Obstacle
//!   class, §V-D) when it covers at least `min_valid_fraction` of the
//!   attempted motion — OMPL's KPIECE keeps a partial motion on the same
//!   rule (`minValidPathFraction`). A blocked extension then still adds
//!   what it explored, which is what gets a tree through a narrow passage.
//!
//! Motions of the goal side are walked from the tree outwards; the path
//! runs them backwards, which the discrete check treats alike.

use super::extend::{Extender, Extension, ExtensionClass};
use super::{steer, Tree};
use crate::error::{IrrtError, Result};
use crate::motion::MotionValidator;
use crate::rng::Rng;
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// How an extension treats a motion that hits an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExtendMode {
    /// All or nothing, as OMPL's RRT and RRT-Connect (the peer comparison).
    Ompl,
    /// Keep the free part up to the obstacle (the benchmarked default:
    /// README, "Planners").
    #[default]
    ToObstacle,
}

impl ExtendMode {
    pub const NAMES: [&'static str; 2] = ["ompl", "to-obstacle"];

    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "ompl" => Ok(ExtendMode::Ompl),
            "to-obstacle" => Ok(ExtendMode::ToObstacle),
            other => Err(IrrtError::input(
                "extend",
                format!("unknown extension mode '{other}' (known: {})", Self::NAMES.join(", ")),
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ExtendMode::Ompl => "ompl",
            ExtendMode::ToObstacle => "to-obstacle",
        }
    }
}

/// Which tree an RRT-Connect iteration extends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Balance {
    /// The trees take turns, as OMPL's RRT-Connect (the peer comparison).
    Alternate,
    /// The trees take turns, except that a tree with fewer than
    /// 1/`BALANCE_RATIO` of the other's nodes is extended until it has not:
    /// a tree that is stuck (alpha-1.5's start, Abstract's) gets the samples
    /// instead of a tree that grows freely. Keeping the trees balanced is
    /// LaValle's advice for bidirectional RRTs (Planning Algorithms, 2006,
    /// §5.5.4); growing the smaller tree at every turn (ratio 1) lost 1.7×
    /// on Twistycool, where both trees fill open rooms (README, "Planners").
    #[default]
    Balanced,
}

/// The node ratio beyond which `Balance::Balanced` extends the smaller tree.
pub const BALANCE_RATIO: usize = 2;

impl Balance {
    pub const NAMES: [&'static str; 2] = ["balanced", "alternate"];

    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "balanced" => Ok(Balance::Balanced),
            "alternate" => Ok(Balance::Alternate),
            other => Err(IrrtError::input(
                "balance",
                format!("unknown tree balance '{other}' (known: {})", Self::NAMES.join(", ")),
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Balance::Balanced => "balanced",
            Balance::Alternate => "alternate",
        }
    }

    /// The side to extend, of trees with `sizes` nodes, when the turn is `turn`'s.
    pub fn side(self, sizes: [usize; 2], turn: usize) -> usize {
        match self {
            Balance::Balanced if sizes[0] * BALANCE_RATIO < sizes[1] => 0,
            Balance::Balanced if sizes[1] * BALANCE_RATIO < sizes[0] => 1,
            _ => turn,
        }
    }
}

/// A partial extension is kept when it covers at least this fraction of
/// the attempted motion (any free step at 0; KPIECE's default is 0.2).
pub const DEFAULT_MIN_VALID_FRACTION: f64 = 0.0;

/// Checks a `min_valid_fraction` option.
pub fn check_min_valid_fraction(f: f64) -> Result<()> {
    if (0.0..=1.0).contains(&f) {
        Ok(())
    } else {
        Err(IrrtError::input("min_valid_fraction", "must be in [0, 1]"))
    }
}

/// The outcome of one growth step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grow {
    /// Nothing added.
    Trapped,
    /// A partial motion, stopped by an obstacle, was added.
    Partial,
    /// A full step of `range` towards the target was added.
    Advanced,
    /// The target itself is on the tree (added, or already there).
    Reached,
}

/// The trees a `Grower` grows, and what their planner records besides.
/// Every call is short (no collision check): a planner shared between
/// threads takes its lock for each one, and the motions are walked outside it.
pub trait GrowTrees {
    /// The nearest node of `side` to `q`, its state copied into `out`.
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)>;
    /// Node `id`'s state into `out`; its side.
    fn node(&mut self, id: u32, out: &mut [f64]) -> usize;
    /// An extension from `near` was tried (I-RRT's labels count it); with
    /// `q_new`, the node it reached is added below `near`: its id.
    fn extended(&mut self, near: u32, ext: &Extension, q_new: Option<&[f64]>) -> Option<u32>;
}

/// A tree with nothing recorded besides its nodes (RRT, RRT-Connect).
pub struct PlainTree<'a>(pub &'a mut Tree, pub &'a crate::space::Space);

impl GrowTrees for PlainTree<'_> {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        self.0.nearest_state_on(side, q, self.1, out)
    }
    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        self.0.copy_node(id, out)
    }
    fn extended(&mut self, near: u32, _ext: &Extension, q_new: Option<&[f64]>) -> Option<u32> {
        q_new.map(|q| self.0.add(q, near, self.1))
    }
}

/// Checks the options RRT and RRT-Connect share: `range` (None: the default) and `min_valid_fraction`.
pub fn check_options(range: Option<f64>, min_valid_fraction: f64) -> Result<()> {
    if let Some(r) = range {
        if !(r.is_finite() && r > 0.0) {
            return Err(IrrtError::input("range", "must be a positive number"));
        }
    }
    check_min_valid_fraction(min_valid_fraction)
}

/// Scratch and parameters of the growth steps.
pub struct Grower {
    pub mode: ExtendMode,
    pub range: f64,
    pub min_valid_fraction: f64,
    extender: Extender,
    motion: MotionValidator,
    from: Vec<f64>,
    q_new: Vec<f64>,
    target: Vec<f64>,
}

impl Grower {
    pub fn new(si: &SpaceInformation, mode: ExtendMode, range: f64, min_valid_fraction: f64) -> Self {
        let n = si.space.state_len();
        Grower {
            mode,
            range,
            min_valid_fraction,
            extender: Extender::new(si),
            motion: MotionValidator::new(si),
            from: vec![0.0; n],
            q_new: vec![0.0; n],
            target: vec![0.0; n],
        }
    }

    /// One step of `side` of the tree towards `target`; the id of the node
    /// added (or, when `Reached` without adding, the node already there).
    pub fn grow<T: GrowTrees>(&mut self, si: &SpaceInformation, t: &mut T, side: usize, target: &[f64]) -> (Grow, u32) {
        let space = &si.space;
        let Some((near, d)) = t.nearest(side, target, &mut self.from) else { return (Grow::Trapped, 0) };
        if d == 0.0 {
            return (Grow::Reached, near);
        }
        let reach = d <= self.range;
        let ext = match self.mode {
            ExtendMode::ToObstacle => self.extender.extend(si, &self.from, target, self.range, &mut self.q_new),
            ExtendMode::Ompl => {
                steer(space, &self.from, target, d, self.range, &mut self.q_new);
                // A motion check assumes its first state valid: the goal side's from the new state.
                let valid = if side == 0 {
                    self.motion.check_motion(si, &self.from, &self.q_new)
                } else {
                    si.is_valid(&self.q_new) && self.motion.check_motion(si, &self.q_new, &self.from)
                };
                let class = if valid { ExtensionClass::Reached } else { ExtensionClass::Collision };
                Extension { class, covered: if valid { 1.0 } else { 0.0 } }
            }
        };
        let grow = match ext.class {
            ExtensionClass::Collision => Grow::Trapped,
            ExtensionClass::Obstacle if ext.covered < self.min_valid_fraction => Grow::Trapped,
            ExtensionClass::Obstacle => Grow::Partial,
            ExtensionClass::Reached if reach => Grow::Reached,
            ExtensionClass::Reached => Grow::Advanced,
        };
        let added = t.extended(near, &ext, (grow != Grow::Trapped).then_some(&self.q_new[..]));
        match added {
            Some(id) => (grow, id),
            None => (Grow::Trapped, 0),
        }
    }

    /// CONNECT: `side` grows towards node `target` (of the other side) until
    /// it is trapped, stopped short, or reaches it: then the node reached.
    pub fn connect<T: GrowTrees>(&mut self, si: &SpaceInformation, t: &mut T, side: usize, target: u32) -> Option<u32> {
        let mut goal = std::mem::take(&mut self.target);
        t.node(target, &mut goal);
        let reached = loop {
            match self.grow(si, t, side, &goal) {
                (Grow::Advanced, _) => continue,
                (Grow::Reached, id) => break Some(id),
                _ => break None,
            }
        };
        self.target = goal;
        reached
    }
}

/// One RRT-Connect iteration on `side`: EXTEND it towards a uniform sample,
/// then CONNECT the other side to the new node. The joined pair (start
/// side's node, goal side's node, the same state) when they meet.
pub fn rrt_connect_iteration<T: GrowTrees>(
    g: &mut Grower,
    si: &SpaceInformation,
    t: &mut T,
    rng: &mut Rng,
    side: usize,
    q_rand: &mut [f64],
) -> Option<(u32, u32)> {
    si.space.sample_uniform(rng, q_rand);
    let (grow, added) = g.grow(si, t, side, q_rand);
    if grow == Grow::Trapped {
        return None;
    }
    connect_to(g, si, t, added)
}

/// Every new node tries to connect to the other side: the joined pair
/// (start side's, goal side's) when it does.
pub fn connect_to<T: GrowTrees>(g: &mut Grower, si: &SpaceInformation, t: &mut T, node: u32) -> Option<(u32, u32)> {
    let side = t.node(node, &mut g.target);
    let reached = g.connect(si, t, 1 - side, node)?;
    Some(if side == 0 { (node, reached) } else { (reached, node) })
}

/// The other side joins node `node` when its nearest node is within a
/// range of it and the motion between them is free (I-RRT's step 10 with
/// the other tree for the goal): the joined pair (start side's, goal side's).
pub fn join_within_range<T: GrowTrees>(
    g: &mut Grower,
    si: &SpaceInformation,
    t: &mut T,
    node: u32,
) -> Option<(u32, u32)> {
    let side = t.node(node, &mut g.target);
    let other = 1 - side;
    let (_, d) = t.nearest(other, &g.target, &mut g.from)?;
    if d > g.range {
        return None;
    }
    let target = std::mem::take(&mut g.target);
    let (grow, reached) = g.grow(si, t, other, &target);
    g.target = target;
    (grow == Grow::Reached).then_some(if side == 0 { (node, reached) } else { (reached, node) })
}

/// The path of a two-sided tree through a joined pair: start → `a` on the
/// start side, then from `b`'s parent to the goal on the goal side (`a`
/// and `b` are the same state, kept once).
pub fn joined_path(tree: &Tree, a: u32, b: u32) -> Vec<f64> {
    let mut path = tree.path_to(a);
    let mut cur = tree.parent(b);
    while cur != super::NO_PARENT {
        path.extend_from_slice(tree.state(cur));
        cur = tree.parent(cur);
    }
    path
}
