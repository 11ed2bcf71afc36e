//! Pairing the new facets' ridges through the new point: an open-addressing table of ridge
//! keys whose slots carry the step that filled them, so that no step clears it (clearing
//! and resizing it every step cost 6% of the time; sorting the ridges instead, a quarter).

/// One ridge through `s` of a new facet, waiting for the other new facet that has it.
#[derive(Clone, Copy)]
struct Slot {
    key: u64,
    /// `facet << 3 | k` (the ridge leaves out the facet's vertex `k`), or [`PAIRED`].
    value: u32,
    /// The step that filled the slot: a slot of another step is empty.
    step: u32,
}

const PAIRED: u32 = u32::MAX;

/// The open-addressing table; its slots outlive a call (kept in the caller's scratch).
#[derive(Default)]
pub(super) struct RidgeTable {
    slots: Vec<Slot>,
    step: u32,
    bits: u32,
}

impl RidgeTable {
    /// Starts a step that will insert up to `ridges` keys: at most half the slots in use.
    pub fn begin(&mut self, ridges: usize) {
        let bits = (2 * ridges).next_power_of_two().max(16).trailing_zeros();
        if self.slots.len() < 1 << bits {
            self.slots.resize(
                1 << bits,
                Slot {
                    key: 0,
                    value: 0,
                    step: 0,
                },
            );
        }
        self.step = self.step.wrapping_add(1);
        if self.step == 0 {
            // Wrapped: every old stamp could be mistaken for a new one.
            self.slots.iter_mut().for_each(|s| s.step = 0);
            self.step = 1;
        }
        self.bits = bits;
    }

    /// Records that facet `facet` has ridge `key` (leaving out its vertex `k`) and answers
    /// whether a facet had it before this step and which, `(facet, k)` (the slot is then
    /// paired), or `(facet, k)` itself when not. `Err` when a third facet has the ridge.
    /// The first-or-second outcome is a coin toss, so it is computed without a branch.
    #[inline]
    pub fn pair(
        &mut self,
        key: u64,
        facet: u32,
        k: usize,
    ) -> Result<(bool, u32, usize), &'static str> {
        let mask = (1usize << self.bits) - 1;
        let mut at = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - self.bits)) as usize;
        loop {
            let slot = self.slots.get_mut(at).ok_or("a ridge table too small")?;
            let live = slot.step == self.step;
            if live && slot.key != key {
                at = (at + 1) & mask;
                continue;
            }
            if live && slot.value == PAIRED {
                return Err("a ridge in more than two new facets");
            }
            let mine = facet << 3 | k as u32;
            let found = if live { slot.value } else { mine };
            *slot = Slot {
                key,
                value: if live { PAIRED } else { mine },
                step: self.step,
            };
            return Ok((live, found >> 3, (found & 7) as usize));
        }
    }
}

/// The keys of the 5 ridges through `s` of the new facet whose other vertices are the
/// sorted `ridge` (16 bits each): `keys[j]` leaves out `ridge[j]` as well as `s`.
#[inline]
pub(super) fn ridge_keys(ridge: &[u16; 5]) -> [u64; 5] {
    let all = ridge.iter().fold(0u128, |acc, &v| (acc << 16) | v as u128);
    std::array::from_fn(|j| {
        // ridge[j] sits at bits 16 (4 - j) of `all`.
        let low_bits = 16 * (4 - j as u32);
        let low = all & ((1u128 << low_bits) - 1);
        let high = (all >> (low_bits + 16)) << low_bits;
        (high | low) as u64
    })
}

/// The sorted `ridge` with `v` inserted, still sorted, and where `v` went. Branch-free: the
/// data-dependent swaps of an insertion cost 8% of the time in mispredictions.
#[inline]
pub(super) fn inserted(ridge: &[u16; 5], v: u16) -> ([u16; 6], usize) {
    let at = ridge.iter().filter(|&&r| r < v).count();
    let out = std::array::from_fn(|i| {
        if i < at {
            ridge[i]
        } else if i == at {
            v
        } else {
            ridge[i - 1]
        }
    });
    (out, at)
}

/// `verts` without `verts[k]`.
#[inline]
pub(super) fn without(verts: &[u16; 6], k: usize) -> [u16; 5] {
    std::array::from_fn(|i| if i < k { verts[i] } else { verts[i + 1] })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_leave_out_one_vertex() {
        let keys = ridge_keys(&[1, 2, 3, 4, 5]);
        let pack = |v: [u64; 4]| v.iter().fold(0u64, |a, &x| (a << 16) | x);
        assert_eq!(keys[0], pack([2, 3, 4, 5]));
        assert_eq!(keys[2], pack([1, 2, 4, 5]));
        assert_eq!(keys[4], pack([1, 2, 3, 4]));
    }

    #[test]
    fn insertion_keeps_the_order() {
        assert_eq!(inserted(&[2, 4, 6, 8, 10], 5), ([2, 4, 5, 6, 8, 10], 2));
        assert_eq!(inserted(&[2, 4, 6, 8, 10], 1), ([1, 2, 4, 6, 8, 10], 0));
        assert_eq!(inserted(&[2, 4, 6, 8, 10], 11), ([2, 4, 6, 8, 10, 11], 5));
        assert_eq!(without(&[1, 2, 3, 4, 5, 6], 2), [1, 2, 4, 5, 6]);
    }

    #[test]
    fn pairs_once_and_refuses_a_third() {
        let mut t = RidgeTable::default();
        t.begin(3);
        assert_eq!(t.pair(7, 1, 2), Ok((false, 1, 2)));
        assert_eq!(t.pair(7, 4, 5), Ok((true, 1, 2)));
        assert!(t.pair(7, 9, 0).is_err());
        // A new step forgets the old keys.
        t.begin(3);
        assert_eq!(t.pair(7, 3, 1), Ok((false, 3, 1)));
    }
}
