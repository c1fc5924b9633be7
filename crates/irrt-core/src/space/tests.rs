//! Property tests shared by every space: the metric and group laws the
//! planners rely on, the nearest-neighbour embedding bound, and sampling.

use super::se2::angle_diff;
use super::*;
use crate::rng::Rng;
use proptest::prelude::*;

/// The spaces under test, including non-default rotation weights.
fn spaces() -> Vec<Space> {
    vec![
        Space::real_vector(vec![-1.0, 0.0, -3.0], vec![2.0, 5.0, -1.0]).unwrap(),
        Space::se2([-2.0, 0.0], [2.0, 3.0]).unwrap(),
        Space::se2_weighted([-20.0, -10.0], [20.0, 30.0], 3.0).unwrap(),
        Space::se3([-1.0, -2.0, 0.0], [1.0, 2.0, 4.0]).unwrap(),
        Space::se3_weighted([-10.0, -10.0, -10.0], [10.0, 10.0, 10.0], 0.3).unwrap(),
    ]
}

/// How far OMPL's SO(3) distance may sit below the true half-angle (its
/// 1 - 1e-9 cutoff), plus floating-point room.
fn metric_tol(s: &Space) -> f64 {
    match s {
        Space::Se3(se3) => 1e-10 + 5e-5 * se3.rotation_weight(),
        _ => 1e-10,
    }
}

/// Distance between two states treating θ ≡ θ + 2π and q ≡ -q, with exact arithmetic on
/// the representation (not the space's metric, which has a cutoff).
fn rep_gap(s: &Space, a: &[f64], b: &[f64]) -> f64 {
    let n = s.bounds().len();
    let mut g = a[..n].iter().zip(&b[..n]).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    match s {
        Space::RealVector(_) => {}
        Space::Se2(_) => g = g.max(angle_diff(a[2], b[2]).abs()),
        Space::Se3(_) => {
            let minus = (3..7).fold(0.0_f64, |m, i| m.max((a[i] - b[i]).abs()));
            let plus = (3..7).fold(0.0_f64, |m, i| m.max((a[i] + b[i]).abs()));
            g = g.max(minus.min(plus));
        }
    }
    g
}

/// A pair of states: independent (mode 0), `b` near `a` at scale 10^-e (mode 1), or equal.
fn pair(s: &Space, seed: u64, mode: u8, e: u32) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng::seed_from_u64(seed);
    let mut a = vec![0.0; s.state_len()];
    let mut b = vec![0.0; s.state_len()];
    s.sample_uniform(&mut rng, &mut a);
    match mode {
        0 => s.sample_uniform(&mut rng, &mut b),
        1 => {
            let sigma = vec![10f64.powi(-(e as i32)); s.dimension()];
            s.sample_gaussian(&mut rng, &a, &sigma, &mut b);
        }
        _ => b.copy_from_slice(&a),
    }
    (a, b)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `|Δ_T| + min_s |Δ_R(s)|` and `max_k |Δ_k|` for the minimising sign: the embed contract's right-hand sides.
fn embed_bounds(s: &Space, a: &[f64], b: &[f64]) -> (f64, f64) {
    let m = s.embedding_len();
    let split = s.embedding_split();
    let mut eb = vec![0.0; m];
    s.embed(b, 1.0, &mut eb);
    let mut best = (f64::INFINITY, f64::INFINITY);
    for sign in [1.0, -1.0] {
        let mut ea = vec![0.0; m];
        s.embed(a, sign, &mut ea);
        let d: Vec<f64> = ea.iter().zip(&eb).map(|(x, y)| x - y).collect();
        let grouped = norm(&d[..split]) + norm(&d[split..]);
        let coord = d.iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
        if grouped < best.0 {
            best = (grouped, coord);
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn identity_and_symmetry(si in 0usize..5, seed: u64, mode in 0u8..3, e in 0u32..9, t in 0.0f64..1.0) {
        let s = &spaces()[si];
        let (a, b) = pair(s, seed, mode, e);
        prop_assert_eq!(s.distance(&a, &a), 0.0);
        let mut o = vec![0.0; s.state_len()];
        s.interpolate(&a, &a, t, &mut o);
        prop_assert!(rep_gap(s, &o, &a) < 1e-12, "{:?} -> {:?}", a, o);
        prop_assert!((s.distance(&a, &b) - s.distance(&b, &a)).abs() < 1e-12);
        prop_assert!(s.distance(&a, &b) >= 0.0);
        prop_assert!(s.distance(&a, &b) <= s.maximum_extent() + 1e-12);
    }

    #[test]
    fn interpolation_endpoints_and_geodesic(si in 0usize..5, seed: u64, mode in 0u8..3, e in 0u32..9, t in 0.0f64..1.0) {
        let s = &spaces()[si];
        let (a, b) = pair(s, seed, mode, e);
        let mut o = vec![0.0; s.state_len()];
        s.interpolate(&a, &b, 0.0, &mut o);
        prop_assert!(rep_gap(s, &o, &a) < 1e-12, "t=0: {:?} vs {:?}", o, a);
        s.interpolate(&a, &b, 1.0, &mut o);
        prop_assert!(rep_gap(s, &o, &b) < 1e-12, "t=1: {:?} vs {:?}", o, b);
        s.interpolate(&a, &b, t, &mut o);
        prop_assert!(s.satisfies_bounds(&o), "{:?}", o);
        let d = s.distance(&a, &b);
        let tol = 2.0 * metric_tol(s);
        prop_assert!((s.distance(&a, &o) - t * d).abs() < tol, "d(a,m)={} t d={}", s.distance(&a, &o), t * d);
        prop_assert!((s.distance(&o, &b) - (1.0 - t) * d).abs() < tol);
    }

    #[test]
    fn triangle_inequality(si in 0usize..5, seed: u64, mode in 0u8..3, e in 0u32..9, seed2: u64) {
        let s = &spaces()[si];
        let (a, b) = pair(s, seed, mode, e);
        let (_, c) = pair(s, seed2, 0, 0);
        // Also a c close to both, where the SO(3) cutoff matters.
        let mut m = vec![0.0; s.state_len()];
        s.interpolate(&a, &b, 0.5, &mut m);
        for c in [&c, &m] {
            prop_assert!(s.distance(&a, c) <= s.distance(&a, &b) + s.distance(&b, c) + 2.0 * metric_tol(s));
        }
    }

    #[test]
    fn retract_inverts_log(si in 0usize..5, seed: u64, mode in 0u8..3, e in 0u32..9) {
        let s = &spaces()[si];
        let (a, b) = pair(s, seed, mode, e);
        let mut v = vec![0.0; s.dimension()];
        s.log(&a, &b, &mut v);
        let mut o = vec![0.0; s.state_len()];
        s.retract(&a, &v, &mut o);
        prop_assert!(rep_gap(s, &o, &b) < 1e-12, "{:?} vs {:?}", o, b);
        // The tangent vector is the shortest one: it realises the distance.
        let n = s.bounds().len();
        let tn = norm(&v[..n]);
        let rot = match s {
            Space::RealVector(_) => 0.0,
            Space::Se2(x) => x.rotation_weight() * v[2].abs(),
            Space::Se3(x) => x.rotation_weight() * 0.5 * norm(&v[3..6]),
        };
        prop_assert!((tn + rot - s.distance(&a, &b)).abs() < metric_tol(s) + 1e-9);
    }

    #[test]
    fn log_inverts_retract(si in 0usize..5, seed: u64, v0 in prop::collection::vec(-1.0f64..1.0, 6), scale in 1e-6f64..1.0) {
        let s = &spaces()[si];
        let mut rng = Rng::seed_from_u64(seed);
        let mut a = vec![0.0; s.state_len()];
        s.sample_uniform(&mut rng, &mut a);
        // |rotation| <= sqrt(3) · 1.7 < π: inside the injectivity radius.
        let v: Vec<f64> = v0[..s.dimension()].iter().map(|x| x * scale * 1.7).collect();
        let mut o = vec![0.0; s.state_len()];
        s.retract(&a, &v, &mut o);
        let mut back = vec![0.0; s.dimension()];
        s.log(&a, &o, &mut back);
        for (x, y) in back.iter().zip(&v) {
            prop_assert!((x - y).abs() < 1e-12, "{:?} vs {:?}", back, v);
        }
    }

    #[test]
    fn embedding_bounds_distance(si in 0usize..5, seed: u64, mode in 0u8..3, e in 0u32..9, wobble in -0.9f64..0.9) {
        let s = &spaces()[si];
        let (mut a, b) = pair(s, seed, mode, e);
        if let Space::Se3(_) = s {
            // Quaternions are only unit up to OMPL's 1e-9 tolerance.
            for c in &mut a[3..7] {
                *c *= 1.0 + wobble * 1e-9;
            }
            prop_assume!(s.satisfies_bounds(&a));
        }
        let d = s.distance(&a, &b) + s.embedding_slack() + 1e-12;
        let (grouped, coord) = embed_bounds(s, &a, &b);
        prop_assert!(grouped <= d, "grouped {} > d {}", grouped, d);
        prop_assert!(coord <= d);
        let (grouped_ba, _) = embed_bounds(s, &b, &a);
        prop_assert!(grouped_ba <= d);
        // Not vacuous: without the cutoff slack the bound is tight to first order.
        if mode == 0 {
            prop_assert!(grouped >= 0.5 * s.distance(&a, &b) - 1e-12);
        }
    }

    #[test]
    fn samples_satisfy_bounds(si in 0usize..5, seed: u64, sig in 0.0f64..10.0) {
        let s = &spaces()[si];
        let mut rng = Rng::seed_from_u64(seed);
        let mut a = vec![0.0; s.state_len()];
        let mut b = vec![0.0; s.state_len()];
        for _ in 0..20 {
            s.sample_uniform(&mut rng, &mut a);
            prop_assert!(s.satisfies_bounds(&a), "{:?}", a);
            let sigma = vec![sig; s.dimension()];
            s.sample_gaussian(&mut rng, &a, &sigma, &mut b);
            prop_assert!(s.satisfies_bounds(&b), "{:?}", b);
        }
    }
}

#[test]
fn embedding_slack_is_needed_only_for_se3_cutoff() {
    // Rotations just below OMPL's cutoff have distance 0 but a non-zero chord.
    let s = Space::se3([0.0; 3], [1.0; 3]).unwrap();
    let a = [0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 1.0];
    let q = se3::quat_exp(&[8e-5, 0.0, 0.0]);
    let b = [0.5, 0.5, 0.5, q[0], q[1], q[2], q[3]];
    assert_eq!(s.distance(&a, &b), 0.0);
    let (grouped, _) = embed_bounds(&s, &a, &b);
    assert!(grouped > 1e-5 && grouped <= s.embedding_slack());
}

#[test]
fn gaussian_moments_in_tangent_coordinates() {
    let cases: Vec<(Space, Vec<f64>, Vec<f64>)> = vec![
        (spaces()[0].clone(), vec![0.5, 2.5, -2.0], vec![0.1, 0.2, 0.05]),
        (spaces()[1].clone(), vec![0.0, 1.5, 3.0], vec![0.1, 0.2, 0.5]),
        (spaces()[3].clone(), vec![0.0, 0.0, 2.0, 0.1, -0.7, 0.1, 0.7], vec![0.1, 0.2, 0.15, 0.3, 0.1, 0.5]),
    ];
    for (s, mut mean, sigma) in cases {
        s.enforce_bounds(&mut mean);
        let mut rng = Rng::seed_from_u64(42);
        let n = 20_000;
        let dim = s.dimension();
        let (mut m1, mut m2) = (vec![0.0; dim], vec![0.0; dim]);
        let mut x = vec![0.0; s.state_len()];
        let mut v = vec![0.0; dim];
        for _ in 0..n {
            s.sample_gaussian(&mut rng, &mean, &sigma, &mut x);
            s.log(&mean, &x, &mut v);
            for k in 0..dim {
                m1[k] += v[k];
                m2[k] += v[k] * v[k];
            }
        }
        for k in 0..dim {
            let mu = m1[k] / n as f64;
            let sd = (m2[k] / n as f64 - mu * mu).sqrt();
            // 5 standard errors for the mean, 4% for the deviation (its error is ~0.5%).
            assert!(mu.abs() < 5.0 * sigma[k] / (n as f64).sqrt(), "{s:?} dim {k}: mean {mu}");
            assert!((sd / sigma[k] - 1.0).abs() < 0.04, "{s:?} dim {k}: sd {sd} vs {}", sigma[k]);
        }
    }
}

#[test]
fn sampling_is_deterministic_per_seed() {
    for s in spaces() {
        let draw = |seed| {
            let mut rng = Rng::seed_from_u64(seed);
            let mut x = vec![0.0; s.state_len()];
            s.sample_uniform(&mut rng, &mut x);
            let mean = x.clone();
            s.sample_gaussian(&mut rng, &mean, &vec![0.1; s.dimension()], &mut x);
            x
        };
        assert_eq!(draw(9), draw(9));
        assert_ne!(draw(9), draw(10));
    }
}

#[test]
fn uniform_samples_fill_the_box() {
    for s in spaces() {
        let mut rng = Rng::seed_from_u64(3);
        let n = s.bounds().len();
        let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
        let mut x = vec![0.0; s.state_len()];
        for _ in 0..20_000 {
            s.sample_uniform(&mut rng, &mut x);
            assert!(s.satisfies_bounds(&x));
            for k in 0..n {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let b = s.bounds();
        for k in 0..n {
            let w = b.high[k] - b.low[k];
            assert!(lo[k] - b.low[k] < 0.01 * w && b.high[k] - hi[k] < 0.01 * w, "{s:?} axis {k}");
        }
    }
}

#[test]
fn valid_segment_count_is_the_largest_component_count_as_in_ompl() {
    // SE(2) with a 6 x 8 box: diagonal 10; fraction 1 %: 0.1 per translation
    // segment, π/100 per rotation segment (weights do not enter).
    let se2 = Space::se2_weighted([0.0, 0.0], [6.0, 8.0], 0.5).unwrap();
    assert_eq!(se2.valid_segment_count(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 0.01), 10);
    assert_eq!(se2.valid_segment_count(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.5], 0.01), 16);
    assert_eq!(se2.valid_segment_count(&[0.0, 0.0, 3.1], &[0.0, 0.0, -3.1], 0.01), 3, "across the seam");
    let se3 = Space::se3([0.0; 3], [2.0, 3.0, 6.0]).unwrap(); // diagonal 7
    let (s, c) = (0.1f64).sin_cos(); // a rotation of 0.2 rad: OMPL arc 0.1
    assert_eq!(
        se3.valid_segment_count(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &[0.05, 0.0, 0.0, s, 0.0, 0.0, c], 0.01),
        7
    );
    let rn = Space::real_vector(vec![0.0; 2], vec![3.0, 4.0]).unwrap();
    assert_eq!(rn.valid_segment_count(&[0.0, 0.0], &[0.5, 0.0], 0.01), 10);
}

/// Bounds whose diagonal overflows (or underflows) would make the motion
/// validator step by an infinite (or zero) length, i.e. check a motion at its
/// ends only: they are refused, naming the bounds.
#[test]
fn bounds_with_a_non_finite_or_zero_diagonal_are_refused() {
    for (low, high) in [([-1e308, 0.0], [1e308, 1.0]), ([-1e200, 0.0], [1e200, 1.0]), ([0.0, 0.0], [1e-200, 1e-200])] {
        match Space::se2(low, high) {
            Err(IrrtError::InvalidInput { field, message }) => {
                assert_eq!(field, "bounds");
                assert!(message.contains("diagonal"), "{message}");
            }
            other => panic!("expected an error for {low:?} {high:?}, got {other:?}"),
        }
    }
    assert!(Space::se2([-1e150, 0.0], [1e150, 1.0]).is_ok(), "large but finite");
    assert!(Space::se3([0.0; 3], [1e-100; 3]).is_ok(), "small but above zero");
}

/// The floor on the resolution keeps segment counts finite and small enough to check.
#[test]
fn segment_counts_at_the_minimum_resolution_stay_bounded() {
    let s = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let n = s.valid_segment_count(&[-10.0, -10.0, -3.0], &[10.0, 10.0, 3.0], MIN_RESOLUTION);
    assert!((1_000_000..=1_000_001).contains(&n), "{n}");
}
