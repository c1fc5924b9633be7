//! Deterministic random numbers for the planners.
//!
//! xoshiro256++ seeded through SplitMix64: small, fast, and its whole state is
//! four `u64`s, so a session can save and restore it exactly (same seed, same
//! tree, bit for bit). Normal variates use the Marsaglia polar method, which is
//! deterministic given the uniform stream.

/// A seedable generator whose state can be read and restored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rng {
    s: [u64; 4],
    /// Second variate of the last polar-method pair, returned by the next call.
    spare_normal: Option<u64>,
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut x = seed;
        let s = [splitmix64(&mut x), splitmix64(&mut x), splitmix64(&mut x), splitmix64(&mut x)];
        Rng { s, spare_normal: None }
    }

    /// The full generator state (for save/resume).
    pub fn state(&self) -> ([u64; 4], Option<f64>) {
        (self.s, self.spare_normal.map(f64::from_bits))
    }

    pub fn from_state(s: [u64; 4], spare: Option<f64>) -> Self {
        Rng { s, spare_normal: spare.map(f64::to_bits) }
    }

    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn uniform01(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform01()
    }

    /// Uniform integer in [0, n); `n` must be positive.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        // Lemire's multiply-shift; the bias is below 2^-64 * n, irrelevant here.
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// Standard normal variate.
    pub fn normal(&mut self) -> f64 {
        if let Some(bits) = self.spare_normal.take() {
            return f64::from_bits(bits);
        }
        loop {
            let u = 2.0 * self.uniform01() - 1.0;
            let v = 2.0 * self.uniform01() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = (-2.0 * s.ln() / s).sqrt();
                self.spare_normal = Some((v * m).to_bits());
                return u * m;
            }
        }
    }

    /// A uniformly distributed unit quaternion `[x, y, z, w]` (Shoemake's method, as OMPL).
    pub fn unit_quaternion(&mut self) -> [f64; 4] {
        let x0 = self.uniform01();
        let r1 = (1.0 - x0).sqrt();
        let r2 = x0.sqrt();
        let t1 = 2.0 * std::f64::consts::PI * self.uniform01();
        let t2 = 2.0 * std::f64::consts::PI * self.uniform01();
        let (s1, c1) = t1.sin_cos();
        let (s2, c2) = t2.sin_cos();
        [s1 * r1, c1 * r1, s2 * r2, c2 * r2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::seed_from_u64(7);
        let mut b = Rng::seed_from_u64(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::seed_from_u64(8).next_u64(), Rng::seed_from_u64(7).next_u64());
    }

    #[test]
    fn state_round_trip_continues_exactly() {
        let mut a = Rng::seed_from_u64(3);
        a.normal(); // leaves a spare normal behind
        let (s, spare) = a.state();
        let mut b = Rng::from_state(s, spare);
        for _ in 0..10 {
            assert_eq!(a.normal().to_bits(), b.normal().to_bits());
        }
    }

    #[test]
    fn normal_moments() {
        let mut r = Rng::seed_from_u64(1);
        let n = 200_000;
        let (mut m, mut v) = (0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            m += x;
            v += x * x;
        }
        m /= n as f64;
        v = v / n as f64 - m * m;
        assert!(m.abs() < 0.01, "mean {m}");
        assert!((v - 1.0).abs() < 0.01, "variance {v}");
    }

    #[test]
    fn uniform_range_and_quaternion_norm() {
        let mut r = Rng::seed_from_u64(2);
        for _ in 0..10_000 {
            let u = r.uniform01();
            assert!((0.0..1.0).contains(&u));
            let q = r.unit_quaternion();
            let n: f64 = q.iter().map(|c| c * c).sum();
            assert!((n - 1.0).abs() < 1e-12);
            assert!(r.below(5) < 5);
        }
    }
}
