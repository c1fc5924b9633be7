//! Configuration spaces (OMPL's `StateSpace`): R^n, SE(2) and SE(3).
//!
//! A state is a flat `[f64]` slice so that trees store states in one
//! preallocated array (no allocation per node). Layouts, the same everywhere
//! in irrt (numpy arrays, JSON, `.path` files):
//! - R^n: `x1 .. xn`
//! - SE(2): `x y theta` (theta in [-pi, pi))
//! - SE(3): `x y z qx qy qz qw` (unit quaternion)
//!
//! Distance follows OMPL's compound spaces: weighted translation distance
//! plus weighted rotation angle (SE(2): rotation weight 0.5 by default,
//! SE(3): 1.0, as in OMPL). Tangent vectors (used by Gaussian sampling and by
//! I-RRT's elliptic sampler, DESIGN.md §2 step 3) have `dimension()` entries:
//! translation first, then rotation (SE(2): one angle; SE(3): a rotation
//! vector in the body frame of the base state).

pub mod real_vector;
pub mod se2;
pub mod se3;

pub use real_vector::RealVectorSpace;
pub use se2::Se2Space;
pub use se3::Se3Space;

use crate::error::{IrrtError, Result};
use crate::rng::Rng;

/// Axis-aligned bounds of the translational (or real-vector) part.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    pub low: Vec<f64>,
    pub high: Vec<f64>,
}

impl Bounds {
    pub fn new(low: Vec<f64>, high: Vec<f64>) -> Self {
        Bounds { low, high }
    }

    /// OMPL's `RealVectorBounds::check`, stricter: same length (`expected`
    /// if given), every value finite and `low < high` (a zero-width axis
    /// would make uniform sampling degenerate), and a diagonal (the maximum
    /// extent) that is finite and above zero: motion validation steps by a
    /// fraction of it, so an overflowing or underflowing one would check a
    /// motion at its end points only. Errors name the field.
    pub fn validate(&self, expected: Option<usize>) -> Result<()> {
        if self.low.len() != self.high.len() {
            return Err(IrrtError::input(
                "bounds",
                format!("low has {} values but high has {}", self.low.len(), self.high.len()),
            ));
        }
        if self.low.is_empty() {
            return Err(IrrtError::input("bounds.low", "needs at least one dimension"));
        }
        if let Some(n) = expected {
            if self.low.len() != n {
                return Err(IrrtError::input("bounds.low", format!("expected {n} values, got {}", self.low.len())));
            }
        }
        for (i, (&lo, &hi)) in self.low.iter().zip(&self.high).enumerate() {
            if !lo.is_finite() {
                return Err(IrrtError::input(format!("bounds.low[{i}]"), format!("{lo} is not finite")));
            }
            if !hi.is_finite() {
                return Err(IrrtError::input(format!("bounds.high[{i}]"), format!("{hi} is not finite")));
            }
            if lo >= hi {
                return Err(IrrtError::input(
                    format!("bounds.high[{i}]"),
                    format!("must be greater than bounds.low[{i}] = {lo}, got {hi}"),
                ));
            }
        }
        let d = self.diagonal();
        if !(d.is_finite() && d > 0.0) {
            return Err(IrrtError::input(
                "bounds",
                format!(
                    "the box's diagonal ({d}) must be a finite number above 0: the bounds span too much or too little"
                ),
            ));
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.low.len()
    }

    pub fn is_empty(&self) -> bool {
        self.low.is_empty()
    }

    /// Length of the box diagonal (OMPL's `RealVectorStateSpace::getMaximumExtent`).
    pub fn diagonal(&self) -> f64 {
        self.low.iter().zip(&self.high).map(|(l, h)| (h - l) * (h - l)).sum::<f64>().sqrt()
    }

    /// Inclusive on both ends, as OMPL's `RealVectorStateSpace::satisfiesBounds`
    /// (NaN is never inside).
    #[inline]
    pub fn contains(&self, x: &[f64]) -> bool {
        x.iter().zip(self.low.iter().zip(&self.high)).all(|(v, (l, h))| *l <= *v && *v <= *h)
    }

    #[inline]
    pub fn clamp(&self, x: &mut [f64]) {
        for (v, (l, h)) in x.iter_mut().zip(self.low.iter().zip(&self.high)) {
            // `max`/`min` rather than `clamp` so NaN becomes a bound, not a panic.
            *v = v.max(*l).min(*h);
        }
    }

    #[inline]
    pub(crate) fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]) {
        for (v, (l, h)) in out.iter_mut().zip(self.low.iter().zip(&self.high)) {
            *v = rng.uniform(*l, *h);
        }
    }

    /// Largest absolute bound, the scale of floating-point error in embedding coordinates.
    pub fn max_abs(&self) -> f64 {
        self.low.iter().chain(&self.high).fold(0.0_f64, |m, v| m.max(v.abs()))
    }
}

/// Checks a rotation weight (SE(2) and SE(3)): finite and non-negative.
pub(crate) fn check_rotation_weight(w: f64) -> Result<()> {
    if w.is_finite() && w >= 0.0 {
        Ok(())
    } else {
        Err(IrrtError::input("rotation_weight", format!("must be finite and >= 0, got {w}")))
    }
}

/// The operations every planner needs from a space.
pub trait StateSpace: Send + Sync {
    /// Degrees of freedom (R^n: n, SE(2): 3, SE(3): 6); the length of a tangent vector.
    fn dimension(&self) -> usize;
    /// Number of `f64` in a stored state (R^n: n, SE(2): 3, SE(3): 7).
    fn state_len(&self) -> usize;
    /// OMPL's `getMaximumExtent`: the largest possible distance between two states.
    fn maximum_extent(&self) -> f64;
    /// OMPL's distance: translation distance plus weighted rotation angle
    /// (a metric, except that SE(3) follows OMPL in reporting rotations below
    /// ~4.5e-5 rad as 0).
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;
    /// `out = a + t (b - a)` along the shortest arc (SO(2)) / slerp (SO(3)).
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]);
    fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]);
    /// A Gaussian around `mean`: `retract(mean, sigma ⊙ z)` with `z ~ N(0, I)`,
    /// `sigma.len() == dimension()`; rotations are perturbed in the tangent space,
    /// then `enforce_bounds` clamps translation into the bounds (as OMPL's
    /// Gaussian samplers do).
    fn sample_gaussian(&self, rng: &mut Rng, mean: &[f64], sigma: &[f64], out: &mut [f64]);
    /// Tangent vector `v` (length `dimension()`) with `retract(a, v) == b`:
    /// translation difference, then the shortest rotation (SE(2): the signed
    /// angle; SE(3): the rotation vector of `qa⁻¹ qb`, whose norm is twice
    /// OMPL's SO(3) distance).
    fn log(&self, a: &[f64], b: &[f64], v: &mut [f64]);
    /// The state reached from `a` along tangent vector `v`.
    fn retract(&self, a: &[f64], v: &[f64], out: &mut [f64]);
    /// Translation inside the (inclusive) bounds, θ in [-π, π], `|‖q‖ - 1| < 1e-9`.
    /// OMPL's `validSegmentCount` with every component's longest valid
    /// segment at `fraction` of that component's own extent: for a compound
    /// space (SE(2), SE(3)) the largest of the translation count
    /// `ceil(|Δt| / (fraction · diagonal))` and the rotation count
    /// `ceil(angle / (fraction · π))` (SO(2), `|Δθ|`) or
    /// `ceil(arc / (fraction · π/2))` (SO(3)); weights do not enter.
    fn valid_segment_count(&self, a: &[f64], b: &[f64], fraction: f64) -> usize;
    fn satisfies_bounds(&self, s: &[f64]) -> bool;
    /// Clamp translation to the bounds, wrap angles, renormalise quaternions.
    fn enforce_bounds(&self, s: &mut [f64]);
    fn bounds(&self) -> &Bounds;
    /// Length of the Euclidean embedding used by nearest-neighbour search.
    fn embedding_len(&self) -> usize;
    /// Embedding coordinates `e(s)` such that for every pair of states and
    /// every coordinate k: `distance(a, b) + embedding_slack() >= |e(a)_k - e(b)_k|`
    /// holds for `a` embedded with `sign = +1` or `sign = -1` (SE(3)'s q / -q
    /// ambiguity; other spaces ignore `sign`), `b` with `+1`. Nearest-neighbour
    /// search prunes with this bound and re-ranks with `distance`.
    ///
    /// The spaces guarantee more, which the k-d search uses. Split the
    /// embedding into the translation group `T = [0, embedding_split())` and
    /// the rotation group `R = [embedding_split(), embedding_len())`, let
    /// `Δ(s) = embed(a, s) - embed(b, +1)`. Then for states within bounds
    ///
    /// `distance(a, b) + embedding_slack() >= |Δ_T| + min_s |Δ_R(s)|`
    ///
    /// (Euclidean norms inside a group, summed across groups). This implies
    /// the per-coordinate bound above for the minimising sign, because
    /// `|Δ_k| <= |Δ_T| + |Δ_R|`. Each space's module proves its case.
    fn embed(&self, s: &[f64], sign: f64, out: &mut [f64]);
    /// Whether `embed` depends on `sign` (only SE(3)).
    fn embedding_has_sign(&self) -> bool;
    /// Number of leading embedding coordinates forming the translation
    /// group (R^n: all of them; SE(2): 2; SE(3): 3). See `embed`.
    fn embedding_split(&self) -> usize;
    /// How much `embed`'s bound may undershoot `distance` (0 except SE(3),
    /// where OMPL's distance rounds rotations below ~4.5e-5 rad to 0), not
    /// counting floating-point rounding.
    fn embedding_slack(&self) -> f64;
}

/// The concrete spaces behind one type (enum dispatch keeps planners
/// monomorphic and lets the Python layer hold any space).
#[derive(Clone, Debug)]
pub enum Space {
    RealVector(RealVectorSpace),
    Se2(Se2Space),
    Se3(Se3Space),
}

macro_rules! dispatch {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            Space::RealVector($s) => $e,
            Space::Se2($s) => $e,
            Space::Se3($s) => $e,
        }
    };
}

impl StateSpace for Space {
    #[inline]
    fn dimension(&self) -> usize {
        dispatch!(self, s => s.dimension())
    }
    #[inline]
    fn state_len(&self) -> usize {
        dispatch!(self, s => s.state_len())
    }
    fn maximum_extent(&self) -> f64 {
        dispatch!(self, s => s.maximum_extent())
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        dispatch!(self, s => s.distance(a, b))
    }
    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        dispatch!(self, s => s.interpolate(a, b, t, out))
    }
    fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]) {
        dispatch!(self, s => s.sample_uniform(rng, out))
    }
    fn sample_gaussian(&self, rng: &mut Rng, mean: &[f64], sigma: &[f64], out: &mut [f64]) {
        dispatch!(self, s => s.sample_gaussian(rng, mean, sigma, out))
    }
    fn log(&self, a: &[f64], b: &[f64], v: &mut [f64]) {
        dispatch!(self, s => s.log(a, b, v))
    }
    fn retract(&self, a: &[f64], v: &[f64], out: &mut [f64]) {
        dispatch!(self, s => s.retract(a, v, out))
    }
    #[inline]
    fn valid_segment_count(&self, a: &[f64], b: &[f64], fraction: f64) -> usize {
        dispatch!(self, s => s.valid_segment_count(a, b, fraction))
    }
    #[inline]
    fn satisfies_bounds(&self, st: &[f64]) -> bool {
        dispatch!(self, s => s.satisfies_bounds(st))
    }
    fn enforce_bounds(&self, st: &mut [f64]) {
        dispatch!(self, s => s.enforce_bounds(st))
    }
    fn bounds(&self) -> &Bounds {
        dispatch!(self, s => s.bounds())
    }
    #[inline]
    fn embedding_len(&self) -> usize {
        dispatch!(self, s => s.embedding_len())
    }
    #[inline]
    fn embed(&self, st: &[f64], sign: f64, out: &mut [f64]) {
        dispatch!(self, s => s.embed(st, sign, out))
    }
    #[inline]
    fn embedding_has_sign(&self) -> bool {
        dispatch!(self, s => s.embedding_has_sign())
    }
    #[inline]
    fn embedding_split(&self) -> usize {
        dispatch!(self, s => s.embedding_split())
    }
    #[inline]
    fn embedding_slack(&self) -> f64 {
        dispatch!(self, s => s.embedding_slack())
    }
}

impl Space {
    /// R^n with the given bounds (`low.len() == high.len() == n`).
    pub fn real_vector(low: Vec<f64>, high: Vec<f64>) -> Result<Space> {
        Ok(Space::RealVector(RealVectorSpace::new(Bounds::new(low, high))?))
    }

    /// SE(2) with OMPL's default rotation weight (0.5).
    pub fn se2(low: [f64; 2], high: [f64; 2]) -> Result<Space> {
        Self::se2_weighted(low, high, se2::DEFAULT_ROTATION_WEIGHT)
    }

    pub fn se2_weighted(low: [f64; 2], high: [f64; 2], rotation_weight: f64) -> Result<Space> {
        let b = Bounds::new(low.to_vec(), high.to_vec());
        Ok(Space::Se2(Se2Space::new(b, rotation_weight)?))
    }

    /// SE(3) with OMPL's default rotation weight (1.0).
    pub fn se3(low: [f64; 3], high: [f64; 3]) -> Result<Space> {
        Self::se3_weighted(low, high, se3::DEFAULT_ROTATION_WEIGHT)
    }

    pub fn se3_weighted(low: [f64; 3], high: [f64; 3], rotation_weight: f64) -> Result<Space> {
        let b = Bounds::new(low.to_vec(), high.to_vec());
        Ok(Space::Se3(Se3Space::new(b, rotation_weight)?))
    }
}

#[cfg(test)]
mod tests;

/// The smallest motion-validation resolution accepted (fraction of the
/// extent): a motion is then checked in at most about a million steps per
/// component. Below it, counts grow without bound and, past `usize`,
/// saturate into a count that checks nothing.
pub const MIN_RESOLUTION: f64 = 1e-6;

/// OMPL's `(unsigned int) ceil(distance / longestValidSegment)`.
#[inline]
pub(crate) fn segments(distance: f64, extent: f64, fraction: f64) -> usize {
    let lvs = extent * fraction;
    if lvs > 0.0 {
        (distance / lvs).ceil() as usize
    } else {
        0
    }
}
