//! Brute-force nearest neighbours (OMPL's `NearestNeighborsLinear`): the
//! reference the k-d forest is tested against, and the cheapest choice for
//! trees of a few dozen nodes.

use super::{state_of, Best1, BestK, Collector, NearestNeighbors};
use crate::space::{Space, StateSpace};

#[derive(Clone, Debug, Default)]
pub struct LinearNearest {
    ids: Vec<u32>,
}

impl LinearNearest {
    pub fn new() -> Self {
        Self::default()
    }

    fn each<C: Collector>(&self, q: &[f64], states: &[f64], space: &Space, col: &mut C) {
        let len = space.state_len();
        for &id in &self.ids {
            col.offer(id, space.distance(q, state_of(states, id, len)));
        }
    }
}

impl NearestNeighbors for LinearNearest {
    fn add(&mut self, id: u32, _states: &[f64], _space: &Space) {
        self.ids.push(id);
    }

    fn nearest(&self, q: &[f64], states: &[f64], space: &Space) -> Option<(u32, f64)> {
        let mut col = Best1 { best: None };
        self.each(q, states, space, &mut col);
        col.best
    }

    fn k_nearest(&self, q: &[f64], k: usize, states: &[f64], space: &Space, out: &mut Vec<(u32, f64)>) {
        let mut col = BestK::new(k, out);
        if k > 0 {
            self.each(q, states, space, &mut col);
        }
        col.finish();
    }

    fn len(&self) -> usize {
        self.ids.len()
    }

    fn clear(&mut self) {
        self.ids.clear();
    }
}
