//! A small deterministic pseudo-random generator (SplitMix64), so that seeded placements are
//! the same on every machine, build and thread count, with no dependency whose algorithm
//! could change under us.

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators").
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// A generator for stream `stream` of `seed` (e.g. one per spawner), independent of the
    /// others in practice.
    pub fn for_stream(seed: u64, stream: u64) -> Self {
        let mut mix =
            SplitMix64::new(seed ^ stream.wrapping_add(1).wrapping_mul(0xA076_1D64_78BD_642F));
        SplitMix64::new(mix.next_u64())
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, with 24 random bits (every value exactly representable).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Uniform in `[lo, hi)` (returns `lo` when the range is empty).
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        if hi > lo {
            (lo + (hi - lo) * self.next_f32()).min(hi)
        } else {
            lo
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequence_is_fixed_and_streams_differ() {
        // First output of SplitMix64 seeded with 0, as published with the algorithm.
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        let a: Vec<u64> = (0..4)
            .map({
                let mut r = SplitMix64::for_stream(7, 0);
                move |_| r.next_u64()
            })
            .collect();
        let b: Vec<u64> = (0..4)
            .map({
                let mut r = SplitMix64::for_stream(7, 1);
                move |_| r.next_u64()
            })
            .collect();
        assert_ne!(a, b);
        let mut r = SplitMix64::new(3);
        for _ in 0..1000 {
            let x = r.range_f32(-2.0, 5.0);
            assert!((-2.0..5.0).contains(&x) || x == 5.0);
        }
    }
}
