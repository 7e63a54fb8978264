//! Footprint fills over points: [`Eval::Footprint`](crate::Eval::Footprint) with one footprint
//! for every point of a slice, in lanes.
//!
//! With one footprint the probes (their count per band, their positions along the longer axis,
//! the culling of each group of bands) and each group's shown bands are the same for every
//! point: they are found once for the batch. Per chunk of [`LANES`] points and per probe, the
//! probe points are placed lane-wise and their band sums taken by the band lanes of
//! [`lanes::band_sums`]; the means are formed in the per-point order, so every value has the
//! bits of [`Tile::multiband_footprint`](crate::Tile::multiband_footprint).

use crate::bands::{FootprintBands, ShownBands};
use crate::coord::Coord;
use crate::float::{Real, LANES};
use crate::footprint::{Footprint, Probes};
use crate::lanes;

/// Groups of bands (bands that share a probe count) a batch keeps. The counts at least double
/// from group to group up to [`MAX_ANISOTROPY`](crate::MAX_ANISOTROPY) (64), so a footprint
/// has at most eight; more would take the per-point path.
pub(crate) const GROUPS: usize = 8;

/// One group of bands: its probe count and the bands it shows at its culling.
pub(crate) type Group<const D: usize, const K: usize, F> = (u32, ShownBands<D, K, F>);

/// `out[i] = multiband_footprint(points[i], footprint, bands)` for bands decorrelated by
/// offsets (else `false`, nothing written), where `finish` normalises a sum and `each` is the
/// per-point call, which a chunk with a coordinate or a probe that is not finite, or beyond the
/// range of the band lanes, takes for every point of it (as does the rest of the slice). An
/// isotropic footprint is one lookup per band: the multiband fill at its width. Out of line,
/// so that the fills of the other modes keep their stack frames.
#[inline(never)]
pub(crate) fn footprint_points<T: Coord, const N: usize, const D: usize, const K: usize>(
    coeffs: &[f32],
    footprint: &Footprint<D>,
    bands: &FootprintBands<K>,
    points: &[[T; D]],
    out: &mut [f32],
    finish: impl Fn(T::Float) -> f32,
    each: impl Fn([T; D]) -> f32,
) -> bool {
    let Some(probes) = Probes::<D, T::Float>::of(footprint, bands) else {
        let log2_width = footprint.log2_width_in::<T::Float>();
        return lanes::multiband_points::<T, N, D, K>(
            coeffs, bands, log2_width, points, out, finish, each,
        );
    };
    let Some(groups) = groups::<N, D, K, T::Float>(&probes, bands) else {
        return false;
    };
    // A shorter slice is not a tile's coefficients (the tile checks them): nothing to write.
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return true;
    };
    lanes::by_chunks(points, out, each, |p| {
        let x = lanes::lane_coordinates(p)?;
        let [mean] = probe_means(&probes, &groups, &x, |shown, q| {
            Some([lanes::band_sums::<N, D, K, T::Float>(c, shown, q)?])
        })?;
        Some(mean.map(&finish))
    });
    true
}

/// The groups of `probes` (at most [`GROUPS`]) with the bands each shows at its culling, or
/// `None` where there are more or a group's bands take the per-point path (not decorrelated by
/// offsets).
#[inline(always)]
pub(crate) fn groups<const N: usize, const D: usize, const K: usize, F: Real>(
    probes: &Probes<D, F>,
    bands: &FootprintBands<K>,
) -> Option<[Option<Group<D, K, F>>; GROUPS]> {
    let mut groups: [Option<Group<D, K, F>>; GROUPS] = [None; GROUPS];
    let mut slots = groups.iter_mut();
    for (count, range) in probes.groups() {
        let slot = slots.next()?;
        let shown = ShownBands::of::<N>(probes.log2_width(count), &bands.only(range))?;
        *slot = Some((count, shown));
    }
    Some(groups)
}

/// The un-normalised footprint means of the `M` components `sums` gives for the probe points
/// of a chunk (`x`, per axis and lane), as [`Probes::mean`] forms them: per group in band order
/// the sum of its probes' components in probe order, divided by the count, added to the total;
/// `None` where a lane cannot vouch for its bits (a probe beyond the finite numbers, or `sums`
/// declining).
#[inline(always)]
pub(crate) fn probe_means<const D: usize, const K: usize, const M: usize, F: Real>(
    probes: &Probes<D, F>,
    groups: &[Option<Group<D, K, F>>; GROUPS],
    x: &[[F; LANES]; D],
    sums: impl Fn(&ShownBands<D, K, F>, &[[F; LANES]; D]) -> Option<[[F; LANES]; M]>,
) -> Option<[[F; LANES]; M]> {
    let mut total = [[F::ZERO; LANES]; M];
    for (count, shown) in groups.iter().flatten() {
        let mut sum = [[F::ZERO; LANES]; M];
        for i in 0..*count {
            let q = probes.lanes(x, *count, i);
            // A probe beyond the finite numbers adds nothing per point: that chunk goes there.
            if !q.iter().flatten().all(|v| v.is_finite()) {
                return None;
            }
            for (s, v) in sum.iter_mut().zip(sums(shown, &q)?) {
                for (s, v) in s.iter_mut().zip(v) {
                    *s += v;
                }
            }
        }
        let n = F::from_small(*count as i32);
        for (t, s) in total.iter_mut().zip(sum) {
            for (t, s) in t.iter_mut().zip(s) {
                *t += s / n;
            }
        }
    }
    Some(total)
}
