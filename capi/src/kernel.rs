//! The supported tile sizes and the run-time dispatch onto the core's const-generic tiles.
//!
//! `Tile<S, N, D>` fixes `N` and `D` at compile time; C chooses them at run time. Each
//! supported `(N, D)` is one instantiation of the same kernel, reached through a `match`
//! ([`with_tile_size!`]) and, for handles, through the object-safe [`Kernel`] trait, whose
//! evaluations all go through the core's one batched entry point, `Tile::fill`, told what to
//! evaluate by the core's `Eval`.
//!
//! Supported: `N` a power of two from 4 up to `WN_MAX_N_1D` (4096), `WN_MAX_N_2D` (1024),
//! `WN_MAX_N_3D` (128) or `WN_MAX_N_4D` (32) for `D` = 1, 2, 3, 4; the largest tiles are
//! 16 KiB, 4 MiB, 8 MiB and 4 MiB of coefficients.

use wavelet_noise::{Footprint, FootprintBands, Grid, Seamless, Tile};

use crate::eval::{Eval, WN_MAX_BANDS};
use crate::status::WnStatus;

/// The largest supported `n` of a 1D tile.
pub const WN_MAX_N_1D: u32 = 4096;
/// The largest supported `n` of a 2D tile.
pub const WN_MAX_N_2D: u32 = 1024;
/// The largest supported `n` of a 3D tile.
pub const WN_MAX_N_3D: u32 = 128;
/// The largest supported `n` of a 4D tile.
pub const WN_MAX_N_4D: u32 = 32;
/// The smallest supported `n` of every dimension.
pub const WN_MIN_N: u32 = 4;

/// Evaluate `$body` with consts `$N` and `$D` set to `(n, d)` when that pair is supported,
/// `$otherwise` if not. The list of arms is the one place that names the supported sizes.
macro_rules! with_tile_size {
    ($n:expr, $d:expr, |$N:ident, $D:ident| $body:expr, $otherwise:expr) => {
        with_tile_size!(@arms ($n, $d), $N, $D, $body, $otherwise;
            (4, 1) (8, 1) (16, 1) (32, 1) (64, 1) (128, 1) (256, 1) (512, 1) (1024, 1)
            (2048, 1) (4096, 1)
            (4, 2) (8, 2) (16, 2) (32, 2) (64, 2) (128, 2) (256, 2) (512, 2) (1024, 2)
            (4, 3) (8, 3) (16, 3) (32, 3) (64, 3) (128, 3)
            (4, 4) (8, 4) (16, 4) (32, 4)
        )
    };
    (@arms $nd:expr, $N:ident, $D:ident, $body:expr, $otherwise:expr;
        $( ($nn:literal, $dd:literal) )*) => {
        match $nd {
            $( ($nn, $dd) => {
                #[allow(dead_code)]
                const $N: usize = $nn;
                #[allow(dead_code)]
                const $D: usize = $dd;
                $body
            } )*
            _ => $otherwise,
        }
    };
}

/// `true` if `(n, d)` is a supported tile size.
pub fn is_supported(n: u32, d: u32) -> bool {
    with_tile_size!(n as usize, d as usize, |N, D| true, false)
}

/// `n^d` for a supported size.
pub fn tile_len(n: u32, d: u32) -> Result<usize, WnStatus> {
    with_tile_size!(
        n as usize,
        d as usize,
        |N, D| Ok(Tile::<&[f32], N, D>::LEN),
        Err(WnStatus::WnErrUnsupported)
    )
}

/// Generate the tile `(n, d, seed)` into `buf` (exactly `n^d` values).
pub fn generate_into(buf: &mut [f32], n: u32, d: u32, seed: u64) -> Result<(), WnStatus> {
    with_tile_size!(
        n as usize,
        d as usize,
        |N, D| Tile::<&mut [f32], N, D>::generate(buf, seed)
            .map(drop)
            .map_err(WnStatus::from),
        Err(WnStatus::WnErrUnsupported)
    )
}

/// The tile of size `(n, d)` over the coefficients in `storage`, either generated from `seed`
/// (`Some`) or taken as they are (`None`, `Tile::from_coefficients`).
pub fn new_kernel(
    storage: Box<[f32]>,
    n: u32,
    d: u32,
    seed: Option<u64>,
) -> Result<Box<dyn Kernel>, WnStatus> {
    with_tile_size!(
        n as usize,
        d as usize,
        |N, D| {
            let tile = match seed {
                Some(seed) => Tile::<Box<[f32]>, N, D>::generate(storage, seed),
                None => Tile::<Box<[f32]>, N, D>::from_coefficients(storage),
            }?;
            Ok(Box::new(tile) as Box<dyn Kernel>)
        },
        Err(WnStatus::WnErrUnsupported)
    )
}

/// A tile of any supported size, behind a vtable.
pub trait Kernel: Send + Sync {
    /// The `N^D` coefficients, axis 0 fastest.
    fn coefficients(&self) -> &[f32];
    /// `Tile::variance` and `Tile::projected_variance`.
    fn variances(&self) -> (f32, f32);
    /// The value of `eval` at the point whose first `D` coordinates are `p`.
    fn value(&self, eval: &Eval, p: &[f64; 4]) -> Result<f32, WnStatus>;
    /// `Tile::sample_with_gradient` at `p`: the value, and the gradient in `grad[..D]`.
    fn gradient(&self, p: &[f64; 4], grad: &mut [f32; 4]) -> f32;
    /// `Tile::multiband_with_gradient` at `p`: the value, and the gradient in `grad[..D]`.
    fn multiband_gradient(
        &self,
        bands: &wavelet_noise::Bands<WN_MAX_BANDS>,
        log2_width: f32,
        p: &[f64; 4],
        grad: &mut [f32; 4],
    ) -> f32;
    /// `Tile::curl` at `p` (`None`), or `Tile::curl_footprint` with the footprint and bands;
    /// `WN_ERR_DIMENSION` unless the tile is 3D.
    fn curl(
        &self,
        p: &[f64; 4],
        footprint: Option<(&Footprint<3>, &FootprintBands<WN_MAX_BANDS>)>,
    ) -> Result<[f32; 3], WnStatus>;
    /// `out[i]` = the value of `eval` at `origin + i * step` (per coordinate, in `f64`; `D + 1`
    /// floats per point in a gradient mode, `out` a whole number of points): the core's batched
    /// fill of a [`Grid::row`], which computes its points the same way and reproduces the
    /// single-point values bit for bit.
    fn fill_row(
        &self,
        eval: &Eval,
        origin: &[f64; 4],
        step: &[f64; 4],
        out: &mut [f32],
    ) -> Result<(), WnStatus>;
    /// The core's `Seamless` texture of `sizes.len()` (1 to `D`) axes from `origin`: plain
    /// noise for `Eval::Plain`, multiband for `Eval::Multiband` (its `log2_width` unused: the
    /// texel's width culls), filled into `out` (exactly the product of `sizes`).
    fn fill_seamless(
        &self,
        eval: &Eval,
        origin: &[f64; 4],
        sizes: &[usize],
        out: &mut [f32],
    ) -> Result<(), WnStatus>;
}

impl<const N: usize, const D: usize> Kernel for Tile<Box<[f32]>, N, D> {
    fn coefficients(&self) -> &[f32] {
        Tile::coefficients(self)
    }

    fn variances(&self) -> (f32, f32) {
        (self.variance(), self.projected_variance())
    }

    fn value(&self, eval: &Eval, p: &[f64; 4]) -> Result<f32, WnStatus> {
        let p: [f64; D] = core::array::from_fn(|a| p[a]);
        let mut out = [0.0f32];
        self.fill(&[p][..], &eval.to_core::<D>(), &mut out)?;
        Ok(out[0])
    }

    fn gradient(&self, p: &[f64; 4], grad: &mut [f32; 4]) -> f32 {
        let p: [f64; D] = core::array::from_fn(|a| p[a]);
        let (value, g) = self.sample_with_gradient(p);
        grad[..D].copy_from_slice(&g);
        value
    }

    fn multiband_gradient(
        &self,
        bands: &wavelet_noise::Bands<WN_MAX_BANDS>,
        log2_width: f32,
        p: &[f64; 4],
        grad: &mut [f32; 4],
    ) -> f32 {
        let p: [f64; D] = core::array::from_fn(|a| p[a]);
        let (value, g) = self.multiband_with_gradient(p, bands, log2_width);
        grad[..D].copy_from_slice(&g);
        value
    }

    fn curl(
        &self,
        p: &[f64; 4],
        footprint: Option<(&Footprint<3>, &FootprintBands<WN_MAX_BANDS>)>,
    ) -> Result<[f32; 3], WnStatus> {
        // Curl is defined on 3D tiles only; this instantiation is one exactly when `D` is 3.
        let tile = (self as &dyn core::any::Any)
            .downcast_ref::<Tile<Box<[f32]>, N, 3>>()
            .ok_or(WnStatus::WnErrDimension)?;
        let p = [p[0], p[1], p[2]];
        Ok(match footprint {
            None => tile.curl(p),
            Some((footprint, bands)) => tile.curl_footprint(p, footprint, bands),
        })
    }

    fn fill_row(
        &self,
        eval: &Eval,
        origin: &[f64; 4],
        step: &[f64; 4],
        out: &mut [f32],
    ) -> Result<(), WnStatus> {
        // Point i of the row is origin[a] + (i as f64) * step[a], one product and one sum per
        // coordinate, exactly as `Grid::point` computes it.
        let origin: [f64; D] = core::array::from_fn(|a| origin[a]);
        let step: [f64; D] = core::array::from_fn(|a| step[a]);
        // `out` holds the points' floats: one each, or `D + 1` in a gradient mode.
        let grid = Grid::row(origin, step, out.len() / eval.floats_per_point(D));
        self.fill(&grid, &eval.to_core::<D>(), out)?;
        Ok(())
    }

    fn fill_seamless(
        &self,
        eval: &Eval,
        origin: &[f64; 4],
        sizes: &[usize],
        out: &mut [f32],
    ) -> Result<(), WnStatus> {
        match *sizes {
            [a] => seamless(self, eval, origin, [a], out),
            [a, b] => seamless(self, eval, origin, [a, b], out),
            [a, b, c] => seamless(self, eval, origin, [a, b, c], out),
            [a, b, c, d] => seamless(self, eval, origin, [a, b, c, d], out),
            _ => Err(WnStatus::WnErrSize),
        }
    }
}

/// [`Kernel::fill_seamless`] with `G` axes.
fn seamless<const N: usize, const D: usize, const G: usize>(
    tile: &Tile<Box<[f32]>, N, D>,
    eval: &Eval,
    origin: &[f64; 4],
    sizes: [usize; G],
    out: &mut [f32],
) -> Result<(), WnStatus> {
    let origin: [f64; D] = core::array::from_fn(|a| origin[a]);
    match eval {
        Eval::Plain => {
            let texture = Seamless::plain(tile, origin, sizes)?;
            tile.fill(texture.grid(), &texture.eval(), out)?;
        }
        Eval::Multiband { bands, .. } => {
            let texture = Seamless::multiband(tile, bands, origin, sizes)?;
            tile.fill(texture.grid(), &texture.eval(), out)?;
        }
        _ => return Err(WnStatus::WnErrUnsupported),
    }
    Ok(())
}
