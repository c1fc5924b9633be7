//! What the CPU can run, for the hot loops compiled twice (portable and
//! for x86-64-v3) and chosen at run time: `collision::traversal`'s descent
//! and the nearest-neighbour search (`nn::incremental_kd`).

/// Whether the CPU has the x86-64-v3 features (AVX2, FMA, BMI); the standard
/// library detects them once and caches the answer.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn has_x86_64_v3() -> bool {
    std::is_x86_feature_detected!("avx2")
        && std::is_x86_feature_detected!("fma")
        && std::is_x86_feature_detected!("bmi1")
        && std::is_x86_feature_detected!("bmi2")
        && std::is_x86_feature_detected!("lzcnt")
        && std::is_x86_feature_detected!("popcnt")
}
