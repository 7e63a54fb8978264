//! Curl noise: a divergence-free 3D vector field, the curl of a vector potential made of three
//! decorrelated wavelet noise evaluations (Bridson, Houriham and Nordenstam 2007, "Curl-noise
//! for procedural fluid flow"; Kim et al. 2008, "Wavelet turbulence", section 4), taken from
//! the tile's analytic gradients.
//!
//! The divergence of a curl is zero whenever the potential's mixed second derivatives commute,
//! which they do for the tensor-product quadratic B-spline: the field is divergence-free by
//! construction, not by correction. Each band is band-limited (a derivative keeps a band in
//! its octave), so the field culls by footprint exactly as the scalar noise does.

use crate::bands::{blend_with_gradient, shown_at, BandRotation, FootprintBands};
use crate::coord::finite;
use crate::coord::{reduce, Coord};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::gradient::add_scaled;
use crate::sample::value_and_gradient_reduced;
use crate::tile::Tile;
use crate::Decorrelation;

/// The offsets, in tile units, of the three components of the vector potential of a tile of
/// size `n`: component `c` of the potential is the noise at `p + curl_offset(n, c)`.
///
/// They spread the components a third of the tile apart on every axis (the farthest three
/// points can be from each other on a circle of length `n`), so their values are uncorrelated
/// for every tile larger than a few cells, and give them different fractional positions on
/// the lattice (0, 3/8, 3/4), so that the cell-aligned variance pattern of one component is
/// not that of the others. Every offset has at most two fraction bits: adding it to a reduced
/// coordinate is exact.
///
/// # Examples
/// ```
/// assert_eq!(wavelet_noise::curl_offset(32, 0), [0.0; 3]);
/// assert_eq!(wavelet_noise::curl_offset(32, 1), [10.375; 3]);
/// assert_eq!(wavelet_noise::curl_offset(32, 2), [21.75; 3]);
/// ```
pub fn curl_offset(n: usize, component: usize) -> [f64; 3] {
    let c = (component % 3) as f64;
    let v = libm::floor(c * n as f64 / 3.0) + c * 0.375;
    [v; 3]
}

/// The gradient of potential component `c` at the reduced point `r` (the noise at
/// `r + curl_offset(N, c)`), per unit of the reduced coordinate: the per-band kernel's, whose
/// bits are those of the canonical stencil.
/// [`curl_offset`] in `F` (exact: a multiple of 1/8 below `N`).
#[inline]
fn offset_in<F: Real>(n: usize, component: usize) -> F {
    let c = component % 3;
    F::from_usize(c * n / 3) + F::from_usize(c) * F::from_f32(0.375)
}

#[inline]
fn component_gradient<const N: usize, F: Real>(coeffs: &[f32], r: [F; 3], c: usize) -> [f32; 3] {
    let o = offset_in::<F>(N, c);
    let n = F::from_usize(N);
    value_and_gradient_reduced::<N, 3, F>(coeffs, [0, 1, 2].map(|i| reduce(r[i] + o, n))).1
}

/// The curl of the potential whose components sit at `r + curl_offset(N, c)`, per unit of the
/// reduced coordinate. Of the nine partial derivatives the six a curl uses are kept (the
/// optimiser drops the other three).
#[inline]
fn curl_at<const N: usize, F: Real>(coeffs: &[f32], r: [F; 3]) -> [f32; 3] {
    let g = [0, 1, 2].map(|c| component_gradient::<N, F>(coeffs, r, c));
    [g[2][1] - g[1][2], g[0][2] - g[2][0], g[1][0] - g[0][1]]
}

/// [`curl_at`] for a rotated band: the potential's components are the noise at the rotated
/// band point `r` (plus their offsets), so the gradient of each with respect to the input
/// point is its full gradient in band coordinates turned back by the rotation's transpose
/// (the chain rule through `r = R p`); the curl is then assembled from those. Nine derivative
/// sums instead of six.
#[inline]
fn rotated_curl_at<const N: usize, F: Real>(
    coeffs: &[f32],
    r: [F; 3],
    rotation: &BandRotation,
) -> [F; 3] {
    let g = [0, 1, 2]
        .map(|c| rotation.rotate_back(component_gradient::<N, F>(coeffs, r, c).map(F::from_f32)));
    [g[2][1] - g[1][2], g[0][2] - g[2][0], g[1][0] - g[0][1]]
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 3> {
    /// Single-band curl noise: `∇ × (ψ0, ψ1, ψ2)` at `p`, where `ψc` is the noise at
    /// `p + `[`curl_offset`]`(N, c)`, from analytic gradients (per unit of `p`).
    ///
    /// The result equals the curl assembled from
    /// [`sample_with_gradient`](Self::sample_with_gradient) at the three points bit for bit, at the
    /// cost of six derivative sums instead of twelve sums. A NaN or infinite coordinate gives zero.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{curl_offset, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9)?;
    /// let v = tile.curl([2.3f64, 4.1, 7.7]);
    /// let g = |c: usize| {
    ///     let o = curl_offset(16, c);
    ///     tile.sample_with_gradient([2.3 + o[0], 4.1 + o[1], 7.7 + o[2]]).1
    /// };
    /// assert_eq!(v[0], g(2)[1] - g(1)[2]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn curl<T: Coord>(&self, p: [T; 3]) -> [f32; 3] {
        let Some(p) = finite(p) else { return [0.0; 3] };
        let n = <T::Float as Real>::from_usize(N);
        curl_at::<N, T::Float>(self.coefficients(), p.map(|x| reduce(x, n)))
    }

    /// Multiband curl noise filtered by a pixel's (or a grid cell's) footprint: the curl of the
    /// potential whose components are multiband noise, each band at its band point plus
    /// [`curl_offset`], culled and faded as [`multiband_footprint`](Self::multiband_footprint)
    /// culls and fades (component 0 of the potential is exactly that scalar noise; with
    /// [`FootprintBands::with_max_anisotropy`] above 1 an anisotropic footprint takes each band's
    /// curl at the same probes, band by band). Bands decorrelated by
    /// [`Decorrelation::Rotations`](crate::Decorrelation::Rotations) are rotated here too: their
    /// gradients are turned back to the axes of `p` before the curl is taken. Bands decorrelated
    /// by [`Decorrelation::Aperiodic`] are blends here too: potential component `c` is the blend
    /// of the lookups at each vertex's point plus `curl_offset(N, c)`, and the curl is taken from
    /// the blends' exact gradients (up to 12 lookups with gradients per band).
    ///
    /// The potential is normalised as multiband noise is (variance 1 when nothing is culled); the
    /// field is its curl per unit of `p`, so band `b` contributes in proportion to `w_b ·
    /// 2^(first_band + b + 1)`: choose weights falling faster than `2^-b` for a field dominated by
    /// its large scales. Only the visible bands are evaluated, six derivative sums each (nine for a
    /// rotated band). A NaN or infinite coordinate gives zero. Components beyond `f32::MAX` (band
    /// exponents above about 120) saturate to `±f32::MAX`, and one whose `f64` sum overflows in
    /// both directions (exponents near [`MAX_BAND`](crate::MAX_BAND) with huge coefficients) is
    /// `0.0`: the result is always finite.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9)?;
    /// let bands = FootprintBands::new(Bands::new(-3, [1.0, 0.35, 0.125])?);
    /// let v = tile.curl_footprint([2.3f64, 4.1, 7.7], &Footprint::Width(0.05), &bands);
    /// assert!(v.iter().all(|c| c.is_finite()));
    /// // A cell larger than every band's wavelength sees no flow.
    /// assert_eq!(tile.curl_footprint([2.3f64, 4.1, 7.7], &Footprint::Width(64.0), &bands), [0.0; 3]);
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn curl_footprint<T: Coord, const K: usize>(
        &self,
        p: [T; 3],
        footprint: &Footprint<3>,
        bands: &FootprintBands<K>,
    ) -> [f32; 3] {
        let Some(p) = finite(p) else { return [0.0; 3] };
        let sum = match Probes::<3, T::Float>::of(footprint, bands) {
            None => self.curl_sum(p, footprint.log2_width_in::<T::Float>(), bands),
            Some(probes) => probes.mean(p, bands, |q, log2_width, group| {
                self.curl_sum(q, log2_width, group)
            }),
        };
        let limit = <T::Float as Real>::from_f32(f32::MAX);
        sum.map(|x| {
            let v = self.normalised_in(x);
            if v.is_nan() {
                0.0
            } else if v > limit {
                f32::MAX
            } else if v < -limit {
                -f32::MAX
            } else {
                v.to_f32()
            }
        })
    }
}

impl<S: AsRef<[f32]>, const N: usize> Tile<S, N, 3> {
    /// The un-normalised curl of the bands `bands` shows at `log2_width`, at the finite point `p`.
    #[inline]
    fn curl_sum<const K: usize, F: Real>(
        &self,
        p: [F; 3],
        log2_width: f32,
        bands: &FootprintBands<K>,
    ) -> [F; 3] {
        if bands.bands().decorrelation() == Decorrelation::Aperiodic {
            return self.aperiodic_curl_sum(p, log2_width, bands);
        }
        let c = self.coefficients();
        let mut sum = [F::ZERO; 3];
        for (band, at) in shown_at::<N, 3, K, F>(p, log2_width, bands) {
            // d/dp of noise(p · 2^e) is 2^e times the gradient in band coordinates (`ldexp`,
            // correctly rounded; an f32 scale beyond the range is infinite and the sum clamps).
            let scale = F::from_f32(band.weight).scale(band.exponent);
            let v = match &at.rotation {
                Some(rotation) => rotated_curl_at::<N, F>(c, at.point, rotation),
                None => curl_at::<N, F>(c, at.point).map(F::from_f32),
            };
            add_scaled(&mut sum, scale, v);
        }
        sum
    }

    /// [`curl_sum`](Self::curl_sum) of [`Decorrelation::Aperiodic`] bands: potential component
    /// `c` of a band is its blend with every vertex's lookup at the lookup point plus
    /// [`curl_offset`]`(N, c)` (as an offset band's lookup is), and the band's curl is taken from
    /// the three blends' exact gradients ([`blend_with_gradient`]). Out of line, so that the
    /// periodic sums keep their code and their stack frame.
    #[inline(never)]
    fn aperiodic_curl_sum<const K: usize, F: Real>(
        &self,
        p: [F; 3],
        log2_width: f32,
        bands: &FootprintBands<K>,
    ) -> [F; 3] {
        let coeffs = self.coefficients();
        let n = F::from_usize(N);
        let mut sum = [F::ZERO; 3];
        for band in bands.shown::<F>(log2_width) {
            let scale = F::from_f32(band.weight).scale(band.exponent);
            let g = [0, 1, 2].map(|c| {
                let o = offset_in::<F>(N, c);
                blend_with_gradient::<N, 3, F>(p, band.exponent, &mut |at| {
                    let q = [0, 1, 2].map(|i| reduce(at.point[i] + o, n));
                    let (v, g) = value_and_gradient_reduced::<N, 3, F>(coeffs, q);
                    (F::from_f32(v), g.map(F::from_f32))
                })
                .1
            });
            let v = [g[2][1] - g[1][2], g[0][2] - g[2][0], g[1][0] - g[0][1]];
            add_scaled(&mut sum, scale, v);
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bands::{band_sum, Bands, Decorrelation};
    use crate::sample::Stencil;

    // On the stack: the unit tests also run without the `std` feature.
    type T3 = Tile<[f32; 4096], 16, 3>;

    /// Component `c` of the potential of `curl_footprint` at `p`, from values alone: the faded
    /// multiband sum at the band points (offset, or rotated and offset) plus `curl_offset`.
    fn potential(
        t: &T3,
        p: [f64; 3],
        s: f32,
        bands: &FootprintBands<3>,
        as_if: Decorrelation,
        c: usize,
    ) -> f64 {
        let as_if = FootprintBands::new(bands.bands().with_decorrelation(as_if));
        let o = curl_offset(16, c);
        let sum = band_sum::<16, 3, 3, f64>(p, s, &as_if, |band| {
            let q = [0, 1, 2].map(|i| reduce(band.point[i] + o[i], 16.0));
            Stencil::at(q, 16).value_exact::<16>(t.coefficients())
        });
        sum * t.inv_std()
    }

    /// RMS of `curl_footprint` minus the central-difference curl of the potential built as if
    /// the bands were decorrelated by `as_if`, and RMS of `curl_footprint` itself.
    fn curl_against_differences(
        t: &T3,
        bands: &FootprintBands<3>,
        as_if: Decorrelation,
    ) -> (f64, f64) {
        let h = 1e-3;
        let fp = Footprint::Width(0.0f32);
        let s = fp.log2_width();
        let (mut err2, mut norm2) = (0.0f64, 0.0f64);
        let mut z = 0x1234_5678_9abc_def0u64;
        for _ in 0..400 {
            let p: [f64; 3] = core::array::from_fn(|_| {
                z = z
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (z >> 11) as f64 / (1u64 << 53) as f64 * 64.0
            });
            // d[c][a]: ∂ψc/∂p_a.
            let d: [[f64; 3]; 3] = core::array::from_fn(|c| {
                core::array::from_fn(|a| {
                    let (mut hi, mut lo) = (p, p);
                    hi[a] += h;
                    lo[a] -= h;
                    (potential(t, hi, s, bands, as_if, c) - potential(t, lo, s, bands, as_if, c))
                        / (2.0 * h)
                })
            });
            let want = [d[2][1] - d[1][2], d[0][2] - d[2][0], d[1][0] - d[0][1]];
            let got = t.curl_footprint(p, &fp, bands);
            for i in 0..3 {
                err2 += (f64::from(got[i]) - want[i]).powi(2);
                norm2 += f64::from(got[i]).powi(2);
            }
        }
        (err2.sqrt(), norm2.sqrt())
    }

    #[test]
    fn rotated_bands_give_the_curl_of_the_rotated_potential() {
        let t = T3::generate([0.0f32; 4096], 31).unwrap();
        let bands = Bands::new(-3, [1.0, 0.5, 0.25]).unwrap();
        for decorrelation in [
            Decorrelation::Offsets,
            Decorrelation::Rotations,
            Decorrelation::Aperiodic,
        ] {
            let fb = FootprintBands::new(bands.with_decorrelation(decorrelation));
            let (err, norm) = curl_against_differences(&t, &fb, decorrelation);
            #[cfg(feature = "std")]
            std::println!(
                "{decorrelation:?}: |curl - differences| / |curl| = {:.2e}",
                err / norm
            );
            assert!(err < 1e-3 * norm, "{decorrelation:?}: {err} vs {norm}");
        }
        // The control: the rotated field is not the curl of the unrotated potential.
        let rotated = FootprintBands::new(bands.with_decorrelation(Decorrelation::Rotations));
        let (err, norm) = curl_against_differences(&t, &rotated, Decorrelation::Offsets);
        #[cfg(feature = "std")]
        std::println!(
            "rotated field against the unrotated potential: {:.2e}",
            err / norm
        );
        assert!(
            err > 0.5 * norm,
            "the test must be able to fail: {err} vs {norm}"
        );
        // Nor is the aperiodic field the curl of the offset potential it was taken as.
        let aperiodic = FootprintBands::new(bands.with_decorrelation(Decorrelation::Aperiodic));
        let (err, norm) = curl_against_differences(&t, &aperiodic, Decorrelation::Offsets);
        #[cfg(feature = "std")]
        std::println!(
            "aperiodic field against the offset potential: {:.2e}",
            err / norm
        );
        assert!(
            err > 0.5 * norm,
            "the test must be able to fail: {err} vs {norm}"
        );
    }
}
