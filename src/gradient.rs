//! Gradients of multiband noise, filtered as the values are: the exact gradient of the faded
//! band sum.
//!
//! The fade of a band depends on the footprint and not on the point, so the gradient of
//! `Σ_b w_b · fade_b · noise(band point of p)` is `Σ_b w_b · fade_b · 2^e_b · Rᵀ ∇noise`: each
//! band's analytic gradient in band coordinates, times the chain-rule factor of its scaling
//! `p · 2^e_b`, turned back to the axes of `p` by the transpose of its rotation
//! ([`Decorrelation::Rotations`](crate::Decorrelation::Rotations)). A band of
//! [`Decorrelation::Aperiodic`] is a blend of lookups with weights that vary with the point: its
//! gradient is the blend's exact gradient, the weights' gradients included
//! (`bands::aperiodic::blend_with_gradient`), times the same `2^e_b`. The probes of an anisotropic
//! footprint sit at fixed offsets from `p`, so the gradient of their mean is the mean of their
//! gradients, taken through the same probe mean as the values. The value part of every result
//! is the value-only call's, bit for bit: the same terms, summed in the same order.
//!
//! Projected noise gives the gradient in the surface's plane: with `t = (1.5 - d) + n (n·d) / 2`
//! the weight arguments of the coefficients (`d = f - k`), `∂t/∂f = -(I - n nᵀ / 2)`, whose
//! part in the plane is `-(I - n nᵀ)`: the in-plane gradient is `-(I - n nᵀ) h`, `h_i` the sum of
//! the coefficients weighted by `B'(t_i)` and the other two axes' `B`.

use crate::bands::{
    band_normal, blend_with_gradient, shown_at, BandSet, FootprintBands, ShownPoints,
};
use crate::coord::{as_3d, finite, Coord};
use crate::eval::{footprint_3d, unit, Eval, PerPoint};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::projected::{projected_value, unit_normal};
use crate::sample::value_and_gradient_reduced;
use crate::tile::Tile;
use crate::Decorrelation;

/// A gradient component as `f32`: beyond the range it saturates to `±f32::MAX`, and a NaN (a
/// sum that overflowed both ways, or an infinite band scale times zero) is `0.0`, so that the
/// result is always finite.
#[inline]
fn saturated<F: Real>(v: F) -> f32 {
    let limit = F::from_f32(f32::MAX);
    if v.is_nan() {
        0.0
    } else if v > limit {
        f32::MAX
    } else if v < -limit {
        -f32::MAX
    } else {
        v.to_f32()
    }
}

/// One point's value and gradient into its floats of a gradient fill: the value, then the
/// components (as many as `out` holds after the value).
#[inline(always)]
pub(crate) fn write_point(out: &mut [f32], value: f32, grad: &[f32]) {
    if let Some((first, rest)) = out.split_first_mut() {
        *first = value;
        for (o, &g) in rest.iter_mut().zip(grad) {
            *o = g;
        }
    }
}

/// One band's terms of a value and gradient sum: `sum += w · v` and `grad += (w · 2^e) · g`,
/// with `g` per unit of the band point: d/dp of noise(p · 2^e) is 2^e times the gradient in
/// band coordinates (`scale` is correctly rounded; an `f32` scale beyond the range is infinite
/// and saturates).
#[inline(always)]
fn add_band<F: Real, const D: usize>(
    sum: &mut F,
    grad: &mut [F; D],
    weight: f32,
    exponent: i32,
    v: F,
    g: [F; D],
) {
    let w = F::from_f32(weight);
    *sum += w * v;
    add_scaled(grad, w.scale(exponent), g);
}

/// `acc += scale · v`, component by component.
#[inline(always)]
pub(crate) fn add_scaled<F: Real, const D: usize>(acc: &mut [F; D], scale: F, v: [F; D]) {
    for (a, v) in acc.iter_mut().zip(v) {
        *a += scale * v;
    }
}

/// The un-normalised value and gradient sums of the bands `bands` shows at `log2_width`, at the
/// finite point `p`: the value sum has the bits of the value-only band sum (its terms, in band
/// order).
#[inline]
pub(crate) fn gradient_sum<const N: usize, const D: usize, const K: usize, F: Real>(
    c: &[f32],
    p: [F; D],
    log2_width: f32,
    bands: &FootprintBands<K>,
) -> (F, [F; D]) {
    let mut sum = F::ZERO;
    let mut grad = [F::ZERO; D];
    if let Some(shown) = ShownPoints::<D, K, F>::of::<N>(p, log2_width, bands) {
        for l in 0..shown.count.min(K) {
            let (v, g) = value_and_gradient_reduced::<N, D, F>(c, shown.point(l));
            let (v, g) = (F::from_f32(v), g.map(F::from_f32));
            add_band(
                &mut sum,
                &mut grad,
                shown.weights[l],
                shown.exponents[l],
                v,
                g,
            );
        }
        return (sum, grad);
    }
    if bands.bands().decorrelation() == Decorrelation::Aperiodic {
        return aperiodic_gradient_sum::<N, D, K, F>(c, p, log2_width, bands);
    }
    for (band, at) in shown_at::<N, D, K, F>(p, log2_width, bands) {
        let (v, g) = value_and_gradient_reduced::<N, D, F>(c, at.point);
        let g = g.map(F::from_f32);
        let g = match &at.rotation {
            Some(rotation) => rotation.rotate_back_axes(g),
            None => g,
        };
        add_band(
            &mut sum,
            &mut grad,
            band.weight,
            band.exponent,
            F::from_f32(v),
            g,
        );
    }
    (sum, grad)
}

/// [`gradient_sum`] of [`Decorrelation::Aperiodic`] bands: each band's blend and its exact
/// gradient ([`blend_with_gradient`]), in band order, the value sum with the bits of the value
/// path's. Out of line, so that the periodic sums keep their code and their stack frame.
#[inline(never)]
fn aperiodic_gradient_sum<const N: usize, const D: usize, const K: usize, F: Real>(
    c: &[f32],
    p: [F; D],
    log2_width: f32,
    bands: &FootprintBands<K>,
) -> (F, [F; D]) {
    let mut sum = F::ZERO;
    let mut grad = [F::ZERO; D];
    for band in bands.shown::<F>(log2_width) {
        let (b, g) = blend_with_gradient::<N, D, F>(p, band.exponent, &mut |at| {
            let (v, g) = value_and_gradient_reduced::<N, D, F>(c, at.point);
            (F::from_f32(v), g.map(F::from_f32))
        });
        // The blend's gradient is per unit of the band point `p · 2^e`.
        add_band(&mut sum, &mut grad, band.weight, band.exponent, b, g);
    }
    (sum, grad)
}

/// [`projected_gradient_sum`](Tile::projected_gradient_sum) of [`Decorrelation::Aperiodic`]
/// bands: each band's blend of projected lookups (the normal is not turned) and its gradient in
/// the plane. The lookups' gradients are in the plane already; the weights' are not, so the
/// blend's gradient is projected into the plane, `g − n (n · g)` (the projection is linear and
/// leaves the lookups' parts as they are). Out of line, as [`aperiodic_gradient_sum`].
#[inline(never)]
fn aperiodic_projected_gradient_sum<const N: usize, const K: usize, F: Real>(
    c: &[f32],
    p: [F; 3],
    unit_normal: [f32; 3],
    bands: &FootprintBands<K>,
    log2_width: f32,
) -> (F, [F; 3]) {
    let normal = band_normal::<F>(unit_normal, None);
    let nf = normal.map(F::from_f32);
    let mut sum = F::ZERO;
    let mut grad = [F::ZERO; 3];
    for band in bands.shown::<F>(log2_width) {
        let (b, g) = blend_with_gradient::<N, 3, F>(p, band.exponent, &mut |at| {
            let v = F::from_f32(projected_value(c, N, at.point, normal));
            (
                v,
                projected_gradient(c, N, at.point, normal).map(F::from_f32),
            )
        });
        let along = (nf[0] * g[0] + nf[1] * g[1]) + nf[2] * g[2];
        let in_plane = [0, 1, 2].map(|i| g[i] - nf[i] * along);
        add_band(&mut sum, &mut grad, band.weight, band.exponent, b, in_plane);
    }
    (sum, grad)
}

/// The mean over the probes of `f`'s value and gradient, each component summed in probe order
/// by the probes' own mean (the one the value-only calls take).
#[inline]
fn probe_mean<const D: usize, const K: usize, F: Real>(
    probes: &Probes<D, F>,
    p: [F; D],
    bands: &FootprintBands<K>,
    mut f: impl FnMut([F; D], f32, &FootprintBands<K>) -> (F, [F; D]),
) -> (F, [F; D]) {
    if D <= 4 {
        // One pass: the value and up to four gradient components as five components.
        let m = probes.mean::<5, K>(p, bands, |q, log2_width, group| {
            let (v, g) = f(q, log2_width, group);
            let mut out = [F::ZERO; 5];
            out[0] = v;
            for (o, &ga) in out[1..].iter_mut().zip(&g) {
                *o = ga;
            }
            out
        });
        let mut grad = [F::ZERO; D];
        for (ga, &mg) in grad.iter_mut().zip(&m[1..]) {
            *ga = mg;
        }
        (m[0], grad)
    } else {
        let [v] = probes.mean::<1, K>(p, bands, |q, log2_width, group| [f(q, log2_width, group).0]);
        let g = probes.mean::<D, K>(p, bands, |q, log2_width, group| f(q, log2_width, group).1);
        (v, g)
    }
}

/// `B'(t)`, the derivative of [`basis`](crate::bspline::basis): `t` on `(0, 1)`, `3 - 2t` on
/// `[1, 2)`, `t - 3` on `[2, 3)`, zero elsewhere.
#[inline]
fn basis_derivative(t: f32) -> f32 {
    if t > 0.0 && t < 1.0 {
        t
    } else if (1.0..2.0).contains(&t) {
        3.0 - 2.0 * t
    } else if (2.0..3.0).contains(&t) {
        t - 3.0
    } else {
        0.0
    }
}

/// The in-plane gradient of projected noise at `r` in `[0, n)^3` with unit normal `normal`, per
/// unit of `r`: `-(I - n nᵀ) h` over the paper's box of coefficients (see the module docs), in
/// `f32`.
fn projected_gradient<F: Real>(coeffs: &[f32], n: usize, r: [F; 3], normal: [f32; 3]) -> [f32; 3] {
    let mut cell = [0usize; 3];
    let mut frac = [0.0f32; 3];
    for i in 0..3 {
        (cell[i], frac[i]) = r[i].cell_fraction(n);
    }
    let mut lo = [0i32; 3];
    let mut hi = [0i32; 3];
    for i in 0..3 {
        let ni = normal[i];
        let support = 3.0 * ni.abs() + 3.0 * libm::sqrtf((1.0 - ni * ni).max(0.0) * 0.5);
        // |frac| < 1 and the support is below 5: small integers.
        lo[i] = libm::ceilf(frac[i] - support) as i32;
        hi[i] = libm::floorf(frac[i] + support) as i32;
    }
    let wrap = |cell: usize, k: i32| -> usize {
        (cell as i64 + i64::from(k)).rem_euclid(n as i64) as usize
    };
    let mut h = [0.0f32; 3];
    for k2 in lo[2]..=hi[2] {
        let d2 = frac[2] - k2 as f32;
        let i2 = wrap(cell[2], k2);
        for k1 in lo[1]..=hi[1] {
            let d1 = frac[1] - k1 as f32;
            let row = (i2 * n + wrap(cell[1], k1)) * n;
            for k0 in lo[0]..=hi[0] {
                let d = [frac[0] - k0 as f32, d1, d2];
                let dot = (normal[0] * d[0] + normal[1] * d[1]) + normal[2] * d[2];
                let t: [f32; 3] = core::array::from_fn(|i| (1.5 - d[i]) + normal[i] * (dot * 0.5));
                let b = t.map(crate::bspline::basis);
                if b[0] == 0.0 && b[1] == 0.0 && b[2] == 0.0 {
                    continue;
                }
                let db = t.map(basis_derivative);
                let c = coeffs.get(row + wrap(cell[0], k0)).copied().unwrap_or(0.0);
                h[0] += c * (db[0] * b[1] * b[2]);
                h[1] += c * (b[0] * db[1] * b[2]);
                h[2] += c * (b[0] * b[1] * db[2]);
            }
        }
    }
    let along = (normal[0] * h[0] + normal[1] * h[1]) + normal[2] * h[2];
    [0, 1, 2].map(|i| normal[i] * along - h[i])
}

impl<S: AsRef<[f32]>, const N: usize, const D: usize> Tile<S, N, D> {
    /// The value and the normalised, saturated gradient of the sums.
    #[inline]
    pub(crate) fn finish_gradient<F: Real>(&self, sum: F, grad: [F; D]) -> (f32, [f32; D]) {
        (
            self.normalised_in(sum).to_f32(),
            grad.map(|g| saturated(self.normalised_in(g))),
        )
    }

    /// [`multiband`](Self::multiband) and its gradient (per unit of `p`): `(value, gradient)`,
    /// the exact gradient of the faded band sum, `Σ_b w_b · fade_b · 2^(first_band + b + 1) ·
    /// ∇noise_b` (each band's gradient turned back by its rotation with
    /// [`Decorrelation::Rotations`](crate::Decorrelation::Rotations); with
    /// [`Decorrelation::Aperiodic`] the exact gradient of each band's blend), over the bands the
    /// value shows and normalised as it is. The value is `multiband`'s, bit for bit.
    ///
    /// A gradient component beyond `f32::MAX` (band exponents above about 120) saturates to
    /// `±f32::MAX`, and one whose sum overflows both ways is `0.0`: the result is always
    /// finite. A NaN or infinite coordinate gives `(0.0, [0.0; D])`. A band's gradient grows with
    /// its frequency: weights falling faster than `2^-b` keep it dominated by the coarse bands.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = Bands::new(-4, [1.0, 0.5, 0.25, 0.125])?;
    /// let p = [10.3f64, -4.2];
    /// let (v, g) = tile.multiband_with_gradient(p, &bands, -2.0);
    /// assert_eq!(v, tile.multiband(p, &bands, -2.0));
    /// let h = 1e-5;
    /// let dx = (tile.multiband([p[0] + h, p[1]], &bands, -2.0)
    ///     - tile.multiband([p[0] - h, p[1]], &bands, -2.0)) as f64 / (2.0 * h);
    /// assert!((f64::from(g[0]) - dx).abs() < 1e-2);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband_with_gradient<T: Coord, B: BandSet<K>, const K: usize>(
        &self,
        p: [T; D],
        bands: &B,
        log2_width: f32,
    ) -> (f32, [f32; D]) {
        let Some(p) = finite(p) else {
            return (0.0, [0.0; D]);
        };
        let bands = bands.footprint_bands();
        let (sum, grad) =
            gradient_sum::<N, D, K, _>(self.coefficients_exact(), p, log2_width, &bands);
        self.finish_gradient(sum, grad)
    }

    /// [`multiband_footprint`](Self::multiband_footprint) and its gradient (per unit of `p`):
    /// the gradient of the footprint-filtered value, with the same culling and fade (see
    /// [`multiband_with_gradient`](Self::multiband_with_gradient)); an anisotropic footprint
    /// ([`FootprintBands::with_max_anisotropy`]) is the mean of the values and gradients at the
    /// same probes. The value is `multiband_footprint`'s, bit for bit.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 11)?;
    /// let bands = FootprintBands::new(Bands::new(-2, [1.0, 0.5, 0.25, 0.125])?)
    ///     .with_max_anisotropy(8);
    /// let grazing = Footprint::Differentials { dx: [0.01f32, 0.0], dy: [0.0, 0.3] };
    /// let p = [3.5f32, 1.25];
    /// let (v, g) = tile.multiband_footprint_with_gradient(p, &grazing, &bands);
    /// assert_eq!(v, tile.multiband_footprint(p, &grazing, &bands));
    /// assert!(g.iter().all(|c| c.is_finite()));
    /// // Nothing shown, nothing to differentiate.
    /// let far = Footprint::Width(100.0);
    /// assert_eq!(tile.multiband_footprint_with_gradient(p, &far, &bands), (0.0, [0.0; 2]));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband_footprint_with_gradient<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        footprint: &Footprint<D>,
        bands: &FootprintBands<K>,
    ) -> (f32, [f32; D]) {
        match Probes::<D, T::Float>::of(footprint, bands) {
            None => self.multiband_with_gradient(p, bands, footprint.log2_width_in::<T::Float>()),
            Some(probes) => {
                let Some(p) = finite(p) else {
                    return (0.0, [0.0; D]);
                };
                let c = self.coefficients_exact();
                let (sum, grad) = probe_mean(&probes, p, bands, |q, log2_width, group| {
                    gradient_sum::<N, D, K, _>(c, q, log2_width, group)
                });
                self.finish_gradient(sum, grad)
            }
        }
    }

    /// The un-normalised projected value and in-plane gradient sums at the finite point `p`.
    #[inline]
    pub(crate) fn projected_gradient_sum<F: Real, const K: usize>(
        &self,
        p: [F; 3],
        unit_normal: [f32; 3],
        bands: &FootprintBands<K>,
        log2_width: f32,
    ) -> (F, [F; 3]) {
        let c = self.coefficients();
        if bands.bands().decorrelation() == Decorrelation::Aperiodic {
            return aperiodic_projected_gradient_sum::<N, K, F>(
                c,
                p,
                unit_normal,
                bands,
                log2_width,
            );
        }
        let mut sum = F::ZERO;
        let mut grad = [F::ZERO; 3];
        for (band, at) in shown_at::<N, 3, K, F>(p, log2_width, bands) {
            let normal = band_normal::<F>(unit_normal, at.rotation.as_ref());
            let v = F::from_f32(projected_value(c, N, at.point, normal));
            let g = projected_gradient(c, N, at.point, normal).map(F::from_f32);
            let g = match &at.rotation {
                Some(rotation) => rotation.rotate_back_axes(g),
                None => g,
            };
            add_band(&mut sum, &mut grad, band.weight, band.exponent, v, g);
        }
        (sum, grad)
    }

    /// The projected value and gradient, normalised.
    #[inline]
    fn finish_projected<F: Real>(&self, sum: F, grad: [F; 3]) -> (f32, [f32; 3]) {
        (
            self.normalised_projected_in(sum).to_f32(),
            grad.map(|g| saturated(self.normalised_projected_in(g))),
        )
    }

    /// [`multiband_projected`](Tile::multiband_projected) for a unit normal, with its gradient.
    pub(crate) fn multiband_projected_unit_with_gradient<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        unit_normal: [f32; 3],
        bands: &FootprintBands<K>,
        log2_width: f32,
    ) -> (f32, [f32; 3]) {
        let Some(p) = finite(p) else {
            return (0.0, [0.0; 3]);
        };
        let (sum, grad) = self.projected_gradient_sum(as_3d(p), unit_normal, bands, log2_width);
        self.finish_projected(sum, grad)
    }

    /// Footprint-filtered projected noise and its in-plane gradient at `p`, the footprint lying
    /// in the plane of the unit normal (what the footprint-on-surface mode evaluates).
    pub(crate) fn footprint_on_surface_with_gradient<T: Coord, const K: usize>(
        &self,
        p: [T; D],
        footprint: &Footprint<3>,
        unit_normal: [f32; 3],
        bands: &FootprintBands<K>,
    ) -> (f32, [f32; 3]) {
        let Some(probes) = Probes::<3, T::Float>::of(footprint, bands) else {
            let log2_width = footprint.log2_width_in::<T::Float>();
            return self.multiband_projected_unit_with_gradient(p, unit_normal, bands, log2_width);
        };
        let Some(p) = finite(p) else {
            return (0.0, [0.0; 3]);
        };
        let (sum, grad) = probe_mean(&probes, as_3d(p), bands, |q, log2_width, group| {
            self.projected_gradient_sum(q, unit_normal, group, log2_width)
        });
        self.finish_projected(sum, grad)
    }
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 3> {
    /// [`multiband_projected`](Self::multiband_projected) and its gradient in the surface's plane
    /// (per unit of `p`; the component along the normal is removed): the exact in-plane gradient
    /// of the faded sum, as [`multiband_with_gradient`](Self::multiband_with_gradient) gives it
    /// for plain noise. The value is `multiband_projected`'s, bit for bit. A zero or NaN normal,
    /// or a NaN or infinite coordinate, gives `(0.0, [0.0; 3])`.
    ///
    /// The gradient is computed over the paper's box of coefficients, about 250 per band: a few
    /// times the cost of the value, which skips the coefficients of zero weight in lanes.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 5)?;
    /// let bands = Bands::new(-3, [1.0, 0.5, 0.25])?;
    /// let (p, normal) = ([1.2f64, 3.4, 5.6], [0.0, 0.6, 0.8]);
    /// let (v, g) = tile.multiband_projected_with_gradient(p, normal, &bands, -2.0);
    /// assert_eq!(v, tile.multiband_projected(p, normal, &bands, -2.0));
    /// // In the plane: no component along the normal.
    /// assert!((0.6 * g[1] + 0.8 * g[2]).abs() < 1e-5 * (g[1].abs() + g[2].abs() + 1.0));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband_projected_with_gradient<T: Coord, B: BandSet<K>, const K: usize>(
        &self,
        p: [T; 3],
        normal: [f32; 3],
        bands: &B,
        log2_width: f32,
    ) -> (f32, [f32; 3]) {
        match unit_normal::<T::Float>(normal) {
            Some(unit) => self.multiband_projected_unit_with_gradient(
                p,
                unit,
                &bands.footprint_bands(),
                log2_width,
            ),
            None => (0.0, [0.0; 3]),
        }
    }
}

impl<'a, const D: usize> Eval<'a, D, 0> {
    /// [`Tile::sample_with_gradient`] at every point: `D + 1` floats per point, the value then
    /// the gradient.
    pub const fn plain_with_gradient() -> Self {
        Eval::PlainGradient
    }
}

impl<'a, const D: usize, const K: usize> Eval<'a, D, K> {
    /// How many floats a fill writes per point: 1 for the value modes; `D + 1` for the gradient
    /// modes, interleaved per point as `[value, ∂/∂p0, …, ∂/∂p(D-1)]` (point `i` at `i · (D +
    /// 1)`). A fill's output holds `points × floats_per_point()` floats.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Eval, Grid, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3)?;
    /// let bands = Bands::new(-3, [1.0, 0.5, 0.25])?;
    /// let eval = Eval::multiband_with_gradient(&bands, -2.0);
    /// assert_eq!(eval.floats_per_point(), 3);
    /// let grid = Grid::row([0.5f64, 2.0], [0.25, 0.0], 10);
    /// let mut out = vec![0.0f32; 10 * 3];
    /// tile.fill(&grid, &eval, &mut out)?;
    /// let (v, g) = tile.multiband_with_gradient(grid.point([4]), &bands, -2.0);
    /// assert_eq!(out[4 * 3..4 * 3 + 3], [v, g[0], g[1]]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn floats_per_point(&self) -> usize {
        match self {
            Eval::PlainGradient
            | Eval::MultibandGradient { .. }
            | Eval::MultibandProjectedGradient { .. }
            | Eval::FootprintGradient { .. } => D.saturating_add(1),
            _ => 1,
        }
    }

    /// [`Tile::multiband_with_gradient`] at every point (`D + 1` floats per point, see
    /// [`floats_per_point`](Self::floats_per_point)).
    pub fn multiband_with_gradient(bands: &impl BandSet<K>, log2_width: f32) -> Self {
        Eval::MultibandGradient {
            bands: bands.footprint_bands(),
            log2_width,
        }
    }

    /// [`Tile::multiband_projected_with_gradient`] at every point (3D tiles; 4 floats per point:
    /// the value and the gradient in the surface's plane).
    pub fn multiband_projected_with_gradient(
        normal: impl Into<PerPoint<'a, [f32; 3]>>,
        bands: &impl BandSet<K>,
        log2_width: f32,
    ) -> Self {
        Eval::MultibandProjectedGradient {
            normal: normal.into(),
            bands: bands.footprint_bands(),
            log2_width,
        }
    }

    /// [`Tile::multiband_footprint_with_gradient`] at every point (`D + 1` floats per point).
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Eval, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3)?;
    /// let bands = FootprintBands::new(Bands::new(-3, [1.0, 0.5, 0.25])?).with_max_anisotropy(8);
    /// let points = [[0.5f32, 1.0], [7.25, -3.0]];
    /// let footprints = [Footprint::Width(0.1), Footprint::Differentials { dx: [0.02, 0.0], dy: [0.0, 0.5] }];
    /// let mut out = [0.0f32; 6];
    /// tile.fill(&points[..], &Eval::footprint_with_gradient(&footprints[..], &bands), &mut out)?;
    /// let (v, g) = tile.multiband_footprint_with_gradient(points[1], &footprints[1], &bands);
    /// assert_eq!(out[3..], [v, g[0], g[1]]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn footprint_with_gradient(
        footprint: impl Into<PerPoint<'a, Footprint<D>>>,
        bands: &FootprintBands<K>,
    ) -> Self {
        Eval::FootprintGradient {
            footprint: footprint.into(),
            bands: *bands,
            normal: None,
        }
    }

    /// [`Eval::footprint_on_surface`] with the gradient in the surface's plane (3D tiles; 4
    /// floats per point). The value part is that mode's value, bit for bit; the gradient is the
    /// exact in-plane gradient of it (the mean of the probes' gradients for an anisotropic
    /// footprint), per unit of `p`.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Eval, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3)?;
    /// let bands = FootprintBands::new(Bands::new(-3, [1.0, 0.5, 0.25])?);
    /// let points = [[0.5f64, 1.0, 2.0]];
    /// let pixel = Footprint::Differentials { dx: [0.05f32, 0.0, 0.0], dy: [0.0, 0.05, 0.0] };
    /// let (mut values, mut with_gradient) = ([0.0f32; 1], [0.0f32; 4]);
    /// tile.fill(&points[..], &Eval::footprint_on_surface(pixel, [0.0, 0.0, 1.0], &bands), &mut values)?;
    /// let eval = Eval::footprint_on_surface_with_gradient(pixel, [0.0, 0.0, 1.0], &bands);
    /// tile.fill(&points[..], &eval, &mut with_gradient)?;
    /// assert_eq!(with_gradient[0], values[0]);
    /// assert_eq!(with_gradient[3], 0.0); // nothing along the normal
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn footprint_on_surface_with_gradient(
        footprint: impl Into<PerPoint<'a, Footprint<D>>>,
        normal: impl Into<PerPoint<'a, [f32; 3]>>,
        bands: &FootprintBands<K>,
    ) -> Self {
        Eval::FootprintGradient {
            footprint: footprint.into(),
            bands: *bands,
            normal: Some(normal.into()),
        }
    }

    /// Point `i`, `p`, of a batch that [`check`](Self::check) accepted, into `out` (its
    /// [`floats_per_point`](Self::floats_per_point) floats): the per-point method's bits.
    #[inline]
    pub(crate) fn gradient_at<S: AsRef<[f32]>, T: Coord, const N: usize>(
        &self,
        tile: &Tile<S, N, D>,
        p: [T; D],
        i: usize,
        out: &mut [f32],
    ) {
        let mut write = |v: f32, g: &[f32]| write_point(out, v, g);
        match self {
            Eval::PlainGradient => {
                let (v, g) = tile.sample_with_gradient(p);
                write(v, &g);
            }
            Eval::MultibandGradient { bands, log2_width } => {
                let (v, g) = tile.multiband_with_gradient(p, bands, *log2_width);
                write(v, &g);
            }
            Eval::MultibandProjectedGradient {
                normal,
                bands,
                log2_width,
            } => {
                let (v, g) = match unit::<T::Float>(normal, i) {
                    Some(n) => {
                        tile.multiband_projected_unit_with_gradient(p, n, bands, *log2_width)
                    }
                    None => (0.0, [0.0; 3]),
                };
                write(v, &g);
            }
            Eval::FootprintGradient {
                footprint,
                bands,
                normal: None,
            } => {
                let (v, g) = match footprint.get(i) {
                    Some(f) => tile.multiband_footprint_with_gradient(p, f, bands),
                    None => (0.0, [0.0; D]),
                };
                write(v, &g);
            }
            Eval::FootprintGradient {
                footprint,
                bands,
                normal: Some(normal),
            } => {
                let (v, g) = match (footprint.get(i), normal.get(i)) {
                    (Some(f), Some(&n)) => match unit_normal::<T::Float>(n) {
                        Some(unit) => {
                            let flat = footprint_3d(f).in_unit_plane(Some(unit));
                            tile.footprint_on_surface_with_gradient(p, &flat, unit, bands)
                        }
                        None => (0.0, [0.0; 3]),
                    },
                    _ => (0.0, [0.0; 3]),
                };
                write(v, &g);
            }
            _ => write(self.value(tile, p, i), &[]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::basis;

    /// The projected value at `r` in `f64` throughout (the canonical loop's formula, every
    /// coefficient of a box wide enough for any normal), the number of terms of non-zero weight
    /// within `reach` of the support, and `Σ |c| · Σ_i |B'(t_i)| Π_(j≠i) B(t_j)`.
    fn exact(c: &[f32], n: usize, r: [f64; 3], nrm: [f64; 3], reach: f64) -> (f64, usize, f64) {
        let b = |t: f64| {
            if t > 0.0 && t < 1.0 {
                t * t / 2.0
            } else if (1.0..2.0).contains(&t) {
                1.0 - ((t - 1.0) * (t - 1.0) + (2.0 - t) * (2.0 - t)) / 2.0
            } else if (2.0..3.0).contains(&t) {
                (3.0 - t) * (3.0 - t) / 2.0
            } else {
                0.0
            }
        };
        let cell = r.map(libm::floor);
        let f = [0, 1, 2].map(|i| r[i] - cell[i]);
        let (mut sum, mut near, mut size) = (0.0, 0usize, 0.0);
        for k2 in -6i64..=6 {
            for k1 in -6i64..=6 {
                for k0 in -6i64..=6 {
                    let k = [k0, k1, k2];
                    let d = [0, 1, 2].map(|i| f[i] - k[i] as f64);
                    let dot = nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2];
                    let t = [0, 1, 2].map(|i| 1.5 - d[i] + nrm[i] * dot / 2.0);
                    if t.iter().all(|&x| x > -reach && x < 3.0 + reach) {
                        near += 1;
                    }
                    let w = t.map(b);
                    let idx = |i: usize| (cell[i] as i64 + k[i]).rem_euclid(n as i64) as usize;
                    let cv = f64::from(c[idx(0) + n * (idx(1) + n * idx(2))]);
                    sum += cv * w[0] * w[1] * w[2];
                    let db = t.map(|x| f64::from(basis_derivative(x as f32)).abs().max(0.0));
                    size += cv.abs()
                        * (db[0] * w[1] * w[2] + w[0] * db[1] * w[2] + w[0] * w[1] * db[2]);
                }
            }
        }
        (sum, near, size)
    }

    /// The in-plane gradient against central differences of the exact value along two tangent
    /// directions. Bound: `L h / 2` with `L` the second derivative of the value along a unit
    /// tangent, at most `2.625 max|c|` per term of non-zero weight within reach (`|B''| ≤ 2`,
    /// `|B'| ≤ 1`, `B ≤ 3/4`, and `t` moves at most as fast as the point), plus the `f64`
    /// rounding of the quotient, plus the `f32` rounding of the gradient: each `t` is within
    /// `48 · 2^-24` (six roundings of numbers below 8), which moves a term by at most `3 ·
    /// 48 · 2^-24 · max|c|`, and the running sums add `(m + 4) · 2^-24` times the sum of the
    /// terms' magnitudes.
    #[test]
    fn the_projected_gradient_is_the_derivative_of_the_value() {
        let t = Tile::<[f32; 4096], 16, 3>::generate([0.0f32; 4096], 5).unwrap();
        let c = t.coefficients();
        let cmax = c.iter().fold(0.0f64, |m, &x| m.max(f64::from(x.abs())));
        let u = 2f64.powi(-24);
        let mut z = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let h = 1e-5;
        let (mut worst, mut g2, mut count) = (0.0f64, 0.0f64, 0usize);
        for _ in 0..200 {
            let r: [f64; 3] = core::array::from_fn(|_| next() * 16.0);
            let raw: [f32; 3] = core::array::from_fn(|_| (next() * 2.0 - 1.0) as f32);
            let Some(n) = unit_normal::<f64>(raw) else {
                continue;
            };
            let g = projected_gradient::<f64>(c, 16, r, n);
            let nd = n.map(f64::from);
            // Two unit tangents.
            let a = if nd[0].abs() < 0.6 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let along = a[0] * nd[0] + a[1] * nd[1] + a[2] * nd[2];
            let t1 = [0, 1, 2].map(|i| a[i] - along * nd[i]);
            let l1 = libm::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
            let t1 = t1.map(|x| x / l1);
            let t2 = [
                nd[1] * t1[2] - nd[2] * t1[1],
                nd[2] * t1[0] - nd[0] * t1[2],
                nd[0] * t1[1] - nd[1] * t1[0],
            ];
            let (_, near, size) = exact(c, 16, r, nd, 2.0 * h);
            let (_, m, _) = exact(c, 16, r, nd, 0.0);
            let lipschitz = 2.625 * cmax * near as f64;
            for dir in [t1, t2] {
                let hi = [0, 1, 2].map(|i| r[i] + h * dir[i]);
                let lo = [0, 1, 2].map(|i| r[i] - h * dir[i]);
                let cd = (exact(c, 16, hi, nd, 0.0).0 - exact(c, 16, lo, nd, 0.0).0) / (2.0 * h);
                let got =
                    f64::from(g[0]) * dir[0] + f64::from(g[1]) * dir[1] + f64::from(g[2]) * dir[2];
                let rounding = 3.0 * 48.0 * u * cmax * m as f64 + (m as f64 + 4.0) * u * size * 3.0;
                let bound = lipschitz * h / 2.0 + 1e-13 * cmax * 729.0 / h + rounding;
                worst = worst.max((got - cd).abs() / bound);
                g2 += got * got;
                count += 1;
                assert!(bound < 0.05, "the bound {bound} must resolve the gradient");
            }
            // Nothing along the normal.
            let normal_part =
                f64::from(g[0]) * nd[0] + f64::from(g[1]) * nd[1] + f64::from(g[2]) * nd[2];
            assert!(normal_part.abs() < 1e-5, "{normal_part}");
        }
        let rms = libm::sqrt(g2 / count as f64);
        assert!(worst <= 1.0, "worst error / bound {worst}");
        assert!(rms > 0.5, "the gradients are not trivially small: {rms}");
        // The basis derivative is the derivative of the basis.
        for i in 1..300 {
            let x = i as f32 * 0.01;
            let d = (basis(x + 1e-3) - basis(x - 1e-3)) / 2e-3;
            assert!((d - basis_derivative(x)).abs() < 2e-3, "{x}");
        }
    }
}
