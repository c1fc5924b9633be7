//! The pseudo-forces of §V-A, in metric tangent coordinates at `q_user`.
//!
//! - `COM`: the centre of mass of the `p` nodes nearest to `q_user`,
//!   weighted by their labels, taken in the tangent space at `q_user`
//!   (`Σ wᵢ log(q_user, qᵢ) / Σ wᵢ`, so it is well defined on SO(2)/SO(3));
//! - `Fa = gain · (COM − q_user)`, its length saturated at `saturation`
//!   (a pull towards what the tree knows, bounded so a far tree does not
//!   yank the user);
//! - `Fr = α Fu' + (1 − α) Fa'`, which shapes the sampler, from the two
//!   forces in one unit (the paper's §VIII: "a normalization \[of\] forces,
//!   in order to let the user decide"): `Fu' = Fu / fu_unit` (default σ: a
//!   user moving σ over the `Fu` horizon pushes at full strength) and
//!   `Fa' = Fa / fa_saturation` (the tree a whole range away pulls at full
//!   strength), each clamped to length 1. So `|Fr| ≤ 1`, α is the user's
//!   real share, and with equal strengths α = 0.5 bisects the two.

use super::metric::{metric_log, metric_retract, norm};
use crate::space::Space;

/// Scratch and outputs of the force computation.
pub struct Forces {
    pub fa: Vec<f64>,
    /// Dimensionless, `|Fr| ≤ 1`.
    pub fr: Vec<f64>,
    /// `Fu'` of the last `update_fr` (dimensionless, length ≤ 1).
    pub fu_n: Vec<f64>,
    /// The centre of mass as a state (valid when `has_com`).
    pub com: Vec<f64>,
    pub has_com: bool,
    v: Vec<f64>,
    tmp: Vec<f64>,
}

impl Forces {
    pub fn new(space: &Space) -> Self {
        use crate::space::StateSpace;
        let d = space.dimension();
        Forces {
            fa: vec![0.0; d],
            fr: vec![0.0; d],
            fu_n: vec![0.0; d],
            com: vec![0.0; space.state_len()],
            has_com: false,
            v: vec![0.0; d],
            tmp: vec![0.0; d],
        }
    }

    /// `Fa` from the neighbours `(state, weight)` of `q_user`; zero when there are none.
    pub fn update_fa<'a>(
        &mut self,
        space: &Space,
        scale: &[f64],
        q_user: &[f64],
        neighbours: impl Iterator<Item = (&'a [f64], f64)>,
        gain: f64,
        saturation: f64,
    ) {
        let mut mean = std::mem::take(&mut self.tmp);
        mean.iter_mut().for_each(|m| *m = 0.0);
        let mut total = 0.0;
        for (q, w) in neighbours {
            metric_log(space, scale, q_user, q, &mut self.v);
            for (m, x) in mean.iter_mut().zip(&self.v) {
                *m += w * x;
            }
            total += w;
        }
        if total > 0.0 {
            mean.iter_mut().for_each(|m| *m /= total);
            metric_retract(space, scale, q_user, &mean, &mut self.v, &mut self.com);
            self.has_com = true;
            for (f, m) in self.fa.iter_mut().zip(&mean) {
                *f = gain * m;
            }
            let len = norm(&self.fa);
            if len > saturation && len > 0.0 {
                let k = saturation / len;
                self.fa.iter_mut().for_each(|f| *f *= k);
            }
        } else {
            self.has_com = false;
            self.fa.iter_mut().for_each(|f| *f = 0.0);
        }
        self.tmp = mean;
    }

    /// `Fr = α Fu' + (1 − α) Fa'` with `Fu' = Fu / fu_unit`, `Fa' = Fa / fa_unit`, each clamped to length 1.
    pub fn update_fr(&mut self, alpha: f64, fu: &[f64], fu_unit: f64, fa_unit: f64) {
        let ku = unit_factor(norm(fu), fu_unit);
        let ka = unit_factor(norm(&self.fa), fa_unit);
        for (((r, n), u), a) in self.fr.iter_mut().zip(self.fu_n.iter_mut()).zip(fu).zip(&self.fa) {
            *n = ku * u;
            *r = alpha * *n + (1.0 - alpha) * ka * a;
        }
    }

    pub fn clear(&mut self) {
        self.fa.iter_mut().for_each(|f| *f = 0.0);
        self.fr.iter_mut().for_each(|f| *f = 0.0);
        self.fu_n.iter_mut().for_each(|f| *f = 0.0);
        self.has_com = false;
    }
}

/// The factor that takes a vector of length `len` to `len / unit`, clamped to 1.
fn unit_factor(len: f64, unit: f64) -> f64 {
    if len > 0.0 && unit > 0.0 {
        (len / unit).min(1.0) / len
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interactive::metric::metric_scale;

    fn se2() -> Space {
        Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap()
    }

    fn angle(a: &[f64], b: &[f64]) -> f64 {
        let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
        (dot / (norm(a) * norm(b))).clamp(-1.0, 1.0).acos()
    }

    #[test]
    fn fr_mixes_user_and_algorithm_in_one_unit() {
        let sp = se2();
        let mut f = Forces::new(&sp);
        // Raw lengths 100 × apart (a lagging tree, a slow hand), each at
        // full strength in its own unit: α really is the user's share.
        f.fa = vec![6.0, 0.0, 0.0];
        let fu = [0.0, 0.06, 0.0];
        f.update_fr(1.0, &fu, 0.06, 6.0);
        assert!(angle(&f.fr, &fu) < 1e-12 && (norm(&f.fr) - 1.0).abs() < 1e-12, "α = 1: along Fu");
        f.update_fr(0.0, &fu, 0.06, 6.0);
        assert!(angle(&f.fr, &f.fa.clone()) < 1e-12, "α = 0: along Fa");
        f.update_fr(0.5, &fu, 0.06, 6.0);
        let fa = f.fa.clone();
        assert!((angle(&f.fr, &fu) - angle(&f.fr, &fa)).abs() < 1e-12, "α = 0.5 bisects equal strengths");
        assert!((angle(&f.fr, &fu) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        // Below the unit a force is proportionally weaker; above it, clamped.
        f.update_fr(0.5, &[0.0, 0.03, 0.0], 0.06, 6.0);
        assert!((f.fr[1] - 0.25).abs() < 1e-12 && (f.fr[0] - 0.5).abs() < 1e-12, "{:?}", f.fr);
        f.update_fr(1.0, &[0.0, 600.0, 0.0], 0.06, 6.0);
        assert!((norm(&f.fr) - 1.0).abs() < 1e-12);
        assert!((norm(&f.fu_n) - 1.0).abs() < 1e-12);
        // No user force: Fr is the algorithm's share alone.
        f.update_fr(0.5, &[0.0; 3], 0.06, 6.0);
        assert!((f.fr[0] - 0.5).abs() < 1e-12 && f.fr[1] == 0.0);
    }

    #[test]
    fn fa_points_from_the_user_to_the_weighted_centre() {
        let sp = se2();
        let scale = metric_scale(&sp, None);
        let mut f = Forces::new(&sp);
        let user = [0.0, 0.0, 0.0];
        let a = [2.0, 0.0, 0.0];
        let b = [0.0, 2.0, 0.0];
        // Weight 3 on a, 1 on b: COM at (1.5, 0.5).
        f.update_fa(&sp, &scale, &user, [(&a[..], 3.0), (&b[..], 1.0)].into_iter(), 1.0, 100.0);
        assert!(f.has_com);
        assert!((f.com[0] - 1.5).abs() < 1e-12 && (f.com[1] - 0.5).abs() < 1e-12);
        assert!((f.fa[0] - 1.5).abs() < 1e-12 && (f.fa[1] - 0.5).abs() < 1e-12);
        // Saturation keeps the direction and bounds the length.
        f.update_fa(&sp, &scale, &user, [(&a[..], 3.0), (&b[..], 1.0)].into_iter(), 1.0, 0.5);
        assert!((norm(&f.fa) - 0.5).abs() < 1e-12);
        assert!((f.fa[0] / f.fa[1] - 3.0).abs() < 1e-9);
        // No neighbours: no force.
        f.update_fa(&sp, &scale, &user, std::iter::empty(), 1.0, 1.0);
        assert!(!f.has_com && f.fa.iter().all(|v| *v == 0.0));
    }

    #[test]
    fn com_of_angles_crosses_the_seam() {
        let sp = se2();
        let scale = metric_scale(&sp, None);
        let mut f = Forces::new(&sp);
        let user = [0.0, 0.0, 3.1];
        let a = [0.0, 0.0, -3.1]; // just across ±π from the user
        f.update_fa(&sp, &scale, &user, [(&a[..], 1.0)].into_iter(), 1.0, 100.0);
        assert!((f.com[2] + 3.1).abs() < 1e-9, "COM {:?}", f.com);
        assert!(f.fa[2] > 0.0, "pull across the seam, not the long way round");
    }
}
