//! Save and load times of a large I-RRT session (docs/session-format.md).
//!
//! ```text
//! cargo run --release -p irrt-core --example session_file_speed -- [NODES] [se2|se3] [FILE]
//! ```
//!
//! Runs I-RRT a little (a simulated user in front of a wall that seals the
//! goal off), then gives it a synthetic tree of `NODES` nodes (default
//! 1,000,000; SE(3) by default): uniform states, each node's parent a random
//! earlier node, random label counters — growing a real million-node tree
//! takes many minutes and the file does not care. Then it times each step
//! of a save and of a load and checks the loaded state equals the saved
//! one: the planner's pause (the in-memory copy), encoding and writing,
//! reading and decoding, the problem check, and the restore (which rebuilds
//! the nearest-neighbour index). Prints one line per step and the file size.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use irrt_core::interactive::labels::NodeStats;
use irrt_core::interactive::planner::UserSource;
use irrt_core::interactive::{session_file, IrrtConfig, IrrtPlanner, SessionSnapshot, SimulatedUser, UserClock};
use irrt_core::planner::Termination;
use irrt_core::rng::Rng;
use irrt_core::space::{Space, StateSpace};
use irrt_core::validity::{SpaceInformation, StateValidityChecker};
use irrt_core::Problem;

/// A wall `x ∈ [2, 3]` across the whole space: the run never solves.
struct Wall;

impl StateValidityChecker for Wall {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        !(2.0..=3.0).contains(&s[0])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let nodes: usize = args.first().map(|s| s.parse()).transpose()?.unwrap_or(1_000_000);
    let se3 = args.get(1).is_none_or(|s| s == "se3");
    let file = args.get(2).map(PathBuf::from).unwrap_or_else(|| std::env::temp_dir().join("irrt-session-speed.irrts"));
    let (space, start, goal, path) = if se3 {
        let s = Space::se3([-10.0; 3], [10.0; 3])?;
        let q = |x: f64| vec![x, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        (s, q(-8.0), q(8.0), [q(-8.0), q(0.0), vec![2.5, 0.5, 0.5, 0.0, 0.0, 0.0, 1.0]].concat())
    } else {
        let s = Space::se2([-10.0; 2], [10.0; 2])?;
        (s, vec![-8.0, 0.0, 0.0], vec![8.0, 0.0, 0.0], vec![-8.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.5, 4.0, 1.0])
    };
    let si = Arc::new(SpaceInformation::new(space, Arc::new(Wall), 0.01));
    let problem = Problem::new(si, start, goal, 1e-6)?;
    let config = IrrtConfig { goal_bias: 0.0, seed: 1, ..IrrtConfig::default() };
    let user = SimulatedUser::new(&problem.si.space, path, 1e-5, UserClock::Iterations, 0.05, None, 1)?;
    let mut source = UserSource::Simulated(Box::new(user));
    let mut small = IrrtPlanner::new(problem.clone(), config)?;
    small.solve(&Termination::new().with_max_iterations(2000), &mut source);
    let mut state = small.snapshot();
    let mut rng = Rng::seed_from_u64(7);
    let n = problem.state_len();
    state.states = vec![0.0; nodes * n];
    for q in state.states.chunks_exact_mut(n) {
        problem.si.space.sample_uniform(&mut rng, q);
    }
    state.parents = (0..nodes).map(|i| if i == 0 { u32::MAX } else { rng.below(i) as u32 }).collect();
    state.classes = (0..nodes).map(|_| rng.below(3) as u8).collect();
    state.stats = (0..nodes)
        .map(|_| NodeStats {
            extensions: rng.below(9) as u32,
            collisions: rng.below(5) as u32,
            blockage: rng.uniform01() as f32,
        })
        .collect();
    let t = Instant::now();
    let planner = IrrtPlanner::restore(problem.clone(), state)?;
    println!(
        "a planner with {} nodes ({}), built in {:.1} s",
        planner.tree().len(),
        if se3 { "SE(3)" } else { "SE(2)" },
        t.elapsed().as_secs_f64()
    );

    let t = Instant::now();
    let snapshot = SessionSnapshot::of(&planner, &source);
    let pause = t.elapsed();
    let t = Instant::now();
    let bytes = session_file::write(&file, &snapshot, problem.fingerprint(), "wall", "")?;
    let write = t.elapsed();
    let t = Instant::now();
    let saved = session_file::read(&file)?;
    let read = t.elapsed();
    let t = Instant::now();
    saved.check_problem(&problem)?;
    let check = t.elapsed();
    let t = Instant::now();
    let restored = IrrtPlanner::restore(problem, saved.snapshot.planner.clone())?;
    let restore = t.elapsed();
    assert!(saved.snapshot == snapshot && restored.tree().len() == planner.tree().len());
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    println!("file {} : {:.1} MB, {:.1} bytes/node", file.display(), bytes as f64 / 1e6, bytes as f64 / nodes as f64);
    println!("save: planner pause (state copy) {:.1} ms, encode + write {:.1} ms", ms(pause), ms(write));
    println!(
        "load: read + checksum + decode {:.1} ms, problem check {:.1} ms, restore (index rebuild) {:.1} ms",
        ms(read),
        ms(check),
        ms(restore)
    );
    Ok(())
}
