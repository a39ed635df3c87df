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

/// Applies comparators `from..to` of [`NETWORK_16`] with constant indices (the loop is
/// unrolled), so that the keys can stay in registers.
#[inline(always)]
fn apply<const FROM: usize, const TO: usize>(keys: &mut [u64; SHORT]) {
    macro_rules! unrolled {
        ($($i:literal)*) => {$(
            if $i >= FROM && $i < TO {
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
    if len <= 8 {
        apply::<0, NETWORK_8>(keys);
    } else {
        apply::<0, { NETWORK_16.len() }>(keys);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_network_sorts_every_zero_one_input() {
        // A comparator network that sorts all 2^n sequences of 0s and 1s sorts everything.
        for bits in 0u32..1 << 16 {
            let mut keys = [0u64; SHORT];
            for (i, key) in keys.iter_mut().enumerate() {
                *key = (bits >> i & 1) as u64;
            }
            sort_short(&mut keys, SHORT);
            assert!(keys.windows(2).all(|w| w[0] <= w[1]), "{bits:016b}");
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
