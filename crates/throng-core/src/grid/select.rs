//! Sorting the few candidates of a neighbour query without branches.
//!
//! A query keeps a dozen or so candidates and needs them in order. An insertion sort does
//! few comparisons, but each one is a branch the processor guesses wrong half of the time;
//! a sorting network does a fixed sequence of compare-exchanges that compile to
//! conditional moves, so it runs at full speed whatever the data.

/// Longest list [`sort_short`] sorts.
pub const SHORT: usize = 16;

/// Batcher's odd–even merge network for 16 inputs (63 comparators). Its first 19
/// comparators sort inputs 0..8 on their own.
#[rustfmt::skip]
const NETWORK_16: [(u8, u8); 63] = [
    (0, 1), (2, 3), (0, 2), (1, 3), (1, 2), (4, 5), (6, 7), (4, 6), (5, 7), (5, 6),
    (0, 4), (2, 6), (2, 4), (1, 5), (3, 7), (3, 5), (1, 2), (3, 4), (5, 6),
    (8, 9), (10, 11), (8, 10), (9, 11), (9, 10), (12, 13), (14, 15), (12, 14), (13, 15),
    (13, 14), (8, 12), (10, 14), (10, 12), (9, 13), (11, 15), (11, 13), (9, 10), (11, 12),
    (13, 14), (0, 8), (4, 12), (4, 8), (2, 10), (6, 14), (6, 10), (2, 4), (6, 8), (10, 12),
    (1, 9), (5, 13), (5, 9), (3, 11), (7, 15), (7, 11), (3, 5), (7, 9), (11, 13), (1, 2),
    (3, 4), (5, 6), (7, 8), (9, 10), (11, 12), (13, 14),
];

/// Comparators of the 8-input network (the first 19 of the 16-input one).
const NETWORK_8: usize = 19;

/// Applies the comparators among the first `TO` of [`NETWORK_16`] whose both inputs are
/// below `LEN`, with constant indices (the loop is unrolled), so that the keys can stay in
/// registers. Inputs from `LEN` on hold `u64::MAX` and never move, so the comparators that
/// touch them are no-ops and are left out.
#[inline(always)]
fn apply<const TO: usize, const LEN: usize>(keys: &mut [u64; SHORT]) {
    macro_rules! unrolled {
        ($($i:literal)*) => {$(
            if $i < TO && (NETWORK_16[$i].1 as usize) < LEN {
                let (a, b) = NETWORK_16[$i];
                let (x, y) = (keys[a as usize], keys[b as usize]);
                keys[a as usize] = x.min(y);
                keys[b as usize] = x.max(y);
            }
        )*};
    }
    unrolled!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29
        30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58
        59 60 61 62);
}

/// Sorts `keys[..len]` ascending (`len <= SHORT`); the rest of `keys` is overwritten with
/// `u64::MAX`.
#[inline(always)]
pub fn sort_short(keys: &mut [u64; SHORT], len: usize) {
    debug_assert!(len <= SHORT);
    for key in &mut keys[len.min(SHORT)..] {
        *key = u64::MAX;
    }
    const ALL: usize = NETWORK_16.len();
    match len {
        ..=8 => apply::<NETWORK_8, 8>(keys),
        9 => apply::<ALL, 9>(keys),
        10 => apply::<ALL, 10>(keys),
        11 => apply::<ALL, 11>(keys),
        12 => apply::<ALL, 12>(keys),
        13 => apply::<ALL, 13>(keys),
        14 => apply::<ALL, 14>(keys),
        15 => apply::<ALL, 15>(keys),
        _ => apply::<ALL, 16>(keys),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_networks_sort_every_zero_one_input() {
        // A comparator network that sorts all 2^n sequences of 0s and 1s sorts everything;
        // each pruned length is checked on its own.
        for len in 0..=SHORT {
            for bits in 0u32..1 << len {
                let mut keys = [0u64; SHORT];
                for (i, key) in keys.iter_mut().enumerate().take(len) {
                    *key = (bits >> i & 1) as u64;
                }
                sort_short(&mut keys, len);
                assert!(keys.windows(2).all(|w| w[0] <= w[1]), "{len}: {bits:016b}");
            }
        }
    }

    #[test]
    fn short_lists_sort_and_pad() {
        let mut state = 7u64;
        for len in 0..=SHORT {
            let mut keys = [0u64; SHORT];
            let mut want = Vec::new();
            for key in keys.iter_mut().take(len) {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                *key = state >> 60;
                want.push(*key);
            }
            want.sort();
            sort_short(&mut keys, len);
            assert_eq!(&keys[..len], &want[..], "length {len}");
            assert!(keys[len..].iter().all(|&k| k == u64::MAX));
        }
    }
}
