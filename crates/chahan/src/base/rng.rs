//! Counter-based random numbers: the draw for lattice point `i` at step `n` is a hash of
//! `(seed, n, i)`, so a run is reproducible bit for bit whatever the order or threading of
//! the per-point loops.

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform draw in [0, 1) for `(seed, stream, index)`.
#[inline]
pub fn uniform(seed: u64, stream: u64, index: u64) -> f64 {
    let h = mix64(seed ^ mix64(stream.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ mix64(index)));
    (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_draws_have_mean_one_half_and_stay_in_unit_interval() {
        let n = 100_000;
        let mut sum = 0.0;
        for i in 0..n {
            let u = uniform(7, 3, i);
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.005);
    }

    #[test]
    fn different_streams_give_different_draws() {
        assert_ne!(uniform(1, 0, 5), uniform(1, 1, 5));
        assert_ne!(uniform(1, 0, 5), uniform(2, 0, 5));
    }
}

#[cfg(test)]
#[path = "rng_tests.rs"]
mod rng_tests;
