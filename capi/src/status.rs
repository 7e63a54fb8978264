//! Status codes, and the guard that keeps panics on the Rust side of the boundary.

use std::panic::{catch_unwind, AssertUnwindSafe};

use wavelet_noise::Error;

/// The result of every fallible call. `WN_OK` is zero; every error is positive. On an error the
/// call's outputs are left unwritten (except `wn_tile_new*`, which set `*out` to NULL), and
/// after `WN_ERR_PANIC` they are unspecified.
// The variant names carry the `Wn` prefix so that cbindgen's ScreamingSnakeCase rename gives the
// C names `WN_OK`, `WN_ERR_NULL`, … (a per-variant rename does not exist in cbindgen).
#[allow(clippy::enum_variant_names)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WnStatus {
    /// Success.
    WnOk = 0,
    /// A required pointer argument is NULL.
    WnErrNull = 1,
    /// A length does not match: a buffer is not `n^d` long, a band count exceeds
    /// `WN_MAX_BANDS`, a plane's row stride is smaller than its width, or a size overflows.
    WnErrSize = 2,
    /// The `(n, d)` pair is not one of the supported tile sizes (see `wn_tile_len`), or an
    /// evaluation mode is unknown.
    WnErrUnsupported = 3,
    /// A band weight is NaN or infinite.
    WnErrWeight = 4,
    /// A band's frequency exponent `first_band + b + 1` leaves `-1000..=1000`.
    WnErrBandRange = 5,
    /// A panic inside the library was caught before it reached the caller (a bug: please
    /// report it). The call's outputs are unspecified.
    WnErrPanic = 6,
    /// A coefficient passed to `wn_tile_new` is NaN, infinite or larger in magnitude than
    /// `1e30`.
    WnErrCoefficient = 7,
    /// The point's dimension differs from the tile's, or a projected evaluation was asked of a
    /// tile that is not 3D.
    WnErrDimension = 8,
    /// A pointer is not aligned for its type.
    WnErrAlign = 9,
    /// The coefficient copy of a new tile could not be allocated.
    WnErrAlloc = 10,
    /// The core reported an error this version of the C API does not know.
    WnErrInternal = 11,
}

/// Every status, in code order (for tests and `wn_status_message`).
pub const ALL_STATUSES: [WnStatus; 12] = [
    WnStatus::WnOk,
    WnStatus::WnErrNull,
    WnStatus::WnErrSize,
    WnStatus::WnErrUnsupported,
    WnStatus::WnErrWeight,
    WnStatus::WnErrBandRange,
    WnStatus::WnErrPanic,
    WnStatus::WnErrCoefficient,
    WnStatus::WnErrDimension,
    WnStatus::WnErrAlign,
    WnStatus::WnErrAlloc,
    WnStatus::WnErrInternal,
];

impl WnStatus {
    /// A NUL-terminated, static description of the status.
    pub const fn message(self) -> &'static core::ffi::CStr {
        match self {
            WnStatus::WnOk => c"ok",
            WnStatus::WnErrNull => c"a required pointer argument is NULL",
            WnStatus::WnErrSize => c"a length or count does not match what the call needs",
            WnStatus::WnErrUnsupported => c"unsupported tile size (n, d) or evaluation mode",
            WnStatus::WnErrWeight => c"a band weight is NaN or infinite",
            WnStatus::WnErrBandRange => c"a band exponent leaves the supported range -1000..=1000",
            WnStatus::WnErrPanic => c"internal panic caught at the C boundary (a bug)",
            WnStatus::WnErrCoefficient => {
                c"a coefficient is NaN, infinite or larger in magnitude than 1e30"
            }
            WnStatus::WnErrDimension => {
                c"the point's dimension does not match the tile, or projection needs a 3D tile"
            }
            WnStatus::WnErrAlign => c"a pointer is not aligned for its type",
            WnStatus::WnErrAlloc => c"the tile's coefficients could not be allocated",
            WnStatus::WnErrInternal => c"the core reported an error unknown to the C API",
        }
    }

    /// The status with code `code`, if there is one.
    pub fn from_code(code: i32) -> Option<WnStatus> {
        ALL_STATUSES.iter().copied().find(|s| *s as i32 == code)
    }
}

impl From<Error> for WnStatus {
    fn from(e: Error) -> Self {
        match e {
            Error::BufferLength { .. } => WnStatus::WnErrSize,
            Error::InvalidCoefficient { .. } => WnStatus::WnErrCoefficient,
            Error::NonFiniteWeight { .. } => WnStatus::WnErrWeight,
            Error::BandOutOfRange { .. } => WnStatus::WnErrBandRange,
            Error::NotThreeDimensional { .. } => WnStatus::WnErrDimension,
            Error::FillLength { .. } | Error::PerPointLength { .. } => WnStatus::WnErrSize,
            Error::SeamlessShape { .. } | Error::NonFiniteOrigin { .. } => WnStatus::WnErrSize,
            Error::SeamlessDecorrelation => WnStatus::WnErrUnsupported,
            _ => WnStatus::WnErrInternal,
        }
    }
}

/// Run `body`, turning its `Err` into the status and a panic into [`WnStatus::WnErrPanic`].
///
/// Every `extern "C"` function runs its body through this, so no panic unwinds into C (since
/// Rust 1.81 an unwind escaping an `extern "C"` function would abort the process instead, but a
/// status is the better answer for a plugin host). The payload is dropped inside a second
/// guard: a payload whose destructor panics must not escape either.
pub fn guard(body: impl FnOnce() -> Result<(), WnStatus>) -> WnStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => WnStatus::WnOk,
        Ok(Err(status)) => status,
        Err(payload) => {
            let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
            WnStatus::WnErrPanic
        }
    }
}

/// [`guard`] for the calls that return nothing (`wn_tile_free`): a panic is swallowed.
pub fn guard_void(body: impl FnOnce()) {
    let _ = guard(|| {
        body();
        Ok(())
    });
}
