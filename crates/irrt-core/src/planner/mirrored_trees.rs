//! The two trees of a two-threaded RRT-Connect: each thread grows its own
//! copy, and the threads send each other the nodes they add.
//!
//! Why copies: one pair of trees behind a read-write lock (the design
//! before this one) cost each thread a fifth of its time waiting for the other's
//! insertions and a quarter more CPU per iteration (cache lines of the index
//! going back and forth between the cores): on silencer, two threads ran
//! 1.3–1.4× the iterations/s of one at 55,000 nodes, while two independent
//! runs each kept a whole core's rate. With a copy each, searches and reads
//! take no lock. At the end of each iteration a thread posts the nodes it
//! added to the other's mailbox (one short lock) and adds the nodes its own
//! mailbox holds. The other thread's nodes arrive one iteration late: a tree
//! missing them is still a valid tree to grow. Each node is added to both
//! copies' indexes, which costs far less than the searches it saves waiting.
//!
//! A node is named across the copies by the thread that made it and its id
//! in that thread's copy. The nodes both copies started with have the same
//! ids in both. There are two threads (`rrt_connect::MAX_THREADS`): a node
//! sent is always below a node of the sender's or of the receiver's.

use super::extend::Extension;
use super::grow::GrowTrees;
use super::Tree;
use crate::space::{Space, StateSpace};
use crate::sync::lock;
use std::sync::Mutex;

/// In a parent sent, this bit says the id is the receiver's own (a node the
/// sender had received from it); without it the id is the sender's.
const RECEIVER_BIT: u32 = 1 << 31;
/// A sender's node not (yet) in this copy.
const ABSENT: u32 = u32::MAX;

/// Nodes one thread sent to the other and the other has not taken yet.
#[derive(Default)]
struct Batch {
    states: Vec<f64>,
    /// Each node's id in the sender's copy.
    ids: Vec<u32>,
    /// Each node's parent: the sender's id, or with `RECEIVER_BIT` the receiver's.
    parents: Vec<u32>,
}

impl Batch {
    fn clear(&mut self) {
        self.states.clear();
        self.ids.clear();
        self.parents.clear();
    }
}

/// One mailbox per thread: what the other thread sent it.
pub struct Mailboxes(Vec<Mutex<Batch>>);

impl Mailboxes {
    pub fn new(threads: usize) -> Self {
        Mailboxes((0..threads).map(|_| Mutex::new(Batch::default())).collect())
    }
}

/// One thread's copy of the trees, and what it needs to exchange nodes.
pub struct MirroredTrees<'a> {
    me: usize,
    tree: Tree,
    space: &'a Space,
    mail: &'a Mailboxes,
    /// For each node of `tree`: its id in the other copy if it came from
    /// there, `ABSENT` if this thread made it (or it was there from the start).
    theirs: Vec<u32>,
    /// The other copy's id → this copy's (`ABSENT`: not one the other made
    /// or not received yet). The nodes both started with map to themselves.
    mine_of: Vec<u32>,
    /// Nodes this thread added since it last sent.
    added: Vec<u32>,
    outgoing: Batch,
    incoming: Batch,
}

impl<'a> MirroredTrees<'a> {
    /// Thread `me`'s copy of `tree` (both threads start from the same one).
    pub fn new(me: usize, tree: Tree, space: &'a Space, mail: &'a Mailboxes) -> Self {
        let n = tree.len();
        MirroredTrees {
            me,
            tree,
            space,
            mail,
            theirs: vec![ABSENT; n],
            mine_of: (0..n as u32).collect(),
            added: Vec::new(),
            outgoing: Batch::default(),
            incoming: Batch::default(),
        }
    }

    /// The thread this copy is grown by.
    pub fn me(&self) -> usize {
        self.me
    }

    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    pub fn into_tree(self) -> Tree {
        self.tree
    }

    /// Posts the nodes this thread added to the other's mailbox, and adds
    /// the ones the other posted to this copy.
    pub fn exchange(&mut self) {
        self.send();
        self.receive();
    }

    fn send(&mut self) {
        if self.added.is_empty() {
            return;
        }
        let out = &mut self.outgoing;
        for &id in &self.added {
            let parent = self.tree.parent(id);
            let theirs = self.theirs[parent as usize];
            out.states.extend_from_slice(self.tree.state(id));
            out.ids.push(id);
            out.parents.push(if theirs == ABSENT { parent } else { RECEIVER_BIT | theirs });
        }
        self.added.clear();
        let mut other = lock(&self.mail.0[1 - self.me]);
        other.states.extend_from_slice(&out.states);
        other.ids.extend_from_slice(&out.ids);
        other.parents.extend_from_slice(&out.parents);
        drop(other);
        out.clear();
    }

    /// Adds what the mailbox holds: in the order sent, so a parent sent
    /// along with its child is added first.
    pub fn receive(&mut self) {
        {
            let mut mine = lock(&self.mail.0[self.me]);
            if mine.ids.is_empty() {
                return;
            }
            std::mem::swap(&mut *mine, &mut self.incoming);
        }
        let n = self.space.state_len();
        for (k, (&id, &parent)) in self.incoming.ids.iter().zip(&self.incoming.parents).enumerate() {
            let parent =
                if parent & RECEIVER_BIT != 0 { parent & !RECEIVER_BIT } else { self.mine_of[parent as usize] };
            debug_assert!(parent != ABSENT, "a node came before its parent");
            let local = self.tree.add(&self.incoming.states[k * n..(k + 1) * n], parent, self.space);
            self.theirs.push(id);
            let id = id as usize;
            if self.mine_of.len() <= id {
                self.mine_of.resize(id + 1, ABSENT);
            }
            self.mine_of[id] = local;
        }
        self.incoming.clear();
    }
}

impl GrowTrees for MirroredTrees<'_> {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        self.tree.nearest_state_on(side, q, self.space, out)
    }

    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        self.tree.copy_node(id, out)
    }

    fn extended(&mut self, near: u32, _ext: &Extension, q_new: Option<&[f64]>) -> Option<u32> {
        let id = self.tree.add(q_new?, near, self.space);
        self.theirs.push(ABSENT);
        self.added.push(id);
        Some(id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::extend::ExtensionClass;

    const EXT: Extension = Extension { class: ExtensionClass::Reached, covered: 1.0 };

    fn states(t: &Tree) -> Vec<(Vec<f64>, Vec<f64>, usize)> {
        // Each node as (state, parent's state, side), sorted: copies hold the
        // same nodes under different ids.
        let mut v: Vec<_> = (0..t.len() as u32)
            .filter(|&i| t.parent(i) != super::super::NO_PARENT)
            .map(|i| (t.state(i).to_vec(), t.state(t.parent(i)).to_vec(), t.side(i)))
            .collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    }

    /// Nodes made on each thread, below the other's nodes, below their own,
    /// and below the nodes both started with, reach the other copy below the
    /// same parents and on the same sides, whichever order the copies
    /// received them in.
    #[test]
    fn both_copies_end_with_the_same_nodes_below_the_same_parents() {
        let space = Space::real_vector(vec![-100.0, -100.0], vec![100.0, 100.0]).unwrap();
        let mut tree = Tree::two_sided(&space, 4);
        tree.add_root(&[0.0, 0.0], 0, &space);
        tree.add_root(&[50.0, 0.0], 1, &space);
        let mail = Mailboxes::new(2);
        let mut a = MirroredTrees::new(0, tree.clone(), &space, &mail);
        let mut b = MirroredTrees::new(1, tree, &space, &mail);
        let mut out = [0.0; 2];
        // a: a chain from the start; b: one node below the goal, both before any exchange.
        let a1 = a.extended(0, &EXT, Some(&[1.0, 0.0])).unwrap();
        let a2 = a.extended(a1, &EXT, Some(&[2.0, 0.0])).unwrap();
        let b1 = b.extended(1, &EXT, Some(&[49.0, 0.0])).unwrap();
        a.exchange();
        // b gets a's chain; it still has its own node's id, and a's nodes are searchable.
        b.exchange();
        assert_eq!(b.nearest(0, &[2.1, 0.0], &mut out).map(|x| out == [2.0, 0.0] && x.1 < 0.11), Some(true));
        // b grows below a's node and below its own; a below b's node.
        let (from_a, _) = b.nearest(0, &[2.0, 0.0], &mut out).unwrap();
        b.extended(from_a, &EXT, Some(&[3.0, 0.0])).unwrap();
        b.extended(b1, &EXT, Some(&[48.0, 0.0])).unwrap();
        a.exchange();
        let (from_b, _) = a.nearest(1, &[49.0, 0.0], &mut out).unwrap();
        assert_eq!(out, [49.0, 0.0]);
        a.extended(from_b, &EXT, Some(&[49.0, 1.0])).unwrap();
        a.extended(a2, &EXT, Some(&[2.0, 1.0])).unwrap();
        b.exchange();
        a.exchange();
        b.exchange();
        assert_eq!(a.tree().len(), 9);
        assert_eq!(states(a.tree()), states(b.tree()));
        let expect: Vec<(Vec<f64>, Vec<f64>, usize)> = vec![
            (vec![1.0, 0.0], vec![0.0, 0.0], 0),
            (vec![2.0, 0.0], vec![1.0, 0.0], 0),
            (vec![2.0, 1.0], vec![2.0, 0.0], 0),
            (vec![3.0, 0.0], vec![2.0, 0.0], 0),
            (vec![48.0, 0.0], vec![49.0, 0.0], 1),
            (vec![49.0, 0.0], vec![50.0, 0.0], 1),
            (vec![49.0, 1.0], vec![49.0, 0.0], 1),
        ];
        assert_eq!(states(a.tree()), expect);
    }
}
