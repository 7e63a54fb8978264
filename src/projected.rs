//! Projected 3D evaluation: Cook & DeRose 2005, section 3.3 and appendix 1
//! (`WProjectedNoise`), with a float absolute value in the support bound.
//!
//! Noise on a surface with unit normal `n`: every coefficient `c` near `p` is weighted by the
//! 3D B-spline evaluated at `c` moved halfway to `p`'s tangent plane along `n`, which integrates
//! the 3D noise along the normal and keeps a 2D slice band-limited.

use crate::bspline::basis_branch_free;
use crate::float::{Real, LANES};

/// The normal scaled to unit length, or `None` when it has no direction (all components zero,
/// or any NaN). Infinite components dominate: `(inf, 1, 0)` points along `+x`.
///
/// The vector is first divided by its largest component, so tiny (even subnormal) and huge
/// normals give the same direction as their unit-length twin and nothing over- or underflows.
#[inline]
pub(crate) fn unit_normal<F: Real>(n: [f32; 3]) -> Option<[f32; 3]> {
    if n.iter().any(|c| c.is_nan()) {
        return None;
    }
    let v = if n.iter().any(|c| c.is_infinite()) {
        n.map(|c| if c.is_infinite() { c.signum() } else { 0.0 })
    } else {
        n
    };
    let largest = v.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    if largest == 0.0 {
        return None;
    }
    let s = v.map(|c| F::from_f32(c) / F::from_f32(largest));
    let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    Some(s.map(|c| (c / len).to_f32()))
}

/// Projected noise at a point `r` already reduced into `[0, n)^3`, for a unit normal.
///
/// The canonical value is the paper's loop: every coefficient `k` (relative to the cell
/// `floor(r)`) of the box `ceil(f - support) ..= floor(f + support)`, in `k2`, `k1`, `k0`
/// order, weighted by `B(t0) B(t1) B(t2)` with, in `f32`,
/// `d = f - k`, `dot = (n0 d0 + n1 d1) + n2 d2`, `t_i = (1.5 - d_i) + n_i (dot / 2)`, and the
/// term `((w0 w1) w2) c` added to a running `f32` sum. Terms of zero weight add nothing (the sum
/// starts at `+0.0` and never becomes `-0.0`), so visiting fewer coefficients gives the same
/// bits as long as none with a non-zero weight is skipped; see [`Projection`].
pub(crate) fn projected_value<F: Real>(
    coeffs: &[f32],
    n: usize,
    r: [F; 3],
    normal: [f32; 3],
) -> f32 {
    Projection::new(normal).value(coeffs, n, r)
}

/// How far, in units of `t`, the row windows reach beyond the support `0 < t < 3`.
///
/// The `f32` arithmetic of a weight's `t` is within `3e-6` of the exact value for the same
/// `f32` inputs (`|d_i| < 6`, a handful of roundings of numbers below 10). The windows are
/// computed in `f32` too, from `c`, `A` and the bounds of [`RowWindows`]: a dozen roundings,
/// each relative to a number below 20 in units of `t` (a bound in units of `k0` is such a
/// number divided by the axis' slope, and the division's relative error scales with it), so a
/// window end is within `2e-5` (in units of `t`) of exact. A margin of `2^-10` therefore keeps
/// every coefficient whose computed weight is non-zero inside its window, with room to spare;
/// the unit tests check the bits against the full box at points and normals of every kind.
const WINDOW_MARGIN: f32 = 1.0 / 1024.0;

/// Slopes `|A[i][0]|` below this are "flat": that `t_i` moves by less than `4 / 65536` over a
/// row (`|k0| <= 4`), so it bounds whole rows instead of `k0` (and `1 / A[i][0]` stays far from
/// overflowing `f32`).
const FLAT_SLOPE: f32 = 1.0 / 65536.0;

/// The margin of a flat axis' row test: [`WINDOW_MARGIN`] plus what the axis moves along a row.
const FLAT_MARGIN: f32 = WINDOW_MARGIN + 1.0 / 4096.0;

/// Axis entries of the per-point tables: the box spans at most `2 * 3.675 + 1 < 9` integers,
/// so 8, and axis 0 is padded to 16 so that a row can always read two vectors of four from
/// its first entry (at most 8).
const BOX: usize = 8;
const PADDED: usize = 16;

/// Terms gathered before they are weighted and summed.
const BATCH: usize = 64;

/// One value per lane: the lane loops over these vectorise.
type Lanes = [f32; LANES];

/// Lanes a row appends at a time (one SSE vector): a window holds about three coefficients
/// and at most the eight of the box, so one append, or two.
const HALF: usize = LANES / 2;

/// The part of projected evaluation that depends on the normal only.
///
/// With `f` the point's offset in its cell, every weight's argument is affine in the
/// coefficient position: `t = c + A k` with `A = I - n nᵀ / 2` and
/// `c_i = 1.5 - f_i + n_i (n · f) / 2`. Along a row `(k1, k2)` the support `0 < t_i < 3` is
/// therefore an interval of `k0` per axis (or, for a flat axis, all of the row or none of it),
/// and their intersection (widened by [`WINDOW_MARGIN`]) is the only part of the row that can
/// carry a non-zero weight: about 54 of the ~250 coefficients of the box, in some 18 rows.
/// The windows of the eight rows of a plane are computed together, in lanes, and every plane's
/// before any row is visited; each row then appends the weight arguments of its window to a
/// [`Batch`], which weighs them in lanes and adds them to the running sum in the canonical
/// order.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projection {
    normal: [f32; 3],
    /// The paper's support radius per axis, `3|n_i| + 3 sqrt((1 - n_i²) / 2)`.
    support: [f32; 3],
    /// `A[i][1]` and `A[i][2]`: how `t_i` moves per unit of `k1` and of `k2`.
    a1: [f32; 3],
    a2: [f32; 3],
    /// `1 / A[i][0]`, or 0 for a flat axis (see [`FLAT_SLOPE`]); axis 0 is never flat.
    inv_slope: [f32; 3],
    /// The `t` bounds that give the lower and the upper end of axis `i`'s `k0` interval
    /// (`-margin` and `3 + margin`, swapped where the slope is negative).
    t_first: [f32; 3],
    t_last: [f32; 3],
}

impl Projection {
    /// The per-normal constants of a unit normal.
    #[inline]
    pub(crate) fn new(normal: [f32; 3]) -> Self {
        // Loops over the axes rather than `array::map`, which the compiler leaves out of line.
        let (t_lo, t_hi) = (-WINDOW_MARGIN, 3.0 + WINDOW_MARGIN);
        let mut p = Projection {
            normal,
            support: [0.0; 3],
            a1: [0.0; 3],
            a2: [0.0; 3],
            inv_slope: [0.0; 3],
            t_first: [t_lo; 3],
            t_last: [t_hi; 3],
        };
        for i in 0..3 {
            let ni = normal[i];
            p.support[i] = 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5);
            let a = |j: usize| {
                let diagonal = if i == j { 1.0 } else { 0.0 };
                diagonal - ni * normal[j] * 0.5
            };
            (p.a1[i], p.a2[i]) = (a(1), a(2));
            let slope = a(0);
            if slope.abs() >= FLAT_SLOPE {
                p.inv_slope[i] = 1.0 / slope;
                if slope < 0.0 {
                    (p.t_first[i], p.t_last[i]) = (t_hi, t_lo);
                }
            }
        }
        p
    }

    /// Projected noise at `r` in `[0, n)^3`: the canonical value of [`projected_value`].
    /// `coeffs` holds the tile's `n^3` coefficients (every index the box visits is below `n`;
    /// a coefficient missing from a shorter slice would count as 0).
    pub(crate) fn value<F: Real>(&self, coeffs: &[f32], n: usize, r: [F; 3]) -> f32 {
        let normal = self.normal;
        // r < n <= MAX_N, so the 32-bit conversion is floor.
        let (mut cell, mut frac) = ([0usize; 3], [0.0f32; 3]);
        for i in 0..3 {
            (cell[i], frac[i]) = r[i].cell_fraction(n);
        }
        let mut lo = [0i32; 3];
        let mut len = [0usize; 3];
        for i in 0..3 {
            lo[i] = ceil_to_i32(frac[i] - self.support[i]);
            let hi = floor_to_i32(frac[i] + self.support[i]);
            debug_assert!((1..=BOX as i32).contains(&(hi - lo[i] + 1)));
            // Small: frac and the support are below 2 (wrapping only drops overflow paths).
            len[i] = hi.wrapping_sub(lo[i]).wrapping_add(1).clamp(0, BOX as i32) as usize;
        }

        // Per-axis tables over the box: n_i d_i and 1.5 - d_i (d_i = f_i - k_i, exact as the
        // canonical loop computes it), and the first coefficient index of each axis.
        let axis0 = AxisTable::<PADDED>::new(frac[0], lo[0], normal[0]);
        let axis1 = AxisTable::<BOX>::new(frac[1], lo[1], normal[1]);
        let axis2 = AxisTable::<BOX>::new(frac[2], lo[2], normal[2]);
        let index0 = indices::<PADDED>(cell[0], lo[0], n);
        let index1 = indices::<BOX>(cell[1], lo[1], n);
        let index2 = indices::<BOX>(cell[2], lo[2], n);
        let row_offset: [u32; BOX] = index1.map(|i| i.wrapping_mul(n as u32));

        // All the windows first: their arithmetic then overlaps, and no row waits for it.
        let windows = RowWindows::new(self, frac, lo, len);
        // At most BOX planes (len is clamped; the min shows the compiler the indices in range).
        let planes = len[2].min(BOX);
        let mut jf = [[0u32; LANES]; BOX];
        let mut count = [[0u32; LANES]; BOX];
        let mut rows = [0u64; BOX];
        for j2 in 0..planes {
            (jf[j2], count[j2]) = windows.plane(self, lo[2].wrapping_add(j2 as i32) as f32);
            let mut bytes = [0u8; LANES];
            for (b, &c) in bytes.iter_mut().zip(&count[j2]) {
                *b = c as u8;
            }
            rows[j2] = u64::from_le_bytes(bytes);
        }

        let mut batch = Batch::new(normal);
        let mut gathered = [0.0f32; HALF];
        for j2 in 0..planes {
            // The non-empty rows of a plane are consecutive (the support is convex); a row
            // inside that range with an empty window costs time, never bits.
            let (jf, count, rows) = (&jf[j2], &count[j2], rows[j2]);
            if rows == 0 {
                continue;
            }
            // Bytes of a non-zero word: both below 8 (the masks only show the compiler so).
            let first_row = (rows.trailing_zeros() as usize / 8) & (BOX - 1);
            let last_row = ((63 - rows.leading_zeros()) as usize / 8) & (BOX - 1);
            let plane = (axis2.nd[j2], axis2.e[j2]);
            let plane_start = index2[j2] as usize * (n * n);
            for j1 in first_row..=last_row {
                let (jf, count) = (jf[j1] as usize, count[j1] as usize);
                let row_start = plane_start + row_offset[j1] as usize;
                let row = (axis1.nd[j1], axis1.e[j1]);
                // Most windows hold at most four coefficients: one vector of lanes, a second
                // for the longer ones.
                batch.push(
                    window(&axis0.nd, jf),
                    window(&axis0.e, jf),
                    row,
                    plane,
                    fetch(coeffs, row_start, &index0, jf, n, &mut gathered),
                    count.min(HALF),
                );
                if count > HALF {
                    batch.push(
                        window(&axis0.nd, jf + HALF),
                        window(&axis0.e, jf + HALF),
                        row,
                        plane,
                        fetch(coeffs, row_start, &index0, jf + HALF, n, &mut gathered),
                        count - HALF,
                    );
                }
            }
        }
        batch.finish()
    }
}

/// `n_i d_i` and `1.5 - d_i` for the entries `k_i = lo + j` of one axis, `d_i = f_i - k_i`.
struct AxisTable<const E: usize> {
    nd: [f32; E],
    e: [f32; E],
}

impl<const E: usize> AxisTable<E> {
    #[inline(always)]
    fn new(frac: f32, lo: i32, normal: f32) -> Self {
        let mut nd = [0.0f32; E];
        let mut e = [0.0f32; E];
        for j in 0..E {
            // |lo| <= 4 and j < E: small (wrapping only drops the overflow path).
            let d = frac - lo.wrapping_add(j as i32) as f32;
            nd[j] = normal * d;
            e[j] = 1.5 - d;
        }
        AxisTable { nd, e }
    }
}

/// The indices `cell + lo + j` modulo `n`, `j < E` (in `u32` lanes; `n <= MAX_N`).
#[inline(always)]
fn indices<const E: usize>(cell: usize, lo: i32, n: usize) -> [u32; E] {
    let mut out = [0u32; E];
    let w = (cell as isize).wrapping_add(lo as isize);
    if n >= E {
        // cell < n and |lo| <= 4 < n: one correction brings cell + lo into the tile, one
        // more each entry.
        let w = if w < 0 { w.wrapping_add(n as isize) } else { w } as usize;
        let b = if w >= n { w - n } else { w } as i32;
        let n = n as i32;
        for (j, o) in crate::indexed(out.iter_mut()) {
            let w = b.wrapping_add(j as i32);
            *o = w.wrapping_sub(n & -i32::from(w >= n)) as u32;
        }
    } else {
        let mut w = w.rem_euclid(n as isize) as usize;
        for o in out.iter_mut() {
            *o = w as u32;
            w = if w >= n.wrapping_sub(1) { 0 } else { w + 1 };
        }
    }
    out
}

/// The `k0` windows of the rows `k1 = lo1 + q` (`q < 8`), as far as they depend on `k1` only:
/// for a sloped axis the interval ends at `k2 = 0`, `(t_first - c - A[i][1] k1) / A[i][0]`
/// and the same with `t_last`; for a flat axis `c + A[i][1] k1`.
struct RowWindows {
    lower: [Lanes; 3],
    upper: [Lanes; 3],
    /// Where the rows start before any axis bounds them: `lo0`, or past the box (`hi0 + 1`)
    /// for rows outside it.
    first: Lanes,
    lo0: i32,
    hi0: i32,
}

impl RowWindows {
    #[inline(always)]
    fn new(p: &Projection, frac: [f32; 3], lo: [i32; 3], len: [usize; 3]) -> Self {
        let n = p.normal;
        let dot = (n[0] * frac[0] + n[1] * frac[1]) + n[2] * frac[2];
        let k1: Lanes = core::array::from_fn(|q| lo[1].wrapping_add(q as i32) as f32);
        let mut lower = [[0.0f32; LANES]; 3];
        let mut upper = [[0.0f32; LANES]; 3];
        for i in 0..3 {
            let c = (1.5 - frac[i]) + n[i] * (dot * 0.5);
            let (a1, inv) = (p.a1[i], p.inv_slope[i]);
            let (t_first, t_last) = (p.t_first[i], p.t_last[i]);
            for q in 0..LANES {
                let base = c + a1 * k1[q];
                if inv != 0.0 {
                    lower[i][q] = (t_first - base) * inv;
                    upper[i][q] = (t_last - base) * inv;
                } else {
                    lower[i][q] = base;
                }
            }
        }
        let (lo0, hi0) = (lo[0], lo[0].wrapping_add(len[0] as i32).wrapping_sub(1));
        let first = core::array::from_fn(|q| {
            if q < len[1] {
                lo0 as f32
            } else {
                hi0.wrapping_add(1) as f32
            }
        });
        RowWindows {
            lower,
            upper,
            first,
            lo0,
            hi0,
        }
    }

    /// The windows of plane `k2`: per row the first entry (relative to `lo0`) and the count.
    #[inline(always)]
    fn plane(&self, p: &Projection, k2: f32) -> ([u32; LANES], [u32; LANES]) {
        let mut first = self.first;
        let mut last = [self.hi0 as f32; LANES];
        let empty = self.hi0.wrapping_add(1) as f32;
        for i in 0..3 {
            let inv = p.inv_slope[i];
            if inv != 0.0 {
                let shift = p.a2[i] * inv * k2;
                for q in 0..LANES {
                    first[q] = max(self.lower[i][q] - shift, first[q]);
                    last[q] = min(self.upper[i][q] - shift, last[q]);
                }
            } else {
                let shift = p.a2[i] * k2;
                for (f, &base) in first.iter_mut().zip(&self.lower[i]) {
                    let g = base + shift;
                    let inside = (g > -FLAT_MARGIN) & (g < 3.0 + FLAT_MARGIN);
                    *f = if inside { *f } else { empty };
                }
            }
        }
        let mut jf = [0u32; LANES];
        let mut count = [0u32; LANES];
        let below = self.lo0.wrapping_sub(1) as f32;
        let origin = ROUND.to_bits().wrapping_add(self.lo0 as u32);
        for q in 0..LANES {
            // Both ends within [lo0 - 1, hi0 + 1], rounded outwards (see `SNAP`) to integers
            // held in the low bits of `ROUND + x`.
            let a = ((min(first[q], empty) + SNAP) + ROUND).to_bits();
            let b = ((max(last[q], below) - SNAP) + ROUND).to_bits();
            jf[q] = a.wrapping_sub(origin);
            let c = b.wrapping_sub(a).wrapping_add(1) as i32;
            count[q] = if c > 0 { c as u32 } else { 0 };
        }
        (jf, count)
    }
}

/// The four table entries from `j` on. A window starts at most 8 entries into the box, and
/// its second half (only for a window longer than 4) at most 7, so `j <= 12`: the clamp never
/// moves it, and shows the compiler the four entries in the table, so that neither a bounds
/// check nor the (dead) zeros remain.
#[inline(always)]
fn window(table: &[f32; PADDED], j: usize) -> &[f32; HALF] {
    let j = j.min(PADDED - HALF);
    table
        .get(j..)
        .and_then(<[f32]>::first_chunk)
        .unwrap_or(&[0.0; HALF])
}

/// The four coefficients of a row from its entry `j` on: in place where they do not wrap
/// round the tile, else gathered into `gathered`.
#[inline(always)]
fn fetch<'a>(
    coeffs: &'a [f32],
    row: usize,
    index: &[u32; PADDED],
    j: usize,
    n: usize,
    gathered: &'a mut [f32; HALF],
) -> &'a [f32; HALF] {
    let index = window_u32(index, j);
    let i = index[0] as usize;
    if i + HALF <= n {
        if let Some(c) = coeffs.get(row + i..).and_then(<[f32]>::first_chunk) {
            return c;
        }
    }
    // The indices are below `n` and the row's `n` coefficients are in the tile: the zero in
    // place of a missing one is never used.
    *gathered = index.map(|i| coeffs.get(row + i as usize).copied().unwrap_or(0.0));
    gathered
}

/// The four indices from `j` on (`j <= 12`, clamped as in [`window`]).
#[inline(always)]
fn window_u32(table: &[u32; PADDED], j: usize) -> &[u32; HALF] {
    let j = j.min(PADDED - HALF);
    table
        .get(j..)
        .and_then(<[u32]>::first_chunk)
        .unwrap_or(&[0; HALF])
}

/// Terms of the canonical sum: rows append the weight arguments `t` of their window (four
/// lanes written, `count` kept), and a full batch is weighted in lanes and added to the
/// running sum in order.
struct Batch {
    normal: [f32; 3],
    len: usize,
    t0: [f32; BATCH + LANES],
    t1: [f32; BATCH + LANES],
    t2: [f32; BATCH + LANES],
    coeff: [f32; BATCH + LANES],
    sum: f32,
}

impl Batch {
    #[inline(always)]
    fn new(normal: [f32; 3]) -> Self {
        Batch {
            normal,
            len: 0,
            t0: [0.0; BATCH + LANES],
            t1: [0.0; BATCH + LANES],
            t2: [0.0; BATCH + LANES],
            coeff: [0.0; BATCH + LANES],
            sum: 0.0,
        }
    }

    /// Append the first `count` of four lanes of a row: `n0 d0`, `1.5 - d0` and the
    /// coefficients per lane, `(n1 d1, 1.5 - d1)` and `(n2 d2, 1.5 - d2)` for the whole row.
    #[inline(always)]
    fn push(
        &mut self,
        nd0: &[f32; HALF],
        e0: &[f32; HALF],
        (nd1, e1): (f32, f32),
        (nd2, e2): (f32, f32),
        coefficients: &[f32; HALF],
        count: usize,
    ) {
        let [n0, n1, n2] = self.normal;
        // len < BATCH, a power of two: the mask only spares the bounds checks.
        let at = self.len & (BATCH - 1);
        let t0 = &mut self.t0[at..at + HALF];
        let t1 = &mut self.t1[at..at + HALF];
        let t2 = &mut self.t2[at..at + HALF];
        for q in 0..HALF {
            let dot = (nd0[q] + nd1) + nd2;
            let half = dot * 0.5;
            t0[q] = e0[q] + n0 * half;
            t1[q] = e1 + n1 * half;
            t2[q] = e2 + n2 * half;
        }
        self.coeff[at..at + HALF].copy_from_slice(coefficients);
        self.len += count;
        if self.len >= BATCH {
            self.flush();
        }
    }

    /// Weight the gathered terms, eight at a time, and add them to the sum in order.
    #[inline(always)]
    fn flush(&mut self) {
        // Whole groups of eight lanes (the arrays hold whole groups; `len` is below
        // `BATCH + HALF`), then the part of the last one.
        let mut groups = (self.t0.as_chunks().0.iter().zip(self.t1.as_chunks().0))
            .zip(self.t2.as_chunks().0.iter().zip(self.coeff.as_chunks().0));
        let len = self.len;
        for ((t0, t1), (t2, coeff)) in groups.by_ref().take(len / LANES) {
            for t in Self::terms(t0, t1, t2, coeff) {
                self.sum += t;
            }
        }
        let rest = len % LANES;
        if let (true, Some(((t0, t1), (t2, coeff)))) = (rest != 0, groups.next()) {
            let terms = Self::terms(t0, t1, t2, coeff);
            for &t in &terms[..rest] {
                self.sum += t;
            }
        }
        self.len = 0;
    }

    /// The eight terms of one group of lanes.
    #[inline(always)]
    fn terms(t0: &Lanes, t1: &Lanes, t2: &Lanes, coeff: &Lanes) -> Lanes {
        let mut terms = [0.0f32; LANES];
        for q in 0..LANES {
            let w0 = basis_branch_free(t0[q]);
            let w1 = basis_branch_free(t1[q]);
            let w2 = basis_branch_free(t2[q]);
            // ((w0 w1) w2) c is the canonical product.
            terms[q] = w0 * w1 * w2 * coeff[q];
        }
        terms
    }

    #[inline(always)]
    fn finish(&mut self) -> f32 {
        self.flush();
        self.sum
    }
}

/// The larger of a candidate bound `a` and the current one `b` (a select, `maxps` on x86; a
/// NaN candidate would leave `b`, though none arises).
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of a candidate bound `a` and the current one `b`.
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// Adding it to an `f32` below `2^22` in magnitude rounds it to an integer (to nearest), held
/// in the low bits of the sum: `(ROUND + x).to_bits() = ROUND.to_bits() + round(x)`.
const ROUND: f32 = 12_582_912.0;

/// Window ends are rounded to integers as `round(first + SNAP)` and `round(last - SNAP)`:
/// `ceil(first)` and `floor(last)`, or one further out when the end lies within `2^-10` of an
/// integer (the additions round by less than `2^-20` for ends below 8), so a window can only
/// grow, and never beyond the box when the ends are within it.
const SNAP: f32 = 0.5 - 1.0 / 1024.0;

/// `ceil(x)` for `|x| < 2^31`, as `libm::ceilf(x) as i32` (one conversion and a compare).
#[inline(always)]
fn ceil_to_i32(x: f32) -> i32 {
    let t = x as i32;
    // `t < x < 2^31`: no wrap (and no overflow path).
    if (t as f32) < x {
        t.wrapping_add(1)
    } else {
        t
    }
}

/// `floor(x)` for `|x| < 2^31`, as `libm::floorf(x) as i32`.
#[inline(always)]
fn floor_to_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) > x {
        t.wrapping_sub(1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::basis;

    /// The canonical loop (the test kit's transcription, shared with tests/suite/canonical.rs).
    fn canonical(c: &[f32], n: usize, r: [f64; 3], nrm: [f32; 3]) -> f32 {
        wavelet_noise_testkit::reference::projected_reduced(c, n, r, nrm, basis)
    }

    use wavelet_noise_testkit::rng::Points as Uniform;

    /// Normals of every kind the windows treat differently, before `unit_normal`.
    fn normal(u: &mut Uniform) -> [f32; 3] {
        let axis = (u.unit() * 3.0) as usize;
        let sign = if u.unit() < 0.5 { -1.0 } else { 1.0 };
        let mut v = [u.signed(), u.signed(), u.signed()];
        match (u.unit() * 12.0) as u32 {
            // Along an axis: two flat axes (or axis 0's slope only).
            0 => {
                v = [0.0; 3];
                v[axis] = sign;
            }
            // Diagonals.
            1 => v = v.map(|c| if c < 0.0 { -1.0 } else { 1.0 }),
            // In a coordinate plane: one flat axis where n0 or n_i vanishes.
            2 => v[axis] = 0.0,
            // Nearly along an axis: slopes just above, at and below FLAT_SLOPE.
            3 => {
                let tiny = [1e-3, 2.0 * FLAT_SLOPE, FLAT_SLOPE, 0.5 * FLAT_SLOPE, 1e-20];
                let t = tiny[(u.unit() * tiny.len() as f64) as usize];
                v = v.map(|c| c * t);
                v[axis] = sign;
            }
            // Tiny and huge vectors, and an infinite component.
            4 => v = v.map(|c| c * 1e-30),
            5 => v = v.map(|c| c * 1e30),
            6 => v[axis] = sign * f32::INFINITY,
            _ => {}
        }
        v
    }

    /// Reduced coordinates: uniform, and at or just off lattice and half-lattice points,
    /// where windows end on integers.
    fn coordinate(u: &mut Uniform, n: usize) -> f64 {
        let x = u.unit() * n as f64;
        let k = libm::floor(x);
        let r = match (u.unit() * 5.0) as u32 {
            0 => k,
            1 => k + 0.5,
            2 => k + 0.5 + (u.unit() - 0.5) * 1e-6,
            3 => k + (u.unit() - 0.5) * 1e-6,
            _ => x,
        };
        if r < 0.0 {
            r + n as f64
        } else if r >= n as f64 {
            r - n as f64
        } else {
            r
        }
    }

    fn check<const N3: usize>(n: usize, count: usize) {
        let mut u = Uniform(0x9e37_79b9 + n as u64);
        let mut c = [0.0f32; N3];
        for v in c.iter_mut() {
            *v = u.signed();
        }
        for _ in 0..count {
            let r = [0, 1, 2].map(|_| coordinate(&mut u, n));
            let Some(nrm) = unit_normal::<f64>(normal(&mut u)) else {
                continue;
            };
            let got = Projection::new(nrm).value(&c, n, r);
            let want = canonical(&c, n, r, nrm);
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "n={n} r={r:?} normal={nrm:?}: {got} vs {want}"
            );
        }
    }

    /// The lane windows, the outward rounding of their ends, the flat-axis row test, the
    /// four-lane rows with their second half, the gathered rows that wrap round the tile (and
    /// tiles below 16 entries, where every index comes from the generic table) and the batch
    /// flushes all give the canonical bits.
    #[test]
    fn lanes_give_the_bits_of_the_canonical_loop() {
        check::<8>(2, 3000);
        check::<64>(4, 5000);
        check::<216>(6, 5000);
        check::<512>(8, 5000);
        check::<1000>(10, 5000);
        check::<4096>(16, 20000);
        check::<5832>(18, 10000);
        check::<32768>(32, 20000);
    }

    #[test]
    fn outward_rounding_never_narrows_a_window() {
        // Ends on and next to integers in [-4, 6]: round(x + SNAP) is ceil(x) or one less,
        // round(x - SNAP) is floor(x) or one more.
        let mut x = -4.0f32;
        while x <= 6.0 {
            for y in [
                x,
                f32::from_bits(x.to_bits() + 1),
                x + 1e-3,
                x + 0.5,
                x - 1e-3,
            ] {
                let a = ((y + SNAP) + ROUND).to_bits() as i32 - ROUND.to_bits() as i32;
                let b = ((y - SNAP) + ROUND).to_bits() as i32 - ROUND.to_bits() as i32;
                let (c, f) = (libm::ceilf(y) as i32, libm::floorf(y) as i32);
                assert!(a == c || a == c - 1, "ceil {y}: {a} vs {c}");
                assert!(b == f || b == f + 1, "floor {y}: {b} vs {f}");
                if y - f as f32 > 2.0 / 1024.0 && c as f32 - y > 2.0 / 1024.0 {
                    assert_eq!((a, b), (c, f), "{y}");
                }
            }
            x += 0.25;
        }
    }
}
