//! Throughput of the mesh collision checker on given states, for comparison
//! with OMPL + FCL (`ompl_fcl_bench CFG --states STATES OUT`).
//!
//! ```text
//! cargo run --release -p irrt-core --example collision_throughput -- \
//!     ROBOT.obj ENV.obj STATES OUT [--repeat N]
//! ```
//!
//! Inputs:
//! - `ROBOT.obj`, `ENV.obj`: Wavefront OBJ subset — `v x y z` vertex lines and
//!   `f a b c ...` faces with 1-based (or negative, relative) indices, `a/b/c`
//!   forms allowed (texture and normal indices ignored), polygons fanned into
//!   triangles; every other line ignored. The robot already re-centred.
//! - `STATES`: one state per line in OMPL's `.path` layout: `x y theta`
//!   (SE(2), rotation about z) or `x y z qx qy qz qw` (SE(3)).
//!
//! Output: `OUT` gets one line per state, `1` if collision-free, `0` if in
//! collision — the convention of `ompl_fcl_bench --states` (whose `1` also
//! requires the state inside the bounds, so give states inside them).
//! Stdout: one line per timed pass and a summary with the median checks/s.
//! As in `ompl_fcl_bench`, 200 untimed checks warm up first, and the timed
//! loop includes turning each state into a pose.

use std::error::Error;
use std::fs;
use std::time::Instant;

use irrt_core::collision::{collide, Bvh, TriMesh};
use nalgebra::{Matrix3, Vector3};

type AnyResult<T> = Result<T, Box<dyn Error>>;

fn parse_obj(path: &str) -> AnyResult<TriMesh> {
    let text = fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut mesh = TriMesh::default();
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let at = || format!("{path}:{}", lineno + 1);
        match words.next() {
            Some("v") => {
                let mut c = [0.0; 3];
                for x in &mut c {
                    *x = words
                        .next()
                        .ok_or_else(|| format!("{}: short vertex", at()))?
                        .parse()
                        .map_err(|e| format!("{}: {e}", at()))?;
                }
                mesh.vertices.push(c);
            }
            Some("f") => {
                let n = mesh.vertices.len() as i64;
                let mut corners = Vec::new();
                for w in words {
                    let i: i64 = w.split('/').next().unwrap_or("").parse().map_err(|e| format!("{}: {e}", at()))?;
                    let i = if i < 0 { n + i } else { i - 1 };
                    let i = u32::try_from(i).map_err(|_| format!("{}: bad index {w}", at()))?;
                    corners.push(i);
                }
                if corners.len() < 3 {
                    return Err(format!("{}: face with fewer than 3 corners", at()).into());
                }
                for k in 1..corners.len() - 1 {
                    mesh.triangles.push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(mesh)
}

/// Rotation of a unit quaternion, with Eigen's `toRotationMatrix` arithmetic
/// (what OMPL.app's FCL checker uses), so both tools see the same matrix.
fn quaternion_matrix(x: f64, y: f64, z: f64, w: f64) -> Matrix3<f64> {
    let (tx, ty, tz) = (2.0 * x, 2.0 * y, 2.0 * z);
    let (twx, twy, twz) = (tx * w, ty * w, tz * w);
    let (txx, txy, txz) = (tx * x, ty * x, tz * x);
    let (tyy, tyz, tzz) = (ty * y, tz * y, tz * z);
    Matrix3::new(
        1.0 - (tyy + tzz),
        txy - twz,
        txz + twy,
        txy + twz,
        1.0 - (txx + tzz),
        tyz - twx,
        txz - twy,
        tyz + twx,
        1.0 - (txx + tyy),
    )
}

/// Rotation about z, with Eigen's `AngleAxis::toRotationMatrix` arithmetic.
fn yaw_matrix(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, (1.0 - c) + c)
}

/// OMPL's SO(3) `enforceBounds`: re-normalise only when off by more than 1e-9.
fn normalised(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n < 1e-9 {
        [0.0, 0.0, 0.0, 1.0]
    } else if (n - 1.0).abs() > 1e-9 {
        q.map(|v| v / n)
    } else {
        q
    }
}

#[derive(Clone, Copy)]
enum State {
    Se2([f64; 3]),
    Se3([f64; 7]),
}

fn parse_states(path: &str) -> AnyResult<Vec<State>> {
    let text = fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut states = Vec::new();
    for (lineno, line) in text.lines().enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{path}:{}: {e}", lineno + 1))?;
        match v.len() {
            0 => {}
            3 => states.push(State::Se2([v[0], v[1], v[2]])),
            7 => {
                let q = normalised([v[3], v[4], v[5], v[6]]);
                states.push(State::Se3([v[0], v[1], v[2], q[0], q[1], q[2], q[3]]));
            }
            n => return Err(format!("{path}:{}: {n} numbers, want 3 (SE(2)) or 7 (SE(3))", lineno + 1).into()),
        }
    }
    Ok(states)
}

#[inline]
fn pose(s: &State) -> (Matrix3<f64>, Vector3<f64>) {
    match *s {
        State::Se2([x, y, theta]) => (yaw_matrix(theta), Vector3::new(x, y, 0.0)),
        State::Se3([x, y, z, qx, qy, qz, qw]) => (quaternion_matrix(qx, qy, qz, qw), Vector3::new(x, y, z)),
    }
}

fn check_all(robot: &Bvh, env: &Bvh, states: &[State], out: &mut [bool]) {
    for (s, hit) in states.iter().zip(out.iter_mut()) {
        let (r, t) = pose(s);
        *hit = collide(robot, &r, &t, env);
    }
}

fn main() -> AnyResult<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        return Err("usage: collision_throughput ROBOT.obj ENV.obj STATES OUT [--repeat N]".into());
    }
    let repeat = match args.get(5).map(String::as_str) {
        Some("--repeat") => args.get(6).ok_or("--repeat needs a count")?.parse::<usize>()?.max(1),
        Some(other) => return Err(format!("unknown option {other}").into()),
        None => 1,
    };
    let (robot_mesh, env_mesh) = (parse_obj(&args[1])?, parse_obj(&args[2])?);
    let states = parse_states(&args[3])?;

    // SE(2) states only turn about z: trees with every box on z, as
    // `irrt-core` builds them for SE(2) problems (`Bvh::build_z_aligned`).
    let planar = states.iter().all(|s| matches!(s, State::Se2(_)));
    let build = if planar { Bvh::build_z_aligned } else { Bvh::build };
    let t0 = Instant::now();
    let robot = build(&robot_mesh, "robot")?;
    let t1 = Instant::now();
    let env = build(&env_mesh, "environment")?;
    let t2 = Instant::now();
    println!(
        "robot {} triangles (tree {:.1} ms), environment {} triangles (tree {:.1} ms), {} states",
        robot.triangle_count(),
        (t1 - t0).as_secs_f64() * 1e3,
        env.triangle_count(),
        (t2 - t1).as_secs_f64() * 1e3,
        states.len()
    );

    let mut hits = vec![false; states.len()];
    let warm = states.len().min(200);
    check_all(&robot, &env, &states[..warm], &mut hits[..warm]);
    let mut rates = Vec::with_capacity(repeat);
    for pass in 0..repeat {
        let start = Instant::now();
        check_all(&robot, &env, &states, &mut hits);
        let secs = start.elapsed().as_secs_f64();
        let rate = states.len() as f64 / secs;
        println!("pass {pass}: {:.6} s, {rate:.1} checks/s", secs);
        rates.push(rate);
    }
    rates.sort_by(f64::total_cmp);
    let colliding = hits.iter().filter(|&&h| h).count();
    println!(
        "states={} colliding={} collision_fraction={:.4} median_checks_per_s={:.1}",
        states.len(),
        colliding,
        colliding as f64 / states.len().max(1) as f64,
        rates[rates.len() / 2]
    );
    let text: String = hits.iter().map(|&h| if h { "0\n" } else { "1\n" }).collect();
    fs::write(&args[4], text).map_err(|e| format!("{}: {e}", args[4]))?;
    Ok(())
}
