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
const GROUPS: usize = 8;

/// One group of bands: its probe count and the bands it shows at its culling.
type Group<const D: usize, const K: usize, F> = (u32, ShownBands<D, K, F>);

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
    let mut groups: [Option<Group<D, K, T::Float>>; GROUPS] = [None; GROUPS];
    let mut slots = groups.iter_mut();
    for (count, range) in probes.groups() {
        let (Some(slot), Some(shown)) = (
            slots.next(),
            ShownBands::of::<N>(probes.log2_width(count), &bands.only(range)),
        ) else {
            return false;
        };
        *slot = Some((count, shown));
    }
    // A shorter slice is not a tile's coefficients (the tile checks them): nothing to write.
    let Some(c) = coeffs.get(..N.pow(D as u32)) else {
        return true;
    };
    lanes::by_chunks(points, out, each, |p| {
        Some(chunk::<T, N, D, K>(c, &probes, &groups, p)?.map(&finish))
    });
    true
}

/// The un-normalised footprint means of one chunk, as `Probes::mean` forms them: per group in
/// band order the sum of its probes' band sums in probe order, divided by the count, added to
/// the total; `None` where a lane cannot vouch for its bits.
#[inline(always)]
fn chunk<T: Coord, const N: usize, const D: usize, const K: usize>(
    c: &[f32],
    probes: &Probes<D, T::Float>,
    groups: &[Option<Group<D, K, T::Float>>; GROUPS],
    p: &[[T; D]; LANES],
) -> Option<[T::Float; LANES]> {
    let x = lanes::lane_coordinates(p)?;
    let zero = <T::Float as Real>::ZERO;
    let mut total = [zero; LANES];
    for (count, shown) in groups.iter().flatten() {
        let mut sum = [zero; LANES];
        for i in 0..*count {
            let q = probes.lanes(&x, *count, i);
            // A probe beyond the finite numbers adds nothing per point: that chunk goes there.
            if !q.iter().flatten().all(|v| v.is_finite()) {
                return None;
            }
            let values = lanes::band_sums::<N, D, K, T::Float>(c, shown, &q)?;
            for (s, v) in sum.iter_mut().zip(values) {
                *s += v;
            }
        }
        let n = <T::Float as Real>::from_small(*count as i32);
        for (t, s) in total.iter_mut().zip(sum) {
            *t += s / n;
        }
    }
    Some(total)
}
