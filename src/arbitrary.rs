//! `arbitrary::Arbitrary` for the crate's parameter types (feature `arbitrary`), so that a
//! fuzzing harness built on this crate gets structured inputs. Every value is a valid one: it
//! is built through the public constructors, which accept it, so a harness spends its
//! executions inside the kernel rather than on inputs the constructors refuse.
//!
//! Sizes are kept small where a value sets the amount of work: a [`Grid`] has at most
//! [`MAX_ARBITRARY_POINTS`] points, so a harness can allocate its output without a second
//! thought.

use arbitrary::{Arbitrary, Result, Unstructured};

use crate::filter::{AnalysisFilter, Truncation, MAX_ANALYSIS_RADIUS};
use crate::{
    Bands, Decorrelation, FadeWindow, Footprint, FootprintBands, GenerateOptions, Grid, MAX_BAND,
    MIN_BAND,
};

/// The most points an arbitrary [`Grid`] has.
pub const MAX_ARBITRARY_POINTS: usize = 4096;

/// A finite `f32`: any bit pattern, with NaN and the infinities replaced by 0.
fn finite_f32(u: &mut Unstructured<'_>) -> Result<f32> {
    let v = f32::from_bits(u.arbitrary()?);
    Ok(if v.is_finite() { v } else { 0.0 })
}

/// A finite `f64`: any bit pattern, with NaN and the infinities replaced by 0.
fn finite_f64(u: &mut Unstructured<'_>) -> Result<f64> {
    let v = f64::from_bits(u.arbitrary()?);
    Ok(if v.is_finite() { v } else { 0.0 })
}

impl<'a> Arbitrary<'a> for Decorrelation {
    /// All three variants from one byte, as `bool` reads it: an even byte is
    /// [`Decorrelation::Offsets`], `1 mod 4` [`Decorrelation::Rotations`], `3 mod 4`
    /// [`Decorrelation::Aperiodic`]. An input decodes the same values after the decorrelation as
    /// when only the first two were generated, so the fuzz corpora keep their coverage.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let byte: u8 = u.arbitrary()?;
        Ok(match byte & 3 {
            0 | 2 => Decorrelation::Offsets,
            1 => Decorrelation::Rotations,
            _ => Decorrelation::Aperiodic,
        })
    }
}

impl<'a, const K: usize> Arbitrary<'a> for Bands<K> {
    /// Finite weights and a first band whose `K` exponents lie in `MIN_BAND..=MAX_BAND`.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let mut weights = [0.0f32; K];
        for w in &mut weights {
            *w = finite_f32(u)?;
        }
        // Exponents first_band + 1 ..= first_band + K must stay in range.
        let k = i32::try_from(K).unwrap_or(i32::MAX);
        let lowest = MIN_BAND - 1;
        let highest = MAX_BAND.saturating_sub(k).max(lowest);
        let first_band = u.int_in_range(lowest..=highest)?;
        let decorrelation = u.arbitrary()?;
        let bands = Bands::new(first_band, weights).or_else(|_| Bands::new(-1, weights));
        match bands {
            Ok(bands) => Ok(bands.with_decorrelation(decorrelation)),
            // Only more bands than the exponent range holds (K > 2001) get here.
            Err(_) => Err(arbitrary::Error::IncorrectFormat),
        }
    }
}

impl<'a> Arbitrary<'a> for FadeWindow {
    /// Finite ends in order (a hard cut where they meet), mostly near the useful range.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let (a, b) = if u.ratio(3, 4)? {
            // Steps of 1/16 in -4..=4: the windows a renderer would choose.
            let a = f32::from(u.int_in_range(-64i16..=64)?) / 16.0;
            let b = f32::from(u.int_in_range(-64i16..=64)?) / 16.0;
            (a, b)
        } else {
            (finite_f32(u)?, finite_f32(u)?)
        };
        let (start, end) = if a <= b { (a, b) } else { (b, a) };
        FadeWindow::new(start, end).map_err(|_| arbitrary::Error::IncorrectFormat)
    }
}

impl<'a, const K: usize> Arbitrary<'a> for FootprintBands<K> {
    /// Bands, a window and a probe count in `1..=MAX_ANISOTROPY` (mostly 1, the isotropic
    /// lookup, so that a harness is not dominated by the cost of many probes).
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let bands = FootprintBands::with_window(u.arbitrary()?, u.arbitrary()?);
        let probes = if u.ratio(1, 4)? {
            u.int_in_range(1..=crate::MAX_ANISOTROPY)?
        } else {
            1
        };
        Ok(bands.with_max_anisotropy(probes))
    }
}

impl<'a, const D: usize> Arbitrary<'a> for Footprint<D> {
    /// A finite width or finite differentials.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        if u.arbitrary()? {
            return Ok(Footprint::Width(finite_f32(u)?));
        }
        let mut dx = [0.0f32; D];
        let mut dy = [0.0f32; D];
        for v in dx.iter_mut().chain(dy.iter_mut()) {
            *v = finite_f32(u)?;
        }
        Ok(Footprint::Differentials { dx, dy })
    }
}

impl<'a, const D: usize, const G: usize> Arbitrary<'a> for Grid<D, G> {
    /// Finite origin and steps, and at most [`MAX_ARBITRARY_POINTS`] points.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let mut origin = [0.0f64; D];
        for v in &mut origin {
            *v = finite_f64(u)?;
        }
        let mut steps = [[0.0f64; D]; G];
        for v in steps.iter_mut().flatten() {
            *v = finite_f64(u)?;
        }
        let mut dims = [0usize; G];
        let mut room = MAX_ARBITRARY_POINTS;
        for d in &mut dims {
            *d = u.int_in_range(0..=room.min(64))?;
            room /= (*d).max(1);
        }
        Ok(Grid::from_parts(origin, steps, dims))
    }
}

impl<'a> Arbitrary<'a> for Truncation {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        Ok(*u.choose(&[
            Truncation::Drop,
            Truncation::Rescale,
            Truncation::FoldIntoEnds,
        ])?)
    }
}

impl<'a> Arbitrary<'a> for AnalysisFilter {
    /// The published filter, or the published or exact taps cut to a valid radius.
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let filter = match u.int_in_range(0u8..=2)? {
            0 => Ok(AnalysisFilter::PUBLISHED),
            1 => AnalysisFilter::published(u.int_in_range(1..=16)?, u.arbitrary()?),
            _ => AnalysisFilter::exact(u.int_in_range(1..=MAX_ANALYSIS_RADIUS)?, u.arbitrary()?),
        };
        filter.map_err(|_| arbitrary::Error::IncorrectFormat)
    }
}

impl<'a> Arbitrary<'a> for GenerateOptions {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        Ok(GenerateOptions::new()
            .with_filter(u.arbitrary()?)
            .with_projected_variance(u.arbitrary()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value built from every one of a few thousand byte strings is accepted by the
    /// constructors it came through (they are re-run here) and bounded as documented.
    #[test]
    fn arbitrary_values_are_valid() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut bytes = [0u8; 256];
        for round in 0..3000 {
            for b in &mut bytes {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                *b = (state >> 56) as u8;
            }
            let len = round % bytes.len();
            let mut u = Unstructured::new(&bytes[..len]);
            let bands: Bands<5> = u.arbitrary().unwrap();
            assert!(Bands::new(bands.first_band(), *bands.unit_weights()).is_ok());
            let window: FadeWindow = u.arbitrary().unwrap();
            assert!(FadeWindow::new(window.start(), window.end()).is_ok());
            let footprint: Footprint<3> = u.arbitrary().unwrap();
            match footprint {
                Footprint::Width(w) => assert!(w.is_finite()),
                Footprint::Differentials { dx, dy } => {
                    assert!(dx.iter().chain(&dy).all(|c| c.is_finite()))
                }
            }
            let grid: Grid<3, 3> = u.arbitrary().unwrap();
            assert!(grid.len().unwrap() <= MAX_ARBITRARY_POINTS);
            assert!(grid.point([0, 0, 0]).iter().all(|c| c.is_finite()));
            let fb: FootprintBands<3> = u.arbitrary().unwrap();
            let probes = fb.max_anisotropy();
            assert!((1..=crate::MAX_ANISOTROPY).contains(&probes));
            let options: GenerateOptions = u.arbitrary().unwrap();
            let radius = options.filter.radius();
            assert!((1..=MAX_ANALYSIS_RADIUS).contains(&radius));
        }
    }

    /// Every decorrelation is generated, alone and inside bands: a harness reaches the
    /// offsets, the rotations and the aperiodic blend.
    #[test]
    fn every_decorrelation_is_generated() {
        let all = [
            Decorrelation::Offsets,
            Decorrelation::Rotations,
            Decorrelation::Aperiodic,
        ];
        for (byte, expected) in [
            (0u8, 0),
            (1, 1),
            (2, 0),
            (3, 2),
            (0xfe, 0),
            (0xfd, 1),
            (0xff, 2),
        ] {
            let got: Decorrelation = Unstructured::new(&[byte]).arbitrary().unwrap();
            assert_eq!(got, all[expected], "byte {byte:#x}");
        }
        let mut seen = [false; 3];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut bytes = [0u8; 64];
        for _ in 0..300 {
            for b in &mut bytes {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                *b = (state >> 24) as u8;
            }
            let bands: Bands<2> = Unstructured::new(&bytes).arbitrary().unwrap();
            let index = all
                .iter()
                .position(|&d| d == bands.decorrelation())
                .unwrap();
            seen[index] = true;
        }
        assert_eq!(seen, [true; 3]);
    }
}
