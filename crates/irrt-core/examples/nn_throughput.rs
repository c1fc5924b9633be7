//! Nearest-neighbour cost as a planner sees it: nodes added one at a time,
//! a `nearest` query before each add (RRT's pattern), in an SE(3) space.
//!
//! ```text
//! cargo run --release -p irrt-core --example nn_throughput -- [NODES] [EXTENT] [--kd-only]
//! ```
//!
//! States are uniform in a cube of side EXTENT (default 1000, the scale of
//! OMPL.app's Home; translation then dominates the metric) or clustered near
//! a line (a tree grown through a passage). Prints µs per query and per
//! add, over the window since the previous milestone (1k/10k/100k/1M
//! nodes), for `IncrementalKd` (the default), `KdForest` and, up to 10k,
//! brute force (`--kd-only` skips it: then `perf stat -e instructions`
//! compares variants on a loaded machine).

use std::time::Instant;

use irrt_core::nn::{IncrementalKd, KdForest, LinearNearest, NearestNeighbors};
use irrt_core::rng::Rng;
use irrt_core::space::{Space, StateSpace};

fn run(name: &str, space: &Space, states: &[f64], queries: &[f64], nn: &mut dyn NearestNeighbors, stops: &[usize]) {
    let len = space.state_len();
    let n = states.len() / len;
    let mut t_query = 0.0;
    let mut t_add = 0.0;
    let mut worst_add = 0.0f64;
    let mut checksum = 0u64;
    let mut next = 0;
    let mut since = 0usize;
    for i in 0..n {
        if i > 0 {
            let q = &queries[i * len..(i + 1) * len];
            let t = Instant::now();
            if let Some((id, _)) = nn.nearest(q, states, space) {
                checksum = checksum.wrapping_add(id as u64);
            }
            t_query += t.elapsed().as_secs_f64();
            since += 1;
        }
        let t = Instant::now();
        nn.add(i as u32, states, space);
        let dt = t.elapsed().as_secs_f64();
        t_add += dt;
        worst_add = worst_add.max(dt);
        if next < stops.len() && i + 1 == stops[next] {
            println!(
                "{name:<12} {:>8} nodes  {:>8.2} µs/query {:>6.2} µs/add, longest add {:>7.2} ms (last window)  checksum {checksum}",
                i + 1,
                1e6 * t_query / since as f64,
                1e6 * t_add / since as f64,
                1e3 * worst_add
            );
            t_query = 0.0;
            t_add = 0.0;
            worst_add = 0.0;
            since = 0;
            next += 1;
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nodes: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let extent: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000.0);
    let space = match Space::se3([0.0; 3], [extent; 3]) {
        Ok(s) => s,
        Err(e) => panic!("space: {e}"),
    };
    let len = space.state_len();
    let mut rng = Rng::seed_from_u64(1);
    for (label, clustered) in [("uniform", false), ("passage", true)] {
        let mut states = vec![0.0; nodes * len];
        let mut queries = vec![0.0; nodes * len];
        for buf in [&mut states, &mut queries] {
            for i in 0..nodes {
                let s = &mut buf[i * len..(i + 1) * len];
                space.sample_uniform(&mut rng, s);
                if clustered {
                    // Near the diagonal, within 2 % of the extent.
                    let t = rng.uniform01() * extent;
                    for c in &mut s[..3] {
                        *c = (t + rng.normal() * 0.02 * extent).clamp(0.0, extent);
                    }
                }
            }
        }
        let stops: Vec<usize> = [1_000, 10_000, 100_000, 1_000_000].into_iter().filter(|&s| s <= nodes).collect();
        println!("-- {label}, SE(3), cube side {extent}");
        run("incremental", &space, &states, &queries, &mut IncrementalKd::new(&space), &stops);
        run("kd-forest", &space, &states, &queries, &mut KdForest::new(&space), &stops);
        if args.iter().any(|a| a == "--kd-only") {
            continue;
        }
        let small: Vec<usize> = stops.iter().copied().filter(|&s| s <= 10_000).collect();
        let cut = small.last().copied().unwrap_or(0);
        run("brute force", &space, &states[..cut * len], &queries[..cut * len], &mut LinearNearest::new(), &small);
    }
}
