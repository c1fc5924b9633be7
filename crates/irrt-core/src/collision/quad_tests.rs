//! `Quad`'s tests: the 4-wide test against `obb::overlap` lane by lane,
//! and the planar test's separations a subset of the 15-axis test's.

use super::super::obb::{columns, overlap, Obb};
use super::*;
use crate::rng::Rng;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

fn random_rotation(rng: &mut Rng) -> Matrix3<f64> {
    let [x, y, z, w] = rng.unit_quaternion();
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
}

/// A box of `far`-sized coordinates, with half extents from thin to large.
fn random_box(rng: &mut Rng, far: f64) -> Obb {
    let h = |rng: &mut Rng| 10f64.powf(rng.uniform(-4.0, 0.0));
    Obb {
        axes: random_rotation(rng),
        center: Vector3::new(far + rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), far + rng.uniform(-1.0, 1.0)),
        half: Vector3::new(h(rng), h(rng), h(rng)),
    }
}

fn quad_of(boxes: &[Obb]) -> Quad {
    // A root with two inner children, whose four leaf children are `boxes`.
    let node = |obb: Obb, child: u32| Node { obb, child, tri: 0 };
    let mut nodes = vec![node(boxes[0], 1), node(boxes[0], 3), node(boxes[0], 5)];
    nodes.extend(boxes.iter().map(|&b| node(b, 0)));
    Quad::of(&nodes, 0)
}

fn separated(a: &Obb, b: &Obb) -> bool {
    !overlap(&columns(&a.axes), &columns(&b.axes), &(b.center - a.center), &a.half, &b.half)
}

/// Slides `b` along its offset from `a` until the two barely overlap
/// (`overlapping`) or barely separate, by bisection.
fn slide_to_contact(a: &Obb, b: &mut Obb, overlapping: bool) {
    let dir = b.center - a.center;
    let (mut lo, mut hi) = (0.0, 8.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let mut t = *b;
        t.center = a.center + dir * mid;
        if separated(a, &t) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    b.center = a.center + dir * if overlapping { lo } else { hi };
}

/// The `f32` lanes never call a pair separated that the `f64` test calls
/// overlapping, and leave few to it: far from the origin too, and for
/// pairs moved to within a hair of touching.
#[test]
fn lanes_never_separate_what_f64_overlaps() {
    let mut rng = Rng::seed_from_u64(5);
    let (mut unsure, mut decided, mut agree_sep) = (0, 0, 0);
    for round in 0..40_000 {
        let far = [0.0, 1e3, 1e5][round % 3];
        let boxes: Vec<Obb> = (0..4).map(|_| random_box(&mut rng, far)).collect();
        let mut b = random_box(&mut rng, far);
        if round % 2 == 1 {
            slide_to_contact(&boxes[0], &mut b, round % 4 == 1);
        }
        let q = quad_of(&boxes);
        let wide = WideBox::new(&columns(&b.axes), &b.center, &b.half);
        let lanes = q.overlap(&wide);
        for (l, a) in boxes.iter().enumerate() {
            let (ov, un) = (lanes.overlap >> l & 1 == 1, lanes.unsure >> l & 1 == 1);
            assert!(!(ov && un));
            if !separated(a, &b) {
                assert!(ov || un, "round {round} lane {l}: f64 overlaps, f32 separates");
            } else if !ov && !un {
                agree_sep += 1;
            }
            // Away from the bisected lane, the f64 test is rarely needed.
            if round % 2 == 0 || l > 0 {
                unsure += un as usize;
                decided += !un as usize;
            }
        }
    }
    assert!(unsure * 100 < decided, "{unsure} unsure of {}", unsure + decided);
    assert!(agree_sep > 10_000, "{agree_sep}");
}

/// A box turned about z only, near `far` in x and y, thin to large.
fn random_z_box(rng: &mut Rng, far: f64) -> Obb {
    let h = |rng: &mut Rng| 10f64.powf(rng.uniform(-4.0, 0.0));
    let (sn, cs) = rng.uniform(-4.0, 4.0).sin_cos();
    Obb {
        axes: Matrix3::new(cs, -sn, 0.0, sn, cs, 0.0, 0.0, 0.0, 1.0),
        center: Vector3::new(far + rng.uniform(-1.0, 1.0), far + rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)),
        half: Vector3::new(h(rng), h(rng), h(rng)),
    }
}

/// On z-aligned boxes the 5-axis test separates, far or near, only lanes
/// the 15-axis test separates the same way, hence never a pair the `f64`
/// test overlaps; and it loses next to none of its separations.
#[test]
fn planar_lanes_separate_what_the_15_axes_do() {
    let mut rng = Rng::seed_from_u64(6);
    let (mut separated_15, mut separated_5) = (0, 0);
    for round in 0..40_000 {
        let far = [0.0, 1e3, 1e5][round % 3];
        let boxes: Vec<Obb> = (0..4).map(|_| random_z_box(&mut rng, far)).collect();
        let mut b = random_z_box(&mut rng, far);
        if round % 2 == 1 {
            slide_to_contact(&boxes[0], &mut b, round % 4 == 1);
        }
        let q = quad_of(&boxes);
        let wide = WideBox::new(&columns(&b.axes), &b.center, &b.half);
        let (l15, l5) = (q.overlap(&wide), q.overlap_planar(&wide));
        // Sure separation is `!(overlap | unsure)`; overlap means "near" on no axis.
        let sure = |l: &Lanes| !(l.overlap | l.unsure) & 0xf;
        assert_eq!(sure(&l5) & !sure(&l15), 0, "round {round}");
        assert_eq!(l15.overlap & !l5.overlap, 0, "round {round}");
        assert_eq!(l5.dist, l15.dist);
        for (l, a) in boxes.iter().enumerate() {
            if !separated(a, &b) {
                assert!(l5.overlap >> l & 1 == 1 || l5.unsure >> l & 1 == 1, "round {round} lane {l}");
            }
        }
        separated_15 += sure(&l15).count_ones();
        separated_5 += sure(&l5).count_ones();
    }
    assert!(separated_15 > 40_000, "{separated_15}");
    assert!(separated_5 * 1000 >= separated_15 * 999, "{separated_5} of {separated_15}");
}

/// Unused lanes are never reported.
#[test]
fn a_quad_of_two_leaves_has_two_lanes() {
    let unit = Obb { axes: Matrix3::identity(), center: Vector3::zeros(), half: Vector3::repeat(1.0) };
    let node = |child: u32| Node { obb: unit, child, tri: 0 };
    let nodes = vec![node(1), node(0), node(0)];
    let q = Quad::of(&nodes, 0);
    assert_eq!(q.entry, [1, 2, NO_ENTRY, NO_ENTRY]);
    let lanes = q.overlap(&WideBox::new(&columns(&unit.axes), &Vector3::zeros(), &unit.half));
    assert_eq!((lanes.overlap, lanes.unsure), (0b11, 0));
}
