//! An OMPL.app-style rigid-body problem planned with irrt-core alone (no
//! Python): a bar must pass through a square window in a wall, in SE(3).
//! The meshes are generated here; `Problem::rigid_body` gives OMPL.app's
//! defaults (rotation weight, validation resolution, goal threshold);
//! RRT-Connect plans on an iteration budget and the path is validated
//! state by state and motion by motion.
//!
//! ```text
//! cargo run --release -p irrt-core --example rigid_body_se3 -- [MAX_ITERATIONS] [SEED]
//! ```
//!
//! `cargo test -p irrt-core` runs it on a small budget (its test below). The
//! window leaves the bar 0.5 to spare on each side: a narrow passage, so the
//! iterations needed vary much with the seed.

use irrt_core::collision::TriMesh;
use irrt_core::path::{path_length, validate_path};
use irrt_core::planner::{RrtConnect, RrtConnectConfig, Status, Termination};
use irrt_core::rigid_body::RigidBodySpace;
use irrt_core::space::{Bounds, StateSpace};
use irrt_core::{IrrtError, Problem};

/// Half the side of the square window in the wall.
const WINDOW: f64 = 0.8;
/// The bar's half sizes: longer than the window is wide, so it goes through lengthwise.
const BAR: [f64; 3] = [1.5, 0.3, 0.3];

/// Appends the 12 triangles of the box `centre ± half` to `mesh`.
fn add_box(mesh: &mut TriMesh, centre: [f64; 3], half: [f64; 3]) {
    let base = mesh.vertices.len() as u32;
    for k in 0..8 {
        let sign = |bit: u32| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
        mesh.vertices.push([
            centre[0] + sign(0) * half[0],
            centre[1] + sign(1) * half[1],
            centre[2] + sign(2) * half[2],
        ]);
    }
    // Two triangles per face, corners numbered by their sign bits (x: 1, y: 2, z: 4).
    let faces = [[0, 2, 6, 4], [1, 5, 7, 3], [0, 4, 5, 1], [2, 3, 7, 6], [0, 1, 3, 2], [4, 6, 7, 5]];
    for [a, b, c, d] in faces {
        mesh.triangles.push([base + a, base + b, base + c]);
        mesh.triangles.push([base + a, base + c, base + d]);
    }
}

/// A wall across x = 0 (0.2 thick, 10 × 10) with a square window in its middle.
fn wall_with_window() -> TriMesh {
    let mut wall = TriMesh::default();
    let (t, h, w) = (0.1, 5.0, WINDOW);
    let side = 0.5 * (h - w); // half-height of the slabs above and below the window
    add_box(&mut wall, [0.0, 0.0, w + side], [t, h, side]);
    add_box(&mut wall, [0.0, 0.0, -(w + side)], [t, h, side]);
    add_box(&mut wall, [0.0, w + side, 0.0], [t, side, w]);
    add_box(&mut wall, [0.0, -(w + side), 0.0], [t, side, w]);
    wall
}

/// What one run found.
pub struct Report {
    pub status: Status,
    pub iterations: u64,
    pub nodes: usize,
    pub checks: u64,
    pub waypoints: usize,
    pub length: f64,
}

/// Builds the problem and plans with RRT-Connect for at most `max_iterations`.
pub fn plan(max_iterations: u64, seed: u64) -> Result<Report, IrrtError> {
    let mut robot = TriMesh::default();
    add_box(&mut robot, [0.0; 3], BAR);
    let bounds = Bounds::new(vec![-5.0; 3], vec![5.0; 3]);
    // Start and goal across the wall, the bar turned sideways (a quarter turn about z): it must turn to pass.
    let (s, c) = (std::f64::consts::FRAC_PI_4.sin(), std::f64::consts::FRAC_PI_4.cos());
    let start = vec![-3.0, 1.0, 0.5, 0.0, 0.0, s, c];
    let goal = vec![3.0, -1.0, -0.5, 0.0, 0.0, s, c];
    let problem = Problem::rigid_body(RigidBodySpace::Se3, bounds, robot, wall_with_window(), start, goal).build()?;
    let si = problem.si.clone();
    let result = RrtConnect::new(problem, RrtConnectConfig { seed, ..RrtConnectConfig::default() })
        .solve(&Termination::new().with_max_iterations(max_iterations))?;
    if result.solved() {
        if let Err(defect) = validate_path(&si, &result.path) {
            return Err(IrrtError::PlannerFailure(format!("the planner returned an invalid path: {defect:?}")));
        }
    }
    Ok(Report {
        status: result.status,
        iterations: result.iterations,
        nodes: result.nodes,
        checks: result.checks,
        waypoints: result.path.len() / si.space.state_len(),
        length: path_length(&si, &result.path),
    })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: u64| match args.get(i) {
        None => default,
        Some(a) => a.parse().unwrap_or_else(|_| {
            eprintln!("rigid_body_se3: argument {}: expected a whole number, got '{a}'", i + 1);
            std::process::exit(2)
        }),
    };
    match plan(number(0, 100_000), number(1, 1)) {
        Ok(r) => {
            let path = if r.waypoints > 0 {
                format!("a valid path of {} states, length {:.3}", r.waypoints, r.length)
            } else {
                "no path".to_string()
            };
            println!(
                "{}: {} iterations, {} nodes, {} checks; {path}",
                r.status.as_str(),
                r.iterations,
                r.nodes,
                r.checks
            );
        }
        Err(e) => {
            eprintln!("rigid_body_se3: {e}");
            std::process::exit(1)
        }
    }
}

#[cfg(test)]
mod tests {
    /// On a small iteration budget (never wall clock; seed 3 needs about
    /// 2,000 iterations, other seeds up to 90,000), a valid path that turns
    /// the bar: the straight motion, the bar sideways, hits the wall.
    #[test]
    fn rrt_connect_passes_the_bar_through_the_window_on_a_small_budget() {
        let r = super::plan(10_000, 3).unwrap();
        assert_eq!(r.status, irrt_core::planner::Status::ExactSolution);
        assert!(r.waypoints >= 3, "{} states", r.waypoints);
    }
}
