//! The row cache of the grid fills: three-tap sums along axis 0 per coefficient row, kept
//! while the axis-0 stencils stay the same.

use super::kernel::{AxisStencils, CHUNK, MAPPED, SLOTS, Y_WAYS, Z_WAYS};

/// Three-tap sums along axis 0 (`(w0·a + w1·b) + w2·c` over one coefficient row) for the
/// points of an [`AxisStencils`], kept per coefficient row and reused until the stencils
/// change.
///
/// Direct-mapped: the row at coefficient position `(y, z)` lives in slot
/// `y mod Y_WAYS + Y_WAYS·(z mod Z_WAYS)` (in 2D, `y mod MAPPED`), so a lookup is one
/// comparison and a block of output rows spanning up to that many coefficient rows on each
/// axis finds every row it needs computed once. Rows of one lookup that map to the same slot
/// (a tile of fewer than three rows, or a wrap round a tile whose size is 2 modulo the ways)
/// go to spare slots.
///
/// The rows live in the caller's array (a local of the fill): built inside the cache they
/// would be built once more in a temporary and copied, doubling the fill's stack.
pub(super) struct RowCache<'a> {
    pub(super) tags: [usize; MAPPED],
    pub(super) rows: &'a mut [[f32; CHUNK]; SLOTS],
}

impl<'a> RowCache<'a> {
    pub(super) fn new(rows: &'a mut [[f32; CHUNK]; SLOTS]) -> Self {
        RowCache {
            tags: [usize::MAX; MAPPED],
            rows,
        }
    }

    pub(super) fn clear(&mut self) {
        self.tags = [usize::MAX; MAPPED];
    }

    /// The slots holding the rows that start at `bases[..count]`, computing the missing ones.
    #[inline]
    pub(super) fn fetch<const N: usize, const D: usize>(
        &mut self,
        coeffs: &[f32],
        bases: &[usize; 9],
        count: usize,
        axis: &AxisStencils,
    ) -> [usize; 9] {
        let mut slot_of = [0usize; 9];
        let mut spare = MAPPED;
        for k in 0..count.min(9) {
            let base = bases[k];
            let row = base / N;
            let slot = if D == 3 {
                row % N % Y_WAYS + Y_WAYS * (row / N % Z_WAYS)
            } else {
                row % MAPPED
            };
            let Some(tag) = self.tags.get_mut(slot) else {
                continue;
            };
            if *tag == base {
                slot_of[k] = slot;
                continue;
            }
            // The slot may hold a row that an earlier lookup of this call returned.
            let mapped = !slot_of[..k].contains(&slot);
            if mapped {
                *tag = base;
            }
            let slot = if mapped { slot } else { spare };
            let row = coeffs.get(base..).and_then(<[f32]>::first_chunk::<N>);
            let (Some(row), Some(out)) = (row, self.rows.get_mut(slot)) else {
                continue;
            };
            three_tap_sums::<N>(row, axis, out);
            spare = spare.saturating_add(usize::from(!mapped));
            slot_of[k] = slot;
        }
        slot_of
    }
}

/// `(w0·row[o0] + w1·row[o1]) + w2·row[o2]` for every point of `axis`: the innermost level of
/// the canonical sum.
#[inline]
pub(super) fn three_tap_sums<const N: usize>(
    row: &[f32; N],
    axis: &AxisStencils,
    out: &mut [f32; CHUNK],
) {
    // Indices are below N already; the mask lets the compiler see it for powers of two.
    let mask = if N.is_power_of_two() {
        N - 1
    } else {
        usize::MAX
    };
    // Offsets are below N (`wrapped_neighbours`): `get` only says so without a panic path.
    let tap = |i: usize| row.get(i & mask).copied().unwrap_or(0.0);
    let points = axis.offsets.iter().zip(&axis.weights).take(axis.len);
    for (v, (o, w)) in out.iter_mut().zip(points) {
        *v = w[0] * tap(o[0]) + w[1] * tap(o[1]) + w[2] * tap(o[2]);
    }
}
