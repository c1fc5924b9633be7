//! What the planner thread publishes for the interaction loop: the tree's
//! nodes with their labels (appended incrementally, labels updated in
//! place) and a feedback snapshot (`Fa`, COM, statistics). The planner only
//! ever `try_lock`s these, so a reader holding a lock delays publication,
//! never planning; what could not be published is published next time.

use super::planner::IrrtPlanner;

/// A copy of the tree for readers.
#[derive(Clone, Debug, Default)]
pub struct Published {
    pub state_len: usize,
    pub states: Vec<f64>,
    pub parents: Vec<u32>,
    /// ExtensionClass of the extension that created each node (root: Reached).
    pub classes: Vec<u8>,
    pub collision_labels: Vec<f32>,
    pub distance_labels: Vec<f32>,
    /// Each node's tree: 0 the start's, 1 the goal's (I-RRT-Connect).
    pub sides: Vec<u8>,
}

/// Nodes `start..start + parents.len()` of a `Published` tree.
#[derive(Clone, Debug, Default)]
pub struct NodeBatch {
    pub start: usize,
    pub states: Vec<f64>,
    pub parents: Vec<u32>,
    pub classes: Vec<u8>,
    pub collision_labels: Vec<f32>,
    pub distance_labels: Vec<f32>,
    pub sides: Vec<u8>,
}

impl Published {
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    pub fn since(&self, start: usize) -> NodeBatch {
        let s = start.min(self.len());
        let n = self.state_len;
        NodeBatch {
            start: s,
            states: self.states[s * n..].to_vec(),
            parents: self.parents[s..].to_vec(),
            classes: self.classes[s..].to_vec(),
            collision_labels: self.collision_labels[s..].to_vec(),
            distance_labels: self.distance_labels[s..].to_vec(),
            sides: self.sides[s..].to_vec(),
        }
    }

    /// Appends the planner's nodes from `self.len()` on and refreshes the
    /// labels of the `dirty` nodes (which are then forgotten).
    pub fn sync(&mut self, planner: &IrrtPlanner, dirty: &mut Vec<u32>) {
        let tree = planner.tree();
        self.state_len = planner.problem().state_len();
        for id in self.len()..tree.len() {
            let i = id as u32;
            self.states.extend_from_slice(tree.state(i));
            self.parents.push(tree.parent(i));
            self.classes.push(planner.classes()[id]);
            self.collision_labels.push(planner.collision_label(i) as f32);
            self.distance_labels.push(planner.distance_label(i) as f32);
            self.sides.push(tree.side(i) as u8);
        }
        for &i in dirty.iter() {
            if let Some(l) = self.collision_labels.get_mut(i as usize) {
                *l = planner.collision_label(i) as f32;
            }
        }
        dirty.clear();
    }
}

/// The latest state of the algorithm, for the interaction loop.
#[derive(Clone, Debug, Default)]
pub struct Feedback {
    pub iteration: u64,
    pub nodes: usize,
    pub solved: bool,
    /// Iteration and seconds since the start at which it was solved.
    pub solved_at: Option<(u64, f64)>,
    /// I-RRT-Connect, solved: the start tree's and the goal tree's nodes where they met.
    pub bridge: Option<(u32, u32)>,
    /// Metric tangent vectors at `q_user` (zero without a user).
    pub fa: Vec<f64>,
    pub fr: Vec<f64>,
    pub com: Option<Vec<f64>>,
    pub q_user: Option<Vec<f64>>,
    /// Collision, Obstacle, Reached.
    pub counts: [u64; 3],
    pub checks: u64,
    pub elapsed_s: f64,
    pub paused: bool,
    pub finished: bool,
    /// Iterations between the last `set_user` and the first sample using it.
    pub user_latency_iterations: Option<u64>,
    /// σ, the uniform-shot period bound and α in force (the adaptive mode's).
    pub sigma: f64,
    pub uniform_period_max: u32,
    pub alpha: f64,
    /// What the adaptive mode measured: speed (per iteration), wobble,
    /// penetration share, lead over the tree, precision.
    pub user_speed: f64,
    pub user_wobble: f64,
    pub user_penetration: f64,
    pub user_lead: f64,
    pub user_precision: f64,
}

impl Feedback {
    pub fn fill(&mut self, planner: &IrrtPlanner, elapsed_s: f64) {
        self.iteration = planner.iterations();
        self.nodes = planner.tree().len();
        if planner.solved() && self.solved_at.is_none() {
            self.solved_at = Some((planner.iterations(), elapsed_s));
        }
        self.solved = planner.solved();
        self.bridge = planner.bridge();
        self.fa.clone_from(&planner.forces().fa);
        self.fr.clone_from(&planner.forces().fr);
        match (planner.forces().has_com, &mut self.com) {
            (true, Some(c)) => c.clone_from(&planner.forces().com),
            (true, None) => self.com = Some(planner.forces().com.clone()),
            (false, _) => self.com = None,
        }
        match (planner.user(), &mut self.q_user) {
            (Some(u), Some(q)) => q.clone_from(&u.q),
            (Some(u), None) => self.q_user = Some(u.q.clone()),
            (None, _) => self.q_user = None,
        }
        self.counts = planner.counts();
        self.user_latency_iterations = planner.user_latency();
        self.checks = planner.checks();
        self.elapsed_s = elapsed_s;
        let (live, meter) = (planner.live(), planner.meter());
        self.sigma = live.sigma;
        self.uniform_period_max = live.period_max;
        self.alpha = live.alpha;
        self.user_precision = live.precision;
        self.user_speed = meter.speed;
        self.user_wobble = meter.wobble;
        self.user_penetration = meter.penetration;
        self.user_lead = meter.lead;
    }
}
