//! The pseudo-forces of §V-A, in metric tangent coordinates at `q_user`.
//!
//! - `COM`: the centre of mass of the `p` nodes nearest to `q_user`,
//!   weighted by their labels, taken in the tangent space at `q_user`
//!   (`Σ wᵢ log(q_user, qᵢ) / Σ wᵢ`, so it is well defined on SO(2)/SO(3));
//! - `Fa = gain · (COM − q_user)`, its length saturated at `saturation`
//!   (a pull towards what the tree knows, bounded so a far tree does not
//!   yank the user);
//! - `Fr = α Fu + (1 − α) Fa`, which shapes the sampler.

use super::metric::{metric_log, metric_retract, norm};
use crate::space::Space;

/// Scratch and outputs of the force computation.
pub struct Forces {
    pub fa: Vec<f64>,
    pub fr: Vec<f64>,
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

    /// `Fr = α Fu + (1 − α) Fa`.
    pub fn update_fr(&mut self, alpha: f64, fu: &[f64]) {
        for ((r, u), a) in self.fr.iter_mut().zip(fu).zip(&self.fa) {
            *r = alpha * u + (1.0 - alpha) * a;
        }
    }

    pub fn clear(&mut self) {
        self.fa.iter_mut().for_each(|f| *f = 0.0);
        self.fr.iter_mut().for_each(|f| *f = 0.0);
        self.has_com = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interactive::metric::metric_scale;

    fn se2() -> Space {
        Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap()
    }

    #[test]
    fn fr_mixes_user_and_algorithm() {
        let sp = se2();
        let mut f = Forces::new(&sp);
        f.fa = vec![2.0, 0.0, 0.0];
        f.update_fr(0.5, &[0.0, 4.0, 0.0]);
        assert_eq!(f.fr, vec![1.0, 2.0, 0.0]);
        f.update_fr(0.0, &[0.0, 4.0, 0.0]);
        assert_eq!(f.fr, f.fa, "α = 0: the algorithm alone");
        f.update_fr(1.0, &[0.0, 4.0, 0.0]);
        assert_eq!(f.fr, vec![0.0, 4.0, 0.0], "α = 1: the user alone");
    }

    #[test]
    fn fa_points_from_the_user_to_the_weighted_centre() {
        let sp = se2();
        let scale = metric_scale(&sp);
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
        let scale = metric_scale(&sp);
        let mut f = Forces::new(&sp);
        let user = [0.0, 0.0, 3.1];
        let a = [0.0, 0.0, -3.1]; // just across ±π from the user
        f.update_fa(&sp, &scale, &user, [(&a[..], 1.0)].into_iter(), 1.0, 100.0);
        assert!((f.com[2] + 3.1).abs() < 1e-9, "COM {:?}", f.com);
        assert!(f.fa[2] > 0.0, "pull across the seam, not the long way round");
    }
}
