//! The k-d structures (the incremental tree and the forest) must return
//! exactly what brute force returns (ids and distances, ties by smaller id)
//! at every size, with inserts interleaved with queries, on uniform,
//! clustered, duplicated, tie-heavy and sorted data.

use super::query::f32_at_least;
use super::*;
use crate::rng::Rng;
use proptest::prelude::*;

fn spaces() -> Vec<Space> {
    vec![
        Space::real_vector(vec![-1.0, 0.0, -3.0], vec![2.0, 5.0, -1.0]).unwrap(),
        Space::se2([-2.0, 0.0], [2.0, 3.0]).unwrap(),
        Space::se3([-1.0, -2.0, 0.0], [1.0, 2.0, 4.0]).unwrap(),
        Space::se3_weighted([-10.0, -10.0, -10.0], [10.0, 10.0, 10.0], 5.0).unwrap(),
        // Longer than the leaves' `f32` pass takes: their rows' exact bounds.
        Space::real_vector(vec![-1.0; 20], vec![1.0; 20]).unwrap(),
    ]
}

#[derive(Clone, Copy, Debug)]
enum Data {
    Uniform,
    /// A few centres with Gaussian spread `10^-e` (down to SE(3)'s distance cutoff).
    Clustered(u32),
    /// Every state repeated several times.
    Duplicates,
    /// Coordinates on a coarse grid (R^n and SE(2)): many exactly equal distances.
    Grid,
}

fn make_state(s: &Space, rng: &mut Rng, data: Data, centres: &[Vec<f64>], prev: &[f64], out: &mut [f64]) {
    let len = s.state_len();
    match data {
        Data::Uniform => s.sample_uniform(rng, out),
        Data::Clustered(e) => {
            let c = &centres[rng.below(centres.len())];
            s.sample_gaussian(rng, c, &vec![10f64.powi(-(e as i32)); s.dimension()], out);
        }
        Data::Duplicates => {
            let n = prev.len() / len;
            if n > 0 && rng.uniform01() < 0.7 {
                let i = rng.below(n);
                out.copy_from_slice(&prev[i * len..(i + 1) * len]);
            } else {
                s.sample_uniform(rng, out);
            }
        }
        Data::Grid => {
            s.sample_uniform(rng, out);
            let n = s.bounds().len();
            for (k, v) in out[..n].iter_mut().enumerate() {
                let lo = s.bounds().low[k];
                *v = lo + ((*v - lo) * 2.0).floor() * 0.5;
            }
            if let Space::Se2(_) = s {
                out[2] = (out[2] / std::f64::consts::FRAC_PI_2).floor() * std::f64::consts::FRAC_PI_2;
            }
            s.enforce_bounds(out);
        }
    }
}

/// Queries: uniform, exactly on stored states, and just next to them.
fn make_query(s: &Space, rng: &mut Rng, states: &[f64], out: &mut [f64]) {
    let len = s.state_len();
    let n = states.len() / len;
    match rng.below(3) {
        1 if n > 0 => {
            let i = rng.below(n);
            out.copy_from_slice(&states[i * len..(i + 1) * len]);
        }
        2 if n > 0 => {
            let i = rng.below(n);
            let mean = states[i * len..(i + 1) * len].to_vec();
            s.sample_gaussian(rng, &mean, &vec![1e-3; s.dimension()], out);
        }
        _ => s.sample_uniform(rng, out),
    }
}

type Make = fn(&Space) -> Box<dyn NearestNeighbors>;

/// The structures under test, by name.
fn structures() -> [(&'static str, Make); 2] {
    [("incremental", |s| Box::new(IncrementalKd::new(s))), ("forest", |s| Box::new(KdForest::new(s)))]
}

fn compare(s: &Space, kd: &dyn NearestNeighbors, lin: &LinearNearest, q: &[f64], states: &[f64]) -> Result<(), String> {
    let a = kd.nearest(q, states, s);
    let b = lin.nearest(q, states, s);
    if a.map(|x| (x.0, x.1.to_bits())) != b.map(|x| (x.0, x.1.to_bits())) {
        return Err(format!("nearest at n={}: kd {a:?} vs linear {b:?}", lin.len()));
    }
    let (mut ka, mut kb) = (Vec::new(), Vec::new());
    for k in [0, 1, 2, 10, 50] {
        kd.k_nearest(q, k, states, s, &mut ka);
        lin.k_nearest(q, k, states, s, &mut kb);
        if ka != kb {
            return Err(format!("k={k} at n={}:\n kd {ka:?}\n lin {kb:?}", lin.len()));
        }
        if ka.len() != k.min(lin.len()) {
            return Err(format!("k={k} returned {} of {}", ka.len(), lin.len()));
        }
    }
    Ok(())
}

/// Inserts `n` points in every structure, querying at the sizes in `checkpoints` (and after every insert up to 40).
fn run(s: &Space, data: Data, seed: u64, n: usize, checkpoints: &[usize], queries: usize) -> Result<(), String> {
    for (name, make) in structures() {
        run_one(make(s).as_mut(), s, data, seed, n, checkpoints, queries).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

fn run_one(
    kd: &mut dyn NearestNeighbors,
    s: &Space,
    data: Data,
    seed: u64,
    n: usize,
    checkpoints: &[usize],
    queries: usize,
) -> Result<(), String> {
    let mut rng = Rng::seed_from_u64(seed);
    let len = s.state_len();
    let centres: Vec<Vec<f64>> = (0..3)
        .map(|_| {
            let mut c = vec![0.0; len];
            s.sample_uniform(&mut rng, &mut c);
            c
        })
        .collect();
    let mut states: Vec<f64> = Vec::with_capacity(n * len);
    let mut lin = LinearNearest::new();
    let mut x = vec![0.0; len];
    let mut q = vec![0.0; len];
    for i in 0..=n {
        if i < 40 || checkpoints.contains(&i) {
            let nq = if i < 40 { 3 } else { queries };
            for _ in 0..nq {
                make_query(s, &mut rng, &states, &mut q);
                compare(s, kd, &lin, &q, &states).map_err(|e| format!("{s:?} {data:?} seed {seed}: {e}"))?;
            }
        }
        if i == n {
            break;
        }
        make_state(s, &mut rng, data, &centres, &states, &mut x);
        states.extend_from_slice(&x);
        kd.add(i as u32, &states, s);
        lin.add(i as u32, &states, s);
        assert_eq!(kd.len(), i + 1);
    }
    Ok(())
}

#[test]
fn matches_brute_force_incrementally_up_to_5000() {
    let cps = [64, 100, 257, 1000, 2048, 5000];
    for s in spaces() {
        for (seed, data) in [Data::Uniform, Data::Clustered(3), Data::Duplicates].into_iter().enumerate() {
            run(&s, data, seed as u64, 5000, &cps, 40).unwrap();
        }
    }
}

#[test]
fn matches_brute_force_on_tight_clusters_and_grids() {
    for s in spaces() {
        for e in [1, 6, 9] {
            run(&s, Data::Clustered(e), 100 + e as u64, 1500, &[100, 500, 1500], 60).unwrap();
        }
        run(&s, Data::Grid, 7, 1500, &[100, 500, 1500], 60).unwrap();
    }
}

#[test]
fn empty_and_small_cases() {
    for (_, make) in structures() {
        empty_and_small(make(&Space::se3([0.0; 3], [1.0; 3]).unwrap()).as_mut());
    }
}

fn empty_and_small(kd: &mut dyn NearestNeighbors) {
    let s = Space::se3([0.0; 3], [1.0; 3]).unwrap();
    let mut out = vec![(9, 9.0)];
    let q = [0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 1.0];
    assert!(kd.is_empty());
    assert_eq!(kd.nearest(&q, &[], &s), None);
    kd.k_nearest(&q, 5, &[], &s, &mut out);
    assert!(out.is_empty(), "out is cleared");
    let states = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0, 1.0, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, -1.0];
    kd.add(0, &states, &s);
    kd.add(1, &states, &s);
    // -q is the same rotation: node 1 sits exactly on the query.
    assert_eq!(kd.nearest(&q, &states, &s), Some((1, 0.0)));
    kd.k_nearest(&q, 5, &states, &s, &mut out);
    assert_eq!(out.len(), 2);
    assert_eq!(out[0], (1, 0.0));
    kd.clear();
    assert_eq!(kd.len(), 0);
    assert_eq!(kd.nearest(&q, &states, &s), None);
}

#[test]
fn ties_go_to_the_smallest_id() {
    for (_, make) in structures() {
        let s = Space::real_vector(vec![-2.0], vec![2.0]).unwrap();
        ties(make(&s).as_mut(), &s);
    }
}

fn ties(kd: &mut dyn NearestNeighbors, s: &Space) {
    let s = s.clone();
    let states: Vec<f64> = (0..200).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
    for i in 0..200 {
        kd.add(i, &states, &s);
    }
    assert_eq!(kd.nearest(&[0.0], &states, &s), Some((0, 1.0)));
    let mut out = Vec::new();
    kd.k_nearest(&[0.0], 4, &states, &s, &mut out);
    assert_eq!(out, vec![(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)]);
    kd.k_nearest(&[-0.5], 3, &states, &s, &mut out);
    assert_eq!(out, vec![(1, 0.5), (3, 0.5), (5, 0.5)]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_histories_match_brute_force(si in 0usize..4, seed: u64, n in 0usize..400, kind in 0u8..4, e in 1u32..10) {
        let s = &spaces()[si];
        let data = match kind {
            0 => Data::Uniform,
            1 => Data::Clustered(e),
            2 => Data::Duplicates,
            _ => Data::Grid,
        };
        let cps: Vec<usize> = (0..=n).step_by(37).collect();
        if let Err(msg) = run(s, data, seed, n, &cps, 5) {
            return Err(TestCaseError::fail(msg));
        }
    }
}

/// `n` uniform states of `s`, one after another.
fn uniform_states(s: &Space, rng: &mut Rng, n: usize) -> Vec<f64> {
    let len = s.state_len();
    let mut states = vec![0.0; n * len];
    for x in states.chunks_exact_mut(len) {
        s.sample_uniform(rng, x);
    }
    states
}

#[test]
fn restoring_all_points_at_once_gives_the_incremental_layout() {
    let s = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
    let mut rng = Rng::seed_from_u64(7);
    let n = 9_000;
    let states = uniform_states(&s, &mut rng, n);
    let mut kd = KdForest::new(&s);
    for i in 0..n {
        kd.add(i as u32, &states, &s);
        let count = i + 1;
        if [1, 31, 32, 33, 127, 128, 129, 500, 512, 2047, 2048, 4000, 8191, 8192, 9000].contains(&count) {
            let restored = KdForest::with_points(&s, &states, count);
            let (a, b) = (kd.slot_sizes(), restored.slot_sizes());
            let trim = |v: &[usize]| v.iter().rposition(|&x| x > 0).map_or(vec![], |k| v[..=k].to_vec());
            assert_eq!(trim(&a), trim(&b), "{count} points");
            assert_eq!(restored.len(), count);
        }
    }
}

/// Spaces whose coordinates leave `f32`'s range (huge bounds) or its
/// normal numbers (tiny bounds): the stored embeddings are scaled before
/// rounding, and the answers stay brute force's.
#[test]
fn matches_brute_force_beyond_f32_range() {
    let huge = 1e150;
    let tiny = 1e-150;
    for s in [
        Space::real_vector(vec![-huge, 0.0], vec![huge, 3.0 * huge]).unwrap(),
        Space::real_vector(vec![-tiny, 0.0], vec![tiny, 3.0 * tiny]).unwrap(),
        Space::se3([-1e60; 3], [1e60; 3]).unwrap(),
    ] {
        assert_ne!(super::embedding_scale(&s), 1.0, "{s:?}");
        for (seed, data) in [Data::Uniform, Data::Clustered(6), Data::Duplicates].into_iter().enumerate() {
            run(&s, data, 300 + seed as u64, 1200, &[100, 500, 1200], 40).unwrap();
        }
    }
    assert_eq!(super::embedding_scale(&spaces()[2]), 1.0);
}

/// An RRT growing down a corridor inserts points in nearly sorted order,
/// and a tree of one value piles every point on the cut: partial
/// rebuilding must keep the incremental tree's depth logarithmic in both,
/// and the answers brute force's.
#[test]
fn the_incremental_tree_stays_shallow_on_sorted_and_equal_points() {
    let s = Space::se3([-1.0, -1.0, -1.0], [1000.0, 1.0, 1.0]).unwrap();
    let len = s.state_len();
    let mut rng = Rng::seed_from_u64(11);
    let n = 20_000;
    for equal in [false, true] {
        let mut states = vec![0.0; n * len];
        let mut kd = IncrementalKd::new(&s);
        let mut lin = LinearNearest::new();
        for i in 0..n {
            let x = &mut states[i * len..(i + 1) * len];
            s.sample_uniform(&mut rng, x);
            if equal {
                x.copy_from_slice(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
            } else {
                x[0] = i as f64 * 0.05;
            }
            kd.add(i as u32, &states, &s);
            lin.add(i as u32, &states, &s);
        }
        // Leaves of 16 to 32 points, children within 3:1 above 128 points.
        let bound = (2.41 * ((n / 16) as f64).log2()).ceil() as usize + 4;
        assert!(kd.depth() <= bound, "equal {equal}: depth {} > {bound}", kd.depth());
        let mut q = vec![0.0; len];
        for _ in 0..50 {
            make_query(&s, &mut rng, &states, &mut q);
            compare(&s, &kd, &lin, &q, &states).unwrap();
        }
    }
}

/// A restored tree is built in one pass with another layout; it must answer
/// what the tree grown point by point answers.
#[test]
fn the_incremental_tree_restored_at_once_answers_the_same() {
    let s = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
    let len = s.state_len();
    let mut rng = Rng::seed_from_u64(3);
    let n = 5_000;
    let states = uniform_states(&s, &mut rng, n);
    let mut kd = IncrementalKd::new(&s);
    for i in 0..n {
        kd.add(i as u32, &states, &s);
        let count = i + 1;
        if [1, 32, 33, 500, 5000].contains(&count) {
            let restored = IncrementalKd::with_points(&s, &states, count);
            assert_eq!(restored.len(), count);
            let mut q = vec![0.0; len];
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for _ in 0..40 {
                make_query(&s, &mut rng, &states[..count * len], &mut q);
                kd.k_nearest(&q, 5, &states, &s, &mut a);
                restored.k_nearest(&q, 5, &states, &s, &mut b);
                assert_eq!(a, b, "{count} points");
            }
        }
    }
}

/// The leaf scan's first cut may drop a row only when the exact test would:
/// its `f32` threshold is never below the `f64` one, and is the nearest such.
#[test]
fn f32_threshold_rounds_up_to_the_nearest_f32() {
    let mut rng = Rng::seed_from_u64(5);
    for _ in 0..20_000 {
        let x = rng.uniform(0.0, 1.0) * 10f64.powf(rng.uniform(-30.0, 30.0));
        let t = f32_at_least(x);
        assert!(f64::from(t) >= x && f64::from(t.next_down()) < x, "{x} -> {t}");
    }
    assert_eq!(f32_at_least(1.5), 1.5);
    assert_eq!(f32_at_least(0.0), 0.0);
    assert_eq!(f32_at_least(1e300), f32::INFINITY);
    assert_eq!(f32_at_least(f64::INFINITY), f32::INFINITY);
    assert_eq!(f32_at_least(f64::NAN), f32::INFINITY);
}

/// The search's portable copy (the one a CPU without AVX2 runs) answers as
/// brute force does, as the copy this CPU runs is checked to above.
#[test]
fn the_portable_search_matches_brute_force() {
    for s in spaces() {
        let mut rng = Rng::seed_from_u64(11);
        let n = 3000;
        let states = uniform_states(&s, &mut rng, n);
        let mut kd = IncrementalKd::new(&s);
        let mut lin = LinearNearest::new();
        for i in 0..n as u32 {
            kd.add(i, &states, &s);
            lin.add(i, &states, &s);
        }
        let mut q = vec![0.0; s.state_len()];
        for _ in 0..300 {
            make_query(&s, &mut rng, &states, &mut q);
            let mut col = Best1 { best: None };
            kd.search_with(&q, &states, &s, &mut col, true);
            assert_eq!(col.best, lin.nearest(&q, &states, &s), "{s:?}");
        }
    }
}
