//! Projected 3D evaluation: Cook & DeRose 2005, section 3.3 and appendix 1
//! (`WProjectedNoise`), with a float absolute value in the support bound.
//!
//! Noise on a surface with unit normal `n`: every coefficient `c` near `p` is weighted by the
//! 3D B-spline evaluated at `c` moved halfway to `p`'s tangent plane along `n`, which integrates
//! the 3D noise along the normal and keeps a 2D slice band-limited.

use crate::bspline::basis_branch_free;

/// The normal scaled to unit length, or `None` when it has no direction (all components zero,
/// or any NaN). Infinite components dominate: `(inf, 1, 0)` points along `+x`.
///
/// The vector is first divided by its largest component, so tiny (even subnormal) and huge
/// normals give the same direction as their unit-length twin and nothing over- or underflows.
#[inline]
pub(crate) fn unit_normal(n: [f32; 3]) -> Option<[f32; 3]> {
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
    let s = v.map(|c| f64::from(c) / f64::from(largest));
    let len = libm::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    Some(s.map(|c| (c / len) as f32))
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
pub(crate) fn projected_value(coeffs: &[f32], n: usize, r: [f64; 3], normal: [f32; 3]) -> f32 {
    Projection::new(normal).value(coeffs, n, r)
}

/// How far, in units of `t`, the row windows reach beyond the support `0 < t < 3`.
///
/// The `f32` arithmetic of a weight's `t` is within `3e-6` of the exact value for the same
/// `f32` inputs (`|d_i| < 6`, a handful of roundings of numbers below 10), and the window
/// bounds are computed in `f64` from those inputs, so a margin of `2^-10` keeps every
/// coefficient whose computed weight is non-zero inside its window, with room to spare.
const WINDOW_MARGIN: f64 = 1.0 / 1024.0;

/// Axis entries of the per-point tables: the box spans at most `2 * 3.675 + 1 < 9` integers,
/// so 8, and axis 0 is padded to 16 so that a row can always read 8 entries from its start.
const BOX: usize = 8;
const PADDED: usize = 16;

/// Terms gathered before they are weighted and summed (a multiple of 8, the lane count).
const BATCH: usize = 64;

/// The part of projected evaluation that depends on the normal only.
///
/// With `f` the point's offset in its cell, every weight's argument is affine in the
/// coefficient position: `t = c + A k` with `A = I - n nᵀ / 2` and
/// `c_i = 1.5 - f_i + n_i (n · f) / 2`. Along a row `(k1, k2)` the support `0 < t_i < 3` is
/// therefore an interval of `k0` per axis, and their intersection (widened by
/// [`WINDOW_MARGIN`]) is the only part of the row that can carry a non-zero weight: about 54
/// of the ~250 coefficients of the box.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projection {
    normal: [f32; 3],
    /// The paper's support radius per axis, `3|n_i| + 3 sqrt((1 - n_i²) / 2)`.
    support: [f32; 3],
    /// `A`, in `f64` from the `f32` normal.
    a: [[f64; 3]; 3],
    /// `1 / A[i][0]`, or 0 where `A[i][0]` is 0 (that `t_i` is constant along a row: a
    /// "flat" axis, which bounds `k1` and `k2` only).
    inv_slope: [f64; 3],
    /// The `t` bounds that give the lower and the upper end of axis `i`'s `k0` interval
    /// (`t_lo` and `t_hi` swap where the slope is negative).
    t_first: [f64; 3],
    t_last: [f64; 3],
    /// How axis `i`'s `k0` interval moves per unit of `k1` and `k2`: `A[i][1] / A[i][0]` and
    /// `A[i][2] / A[i][0]` (0 for flat axes).
    mu: [f64; 3],
    nu: [f64; 3],
    /// The pairs `(p, q)` of axes with a slope: a row is non-empty only where `p`'s lower end
    /// stays below `q`'s upper end, `(mu_q - mu_p) k1 <= upper_q - lower_p`; the last entry is
    /// `1 / (mu_q - mu_p)` (0 when they are parallel).
    pairs: [(usize, usize, f64); 6],
    pair_count: usize,
}

/// Slack, in units of `k1`, added to the row range of a plane: a row let in by it has an empty
/// window (or only zero weights), so it costs time, never bits.
const ROW_SLACK: f64 = 1.0 / 1024.0;

impl Projection {
    /// The per-normal constants of a unit normal.
    #[inline]
    pub(crate) fn new(normal: [f32; 3]) -> Self {
        let support =
            normal.map(|ni| 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5));
        let nf = normal.map(f64::from);
        let mut a = [[0.0f64; 3]; 3];
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = if i == j { 1.0 } else { 0.0 } - nf[i] * nf[j] * 0.5;
            }
        }
        let inv_slope = [0, 1, 2].map(|i| if a[i][0] != 0.0 { 1.0 / a[i][0] } else { 0.0 });
        let (t_lo, t_hi) = (-WINDOW_MARGIN, 3.0 + WINDOW_MARGIN);
        let t_first = inv_slope.map(|s| if s < 0.0 { t_hi } else { t_lo });
        let t_last = inv_slope.map(|s| if s < 0.0 { t_lo } else { t_hi });
        let mu = [0, 1, 2].map(|i| a[i][1] * inv_slope[i]);
        let nu = [0, 1, 2].map(|i| a[i][2] * inv_slope[i]);
        let mut pairs = [(0, 0, 0.0); 6];
        let mut pair_count = 0;
        for p in 0..3 {
            for q in 0..3 {
                if p != q && inv_slope[p] != 0.0 && inv_slope[q] != 0.0 {
                    let beta = mu[q] - mu[p];
                    pairs[pair_count] = (p, q, if beta != 0.0 { 1.0 / beta } else { 0.0 });
                    pair_count += 1;
                }
            }
        }
        Projection {
            normal,
            support,
            a,
            inv_slope,
            t_first,
            t_last,
            mu,
            nu,
            pairs,
            pair_count,
        }
    }

    /// The range of `k1` (as `f64` bounds, inclusive) in `lo..=hi` where the row `(k1, k2)`
    /// can hold a non-zero weight, given each axis' `k0` interval ends at `k1 = 0` for this
    /// `k2` (`lower`, `upper`) and `g_i = c_i + A[i][2] k2`: Fourier–Motzkin elimination of
    /// `k0` from the support conditions, with [`ROW_SLACK`].
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn row_range(
        &self,
        lower: [f64; 3],
        upper: [f64; 3],
        g: [f64; 3],
        lo: f64,
        hi: f64,
    ) -> (f64, f64) {
        let (mut first, mut last) = (lo, hi);
        for &(p, q, inv_beta) in &self.pairs[..self.pair_count] {
            let rhs = upper[q] - lower[p];
            let bound = rhs * inv_beta;
            if inv_beta > 0.0 {
                last = min(bound + ROW_SLACK, last);
            } else if inv_beta < 0.0 {
                first = max(bound - ROW_SLACK, first);
            } else if rhs < 0.0 {
                return (1.0, 0.0);
            }
        }
        for i in 0..3 {
            if self.inv_slope[i] != 0.0 {
                continue;
            }
            // A flat axis: -margin < g_i + A[i][1] k1 < 3 + margin.
            let a1 = self.a[i][1];
            let (t_lo, t_hi) = (-WINDOW_MARGIN, 3.0 + WINDOW_MARGIN);
            if a1 == 0.0 {
                if !(g[i] > t_lo && g[i] < t_hi) {
                    return (1.0, 0.0);
                }
                continue;
            }
            let (p, q) = ((t_lo - g[i]) / a1, (t_hi - g[i]) / a1);
            let (from, to) = if p < q { (p, q) } else { (q, p) };
            first = max(from - ROW_SLACK, first);
            last = min(to + ROW_SLACK, last);
        }
        (first, last)
    }

    /// Projected noise at `r` in `[0, n)^3`: the canonical value of [`projected_value`].
    // `!(a <= b)` is meant: it is also true when a bound is NaN.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub(crate) fn value(&self, coeffs: &[f32], n: usize, r: [f64; 3]) -> f32 {
        let normal = self.normal;
        // r < n <= MAX_N, so the 32-bit conversion is floor.
        let cell = r.map(|x| x as u32 as usize);
        let frac = [0, 1, 2].map(|i| (r[i] - cell[i] as f64) as f32);
        let mut lo = [0i32; 3];
        let mut len = [0usize; 3];
        for i in 0..3 {
            lo[i] = ceil_to_i32(frac[i] - self.support[i]);
            let hi = floor_to_i32(frac[i] + self.support[i]);
            debug_assert!((1..=BOX as i32).contains(&(hi - lo[i] + 1)));
            len[i] = (hi - lo[i] + 1).clamp(0, BOX as i32) as usize;
        }

        // Per-axis tables over the box: n_i d_i, 1.5 - d_i and the wrapped coefficient offset.
        let mut nd = [[0.0f32; PADDED]; 3];
        let mut e = [[0.0f32; PADDED]; 3];
        let mut offset = [[0usize; PADDED]; 3];
        let mut stride = 1usize;
        for i in 0..3 {
            let entries = if i == 0 { PADDED } else { len[i] };
            let mut wrapped = (cell[i] as i64 + i64::from(lo[i])).rem_euclid(n as i64) as usize;
            for j in 0..entries {
                let d = frac[i] - (lo[i] + j as i32) as f32;
                nd[i][j] = normal[i] * d;
                e[i][j] = 1.5 - d;
                offset[i][j] = wrapped * stride;
                wrapped += 1;
                if wrapped == n {
                    wrapped = 0;
                }
            }
            stride *= n;
        }
        // Where a row's 16 padded entries do not wrap round the tile, its coefficients are
        // contiguous.
        let contiguous = offset[0][0] + PADDED <= n;

        // t = c + A k from the f32 inputs, in f64; along a row t_i = base_i + A[i][0] k0.
        let f = frac.map(f64::from);
        let nf = normal.map(f64::from);
        let dot_f = nf[0] * f[0] + nf[1] * f[1] + nf[2] * f[2];
        let c = [0, 1, 2].map(|i| 1.5 - f[i] + nf[i] * dot_f * 0.5);
        let (lo0, hi0) = (f64::from(lo[0]), f64::from(lo[0] + len[0] as i32 - 1));

        // Axis i's k0 interval on the row (k1, k2) is lower_i - mu_i k1 - nu_i k2 ..=
        // upper_i - ..., with lower_i = (t_first_i - c_i) / A[i][0] (flat axes: unbounded).
        let mut lower = [f64::NEG_INFINITY; 3];
        let mut upper = [f64::INFINITY; 3];
        for i in 0..3 {
            if self.inv_slope[i] != 0.0 {
                lower[i] = (self.t_first[i] - c[i]) * self.inv_slope[i];
                upper[i] = (self.t_last[i] - c[i]) * self.inv_slope[i];
            }
        }
        let (lo1, hi1) = (f64::from(lo[1]), f64::from(lo[1] + len[1] as i32 - 1));

        let mut batch = Batch::new(normal);
        for j2 in 0..len[2] {
            let k2 = f64::from(lo[2] + j2 as i32);
            let lower2 = [0, 1, 2].map(|i| lower[i] - self.nu[i] * k2);
            let upper2 = [0, 1, 2].map(|i| upper[i] - self.nu[i] * k2);
            let g = [0, 1, 2].map(|i| c[i] + self.a[i][2] * k2);
            let (from1, to1) = self.row_range(lower2, upper2, g, lo1, hi1);
            if !(from1 <= to1) {
                continue;
            }
            // Within the box, so the conversions are exact.
            let j1_first = (ceil_f64_to_i32(from1) - lo[1]) as usize;
            let j1_last = (floor_f64_to_i32(to1) - lo[1]) as usize;
            for j1 in j1_first..=j1_last {
                let k1 = f64::from(lo[1] + j1 as i32);
                let (mut first, mut last) = (lo0, hi0);
                for i in 0..3 {
                    let from = lower2[i] - self.mu[i] * k1;
                    let to = upper2[i] - self.mu[i] * k1;
                    first = max(from, first);
                    last = min(to, last);
                }
                if !(first <= last) {
                    continue;
                }
                let jf = ceil_f64_to_i32(first) - lo[0];
                let jl = floor_f64_to_i32(last) - lo[0];
                if jf > jl {
                    continue;
                }
                let jf = jf as usize;
                let row = offset[1][j1] + offset[2][j2];
                let lanes = if contiguous {
                    let start = row + offset[0][jf];
                    batch.lanes(&coeffs[start..start + 8])
                } else {
                    let o = &offset[0][jf..jf + 8];
                    batch.gathered_lanes(|q| coeffs[row + o[q]])
                };
                lanes.set(
                    &nd[0][jf..jf + 8],
                    &e[0][jf..jf + 8],
                    (nd[1][j1], e[1][j1]),
                    (nd[2][j2], e[2][j2]),
                );
                batch.advance((jl as usize + 1 - jf).min(8));
            }
        }
        batch.finish()
    }
}

/// Terms of the canonical sum in structure-of-arrays form: rows are appended in order, then
/// weighted lane by lane (which vectorises) and added to the running sum in order.
struct Batch {
    normal: [f32; 3],
    len: usize,
    nd0: [f32; BATCH + 8],
    e0: [f32; BATCH + 8],
    nd1: [f32; BATCH + 8],
    e1: [f32; BATCH + 8],
    nd2: [f32; BATCH + 8],
    e2: [f32; BATCH + 8],
    /// The coefficients, replaced by the terms when the batch is weighted.
    coeff: [f32; BATCH + 8],
    sum: f32,
}

/// The eight lanes of a batch that a row writes (only the first `count` are kept).
struct Lanes<'a> {
    nd0: &'a mut [f32],
    e0: &'a mut [f32],
    nd1: &'a mut [f32],
    e1: &'a mut [f32],
    nd2: &'a mut [f32],
    e2: &'a mut [f32],
}

impl Lanes<'_> {
    #[inline(always)]
    fn set(self, nd0: &[f32], e0: &[f32], (nd1, e1): (f32, f32), (nd2, e2): (f32, f32)) {
        self.nd0.copy_from_slice(nd0);
        self.e0.copy_from_slice(e0);
        self.nd1.fill(nd1);
        self.e1.fill(e1);
        self.nd2.fill(nd2);
        self.e2.fill(e2);
    }
}

impl Batch {
    #[inline(always)]
    fn new(normal: [f32; 3]) -> Self {
        Batch {
            normal,
            len: 0,
            nd0: [0.0; BATCH + 8],
            e0: [0.0; BATCH + 8],
            nd1: [0.0; BATCH + 8],
            e1: [0.0; BATCH + 8],
            nd2: [0.0; BATCH + 8],
            e2: [0.0; BATCH + 8],
            coeff: [0.0; BATCH + 8],
            sum: 0.0,
        }
    }

    /// The next eight lanes, with `coeffs` (eight values) as their coefficients.
    #[inline(always)]
    fn lanes(&mut self, coeffs: &[f32]) -> Lanes<'_> {
        let at = self.len;
        self.coeff[at..at + 8].copy_from_slice(coeffs);
        self.lanes_at(at)
    }

    /// The next eight lanes, with coefficient `q` read through `coeff`.
    #[inline(always)]
    fn gathered_lanes(&mut self, coeff: impl Fn(usize) -> f32) -> Lanes<'_> {
        let at = self.len;
        for (q, v) in self.coeff[at..at + 8].iter_mut().enumerate() {
            *v = coeff(q);
        }
        self.lanes_at(at)
    }

    #[inline(always)]
    fn lanes_at(&mut self, at: usize) -> Lanes<'_> {
        Lanes {
            nd0: &mut self.nd0[at..at + 8],
            e0: &mut self.e0[at..at + 8],
            nd1: &mut self.nd1[at..at + 8],
            e1: &mut self.e1[at..at + 8],
            nd2: &mut self.nd2[at..at + 8],
            e2: &mut self.e2[at..at + 8],
        }
    }

    /// Keep `count <= 8` of the lanes just written; weigh and sum once the batch is full.
    #[inline(always)]
    fn advance(&mut self, count: usize) {
        self.len += count;
        if self.len >= BATCH {
            self.flush();
        }
    }

    /// Weight the gathered terms and add them to the sum, in order.
    #[inline(always)]
    fn flush(&mut self) {
        let [n0, n1, n2] = self.normal;
        let groups = self.len.div_ceil(8);
        for g in 0..groups {
            let lanes = g * 8..g * 8 + 8;
            let (nd0, e0) = (&self.nd0[lanes.clone()], &self.e0[lanes.clone()]);
            let (nd1, e1) = (&self.nd1[lanes.clone()], &self.e1[lanes.clone()]);
            let (nd2, e2) = (&self.nd2[lanes.clone()], &self.e2[lanes.clone()]);
            let coeff = &mut self.coeff[lanes];
            for q in 0..8 {
                let dot = nd0[q] + nd1[q] + nd2[q];
                let half = dot * 0.5;
                let w0 = basis_branch_free(e0[q] + n0 * half);
                let w1 = basis_branch_free(e1[q] + n1 * half);
                let w2 = basis_branch_free(e2[q] + n2 * half);
                // Spelled out: ((w0 w1) w2) c is the canonical product.
                #[allow(clippy::assign_op_pattern)]
                {
                    coeff[q] = w0 * w1 * w2 * coeff[q];
                }
            }
        }
        for &t in &self.coeff[..self.len] {
            self.sum += t;
        }
        self.len = 0;
    }

    #[inline(always)]
    fn finish(&mut self) -> f32 {
        self.flush();
        self.sum
    }
}

/// The larger of a candidate bound `a` and the current one `b` (a select; a NaN candidate
/// would leave `b`, the wider window, though none arises).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of a candidate bound `a` and the current one `b`.
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// `ceil(x)` for `|x| < 2^31` (one conversion and a compare).
#[inline(always)]
fn ceil_f64_to_i32(x: f64) -> i32 {
    let t = x as i32;
    if f64::from(t) < x {
        t + 1
    } else {
        t
    }
}

/// `floor(x)` for `|x| < 2^31`.
#[inline(always)]
fn floor_f64_to_i32(x: f64) -> i32 {
    let t = x as i32;
    if f64::from(t) > x {
        t - 1
    } else {
        t
    }
}

/// `ceil(x)` for `|x| < 2^31`, as `libm::ceilf(x) as i32` (one conversion and a compare).
#[inline(always)]
fn ceil_to_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) < x {
        t + 1
    } else {
        t
    }
}

/// `floor(x)` for `|x| < 2^31`, as `libm::floorf(x) as i32`.
#[inline(always)]
fn floor_to_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) > x {
        t - 1
    } else {
        t
    }
}
