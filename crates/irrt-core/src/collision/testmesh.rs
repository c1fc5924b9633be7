//! Generated meshes for the tests: a torus-like ring (the environment), a
//! key-like bar (the robot) and random soups, each with some zero-area and
//! duplicate triangles mixed in; and walls extruded from a plan, as the
//! OMPL.app 2D problems are (every triangle horizontal or vertical).

use super::trimesh::TriMesh;
use crate::rng::Rng;
use std::f64::consts::TAU;

fn push(m: &mut TriMesh, p: [f64; 3]) -> u32 {
    m.vertices.push(p);
    (m.vertices.len() - 1) as u32
}

/// A torus around the z axis (tube radius `minor`, ring radius `major`),
/// `segments` x `sides` quads, vertices jittered by up to `wobble` x `minor`,
/// plus `degenerate` zero-area triangles: needles sticking out of the tube
/// (hittable on their own), point triangles and duplicates.
pub fn ring(
    minor: f64,
    major: f64,
    wobble: f64,
    segments: usize,
    sides: usize,
    degenerate: usize,
    seed: u64,
) -> TriMesh {
    let mut rng = Rng::seed_from_u64(seed);
    let mut m = TriMesh::default();
    for i in 0..segments {
        let u = TAU * i as f64 / segments as f64;
        for j in 0..sides {
            let v = TAU * j as f64 / sides as f64;
            let r = minor * (1.0 + wobble * rng.uniform(-0.5, 0.5));
            let rho = major + r * v.cos();
            push(&mut m, [rho * u.cos(), rho * u.sin(), r * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % segments) * sides + (j % sides)) as u32;
    for i in 0..segments {
        for j in 0..sides {
            m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    for k in 0..degenerate {
        let (i, j) = (rng.below(segments), rng.below(sides));
        let u = TAU * i as f64 / segments as f64;
        let v = TAU * j as f64 / sides as f64;
        let base = m.vertices[id(i, j) as usize];
        let out = [u.cos() * v.cos(), u.sin() * v.cos(), v.sin()];
        let len = minor * rng.uniform(0.3, 1.0);
        let tip = push(&mut m, [base[0] + len * out[0], base[1] + len * out[1], base[2] + len * out[2]]);
        let b = id(i, j);
        match k % 4 {
            // Exactly collinear: a repeated corner.
            0 => m.triangles.push([b, tip, tip]),
            // Collinear up to rounding: the midpoint as third corner.
            1 => {
                let mid = push(
                    &mut m,
                    [base[0] + 0.5 * len * out[0], base[1] + 0.5 * len * out[1], base[2] + 0.5 * len * out[2]],
                );
                m.triangles.push([mid, b, tip]);
            }
            2 => m.triangles.push([b, b, b]),
            _ => {
                let t = m.triangles[rng.below(2 * segments * sides)];
                m.triangles.push(t);
            }
        }
    }
    m
}

/// A bar along x (`length`, polygonal section of `sides` and radius
/// `radius`) with a prong along y at one end — a key — plus `degenerate`
/// zero-area triangles: a needle continuing the bar and point triangles.
pub fn key(length: f64, radius: f64, sides: usize, degenerate: usize) -> TriMesh {
    let mut m = TriMesh::default();
    prism(&mut m, [-0.5 * length, 0.0, 0.0], 0, length, radius, sides);
    prism(&mut m, [0.5 * length - radius, 0.0, 0.0], 1, 0.4 * length, 0.7 * radius, sides);
    for k in 0..degenerate {
        let a = push(&mut m, [-0.5 * length, 0.0, 0.0]);
        let tip = push(&mut m, [-0.5 * length - 0.5 * length * (1.0 + k as f64) / degenerate as f64, 0.0, 0.0]);
        if k % 2 == 0 {
            m.triangles.push([a, tip, tip]);
        } else {
            m.triangles.push([tip, tip, tip]);
        }
    }
    m
}

/// A closed prism starting at `start`, along axis `axis` (0 = x, 1 = y).
fn prism(m: &mut TriMesh, start: [f64; 3], axis: usize, length: f64, radius: f64, sides: usize) {
    let place = |along: f64, a: f64, b: f64| -> [f64; 3] {
        match axis {
            0 => [start[0] + along, start[1] + a, start[2] + b],
            _ => [start[0] + a, start[1] + along, start[2] + b],
        }
    };
    let first = m.vertices.len() as u32;
    for end in 0..2 {
        for j in 0..sides {
            let t = TAU * j as f64 / sides as f64;
            m.vertices.push(place(end as f64 * length, radius * t.cos(), radius * t.sin()));
        }
    }
    let c0 = push(m, place(0.0, 0.0, 0.0));
    let c1 = push(m, place(length, 0.0, 0.0));
    let s = sides as u32;
    for j in 0..s {
        let (a, b) = (first + j, first + (j + 1) % s);
        m.triangles.push([a, b, b + s]);
        m.triangles.push([a, b + s, a + s]);
        m.triangles.push([c0, b, a]);
        m.triangles.push([c1, a + s, b + s]);
    }
}

/// `n` random triangles of assorted sizes in [-1, 1]^3, every tenth of them
/// degenerate (collinear or a point).
pub fn soup(n: usize, seed: u64) -> TriMesh {
    let mut rng = Rng::seed_from_u64(seed);
    let mut m = TriMesh::default();
    for k in 0..n {
        let c = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
        let s = 0.3 * rng.uniform01().powi(2);
        let corner = |rng: &mut Rng| [c[0] + s * rng.normal(), c[1] + s * rng.normal(), c[2] + s * rng.normal()];
        let a = corner(&mut rng);
        let b = corner(&mut rng);
        let third = match k % 10 {
            0 => a,
            1 => [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])],
            _ => corner(&mut rng),
        };
        let (ia, ib) = (push(&mut m, a), push(&mut m, b));
        let ic = push(&mut m, third);
        m.triangles.push([ia, ib, ic]);
    }
    m
}

/// `n` walls standing on z = 0, each a box `height` tall extruded from a
/// random rectangle of the x y square `[-reach, reach]^2` turned by a random
/// angle (12 triangles, 8 vertices; caps at z = 0 and z = `height`).
pub fn walls(n: usize, reach: f64, height: f64, seed: u64) -> TriMesh {
    let mut rng = Rng::seed_from_u64(seed);
    let mut m = TriMesh::default();
    for _ in 0..n {
        let (cx, cy) = (rng.uniform(-reach, reach), rng.uniform(-reach, reach));
        let (hx, hy) = (rng.uniform(0.02, 0.4) * reach, rng.uniform(0.005, 0.05) * reach);
        let (sn, cs) = rng.uniform(0.0, TAU).sin_cos();
        let base = m.vertices.len() as u32;
        for z in [0.0, height] {
            for (u, v) in [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)] {
                push(&mut m, [cx + cs * u - sn * v, cy + sn * u + cs * v, z]);
            }
        }
        let quad = |m: &mut TriMesh, [a, b, c, d]: [u32; 4]| {
            m.triangles.push([base + a, base + b, base + c]);
            m.triangles.push([base + a, base + c, base + d]);
        };
        quad(&mut m, [0, 3, 2, 1]);
        quad(&mut m, [4, 5, 6, 7]);
        for k in 0..4 {
            let k1 = (k + 1) % 4;
            quad(&mut m, [k, k1, k1 + 4, k + 4]);
        }
    }
    m
}
