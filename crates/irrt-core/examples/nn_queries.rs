//! Nearest-neighbour query rates on a built index: NODES uniform SE(3)
//! states (default 100,000) in a cube of side 20, inserted one at a time
//! into the incremental k-d tree (the default), then 20,000 nearest and 10-nearest queries (200 for
//! brute force, which is that much slower). Prints insertions per second,
//! queries per second for both structures and the index's bytes per point.
//!
//! ```text
//! cargo run --release -p irrt-core --example nn_queries -- [NODES]
//! ```
//!
//! `nn_throughput` measures the planner's pattern instead (a query before
//! each insertion). Figures only: no claim is checked here.

use std::time::Instant;

use irrt_core::nn::{IncrementalKd, LinearNearest, NearestNeighbors};
use irrt_core::rng::Rng;
use irrt_core::space::{Space, StateSpace};

/// Queries per second of `query` over the first `count` of `queries`.
fn rate(queries: &[Vec<f64>], count: usize, mut query: impl FnMut(&[f64])) -> f64 {
    let t = Instant::now();
    for q in queries.iter().take(count) {
        query(q);
    }
    count as f64 / t.elapsed().as_secs_f64()
}

fn main() {
    let n: usize = match std::env::args().nth(1) {
        None => 100_000,
        Some(a) => a.parse().unwrap_or_else(|_| {
            eprintln!("nn_queries: NODES: expected a whole number, got '{a}'");
            std::process::exit(2)
        }),
    };
    let s = match Space::se3([-10.0; 3], [10.0; 3]) {
        Ok(s) => s,
        Err(e) => panic!("space: {e}"),
    };
    let len = s.state_len();
    let mut rng = Rng::seed_from_u64(1);
    let mut states = vec![0.0; n * len];
    states.chunks_exact_mut(len).for_each(|x| s.sample_uniform(&mut rng, x));
    let mut kd = IncrementalKd::new(&s);
    let mut lin = LinearNearest::new();
    let t = Instant::now();
    for i in 0..n as u32 {
        kd.add(i, &states, &s);
    }
    let build = t.elapsed().as_secs_f64();
    for i in 0..n as u32 {
        lin.add(i, &states, &s);
    }
    let queries: Vec<Vec<f64>> = (0..20_000)
        .map(|_| {
            let mut q = vec![0.0; len];
            s.sample_uniform(&mut rng, &mut q);
            q
        })
        .collect();
    // Summed and printed, so that no query is optimised away.
    let mut sink = 0.0;
    let kd1 = rate(&queries, 20_000, |q| sink += kd.nearest(q, &states, &s).map_or(0.0, |r| r.1));
    let lin1 = rate(&queries, 200, |q| sink += lin.nearest(q, &states, &s).map_or(0.0, |r| r.1));
    let mut out = Vec::new();
    let kd10 = rate(&queries, 20_000, |q| {
        kd.k_nearest(q, 10, &states, &s, &mut out);
        sink += out.first().map_or(0.0, |r| r.1)
    });
    let lin10 = rate(&queries, 200, |q| {
        lin.k_nearest(q, 10, &states, &s, &mut out);
        sink += out.first().map_or(0.0, |r| r.1)
    });
    println!("SE(3) n={n}: insert {:.0} points/s ({build:.3} s in all)", n as f64 / build);
    println!("nearest: kd {kd1:.0} q/s, brute force {lin1:.0} q/s ({:.0}x)", kd1 / lin1);
    println!("k=10:    kd {kd10:.0} q/s, brute force {lin10:.0} q/s ({:.0}x)", kd10 / lin10);
    println!("index: {:.1} bytes/point (checksum {sink})", kd.heap_bytes() as f64 / n as f64);
}
