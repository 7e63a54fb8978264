//! The C ABI of `wavelet-noise` (Cook & DeRose 2005 wavelet noise) for engine plugins.
//!
//! Build the static library with `cargo build --release` in `capi/`, include
//! `capi/include/wavelet_noise.h` (generated from this crate by cbindgen) and link
//! `target/release/libwavelet_noise_capi.a -lm -lpthread -ldl`. `docs/capi.md` at the
//! repository root has the whole contract and a C example.
//!
//! Every function returns a [`WnStatus`] (except `wn_tile_free` and `wn_status_message`),
//! checks its pointers for NULL and alignment and its sizes before it reads or writes, and runs
//! its body under `catch_unwind`, so no panic crosses into C (`WN_ERR_PANIC` instead). Values
//! are the core's, bit for bit: the same `(n, d, seed)` gives the same tile on every platform,
//! and a sample here equals `Tile::sample` of the same point in Rust.
//!
//! Pointer contract, for every function: pointer arguments must be non-NULL (except where a
//! function says otherwise), aligned, and valid for the number of values the function names;
//! an output must not overlap an input array or the tile's coefficients. A `WnTile` is
//! immutable once created: any number of threads may evaluate one tile at the same time;
//! `wn_tile_free` must not race with other uses of the same tile.
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(missing_docs)]

#[macro_use]
mod kernel;
mod eval;
mod ptr;
mod status;

/// The library's internal conversions and guards, for its integration tests
/// (`tests/internals.rs`): neither part of the C API nor a Rust API.
#[doc(hidden)]
pub mod internals {
    pub use crate::eval::{footprint_log2, footprint_width, padded_bands};
    pub use crate::kernel::{generate_into, is_supported, tile_len};
    pub use crate::status::{guard, ALL_STATUSES};
}

use core::ffi::c_char;
use core::ptr::null_mut;

use wavelet_noise::Decorrelation;

pub use eval::{
    WnEval, WN_DECORRELATION_APERIODIC, WN_DECORRELATION_OFFSETS, WN_DECORRELATION_ROTATIONS,
    WN_EVAL_MULTIBAND, WN_EVAL_MULTIBAND_GRADIENT, WN_EVAL_MULTIBAND_PROJECTED,
    WN_EVAL_MULTIBAND_PROJECTED_GRADIENT, WN_EVAL_PLAIN, WN_EVAL_PLAIN_GRADIENT, WN_EVAL_PROJECTED,
    WN_MAX_BANDS,
};
pub use kernel::{WN_MAX_N_1D, WN_MAX_N_2D, WN_MAX_N_3D, WN_MAX_N_4D, WN_MIN_N};
pub use status::WnStatus;

use eval::Eval;
use status::guard;

use kernel::Kernel;
use ptr::{Out, OutArray};
use status::guard_void;

/// An immutable noise tile owned by the library: its own copy of the `n^d` coefficients and
/// their variances. Created by `wn_tile_new` or `wn_tile_new_generated`, released by
/// `wn_tile_free`.
pub struct WnTile {
    n: u32,
    d: u32,
    kernel: Box<dyn Kernel>,
}

impl WnTile {
    /// `WN_ERR_DIMENSION` unless a point of `dims` coordinates fits this tile.
    fn check_dims(&self, dims: usize) -> Result<(), WnStatus> {
        if dims == self.d as usize {
            Ok(())
        } else {
            Err(WnStatus::WnErrDimension)
        }
    }

    /// `WN_ERR_DIMENSION` unless this is a 3D tile.
    fn check_3d(&self) -> Result<(), WnStatus> {
        self.check_dims(3)
    }
}

/// Allocate `len` floats without aborting on failure: `WN_ERR_ALLOC` instead.
fn allocate(len: usize) -> Result<Vec<f32>, WnStatus> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| WnStatus::WnErrAlloc)?;
    Ok(v)
}

/// Box a kernel as a handle for C.
fn into_handle(n: u32, d: u32, kernel: Box<dyn Kernel>) -> *mut WnTile {
    Box::into_raw(Box::new(WnTile { n, d, kernel }))
}

// ---------------------------------------------------------------------------------------------
// Status

/// A static, NUL-terminated description of `status` (any integer: unknown codes get
/// "unknown status"). Never NULL; the caller must not free it.
#[no_mangle]
pub extern "C" fn wn_status_message(status: i32) -> *const c_char {
    let mut message = c"unknown status".as_ptr();
    guard_void(|| {
        if let Some(s) = WnStatus::from_code(status) {
            message = s.message().as_ptr();
        }
    });
    message
}

// ---------------------------------------------------------------------------------------------
// Tiles

/// Store `n^d` in `*len` if `(n, d)` is a supported tile size.
///
/// Supported: `n` a power of two from `WN_MIN_N` (4) to `WN_MAX_N_1D` (4096), `WN_MAX_N_2D`
/// (1024), `WN_MAX_N_3D` (128) or `WN_MAX_N_4D` (32) for `d` = 1, 2, 3, 4.
///
/// Errors: `WN_ERR_NULL`, `WN_ERR_ALIGN`, `WN_ERR_UNSUPPORTED`.
///
/// # Safety
/// `len` must be valid for writing one `size_t`.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_len(n: u32, d: u32, len: *mut usize) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees `len` is writable.
        let len = unsafe { Out::new(len) }?;
        len.write(kernel::tile_len(n, d)?);
        Ok(())
    })
}

/// Fill `buf` (`len` floats, exactly `n^d`) with the tile of size `(n, d)` for `seed`: the
/// same bits as `Tile::<_, n, d>::generate(buf, seed)` in Rust, on every platform, whatever
/// `buf` held. Coefficient `(x0, x1, ...)` is at index `x0 + n*(x1 + n*(x2 + ...))`. Needs no
/// memory beyond `buf` and O(n) stack.
///
/// Errors, in the order checked: `WN_ERR_NULL`, `WN_ERR_ALIGN`, `WN_ERR_UNSUPPORTED`,
/// `WN_ERR_SIZE` (`len != n^d`). Nothing is written on an error.
///
/// # Safety
/// `buf` must be valid for reading and writing `len` floats.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_generate(
    buf: *mut f32,
    len: usize,
    n: u32,
    d: u32,
    seed: u64,
) -> WnStatus {
    guard(|| {
        ptr::check(buf.cast_const())?;
        let expected = kernel::tile_len(n, d)?;
        if len != expected {
            return Err(WnStatus::WnErrSize);
        }
        // SAFETY: the caller guarantees `len` writable floats at `buf`.
        let buf = unsafe { ptr::slice_mut(buf, len) }?;
        kernel::generate_into(buf, n, d, seed)
    })
}

/// Create a tile from `len` (exactly `n^d`) coefficients, e.g. a tile loaded from disk. The
/// coefficients are copied: the caller may free or change `coeffs` as soon as this returns.
/// The variances that normalise multiband noise are computed from the data.
///
/// On success `*out` is the new tile (free it with `wn_tile_free`); on any error after `out`
/// was checked, `*out` is NULL.
///
/// Errors, in the order checked: `WN_ERR_NULL`, `WN_ERR_ALIGN` (`out`, then `coeffs`),
/// `WN_ERR_UNSUPPORTED`, `WN_ERR_SIZE` (`len != n^d`), `WN_ERR_ALLOC`, `WN_ERR_COEFFICIENT`
/// (a NaN, infinite or larger than 1e30 value).
///
/// # Safety
/// `coeffs` must be valid for reading `len` floats, `out` for writing one pointer.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_new(
    coeffs: *const f32,
    len: usize,
    n: u32,
    d: u32,
    out: *mut *mut WnTile,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees `out` is writable.
        let out = unsafe { Out::new(out) }?;
        out.write(null_mut());
        ptr::check(coeffs)?;
        let expected = kernel::tile_len(n, d)?;
        if len != expected {
            return Err(WnStatus::WnErrSize);
        }
        // SAFETY: the caller guarantees `len` readable floats at `coeffs`.
        let coeffs = unsafe { ptr::slice(coeffs, len) }?;
        let mut storage = allocate(len)?;
        storage.extend_from_slice(coeffs);
        let kernel = kernel::new_kernel(storage.into_boxed_slice(), n, d, None)?;
        out.write(into_handle(n, d, kernel));
        Ok(())
    })
}

/// Create the tile `(n, d, seed)` in memory the library allocates: the tile
/// `wn_tile_generate` would write, as a handle. `*out` as for `wn_tile_new`.
///
/// Errors: `WN_ERR_NULL`, `WN_ERR_ALIGN`, `WN_ERR_UNSUPPORTED`, `WN_ERR_ALLOC`.
///
/// # Safety
/// `out` must be valid for writing one pointer.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_new_generated(
    n: u32,
    d: u32,
    seed: u64,
    out: *mut *mut WnTile,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees `out` is writable.
        let out = unsafe { Out::new(out) }?;
        out.write(null_mut());
        let len = kernel::tile_len(n, d)?;
        let mut storage = allocate(len)?;
        storage.resize(len, 0.0);
        let kernel = kernel::new_kernel(storage.into_boxed_slice(), n, d, Some(seed))?;
        out.write(into_handle(n, d, kernel));
        Ok(())
    })
}

/// Release a tile. NULL is ignored. The tile must not be used afterwards, nor freed twice.
///
/// # Safety
/// `tile` must be NULL or a tile from `wn_tile_new*` that has not been freed, with no call on
/// it running in another thread.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_free(tile: *mut WnTile) {
    guard_void(|| {
        if !tile.is_null() {
            // SAFETY: the caller guarantees `tile` came from `Box::into_raw` in `into_handle`
            // and is released only here, once.
            drop(unsafe { Box::from_raw(tile) });
        }
    })
}

/// Store the tile's size in `*n` and dimension in `*d`.
///
/// Errors: `WN_ERR_NULL`, `WN_ERR_ALIGN`.
///
/// # Safety
/// `tile` must be a live tile; `n` and `d` must be valid for writing one `uint32_t` each.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_info(tile: *const WnTile, n: *mut u32, d: *mut u32) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile and writable outputs.
        let (tile, n, d) = unsafe { (ptr::reference(tile)?, Out::new(n)?, Out::new(d)?) };
        n.write(tile.n);
        d.write(tile.d);
        Ok(())
    })
}

/// Store the tile's single-band variances: `*plain` is the exact mean of the squared plain
/// noise (about 0.19 for n = 32, d = 3), `*projected` the estimated mean of the squared
/// projected noise (3D tiles; 0 otherwise). Multiband noise divides by their square roots.
///
/// Errors: `WN_ERR_NULL`, `WN_ERR_ALIGN`.
///
/// # Safety
/// `tile` must be a live tile; `plain` and `projected` must be valid for writing one float.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_variance(
    tile: *const WnTile,
    plain: *mut f32,
    projected: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile and writable outputs.
        let (tile, plain, projected) = unsafe {
            (
                ptr::reference(tile)?,
                Out::new(plain)?,
                Out::new(projected)?,
            )
        };
        let (v, p) = tile.kernel.variances();
        plain.write(v);
        projected.write(p);
        Ok(())
    })
}

/// Store a pointer to the tile's `n^d` coefficients (axis 0 fastest) in `*data` and their
/// count in `*len`, e.g. to upload them as a texture. The memory belongs to the tile: it stays
/// valid and unchanged until `wn_tile_free`, and must not be written.
///
/// Errors: `WN_ERR_NULL`, `WN_ERR_ALIGN`.
///
/// # Safety
/// `tile` must be a live tile; `data` and `len` must be valid for writing one pointer and one
/// `size_t`.
#[no_mangle]
pub unsafe extern "C" fn wn_tile_coefficients(
    tile: *const WnTile,
    data: *mut *const f32,
    len: *mut usize,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile and writable outputs.
        let (tile, data, len) = unsafe { (ptr::reference(tile)?, Out::new(data)?, Out::new(len)?) };
        let c = tile.kernel.coefficients();
        data.write(c.as_ptr());
        len.write(c.len());
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// Evaluation at one point
//
// Every single-point call checks, in this order: its pointers in argument order (NULL, then
// alignment), the point's dimension, then the band parameters; only then does it read the
// point and write its outputs.

/// The plain noise at `p` (`dims` coordinates, equal to the tile's `d`): the quadratic
/// B-spline through the coefficients, periodic with period `n`. `p` is reduced modulo `n`
/// exactly, so far points keep full precision. A NaN or infinite coordinate gives 0. `float`
/// coordinates converted to `double` give the same value as Rust's `f32` points.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `out`), `WN_ERR_DIMENSION`
/// (`dims != d`).
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading `dims` doubles, `out` for writing one
/// float.
#[no_mangle]
pub unsafe extern "C" fn wn_sample(
    tile: *const WnTile,
    p: *const f64,
    dims: usize,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile and a writable `out`.
        let (tile, out) = unsafe { (ptr::reference(tile)?, Out::new(out)?) };
        ptr::check(p)?;
        tile.check_dims(dims)?;
        // SAFETY: the caller guarantees `dims` readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, dims) }?;
        out.write(tile.kernel.value(&Eval::Plain, &p)?);
        Ok(())
    })
}

/// The plain noise at `p` in `*value` and its analytic gradient (per unit of `p`) in
/// `gradient[0..dims]`. A NaN or infinite coordinate gives 0 and a zero gradient.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `value`, `gradient`),
/// `WN_ERR_DIMENSION` (`dims != d`).
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading `dims` doubles, `value` for writing one
/// float and `gradient` for writing `dims` floats.
#[no_mangle]
pub unsafe extern "C" fn wn_sample_gradient(
    tile: *const WnTile,
    p: *const f64,
    dims: usize,
    value: *mut f32,
    gradient: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        // SAFETY: the caller guarantees one writable float at `value` and `dims` at `gradient`.
        let (value, gradient) = unsafe { (Out::new(value)?, OutArray::new(gradient, dims)?) };
        tile.check_dims(dims)?;
        // SAFETY: the caller guarantees `dims` readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, dims) }?;
        let mut g = [0.0f32; 4];
        let v = tile.kernel.gradient(&p, &mut g);
        gradient.write(&g[..dims]);
        value.write(v);
        Ok(())
    })
}

/// Projected noise at `p` (3 doubles) on a surface with normal `normal` (3 floats, any
/// length): the 3D noise integrated along the normal, which keeps a 2D view of it
/// band-limited. A zero or NaN normal, or a NaN or infinite coordinate, gives 0. 3D tiles only.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `normal`, `out`), `WN_ERR_DIMENSION`
/// (the tile is not 3D).
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading 3 doubles, `normal` for reading 3 floats,
/// `out` for writing one float.
#[no_mangle]
pub unsafe extern "C" fn wn_sample_projected(
    tile: *const WnTile,
    p: *const f64,
    normal: *const f32,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        ptr::check(normal)?;
        // SAFETY: the caller guarantees a writable `out`.
        let out = unsafe { Out::new(out) }?;
        tile.check_3d()?;
        // SAFETY: the caller guarantees 3 readable doubles at `p` and 3 floats at `normal`.
        let (p, normal) = unsafe { (ptr::read_point(p, 3)?, ptr::read_array(normal)?) };
        out.write(tile.kernel.value(&Eval::Projected { normal }, &p)?);
        Ok(())
    })
}

/// Multiband noise at `p`: `sum_b w_b * fade_b * noise(p * 2^(first_band + b + 1) + o_b)` for
/// the `count` weights (at most `WN_MAX_BANDS`), normalised by the tile's plain variance so
/// that the output has variance 1 when nothing is culled. `o_b` is a fixed offset per band.
///
/// `footprint` is the width of the pixel's footprint in units of `p` (isotropic). With
/// `log2_width = log2(footprint)`, band `b` keeps the fraction `clamp(-(log2_width + first_band + b), 0, 1)` of
/// its weight, so a band fades out continuously where it would alias, and fully culled bands
/// cost nothing. A footprint `<= 0` or NaN culls nothing (an unfiltered lookup); an infinite
/// footprint culls everything (0). Culled bands still count in the normalisation, so distant
/// surfaces fade to the mean as a filtered texture would. The result equals Rust's
/// `Tile::multiband(p, &Bands::<count>::new(first_band, weights)?, log2_width)` bit for bit.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `weights` unless `count` is 0, `out`),
/// `WN_ERR_DIMENSION` (`dims != d`), `WN_ERR_SIZE` (`count > WN_MAX_BANDS`), `WN_ERR_WEIGHT`
/// (a NaN or infinite weight), `WN_ERR_BAND_RANGE` (an exponent `first_band + b + 1` outside
/// -1000..=1000).
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading `dims` doubles, `weights` for reading
/// `count` floats (it may be NULL if `count` is 0), `out` for writing one float.
#[no_mangle]
pub unsafe extern "C" fn wn_multiband(
    tile: *const WnTile,
    p: *const f64,
    dims: usize,
    first_band: i32,
    weights: *const f32,
    count: usize,
    footprint: f64,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        if count > 0 {
            ptr::check(weights)?;
        }
        // SAFETY: the caller guarantees a writable `out`.
        let out = unsafe { Out::new(out) }?;
        tile.check_dims(dims)?;
        // SAFETY: the caller guarantees `count` readable floats at `weights`.
        let (bands, log2_width) = unsafe { Eval::bands(first_band, weights, count, footprint) }?;
        // SAFETY: the caller guarantees `dims` readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, dims) }?;
        out.write(
            tile.kernel
                .value(&Eval::Multiband { bands, log2_width }, &p)?,
        );
        Ok(())
    })
}

/// Multiband noise at `p` in `*value`, as `wn_multiband` computes it (the same bits), and in
/// `gradient[0..dims]` its gradient per unit of `p`: the exact gradient of the faded band sum,
/// culled and faded by `footprint` as the value is (each band's gradient times its
/// `2^(first_band + b + 1)`). Equals Rust's `Tile::multiband_with_gradient` bit for bit. A
/// gradient component beyond the `f32` range saturates to `±FLT_MAX`; a NaN or infinite
/// coordinate gives 0 and a zero gradient.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `weights` unless `count` is 0,
/// `value`, `gradient`), then as `wn_multiband`.
///
/// # Safety
/// As `wn_multiband`, with `value` valid for writing one float and `gradient` for writing
/// `dims` floats.
#[no_mangle]
pub unsafe extern "C" fn wn_multiband_gradient(
    tile: *const WnTile,
    p: *const f64,
    dims: usize,
    first_band: i32,
    weights: *const f32,
    count: usize,
    footprint: f64,
    value: *mut f32,
    gradient: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        if count > 0 {
            ptr::check(weights)?;
        }
        // SAFETY: the caller guarantees one writable float at `value` and `dims` at `gradient`.
        let (value, gradient) = unsafe { (Out::new(value)?, OutArray::new(gradient, dims)?) };
        tile.check_dims(dims)?;
        // SAFETY: the caller guarantees `count` readable floats at `weights`.
        let (bands, log2_width) = unsafe { Eval::bands(first_band, weights, count, footprint) }?;
        // SAFETY: the caller guarantees `dims` readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, dims) }?;
        let mut g = [0.0f32; 4];
        let v = tile
            .kernel
            .multiband_gradient(&bands, log2_width, &p, &mut g);
        gradient.write(&g[..dims]);
        value.write(v);
        Ok(())
    })
}

/// Multiband projected noise: `wn_multiband` with every band evaluated as by
/// `wn_sample_projected` (normal `normal`, 3 floats), normalised by the tile's projected
/// variance. 3D tiles only; `p` has 3 coordinates.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `normal`, `weights` unless `count` is
/// 0, `out`), `WN_ERR_DIMENSION` (the tile is not 3D), then as `wn_multiband`.
///
/// # Safety
/// As `wn_multiband` with `dims` = 3, and `normal` valid for reading 3 floats.
#[no_mangle]
pub unsafe extern "C" fn wn_multiband_projected(
    tile: *const WnTile,
    p: *const f64,
    normal: *const f32,
    first_band: i32,
    weights: *const f32,
    count: usize,
    footprint: f64,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        ptr::check(normal)?;
        if count > 0 {
            ptr::check(weights)?;
        }
        // SAFETY: the caller guarantees a writable `out`.
        let out = unsafe { Out::new(out) }?;
        tile.check_3d()?;
        // SAFETY: the caller guarantees `count` readable floats at `weights`.
        let (bands, log2_width) = unsafe { Eval::bands(first_band, weights, count, footprint) }?;
        // SAFETY: the caller guarantees 3 readable doubles at `p` and 3 floats at `normal`.
        let (p, normal) = unsafe { (ptr::read_point(p, 3)?, ptr::read_array(normal)?) };
        out.write(tile.kernel.value(
            &Eval::MultibandProjected {
                normal,
                bands,
                log2_width,
            },
            &p,
        )?);
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// Curl and time: the particle-system calls

/// Curl noise at `p` (3 doubles) into `out[0..3]`: the curl of the vector potential whose
/// components are the noise at `p + curl_offset(n, c)` (`c` = 0, 1, 2), from analytic gradients,
/// per unit of `p`. The field is divergence-free by construction; advect particles with it.
/// A NaN or infinite coordinate gives zero. Equal to Rust's `Tile::curl(p)` bit for bit.
/// 3D tiles only.
///
/// Errors: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `out`), `WN_ERR_DIMENSION` (the tile
/// is not 3D). Nothing is written on an error.
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading 3 doubles, `out` for writing 3 floats.
#[no_mangle]
pub unsafe extern "C" fn wn_curl(tile: *const WnTile, p: *const f64, out: *mut f32) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        // SAFETY: the caller guarantees 3 writable floats at `out`.
        let out = unsafe { OutArray::new(out, 3) }?;
        tile.check_3d()?;
        // SAFETY: the caller guarantees 3 readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, 3) }?;
        out.write(&tile.kernel.curl(&p, None)?);
        Ok(())
    })
}

/// Multiband curl noise at `p` (3 doubles) into `out[0..3]`, filtered by a footprint: the curl
/// of the potential whose components are multiband noise (`first_band`, the `count` weights,
/// at most `WN_MAX_BANDS`), each band culled and faded by the footprint, only the visible bands
/// evaluated. `footprint` is the width of a particle's cell (or a pixel) in units of `p`,
/// rounded to `float` (the core's `Footprint::Width`); a width `<= 0` or NaN culls nothing, an
/// infinite one culls everything (zero flow). Bands fade with the core's default window for
/// footprints, `FadeWindow::WIDE` (`-1..1` in `log2_width + first_band + b`; `wn_multiband` uses the
/// paper's `-1..0`). Band `b` contributes in proportion to `w_b * 2^(first_band + b + 1)`: use
/// weights falling faster than `2^-b` for a flow dominated by its large eddies. Always finite.
///
/// Equal bit for bit to Rust's `Tile::curl_footprint(p, &Footprint::Width((float)footprint),
/// &FootprintBands::new(Bands::<count>::new(first_band, weights)?))` (a width `<= 0` or NaN as
/// `Footprint::Width(0.0)`).
///
/// Errors, in the order checked: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `weights` unless
/// `count` is 0, `out`), `WN_ERR_DIMENSION` (the tile is not 3D), `WN_ERR_SIZE`
/// (`count > WN_MAX_BANDS`), `WN_ERR_WEIGHT`, `WN_ERR_BAND_RANGE` (as `wn_multiband`). Nothing
/// is written on an error.
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading 3 doubles, `weights` for reading `count`
/// floats (it may be NULL if `count` is 0), `out` for writing 3 floats.
#[no_mangle]
pub unsafe extern "C" fn wn_curl_footprint(
    tile: *const WnTile,
    p: *const f64,
    first_band: i32,
    weights: *const f32,
    count: usize,
    footprint: f64,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        if count > 0 {
            ptr::check(weights)?;
        }
        // SAFETY: the caller guarantees 3 writable floats at `out`.
        let out = unsafe { OutArray::new(out, 3) }?;
        tile.check_3d()?;
        // SAFETY: the caller guarantees `count` readable floats at `weights`.
        let (bands, footprint) =
            unsafe { eval::footprint_bands(first_band, weights, count, footprint) }?;
        // SAFETY: the caller guarantees 3 readable doubles at `p`.
        let p = unsafe { ptr::read_point(p, 3) }?;
        out.write(&tile.kernel.curl(&p, Some((&footprint, &bands)))?);
        Ok(())
    })
}

/// Time-varying multiband noise for a 4D tile: the noise at the point `(p[0], p[1], p[2],
/// time)`, culled by the spatial footprint. Every band scales time as it scales space, so fine
/// bands change faster, as small eddies do. `first_band`, `weights`, `count` and `footprint` as
/// `wn_curl_footprint` (the width rounded to `float`, the default window `FadeWindow::WIDE`):
/// the footprint is spatial, since a pixel or particle cell says nothing about time.
///
/// Equal bit for bit to Rust's `Tile::<_, n, 4>::multiband([p[0], p[1], p[2], time],
/// &FootprintBands::new(Bands::<count>::new(first_band, weights)?),
/// Footprint::<3>::Width((float)footprint).log2_width())`. A NaN or infinite coordinate or
/// time gives 0.
///
/// Errors, in the order checked: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `p`, `weights` unless
/// `count` is 0, `out`), `WN_ERR_DIMENSION` (the tile is not 4D), then the band errors of
/// `wn_curl_footprint`. Nothing is written on an error.
///
/// # Safety
/// `tile` must be a live tile, `p` valid for reading 3 doubles, `weights` for reading `count`
/// floats (it may be NULL if `count` is 0), `out` for writing one float.
#[no_mangle]
pub unsafe extern "C" fn wn_multiband_4d(
    tile: *const WnTile,
    p: *const f64,
    time: f64,
    first_band: i32,
    weights: *const f32,
    count: usize,
    footprint: f64,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile.
        let tile = unsafe { ptr::reference(tile) }?;
        ptr::check(p)?;
        if count > 0 {
            ptr::check(weights)?;
        }
        // SAFETY: the caller guarantees a writable `out`.
        let out = unsafe { Out::new(out) }?;
        tile.check_dims(4)?;
        // SAFETY: the caller guarantees `count` readable floats at `weights`.
        let (bands, footprint) =
            unsafe { eval::footprint_bands(first_band, weights, count, footprint) }?;
        // SAFETY: the caller guarantees 3 readable doubles at `p`.
        let [x, y, z, _] = unsafe { ptr::read_point(p, 3) }?;
        let eval = Eval::FootprintMultiband {
            bands,
            log2_width: footprint.log2_width(),
        };
        out.write(tile.kernel.value(&eval, &[x, y, z, time])?);
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// Fills
//
// A fill evaluates one `WnEval` at a grid of points: each row is the core's batched fill of a
// `Grid::row` (monomorphised per tile size), which reproduces the per-point values bit for bit.

/// What both fills check first, in their documented order (`tile`, `eval`'s alignment, each
/// point pointer, `out`, `dims`, then `eval` itself), and the points they copy.
///
/// # Safety
/// `tile` must be a live tile, `eval` NULL or a readable `WnEval`, and each of `points` valid
/// for reading `dims` doubles.
unsafe fn fill_inputs<'a, const P: usize>(
    tile: *const WnTile,
    eval: *const WnEval,
    points: [*const f64; P],
    dims: usize,
    out: *mut f32,
) -> Result<(&'a WnTile, Eval, [[f64; 4]; P]), WnStatus> {
    // SAFETY: forwarded: the caller guarantees a live tile.
    let tile = unsafe { ptr::reference(tile) }?;
    if !eval.is_null() {
        ptr::check(eval)?;
    }
    for &p in &points {
        ptr::check(p)?;
    }
    ptr::check(out.cast_const())?;
    tile.check_dims(dims)?;
    // SAFETY: forwarded: the caller guarantees `eval` is NULL or a readable `WnEval`.
    let eval = unsafe { Eval::from_ffi(eval, tile.d as usize) }?;
    let mut read = [[0.0f64; 4]; P];
    for (slot, &p) in read.iter_mut().zip(&points) {
        // SAFETY: forwarded: the caller guarantees `dims` readable doubles at `p`.
        *slot = unsafe { ptr::read_point(p, dims) }?;
    }
    Ok((tile, eval, read))
}

/// Fill `out` with `eval` (NULL: plain noise) at the `count` points
/// `p_i[a] = origin[a] + (double)i * step[a]`, `a < dims` (one product and one sum per
/// coordinate, in double: no error accumulates along the row). The values equal those of the
/// single-point calls at the same points. A value mode writes one float per point,
/// `out[0..count]`; a gradient mode (`WN_EVAL_*_GRADIENT`) writes `d + 1` per point,
/// `out[i * (d + 1)]` the value at point `i` and `out[i * (d + 1) + 1 + a]` its derivative along
/// axis `a`, `(d + 1) * count` floats in all.
///
/// Errors, in the order checked: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `eval`'s alignment,
/// `origin`, `step`, `out`), `WN_ERR_DIMENSION` (`dims != d`, or a projected mode on a tile
/// that is not 3D), `WN_ERR_UNSUPPORTED` (an unknown mode or decorrelation, or a decorrelation
/// in a mode without bands), the band errors of `wn_multiband`, `WN_ERR_SIZE` (the output's
/// floats exceed the address space). Nothing is written on an error.
///
/// # Safety
/// `tile` must be a live tile; `eval` NULL or a readable `WnEval` (with `band_count` readable
/// weights in the multiband modes); `origin` and `step` valid for reading `dims` doubles;
/// `out` valid for writing `count` floats (`(d + 1) * count` in a gradient mode) and
/// overlapping none of the inputs.
#[no_mangle]
pub unsafe extern "C" fn wn_fill_row(
    tile: *const WnTile,
    eval: *const WnEval,
    origin: *const f64,
    step: *const f64,
    dims: usize,
    count: usize,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile, `eval` NULL or readable, and `dims`
        // readable doubles at `origin` and `step`; they are copied before `out` is borrowed.
        let (tile, eval, [origin, step]) =
            unsafe { fill_inputs(tile, eval, [origin, step], dims, out) }?;
        let len = count
            .checked_mul(eval.floats_per_point(dims))
            .ok_or(WnStatus::WnErrSize)?;
        // SAFETY: the caller guarantees `count` writable floats per point at `out` (`d + 1`
        // in a gradient mode), overlapping no input.
        let out = unsafe { ptr::slice_mut(out, len) }?;
        tile.kernel.fill_row(&eval, &origin, &step, out)?;
        Ok(())
    })
}

/// Fill a `width` x `height` plane: row `j` (at `out + j * row_stride`, `row_stride` floats
/// apart) is `wn_fill_row` of `width` points from the origin
/// `o_j[a] = origin[a] + (double)j * step_v[a]` with step `step_u`, so `out[j * row_stride + i]`
/// is `eval` at `o_j + (double)i * step_u`. A row holds `width` floats, or `(d + 1) * width` in
/// a gradient mode (point `i` of row `j` at `out[j * row_stride + i * (d + 1)]`, laid out as in
/// `wn_fill_row`), and `row_stride` must be at least that. The floats between rows are not
/// touched, so a plane can fill a sub-rectangle of a larger image.
///
/// Errors: as `wn_fill_row` (`step_v` is checked after `step_u`), and `WN_ERR_SIZE` if
/// `row_stride` is less than a row's floats or the plane's extent overflows. Nothing is written
/// on an error. An empty plane (`width` or `height` 0) is `WN_OK` at once after the pointer,
/// dimension and `eval` checks, whatever the other sizes: a fill's work is bounded by its
/// output.
///
/// # Safety
/// As `wn_fill_row`, with `step_u` and `step_v` valid for reading `dims` doubles and `out`
/// valid for writing the floats of each of the `height` rows.
#[no_mangle]
pub unsafe extern "C" fn wn_fill_plane(
    tile: *const WnTile,
    eval: *const WnEval,
    origin: *const f64,
    step_u: *const f64,
    step_v: *const f64,
    dims: usize,
    width: usize,
    height: usize,
    out: *mut f32,
    row_stride: usize,
) -> WnStatus {
    guard(|| {
        // SAFETY: the caller guarantees a live tile, `eval` NULL or readable, and `dims`
        // readable doubles at each point pointer; they are copied before any output row is
        // borrowed.
        let (tile, eval, [origin, step_u, step_v]) =
            unsafe { fill_inputs(tile, eval, [origin, step_u, step_v], dims, out) }?;
        // The work is bounded by the output: an empty plane has no extent to check and no row
        // to walk, however many rows or however wide a stride it names.
        if width == 0 || height == 0 {
            return Ok(());
        }
        let row_len = width
            .checked_mul(eval.floats_per_point(dims))
            .ok_or(WnStatus::WnErrSize)?;
        if row_stride < row_len {
            return Err(WnStatus::WnErrSize);
        }
        // The last float written is at (height - 1) * row_stride + row_len - 1.
        let extent = match height.checked_sub(1) {
            None => 0,
            Some(last) => last
                .checked_mul(row_stride)
                .and_then(|x| x.checked_add(row_len))
                .ok_or(WnStatus::WnErrSize)?,
        };
        if extent > isize::MAX as usize / core::mem::size_of::<f32>() {
            return Err(WnStatus::WnErrSize);
        }
        for j in 0..height {
            let t = j as f64;
            let row_origin: [f64; 4] = core::array::from_fn(|a| origin[a] + t * step_v[a]);
            // SAFETY: `j * row_stride + row_len <= extent` fits the address space (checked), and
            // the caller guarantees the `row_len` floats of row `j` are writable and overlap no
            // input; rows do not overlap each other because `row_stride >= row_len`.
            let row = unsafe { ptr::slice_mut(out.add(j * row_stride), row_len) }?;
            tile.kernel.fill_row(&eval, &row_origin, &step_u, row)?;
        }
        Ok(())
    })
}

/// Fill a seamless texture: `axes` (1 to `d`) axes of `sizes[0] x sizes[1] x ...` texels that
/// span exactly one period of the noise, so the texture wraps (texel `sizes[g]` along an axis
/// would be texel 0, bit for bit), for any sizes, powers of two or not. Axis `g` of the texture
/// runs along tile axis `g`; the tile's other axes stay at `origin`. `eval` NULL or
/// `WN_EVAL_PLAIN`: plain noise, period `n`; `WN_EVAL_MULTIBAND`: multiband noise, period
/// `n * 2^-(first_band + 1)`, culled by the texel's longer side, `period / min(sizes)`
/// (`eval->footprint` is not used), with offsets (`WN_DECORRELATION_OFFSETS`, the default) on
/// any tile or rotations (`WN_DECORRELATION_ROTATIONS`) on a 1D or 4D tile, where they are the
/// offsets alone: rotated 2D and 3D bands share no period and aperiodic ones have none. Texel `(i, j, ...)` is at `origin + (i * period) / sizes[0]`
/// along axis 0 (and so on) and is written at `out[i + sizes[0] * (j + sizes[1] * ...)]`.
///
/// Errors, in the order checked: `WN_ERR_NULL` / `WN_ERR_ALIGN` (`tile`, `eval`'s alignment,
/// `origin`, `sizes`, `out`), `WN_ERR_DIMENSION` (`dims != d`, or a projected mode on a tile that
/// is not 3D), `WN_ERR_UNSUPPORTED` (an unknown mode or decorrelation), the band errors of
/// `wn_multiband`, `WN_ERR_UNSUPPORTED` (a projected or gradient mode, aperiodic bands, or
/// rotated bands on a 2D or 3D tile), `WN_ERR_SIZE` (`axes` not in `1..=d`, a size of 0 or too
/// large for exact texel positions, a non-finite origin, or the product of the sizes
/// overflowing). Nothing is written on an error.
///
/// # Safety
/// `tile` must be a live tile; `eval` NULL or a readable `WnEval` (with `band_count` readable
/// weights in the multiband mode); `origin` valid for reading `dims` doubles and `sizes` for
/// reading `axes` sizes (at most 4 are read); `out` valid for writing the product of the sizes
/// floats and overlapping none of the inputs.
#[no_mangle]
pub unsafe extern "C" fn wn_fill_seamless(
    tile: *const WnTile,
    eval: *const WnEval,
    origin: *const f64,
    dims: usize,
    sizes: *const usize,
    axes: usize,
    out: *mut f32,
) -> WnStatus {
    guard(|| {
        ptr::check(sizes)?;
        // SAFETY: the caller guarantees a live tile, `eval` NULL or readable, and `dims`
        // readable doubles at `origin`; they are copied before `out` is borrowed.
        let (tile, eval, [origin]) = unsafe { fill_inputs(tile, eval, [origin], dims, out) }?;
        let periodic = match &eval {
            Eval::Plain => true,
            // Rotations turn the bands of 2D and 3D tiles only (elsewhere they are the offsets);
            // the core refuses the others too, but only once the sizes have been checked.
            Eval::Multiband { bands, .. } => match bands.decorrelation() {
                Decorrelation::Offsets => true,
                Decorrelation::Rotations => !matches!(tile.d, 2 | 3),
                _ => false,
            },
            _ => false,
        };
        if !periodic {
            return Err(WnStatus::WnErrUnsupported);
        }
        if axes == 0 || axes > tile.d as usize {
            return Err(WnStatus::WnErrSize);
        }
        // SAFETY: the caller guarantees `axes` readable sizes; `axes <= d <= 4`.
        let sizes = unsafe { ptr::slice(sizes, axes) }?;
        let count = sizes
            .iter()
            .try_fold(1usize, |n, &s| n.checked_mul(s))
            .filter(|&n| n <= isize::MAX as usize / core::mem::size_of::<f32>())
            .ok_or(WnStatus::WnErrSize)?;
        // SAFETY: the caller guarantees `count` writable floats at `out`, overlapping no input.
        let out = unsafe { ptr::slice_mut(out, count) }?;
        tile.kernel.fill_seamless(&eval, &origin, sizes, out)?;
        Ok(())
    })
}
