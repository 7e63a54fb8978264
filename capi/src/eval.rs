//! What to evaluate: plain, projected or multiband noise, with or without its gradient, and how
//! the bands are decorrelated; checked once per call.
//!
//! C passes band parameters as `(first_band, weights, count)` with a run-time count; the core's
//! `Bands<K>` has a compile-time one. Every count is mapped onto `Bands<WN_MAX_BANDS>` with the
//! missing weights zero, which gives the same bits as `Bands<count>` (see [`padded_bands`]), so
//! one instantiation per tile size serves every count.

use wavelet_noise::{
    Bands, Decorrelation, Footprint, FootprintBands, PerPoint, MAX_BAND, MIN_BAND,
};

use crate::ptr;
use crate::status::WnStatus;

/// The largest band count of a multiband call.
pub const WN_MAX_BANDS: usize = 16;

/// `WnEval::mode`: the plain noise (`wn_sample`).
pub const WN_EVAL_PLAIN: u32 = 0;
/// `WnEval::mode`: projected noise with `normal` (`wn_sample_projected`); 3D tiles only.
pub const WN_EVAL_PROJECTED: u32 = 1;
/// `WnEval::mode`: multiband noise with `first_band`, `weights`, `band_count` and `footprint`
/// (`wn_multiband`).
pub const WN_EVAL_MULTIBAND: u32 = 2;
/// `WnEval::mode`: multiband projected noise (`wn_multiband_projected`); 3D tiles only.
pub const WN_EVAL_MULTIBAND_PROJECTED: u32 = 3;
/// `WnEval::mode`: the plain noise and its gradient (`wn_sample_gradient`): `d + 1` floats per
/// point, `[value, d/dp0, ..., d/dp(d-1)]`, point after point.
pub const WN_EVAL_PLAIN_GRADIENT: u32 = 4;
/// `WnEval::mode`: multiband noise and its gradient (`wn_multiband_gradient`): `d + 1` floats
/// per point, `[value, d/dp0, ..., d/dp(d-1)]`, point after point.
pub const WN_EVAL_MULTIBAND_GRADIENT: u32 = 5;
/// `WnEval::mode`: multiband projected noise and its gradient in the surface's plane (the
/// component along the normal is zero); 3D tiles only: 4 floats per point,
/// `[value, d/dx, d/dy, d/dz]`, point after point.
pub const WN_EVAL_MULTIBAND_PROJECTED_GRADIENT: u32 = 6;

/// Or-ed into `WnEval::mode` of a multiband mode: a fixed offset per band (the default, also
/// when no decorrelation is or-ed in), the core's `Decorrelation::Offsets`.
pub const WN_DECORRELATION_OFFSETS: u32 = 0;
/// Or-ed into `WnEval::mode` of a multiband mode: the offset and a fixed rational rotation per
/// band on 2D and 3D tiles (1D and 4D tiles: the offsets alone), the core's
/// `Decorrelation::Rotations`.
pub const WN_DECORRELATION_ROTATIONS: u32 = 0x100;
/// Or-ed into `WnEval::mode` of a multiband mode: noise that does not repeat, each band a
/// variance-preserving blend of `d + 1` randomly offset lookups per simplex of a cell grid, the
/// core's `Decorrelation::Aperiodic`. Costs up to `d + 1` lookups per band; not seamless, and
/// not in the gradient modes (`WN_ERR_UNSUPPORTED`).
pub const WN_DECORRELATION_APERIODIC: u32 = 0x200;

/// The bits of `WnEval::mode` that hold the evaluation mode; the decorrelation is above them.
const MODE_BITS: u32 = 0xff;

/// What a fill evaluates at each of its points. Fields a mode does not use are ignored (and
/// `weights` may then be NULL).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct WnEval {
    /// One of the `WN_EVAL_*` modes; in a multiband mode (`WN_EVAL_MULTIBAND`,
    /// `WN_EVAL_MULTIBAND_PROJECTED` and their `_GRADIENT` modes) or-ed with at most one of the
    /// `WN_DECORRELATION_*` constants (none: offsets). Anything else, a decorrelation in a mode
    /// without bands included, is `WN_ERR_UNSUPPORTED`.
    pub mode: u32,
    /// The first band (multiband modes): band `b` is evaluated at `p * 2^(first_band + b + 1)`.
    pub first_band: i32,
    /// The surface normal (projected modes); it need not have unit length.
    pub normal: [f32; 3],
    /// `band_count` band weights (multiband modes); NULL only if `band_count` is 0.
    pub weights: *const f32,
    /// The number of bands, at most `WN_MAX_BANDS` (multiband modes).
    pub band_count: usize,
    /// The footprint width in input units (multiband modes); see `wn_multiband`.
    pub footprint: f64,
}

/// A checked evaluation request.
#[derive(Clone, Copy, Debug)]
pub enum Eval {
    /// `Tile::sample`.
    Plain,
    /// `Tile::sample_projected` (3D tiles only).
    Projected {
        /// The normal as given.
        normal: [f32; 3],
    },
    /// `Tile::multiband`.
    Multiband {
        /// The bands, padded to `WN_MAX_BANDS`.
        bands: Bands<WN_MAX_BANDS>,
        /// log2 of the footprint's width.
        log2_width: f32,
    },
    /// `Tile::multiband` with `FootprintBands` (the default window, `FadeWindow::WIDE`): the
    /// 4D time entry point.
    FootprintMultiband {
        /// The bands, padded to `WN_MAX_BANDS`, with the default window.
        bands: FootprintBands<WN_MAX_BANDS>,
        /// log2 of the footprint's width.
        log2_width: f32,
    },
    /// `Tile::multiband_projected` (3D tiles only).
    MultibandProjected {
        /// The normal as given.
        normal: [f32; 3],
        /// The bands, padded to `WN_MAX_BANDS`.
        bands: Bands<WN_MAX_BANDS>,
        /// log2 of the footprint's width.
        log2_width: f32,
    },
    /// `Tile::sample_with_gradient`: `D + 1` floats per point.
    PlainGradient,
    /// `Tile::multiband_with_gradient`: `D + 1` floats per point.
    MultibandGradient {
        /// The bands, padded to `WN_MAX_BANDS`.
        bands: Bands<WN_MAX_BANDS>,
        /// log2 of the footprint's width.
        log2_width: f32,
    },
    /// `Tile::multiband_projected_with_gradient` (3D tiles only): 4 floats per point.
    MultibandProjectedGradient {
        /// The normal as given.
        normal: [f32; 3],
        /// The bands, padded to `WN_MAX_BANDS`.
        bands: Bands<WN_MAX_BANDS>,
        /// log2 of the footprint's width.
        log2_width: f32,
    },
}

/// The decorrelation or-ed into a mode (the bits above [`MODE_BITS`]), if it is a known one.
fn decorrelation(mode: u32) -> Option<Decorrelation> {
    match mode & !MODE_BITS {
        WN_DECORRELATION_OFFSETS => Some(Decorrelation::Offsets),
        WN_DECORRELATION_ROTATIONS => Some(Decorrelation::Rotations),
        WN_DECORRELATION_APERIODIC => Some(Decorrelation::Aperiodic),
        _ => None,
    }
}

impl Eval {
    /// The request `eval` points to (NULL: plain) for a tile of dimension `d`.
    ///
    /// # Safety
    /// A non-NULL, aligned `eval` must point to a readable `WnEval` whose `weights`, in the
    /// multiband modes, satisfy [`Eval::bands`]'s requirement.
    pub unsafe fn from_ffi(eval: *const WnEval, d: usize) -> Result<Eval, WnStatus> {
        if eval.is_null() {
            return Ok(Eval::Plain);
        }
        // SAFETY: forwarded: the caller guarantees a readable `WnEval`.
        let [e] = unsafe { ptr::read_array::<WnEval, 1>(eval) }?;
        let base = e.mode & MODE_BITS;
        let projected = matches!(
            base,
            WN_EVAL_PROJECTED | WN_EVAL_MULTIBAND_PROJECTED | WN_EVAL_MULTIBAND_PROJECTED_GRADIENT
        );
        if projected && d != 3 {
            return Err(WnStatus::WnErrDimension);
        }
        let decorrelation = decorrelation(e.mode).ok_or(WnStatus::WnErrUnsupported)?;
        let banded = matches!(
            base,
            WN_EVAL_MULTIBAND
                | WN_EVAL_MULTIBAND_PROJECTED
                | WN_EVAL_MULTIBAND_GRADIENT
                | WN_EVAL_MULTIBAND_PROJECTED_GRADIENT
        );
        // A decorrelation names how bands are kept apart: in a mode without bands it is a
        // mistake the caller hears of, not a bit silently dropped.
        if !banded && decorrelation != Decorrelation::Offsets {
            return Err(WnStatus::WnErrUnsupported);
        }
        let bands = || {
            // SAFETY: forwarded: the caller guarantees `weights` for the multiband modes.
            unsafe { Eval::bands(e.first_band, e.weights, e.band_count, e.footprint) }
                .map(|(bands, log2_width)| (bands.with_decorrelation(decorrelation), log2_width))
        };
        let normal = e.normal;
        match base {
            WN_EVAL_PLAIN => Ok(Eval::Plain),
            WN_EVAL_PROJECTED => Ok(Eval::Projected { normal }),
            WN_EVAL_MULTIBAND => {
                bands().map(|(bands, log2_width)| Eval::Multiband { bands, log2_width })
            }
            WN_EVAL_MULTIBAND_PROJECTED => {
                bands().map(|(bands, log2_width)| Eval::MultibandProjected {
                    normal,
                    bands,
                    log2_width,
                })
            }
            WN_EVAL_PLAIN_GRADIENT => Ok(Eval::PlainGradient),
            WN_EVAL_MULTIBAND_GRADIENT => {
                bands().map(|(bands, log2_width)| Eval::MultibandGradient { bands, log2_width })
            }
            WN_EVAL_MULTIBAND_PROJECTED_GRADIENT => {
                bands().map(|(bands, log2_width)| Eval::MultibandProjectedGradient {
                    normal,
                    bands,
                    log2_width,
                })
            }
            _ => Err(WnStatus::WnErrUnsupported),
        }
    }

    /// The floats a fill writes per point on a tile of dimension `d`: 1, or `d + 1` for the
    /// gradient modes (the core's `Eval::floats_per_point`).
    pub fn floats_per_point(&self, d: usize) -> usize {
        match self {
            Eval::PlainGradient
            | Eval::MultibandGradient { .. }
            | Eval::MultibandProjectedGradient { .. } => d + 1,
            _ => 1,
        }
    }

    /// The core's evaluation mode for a tile of `D` dimensions (projected modes are only ever
    /// built for `D = 3`: [`from_ffi`](Self::from_ffi) and the projected entry points check it,
    /// and the core answers `Error::NotThreeDimensional` otherwise).
    pub fn to_core<const D: usize>(self) -> wavelet_noise::Eval<'static, D, WN_MAX_BANDS> {
        match self {
            Eval::Plain => wavelet_noise::Eval::Plain,
            Eval::Projected { normal } => wavelet_noise::Eval::Projected {
                normal: PerPoint::All(normal),
            },
            Eval::Multiband { bands, log2_width } => {
                wavelet_noise::Eval::multiband(&bands, log2_width)
            }
            Eval::FootprintMultiband { bands, log2_width } => {
                wavelet_noise::Eval::multiband(&bands, log2_width)
            }
            Eval::MultibandProjected {
                normal,
                bands,
                log2_width,
            } => wavelet_noise::Eval::multiband_projected(normal, &bands, log2_width),
            Eval::PlainGradient => wavelet_noise::Eval::PlainGradient,
            Eval::MultibandGradient { bands, log2_width } => {
                wavelet_noise::Eval::multiband_with_gradient(&bands, log2_width)
            }
            Eval::MultibandProjectedGradient {
                normal,
                bands,
                log2_width,
            } => wavelet_noise::Eval::multiband_projected_with_gradient(normal, &bands, log2_width),
        }
    }

    /// Checked band parameters and the footprint's `log2_width`.
    ///
    /// # Safety
    /// If `count > 0` and `weights` is non-NULL and aligned, it must be valid for reads of
    /// `count` floats (only the first `WN_MAX_BANDS` are ever read).
    pub unsafe fn bands(
        first_band: i32,
        weights: *const f32,
        count: usize,
        footprint: f64,
    ) -> Result<(Bands<WN_MAX_BANDS>, f32), WnStatus> {
        if count > WN_MAX_BANDS {
            return Err(WnStatus::WnErrSize);
        }
        let weights: &[f32] = if count == 0 {
            &[]
        } else {
            // SAFETY: forwarded: the caller guarantees `count` readable floats.
            unsafe { ptr::slice(weights, count) }?
        };
        Ok((
            padded_bands(first_band, weights)?,
            footprint_log2(footprint),
        ))
    }
}

/// `Bands<WN_MAX_BANDS>` that evaluates exactly like `Bands::<K>::new(first_band, weights)`
/// with `K = weights.len() <= WN_MAX_BANDS`, and fails exactly when that would.
///
/// The real weights go first and zeros after them (or, when the padded bands would pass
/// `MAX_BAND`, zeros first and `first_band` lowered to match: every real band keeps its
/// exponent). The same bits follow because the normalisation adds only `0.0` terms for the
/// zeros, the evaluation skips zero-weight bands, a band's exponent is `first_band + b + 1` in
/// both, and its fade `clamp(-(log2_width + first_band + b))` differs only in how the integers are
/// split: where the fade is strictly between 0 and 1, `|s|` is below 2^11 with at most 24
/// significant bits, so both sums are exact; elsewhere rounding is monotone and both clamp to
/// the same end.
pub fn padded_bands(first_band: i32, weights: &[f32]) -> Result<Bands<WN_MAX_BANDS>, WnStatus> {
    let count = weights.len();
    if count > WN_MAX_BANDS {
        return Err(WnStatus::WnErrSize);
    }
    // The checks of `Bands::<count>::new`, in its order: weights, then the exponent range.
    if weights.iter().any(|w| !w.is_finite()) {
        return Err(WnStatus::WnErrWeight);
    }
    let lowest = i64::from(first_band) + 1;
    let highest = lowest + count as i64 - 1;
    if count > 0 && (lowest < i64::from(MIN_BAND) || highest > i64::from(MAX_BAND)) {
        return Err(WnStatus::WnErrBandRange);
    }
    let mut padded = [0.0f32; WN_MAX_BANDS];
    let spare = WN_MAX_BANDS - count;
    let (start, first) = if count == 0 {
        (0, 0)
    } else if lowest + WN_MAX_BANDS as i64 - 1 <= i64::from(MAX_BAND) {
        (0, first_band)
    } else {
        // In range: `first_band > MAX_BAND - WN_MAX_BANDS`, so this stays above `MIN_BAND`.
        (spare, first_band - spare as i32)
    };
    padded[start..start + count].copy_from_slice(weights);
    Bands::new(first, padded).map_err(WnStatus::from)
}

/// The footprint of the entry points that take the core's `Footprint` (curl and 4D time): the
/// width rounded to `float`, as `Footprint::Width` holds it, for a width `> 0`; a width `<= 0` or
/// NaN is a zero footprint, which culls nothing. An infinite width (or one beyond `FLT_MAX`)
/// culls every band.
pub fn footprint_width(width: f64) -> Footprint<3> {
    if width > 0.0 {
        Footprint::Width(width as f32)
    } else {
        Footprint::Width(0.0)
    }
}

/// Checked band parameters with the default fade window (`FootprintBands::new`), and the
/// footprint of [`footprint_width`].
///
/// # Safety
/// As [`Eval::bands`].
pub unsafe fn footprint_bands(
    first_band: i32,
    weights: *const f32,
    count: usize,
    width: f64,
) -> Result<(FootprintBands<WN_MAX_BANDS>, Footprint<3>), WnStatus> {
    // SAFETY: forwarded: the caller guarantees `count` readable floats.
    let (bands, _) = unsafe { Eval::bands(first_band, weights, count, width) }?;
    Ok((FootprintBands::new(bands), footprint_width(width)))
}

/// `log2_width = log2(width)` for an isotropic footprint `width > 0` (computed in `f64` through
/// `libm`, then rounded to `f32`); a width `<= 0` or NaN gives `-inf`, which culls nothing.
/// An infinite width gives `+inf`, which culls every band.
pub fn footprint_log2(width: f64) -> f32 {
    if width > 0.0 {
        libm::log2(width) as f32
    } else {
        f32::NEG_INFINITY
    }
}
