//! Seamless textures at any size: the noise's period mapped onto a texture of `W × H` (or a
//! row, a volume, a loop in time) texels, so that the texture wraps.

use crate::bands::{BandSet, Decorrelation, FootprintBands};
use crate::coord::Coord;
use crate::eval::Eval;
use crate::fill::Grid;
use crate::tile::Tile;
use crate::Error;

/// A texture that tiles without seams: `dims[g]` texels along grid axis `g` span exactly one
/// period of the noise along tile axis `g`, so the texel after the last one of a row is the
/// first one of that row, and the step across the edge is a step of the noise like any other.
///
/// - Plain noise ([`Seamless::plain`]) repeats every `N` units, the tile.
/// - Multiband noise ([`Seamless::multiband`]) repeats every `P = N · 2^-e`, where `e =
///   first_band + b + 1` is the frequency exponent of the coarsest band `b` with a non-zero
///   weight (usually `b = 0`): every finer band repeats every `N · 2^-(e + k)`, which divides `P`, as do the decorrelating offsets (fixed per band, added
///   after each band's own reduction modulo `N`). The bands are culled by the texel's
///   footprint, its longer side `P / min(dims)`: a texel's value is [`Tile::multiband`] at
///   its point and `log2_width = log2(P / min(dims))` ([`log2_width`](Self::log2_width)).
///
/// Any size works, a power of two or not, a multiple of `N` or not: texel `i` of an axis lies
/// at `origin + (i mod W) · P / W`, the product exact and the quotient rounded once, so the
/// texel one past the last, `i = W`, is texel 0 exactly (and the point of the unreduced
/// index, `i · P / W` at `i = W`, would be exactly `P`, where the noise has the bits it has at
/// 0). With the origin at 0 each texel is within half an ulp of `P` of its exact position
/// (adding an origin rounds once more, by at most an ulp of `P`), so no step, the one across
/// the edge included, differs from `P / W` by more than an ulp of `P` (three with an origin).
///
/// Grid axis `g` runs along tile axis `g` (`G <= D`); the tile's other axes stay at
/// `origin`. A 2D texture from a 2D tile, a wrapping volume from a 3D tile, a 2D texture
/// whose frames loop in time from a 3D tile (the frames along axis 2), a looping volume from
/// a 4D tile: each is a `Seamless` of as many axes as it wraps in.
///
/// Fill it with [`Tile::fill`] and [`grid`](Self::grid) and [`eval`](Self::eval), which
/// writes texel `[i, j, …]` at `i + W · (j + H · …)`, axis 0 fastest.
///
/// [`Decorrelation::Rotations`](crate::Decorrelation::Rotations) is not supported in 2D and
/// 3D ([`Error::SeamlessDecorrelation`]): each rotated band repeats only every `m · N` of its own
/// lattice units, `m` up to 61 and different from band to band, so the bands share no period
/// a texture could span. In 1D and 4D, where it adds no rotation, it is accepted.
/// [`Decorrelation::Aperiodic`](crate::Decorrelation::Aperiodic) bands have no period at all,
/// and are the same error.
///
/// # Examples
/// ```
/// use wavelet_noise::{Bands, Eval, Seamless, Tile};
/// let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 7)?;
/// let bands = Bands::new(-3, [1.0, 0.5, 0.25, 0.125])?;
/// // 300 x 200 texels over one period of the bands, 16 · 2^2 = 64 units.
/// let texture = Seamless::multiband(&tile, &bands, [0.0, 0.0], [300, 200])?;
/// assert_eq!(texture.period(), 64.0);
/// let mut out = vec![0.0f32; 300 * 200];
/// tile.fill(texture.grid(), &texture.eval(), &mut out)?;
/// // Texel (299, 5) and the one past it, which is texel (0, 5).
/// assert_eq!(texture.texel(&tile, [300, 5]), out[5 * 300]);
/// assert_eq!(out[5 * 300 + 299], texture.texel(&tile, [299, 5]));
/// // The texel is the multiband value at its point, culled by the texel's width.
/// let p = texture.grid().point([299, 5]);
/// assert_eq!(out[5 * 300 + 299], tile.multiband(p, &bands, texture.log2_width()));
/// # Ok::<(), wavelet_noise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seamless<const D: usize, const G: usize, const K: usize = 0> {
    grid: Grid<D, G>,
    bands: Option<FootprintBands<K>>,
    period: f64,
    log2_width: f32,
}

impl<const D: usize, const G: usize> Seamless<D, G, 0> {
    /// A texture of plain noise ([`Tile::sample`]) from `tile`'s type: `dims` texels over
    /// one tile, `N` units, from `origin` (reduced modulo `N` on the wrapped axes).
    ///
    /// # Errors
    /// [`Error::SeamlessShape`] for a size of 0 or beyond `2^53 / N` (or more grid axes than
    /// the tile has); [`Error::NonFiniteOrigin`] for a NaN or infinite origin.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Eval, Seamless, Tile};
    /// let tile = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 2)?;
    /// // A 20 x 12 x 6 volume that wraps on every axis.
    /// let volume = Seamless::plain(&tile, [0.5, 0.0, 3.0], [20, 12, 6])?;
    /// let mut out = vec![0.0f32; 20 * 12 * 6];
    /// tile.fill(volume.grid(), &volume.eval(), &mut out)?;
    /// assert_eq!(volume.texel(&tile, [20, 12, 6]), out[0]);
    /// assert!(Seamless::plain(&tile, [0.0; 3], [20, 0, 6]).is_err());
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn plain<S: AsRef<[f32]>, T: Coord, const N: usize>(
        tile: &Tile<S, N, D>,
        origin: [T; D],
        dims: [usize; G],
    ) -> Result<Self, Error> {
        let _ = tile;
        let period = N as f64;
        Ok(Seamless {
            grid: Grid::seamless(origin.map(Coord::to_f64), period, dims)?,
            bands: None,
            period,
            log2_width: texel_log2_width(period, &dims),
        })
    }
}

impl<const D: usize, const G: usize, const K: usize> Seamless<D, G, K> {
    /// A texture of multiband noise ([`Tile::multiband`], with the [`Bands`](crate::Bands)'
    /// fade window or a [`FootprintBands`]' own) from `tile`'s type: `dims` texels over the
    /// period of the coarsest band with a non-zero weight, `N · 2^-(first_band + 1)` units
    /// when that is band 0, from `origin` (reduced
    /// modulo the period on the wrapped axes), every texel culled at
    /// [`log2_width`](Self::log2_width).
    ///
    /// # Errors
    /// [`Error::SeamlessDecorrelation`] for [`Decorrelation::Rotations`](crate::Decorrelation)
    /// on a 2D or 3D tile and for [`Decorrelation::Aperiodic`](crate::Decorrelation), which
    /// has no period; [`Error::BandOutOfRange`] for an empty band set whose
    /// `first_band` gives no finite period; [`Error::SeamlessShape`] for a size of 0 or one
    /// for which `size · period` or `period / size` leaves the normal `f64` range (or more
    /// grid axes than the tile has); [`Error::NonFiniteOrigin`] for a NaN or infinite origin.
    ///
    /// # Examples
    /// ```
    /// use wavelet_noise::{Bands, Decorrelation, Error, Seamless, Tile};
    /// let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 4)?;
    /// let bands = Bands::new(-2, [1.0, 0.6, 0.36])?;
    /// // A 96 x 80 texture whose 30 frames loop: time is tile axis 2.
    /// let texture = Seamless::multiband(&tile, &bands, [0.0; 3], [96, 80, 30])?;
    /// assert_eq!(texture.period(), 32.0);
    /// assert_eq!(texture.texel(&tile, [7, 9, 30]), texture.texel(&tile, [7, 9, 0]));
    /// let rotated = bands.with_decorrelation(Decorrelation::Rotations);
    /// assert_eq!(Seamless::multiband(&tile, &rotated, [0.0; 3], [96, 80, 30]),
    ///            Err(Error::SeamlessDecorrelation));
    /// # Ok::<(), wavelet_noise::Error>(())
    /// ```
    pub fn multiband<S: AsRef<[f32]>, T: Coord, B: BandSet<K>, const N: usize>(
        tile: &Tile<S, N, D>,
        bands: &B,
        origin: [T; D],
        dims: [usize; G],
    ) -> Result<Self, Error> {
        let _ = tile;
        let bands = bands.footprint_bands();
        let set = bands.bands();
        let decorrelation = set.decorrelation();
        // Rotations turn the bands of 2D and 3D tiles only (elsewhere they are the offsets).
        // Aperiodic bands have no period at all.
        if K > 0
            && (decorrelation == Decorrelation::Aperiodic
                || (decorrelation == Decorrelation::Rotations && matches!(D, 2 | 3)))
        {
            return Err(Error::SeamlessDecorrelation);
        }
        // The coarsest band with a weight repeats every N · 2^-exponent; every finer band's
        // period divides it. (Bands of weight 0 add nothing; with none, the noise is 0 and
        // band 0's period serves.) scalbn is exact (a power of two times a small integer).
        let coarsest = set.unit_weights().iter().position(|&w| w != 0.0);
        let exponent = set.exponent(coarsest.unwrap_or(0));
        let period = libm::scalbn(N as f64, exponent.saturating_neg());
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::BandOutOfRange {
                first_band: set.first_band(),
                count: K,
            });
        }
        Ok(Seamless {
            grid: Grid::seamless(origin.map(Coord::to_f64), period, dims)?,
            bands: Some(bands),
            period,
            log2_width: texel_log2_width(period, &dims),
        })
    }

    /// The texels' points: [`Tile::fill`] this grid with [`eval`](Self::eval).
    pub fn grid(&self) -> &Grid<D, G> {
        &self.grid
    }

    /// What each texel evaluates: [`Eval::plain`], or [`Eval::multiband`] with the bands at
    /// [`log2_width`](Self::log2_width).
    pub fn eval(&self) -> Eval<'static, D, K> {
        match self.bands {
            None => Eval::Plain,
            Some(bands) => Eval::Multiband {
                bands,
                log2_width: self.log2_width,
            },
        }
    }

    /// The period the texture spans along each of its axes, in the tile's units.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The texel's footprint, `log2(period / min(dims))` (its longer side), at which the
    /// multiband texels are culled. Plain noise is not culled.
    pub fn log2_width(&self) -> f32 {
        self.log2_width
    }

    /// The value of texel `index` (any index: it wraps, so texel `W` is texel 0), the bits
    /// [`Tile::fill`] writes there.
    pub fn texel<S: AsRef<[f32]>, const N: usize>(
        &self,
        tile: &Tile<S, N, D>,
        index: [usize; G],
    ) -> f32 {
        self.eval().value(tile, self.grid.point(index), 0)
    }
}

/// `log2(period / min(dims))`, the log2 of the texel's longer side, in `f64`.
fn texel_log2_width(period: f64, dims: &[usize]) -> f32 {
    let smallest = dims.iter().copied().min().unwrap_or(1).max(1);
    libm::log2(period / smallest as f64) as f32
}
