//! What to evaluate, said once: the evaluation mode that batches of points (grids and point
//! lists, [`Tile::fill`]), the parallel fills and the C ABI take, instead of one method per
//! mode and batch shape.
//!
//! Every mode's value at a point is the per-point method's value there, bit for bit: a batch
//! may share work between its points, never change what a point gets.

use crate::bands::{BandSet, FootprintBands};
use crate::coord::Coord;
use crate::coord::{as_3d, finite};
use crate::float::Real;
use crate::footprint::{Footprint, Probes};
use crate::projected::{projected_value, unit_normal};
use crate::tile::Tile;
use crate::Error;

/// A value shared by every point of a batch, or one per point (in the batch's output order).
///
/// # Examples
/// ```
/// use wavelet_noise::PerPoint;
/// let up: PerPoint<'_, [f32; 3]> = [0.0, 0.0, 1.0].into();
/// let each = [[0.0f32, 0.0, 1.0], [1.0, 0.0, 0.0]];
/// let per_point: PerPoint<'_, [f32; 3]> = each[..].into();
/// assert_eq!(up.get(5), Some(&[0.0, 0.0, 1.0]));
/// assert_eq!(per_point.get(1), Some(&[1.0, 0.0, 0.0]));
/// assert_eq!(per_point.get(2), None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PerPoint<'a, T> {
    /// One value for every point.
    All(T),
    /// `values[i]` for point `i`; a batch checks that there is exactly one per point.
    Each(&'a [T]),
}

impl<T> PerPoint<'_, T> {
    /// The value of point `i` (`None` past the end of an `Each`).
    #[inline]
    pub fn get(&self, i: usize) -> Option<&T> {
        match self {
            PerPoint::All(v) => Some(v),
            PerPoint::Each(values) => values.get(i),
        }
    }

    /// [`Error::PerPointLength`] unless this holds a value for each of `points` points.
    fn check(&self, points: usize) -> Result<(), Error> {
        match self {
            PerPoint::Each(values) if values.len() != points => Err(Error::PerPointLength {
                expected: points,
                actual: values.len(),
            }),
            _ => Ok(()),
        }
    }
}

impl<T> From<T> for PerPoint<'_, T> {
    fn from(value: T) -> Self {
        PerPoint::All(value)
    }
}

impl<'a, T> From<&'a [T]> for PerPoint<'a, T> {
    fn from(values: &'a [T]) -> Self {
        PerPoint::Each(values)
    }
}

/// What a batch evaluates at each of its points, for a tile of `D` dimensions and `K` bands.
///
/// Each mode is a per-point method of [`Tile`]; a batch writes exactly that method's value
/// at every point:
///
/// | mode | per point |
/// |---|---|
/// | [`Eval::plain`] | [`Tile::sample`] |
/// | [`Eval::projected`] | [`Tile::sample_projected`] (3D) |
/// | [`Eval::multiband`] | [`Tile::multiband`] |
/// | [`Eval::multiband_projected`] | [`Tile::multiband_projected`] (3D) |
/// | [`Eval::footprint`] | [`Tile::multiband_footprint`] |
/// | [`Eval::footprint_on_surface`] | [`Tile::multiband_projected`] at the footprint's `log2_width` in the surface's plane (3D), or each band's mean over its probes for an anisotropic footprint ([`FootprintBands::with_max_anisotropy`]) |
/// | [`Eval::plain_with_gradient`] | [`Tile::sample_with_gradient`] |
/// | [`Eval::multiband_with_gradient`] | [`Tile::multiband_with_gradient`] |
/// | [`Eval::multiband_projected_with_gradient`] | [`Tile::multiband_projected_with_gradient`] (3D) |
/// | [`Eval::footprint_with_gradient`] | [`Tile::multiband_footprint_with_gradient`] |
/// | [`Eval::footprint_on_surface_with_gradient`] | [`Eval::footprint_on_surface`]'s value and its gradient in the surface's plane (3D) |
///
/// The gradient modes write [`Eval::floats_per_point`] (`D + 1`) floats per point, the value
/// then the gradient per unit of `p`, point after point.
///
/// Normals and footprints are [`PerPoint`]: one for the whole batch, or one per point (a
/// G-buffer, particles).
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Eval, Grid, Tile};
/// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 3)?;
/// let bands = Bands::new(-3, [1.0, 0.5, 0.25])?;
/// let grid = Grid::plane([0.0f32, 0.0, 2.5], [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]], 8, 8);
/// let mut out = [0.0f32; 64];
/// tile.fill(&grid, &Eval::multiband(&bands, -2.0), &mut out)?;
/// assert_eq!(out[9], tile.multiband(grid.point([1, 1]), &bands, -2.0));
/// // Projected modes need a 3D tile.
/// let flat = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 3)?;
/// let row = Grid::row([0.0f32, 0.0], [0.5, 0.0], 4);
/// assert!(flat.fill(&row, &Eval::projected([0.0, 0.0, 1.0]), &mut [0.0; 4]).is_err());
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub enum Eval<'a, const D: usize, const K: usize = 0> {
    /// Plain single-band noise.
    Plain,
    /// Projected single-band noise with the surface's normals (3D tiles).
    Projected {
        /// The normals (any length; see [`Tile::sample_projected`]).
        normal: PerPoint<'a, [f32; 3]>,
    },
    /// Multiband noise culled at `log2_width`.
    Multiband {
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// log2 of the footprint's width, in units of `p` (see [`Tile::multiband`]).
        log2_width: f32,
    },
    /// Multiband projected noise culled at `log2_width` (3D tiles).
    MultibandProjected {
        /// The normals.
        normal: PerPoint<'a, [f32; 3]>,
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// log2 of the footprint's width, in units of `p` (see [`Tile::multiband`]).
        log2_width: f32,
    },
    /// Multiband noise culled by each point's footprint; with normals, projected noise culled
    /// by the footprint as it lies in the surface's plane (3D tiles).
    Footprint {
        /// The footprints.
        footprint: PerPoint<'a, Footprint<D>>,
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// The surface's normals, for noise on a surface.
        normal: Option<PerPoint<'a, [f32; 3]>>,
    },
    /// [`Eval::Plain`] with its gradient: `D + 1` floats per point (see
    /// [`floats_per_point`](Eval::floats_per_point)).
    PlainGradient,
    /// [`Eval::Multiband`] with its gradient: `D + 1` floats per point.
    MultibandGradient {
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// log2 of the footprint's width, in units of `p` (see [`Tile::multiband`]).
        log2_width: f32,
    },
    /// [`Eval::MultibandProjected`] with its gradient in the surface's plane (3D tiles): 4 floats
    /// per point.
    MultibandProjectedGradient {
        /// The normals.
        normal: PerPoint<'a, [f32; 3]>,
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// log2 of the footprint's width, in units of `p` (see [`Tile::multiband`]).
        log2_width: f32,
    },
    /// [`Eval::Footprint`] with its gradient (in the surface's plane, with normals): `D + 1`
    /// floats per point.
    FootprintGradient {
        /// The footprints.
        footprint: PerPoint<'a, Footprint<D>>,
        /// The bands and their fade window.
        bands: FootprintBands<K>,
        /// The surface's normals, for noise on a surface.
        normal: Option<PerPoint<'a, [f32; 3]>>,
    },
}

impl<const D: usize> Eval<'_, D, 0> {
    /// [`Tile::sample`] at every point.
    pub const fn plain() -> Self {
        Eval::Plain
    }
}

impl<'a, const D: usize> Eval<'a, D, 0> {
    /// [`Tile::sample_projected`] at every point, with one normal or one per point.
    pub fn projected(normal: impl Into<PerPoint<'a, [f32; 3]>>) -> Self {
        Eval::Projected {
            normal: normal.into(),
        }
    }
}

impl<'a, const D: usize, const K: usize> Eval<'a, D, K> {
    /// [`Tile::multiband`] with `bands` ([`Bands`](crate::Bands) or [`FootprintBands`]) at
    /// `log2_width` at every point.
    pub fn multiband(bands: &impl BandSet<K>, log2_width: f32) -> Self {
        Eval::Multiband {
            bands: bands.footprint_bands(),
            log2_width,
        }
    }

    /// [`Tile::multiband_projected`] at every point, with one normal or one per point.
    pub fn multiband_projected(
        normal: impl Into<PerPoint<'a, [f32; 3]>>,
        bands: &impl BandSet<K>,
        log2_width: f32,
    ) -> Self {
        Eval::MultibandProjected {
            normal: normal.into(),
            bands: bands.footprint_bands(),
            log2_width,
        }
    }

    /// [`Tile::multiband_footprint`] at every point, with one footprint or one per point.
    pub fn footprint(
        footprint: impl Into<PerPoint<'a, Footprint<D>>>,
        bands: &FootprintBands<K>,
    ) -> Self {
        Eval::Footprint {
            footprint: footprint.into(),
            bands: *bands,
            normal: None,
        }
    }

    /// Footprint-filtered noise on a surface: [`Tile::multiband_projected`] with `log2_width` from
    /// the footprint as it lies in the surface's plane, `footprint.in_plane(normal).log2_width()`
    /// ([`Footprint::in_plane`]), the bands faded by `bands`' window (3D tiles). With
    /// [`FootprintBands::with_max_anisotropy`] above 1 an anisotropic footprint is filtered band
    /// by band, each band the mean of its lookups along the longer axis of the in-plane
    /// footprint, every band culled by its shorter axis ([`FootprintBands::lookups`]). For `f32` points the normal is made a unit vector in `f32`, as their projected
    /// lookup does, so the in-plane footprint can differ from `in_plane`'s in its last bits.
    pub fn footprint_on_surface(
        footprint: impl Into<PerPoint<'a, Footprint<D>>>,
        normal: impl Into<PerPoint<'a, [f32; 3]>>,
        bands: &FootprintBands<K>,
    ) -> Self {
        Eval::Footprint {
            footprint: footprint.into(),
            bands: *bands,
            normal: Some(normal.into()),
        }
    }

    /// Whether the mode evaluates projected noise.
    fn is_projected(&self) -> bool {
        matches!(
            self,
            Eval::Projected { .. }
                | Eval::MultibandProjected { .. }
                | Eval::MultibandProjectedGradient { .. }
                | Eval::Footprint {
                    normal: Some(_),
                    ..
                }
                | Eval::FootprintGradient {
                    normal: Some(_),
                    ..
                }
        )
    }

    /// Check the mode for a batch of `points` points: projected modes need `D = 3`, and every
    /// per-point value must have one entry per point.
    pub(crate) fn check(&self, points: usize) -> Result<(), Error> {
        if self.is_projected() && D != 3 {
            return Err(Error::NotThreeDimensional { dimensions: D });
        }
        match self {
            Eval::Plain
            | Eval::Multiband { .. }
            | Eval::PlainGradient
            | Eval::MultibandGradient { .. } => Ok(()),
            Eval::Projected { normal }
            | Eval::MultibandProjected { normal, .. }
            | Eval::MultibandProjectedGradient { normal, .. } => normal.check(points),
            Eval::Footprint {
                footprint, normal, ..
            }
            | Eval::FootprintGradient {
                footprint, normal, ..
            } => {
                footprint.check(points)?;
                normal.as_ref().map_or(Ok(()), |n| n.check(points))
            }
        }
    }

    /// The value of point `i`, `p`, of a batch that [`check`](Self::check) accepted: the
    /// per-point method's value, bit for bit.
    #[inline]
    pub(crate) fn value<S: AsRef<[f32]>, T: Coord, const N: usize>(
        &self,
        tile: &Tile<S, N, D>,
        p: [T; D],
        i: usize,
    ) -> f32 {
        let c = tile.coefficients();
        match self {
            Eval::Plain => tile.sample(p),
            Eval::Projected { normal } => match (finite(p), unit::<T::Float>(normal, i)) {
                (Some(r), Some(n)) => projected_value(c, N, as_3d(r), n),
                _ => 0.0,
            },
            Eval::Multiband { bands, log2_width } => tile.multiband(p, bands, *log2_width),
            Eval::MultibandProjected {
                normal,
                bands,
                log2_width,
            } => match unit::<T::Float>(normal, i) {
                Some(n) => tile.multiband_projected_unit(p, n, bands, *log2_width),
                None => 0.0,
            },
            Eval::Footprint {
                footprint,
                bands,
                normal: None,
            } => match footprint.get(i) {
                Some(f) => tile.multiband_footprint(p, f, bands),
                None => 0.0,
            },
            Eval::Footprint {
                footprint,
                bands,
                normal: Some(normal),
            } => match (footprint.get(i), normal.get(i)) {
                (Some(f), Some(&n)) => match unit_normal::<T::Float>(n) {
                    Some(unit) => {
                        let flat = footprint_3d(f).in_unit_plane(Some(unit));
                        footprint_on_surface(tile, p, &flat, unit, bands)
                    }
                    None => 0.0,
                },
                _ => 0.0,
            },
            // The gradient modes write through `gradient_at` (the fills dispatch them first).
            Eval::PlainGradient
            | Eval::MultibandGradient { .. }
            | Eval::MultibandProjectedGradient { .. }
            | Eval::FootprintGradient { .. } => 0.0,
        }
    }
}

/// The unit normal of point `i`, or `None` for a normal without direction.
#[inline]
pub(crate) fn unit<F: Real>(normal: &PerPoint<'_, [f32; 3]>, i: usize) -> Option<[f32; 3]> {
    normal.get(i).copied().and_then(unit_normal::<F>)
}

/// A footprint of a 3D tile (see [`as_3d`]).
#[inline]
pub(crate) fn footprint_3d<const D: usize>(f: &Footprint<D>) -> Footprint<3> {
    let pad = |v: &[f32; D]| core::array::from_fn(|a| if a < D { v[a] } else { 0.0 });
    match f {
        Footprint::Width(w) => Footprint::Width(*w),
        Footprint::Differentials { dx, dy } => Footprint::Differentials {
            dx: pad(dx),
            dy: pad(dy),
        },
    }
}

/// Footprint-filtered projected noise at `p` on the surface with unit normal `unit_normal`,
/// `footprint` lying in its plane: one lookup at the footprint's `log2_width`, or the mean of the
/// probes of an anisotropic footprint (which run along it, in the plane).
#[inline]
fn footprint_on_surface<
    S: AsRef<[f32]>,
    T: Coord,
    const N: usize,
    const D: usize,
    const K: usize,
>(
    tile: &Tile<S, N, D>,
    p: [T; D],
    footprint: &Footprint<3>,
    unit_normal: [f32; 3],
    bands: &FootprintBands<K>,
) -> f32 {
    let Some(probes) = Probes::<3, T::Float>::of(footprint, bands) else {
        let log2_width = footprint.log2_width_in::<T::Float>();
        return tile.multiband_projected_unit(p, unit_normal, bands, log2_width);
    };
    let Some(p) = finite(p) else { return 0.0 };
    let [mean] = probes.mean(as_3d(p), bands, |q, log2_width, group| {
        [tile.projected_band_sum(q, unit_normal, group, log2_width)]
    });
    tile.normalised_projected_in(mean).to_f32()
}
