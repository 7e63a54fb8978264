//! The C entry points called from Rust: every error code, outputs untouched on errors, and the
//! values equal to the core's own (bit for bit) for every band count and evaluation mode.
#![allow(clippy::undocumented_unsafe_blocks)] // every call below passes valid, live pointers

use std::ptr::{null, null_mut};

use wavelet_noise::{Bands, Tile};
use wavelet_noise_capi::*;

use wavelet_noise_testkit::golden;

use golden::fnv1a;

const OK: WnStatus = WnStatus::WnOk;
const SENTINEL: f32 = -12345.0;

struct Handle(*mut WnTile);

impl Handle {
    fn generated(n: u32, d: u32, seed: u64) -> Handle {
        let mut t = null_mut();
        assert_eq!(unsafe { wn_tile_new_generated(n, d, seed, &mut t) }, OK);
        assert!(!t.is_null());
        Handle(t)
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { wn_tile_free(self.0) };
    }
}

fn sample(t: &Handle, p: &[f64]) -> f32 {
    let mut v = SENTINEL;
    assert_eq!(unsafe { wn_sample(t.0, p.as_ptr(), p.len(), &mut v) }, OK);
    v
}

fn multiband(t: &Handle, p: &[f64], first: i32, w: &[f32], footprint: f64) -> (WnStatus, f32) {
    let mut v = SENTINEL;
    let s = unsafe {
        wn_multiband(
            t.0,
            p.as_ptr(),
            p.len(),
            first,
            w.as_ptr(),
            w.len(),
            footprint,
            &mut v,
        )
    };
    (s, v)
}

/// A pointer one byte past an aligned one: misaligned for every type wider than a byte.
fn misaligned<T>(p: *const T) -> *const T {
    p.cast::<u8>().wrapping_add(1).cast()
}

fn misaligned_mut<T>(p: *mut T) -> *mut T {
    p.cast::<u8>().wrapping_add(1).cast()
}

#[test]
fn status_messages() {
    for code in 0..12 {
        let m = unsafe { std::ffi::CStr::from_ptr(wn_status_message(code)) };
        assert!(!m.is_empty());
        assert_eq!(m, WnStatus::from_code(code).unwrap().message());
    }
    for code in [-1, 12, i32::MAX, i32::MIN] {
        let m = unsafe { std::ffi::CStr::from_ptr(wn_status_message(code)) };
        assert_eq!(m.to_str().unwrap(), "unknown status");
    }
}

#[test]
fn tile_len_and_generate_errors() {
    let mut len = 0usize;
    assert_eq!(unsafe { wn_tile_len(16, 3, &mut len) }, OK);
    assert_eq!(len, 4096);
    assert_eq!(
        unsafe { wn_tile_len(16, 3, null_mut()) },
        WnStatus::WnErrNull
    );
    assert_eq!(
        unsafe { wn_tile_len(16, 3, misaligned_mut(&mut len)) },
        WnStatus::WnErrAlign
    );
    for (n, d) in [(6, 2), (2, 1), (256, 3), (64, 4), (8, 0), (8, 5), (8192, 1)] {
        assert_eq!(
            unsafe { wn_tile_len(n, d, &mut len) },
            WnStatus::WnErrUnsupported,
            "({n}, {d})"
        );
    }

    let mut buf = vec![SENTINEL; 65];
    let g = |buf: *mut f32, len, n, d| unsafe { wn_tile_generate(buf, len, n, d, 1) };
    assert_eq!(g(null_mut(), 64, 8, 2), WnStatus::WnErrNull);
    assert_eq!(
        g(misaligned_mut(buf.as_mut_ptr()), 64, 8, 2),
        WnStatus::WnErrAlign
    );
    assert_eq!(g(buf.as_mut_ptr(), 64, 6, 2), WnStatus::WnErrUnsupported);
    assert_eq!(g(buf.as_mut_ptr(), 63, 8, 2), WnStatus::WnErrSize);
    assert_eq!(g(buf.as_mut_ptr(), 65, 8, 2), WnStatus::WnErrSize);
    assert!(buf.iter().all(|&v| v == SENTINEL), "written on an error");
    assert_eq!(g(buf.as_mut_ptr(), 64, 8, 2), OK);
    assert_eq!(buf[64], SENTINEL, "written past len");
    let direct = Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 1).unwrap();
    assert_eq!(&buf[..64], direct.coefficients());
}

/// The pinned tile hashes (testkit/src/golden.rs, `TILE_HASHES`), through the C entry point.
#[test]
fn golden_hashes_through_the_c_entry_point() {
    for g in &golden::TILE_HASHES {
        let (n, d, seed, want) = (g.n as u32, g.d as u32, g.seed, g.hash);
        let len = (n as usize).pow(d);
        let mut buf = vec![f32::NAN; len];
        assert_eq!(
            unsafe { wn_tile_generate(buf.as_mut_ptr(), len, n, d, seed) },
            OK
        );
        assert_eq!(fnv1a(&buf), want, "({n}, {d}, {seed})");
        let t = Handle::generated(n, d, seed);
        let (mut data, mut l) = (null(), 0usize);
        assert_eq!(unsafe { wn_tile_coefficients(t.0, &mut data, &mut l) }, OK);
        let coeffs = unsafe { std::slice::from_raw_parts(data, l) };
        assert_eq!(fnv1a(coeffs), want);
    }
}

#[test]
fn tile_new_errors_and_copy_semantics() {
    let mut buf = vec![0.0f32; 512];
    assert_eq!(
        unsafe { wn_tile_generate(buf.as_mut_ptr(), 512, 8, 3, 9) },
        OK
    );
    let mut t: *mut WnTile = std::ptr::dangling_mut::<WnTile>(); // garbage the call must overwrite
    let new = |c: *const f32, len, n, d, out| unsafe { wn_tile_new(c, len, n, d, out) };
    assert_eq!(
        new(buf.as_ptr(), 512, 8, 3, null_mut()),
        WnStatus::WnErrNull
    );
    assert_eq!(new(null(), 512, 8, 3, &mut t), WnStatus::WnErrNull);
    assert!(t.is_null(), "*out must be NULL after an error");
    t = std::ptr::dangling_mut::<WnTile>();
    assert_eq!(
        new(misaligned(buf.as_ptr()), 512, 8, 3, &mut t),
        WnStatus::WnErrAlign
    );
    assert!(t.is_null());
    assert_eq!(
        new(buf.as_ptr(), 512, 6, 3, &mut t),
        WnStatus::WnErrUnsupported
    );
    assert_eq!(new(buf.as_ptr(), 511, 8, 3, &mut t), WnStatus::WnErrSize);
    for bad in [f32::NAN, f32::INFINITY, -f32::INFINITY, 1.0e31] {
        let mut copy = buf.clone();
        copy[100] = bad;
        t = std::ptr::dangling_mut::<WnTile>();
        assert_eq!(
            new(copy.as_ptr(), 512, 8, 3, &mut t),
            WnStatus::WnErrCoefficient
        );
        assert!(t.is_null());
    }
    assert_eq!(new(buf.as_ptr(), 512, 8, 3, &mut t), OK);
    let t = Handle(t);
    let p = [1.3, 2.7, -4.1];
    let before = sample(&t, &p);
    // The tile holds a copy: changing the caller's buffer changes nothing.
    buf.iter_mut().for_each(|c| *c = 7.0);
    assert_eq!(sample(&t, &p), before);
    let direct = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 9).unwrap();
    assert_eq!(before, direct.sample(p));

    let (mut n, mut d) = (0u32, 0u32);
    assert_eq!(unsafe { wn_tile_info(t.0, &mut n, &mut d) }, OK);
    assert_eq!((n, d), (8, 3));
    assert_eq!(
        unsafe { wn_tile_info(null(), &mut n, &mut d) },
        WnStatus::WnErrNull
    );
    assert_eq!(
        unsafe { wn_tile_info(t.0, null_mut(), &mut d) },
        WnStatus::WnErrNull
    );
    let (mut v, mut pv) = (SENTINEL, SENTINEL);
    assert_eq!(unsafe { wn_tile_variance(t.0, &mut v, &mut pv) }, OK);
    assert_eq!((v, pv), (direct.variance(), direct.projected_variance()));
    assert_eq!(
        unsafe { wn_tile_variance(t.0, &mut v, null_mut()) },
        WnStatus::WnErrNull
    );
    let mut data = null();
    assert_eq!(
        unsafe { wn_tile_coefficients(t.0, &mut data, null_mut()) },
        WnStatus::WnErrNull
    );

    let mut g = null_mut();
    assert_eq!(
        unsafe { wn_tile_new_generated(7, 2, 0, &mut g) },
        WnStatus::WnErrUnsupported
    );
    assert!(g.is_null());
    assert_eq!(
        unsafe { wn_tile_new_generated(8, 2, 0, null_mut()) },
        WnStatus::WnErrNull
    );
    unsafe { wn_tile_free(null_mut()) };
}

#[test]
fn single_point_errors_leave_outputs_alone() {
    let t2 = Handle::generated(16, 2, 3);
    let t3 = Handle::generated(8, 3, 3);
    let p = [0.5f64, 1.5, 2.5, 3.5];
    let normal = [0.0f32, 0.0, 1.0];
    let w = [1.0f32, 0.5];
    let mut out = SENTINEL;
    let mut grad = [SENTINEL; 4];

    let s = |t: *const WnTile, p: *const f64, dims, out: *mut f32| unsafe {
        wn_sample(t, p, dims, out)
    };
    assert_eq!(s(null(), p.as_ptr(), 2, &mut out), WnStatus::WnErrNull);
    assert_eq!(s(t2.0, null(), 2, &mut out), WnStatus::WnErrNull);
    assert_eq!(s(t2.0, p.as_ptr(), 2, null_mut()), WnStatus::WnErrNull);
    assert_eq!(
        s(t2.0, misaligned(p.as_ptr()), 2, &mut out),
        WnStatus::WnErrAlign
    );
    assert_eq!(
        s(t2.0, p.as_ptr(), 2, misaligned_mut(&mut out)),
        WnStatus::WnErrAlign
    );
    for dims in [0, 1, 3, 4, 5, usize::MAX] {
        assert_eq!(
            s(t2.0, p.as_ptr(), dims, &mut out),
            WnStatus::WnErrDimension
        );
    }
    // NULL is reported before the dimension.
    assert_eq!(s(t2.0, null(), 7, &mut out), WnStatus::WnErrNull);
    assert_eq!(out, SENTINEL);

    let gr = |dims, value: *mut f32, g: *mut f32| unsafe {
        wn_sample_gradient(t2.0, p.as_ptr(), dims, value, g)
    };
    assert_eq!(gr(2, null_mut(), grad.as_mut_ptr()), WnStatus::WnErrNull);
    assert_eq!(gr(2, &mut out, null_mut()), WnStatus::WnErrNull);
    assert_eq!(gr(3, &mut out, grad.as_mut_ptr()), WnStatus::WnErrDimension);
    assert_eq!((out, grad), (SENTINEL, [SENTINEL; 4]));
    assert_eq!(gr(2, &mut out, grad.as_mut_ptr()), OK);
    assert_eq!(grad[2..], [SENTINEL; 2], "gradient written past dims");
    out = SENTINEL;

    let pr = |t: *const WnTile, n: *const f32, out: *mut f32| unsafe {
        wn_sample_projected(t, p.as_ptr(), n, out)
    };
    assert_eq!(
        pr(t2.0, normal.as_ptr(), &mut out),
        WnStatus::WnErrDimension
    );
    assert_eq!(pr(t3.0, null(), &mut out), WnStatus::WnErrNull);
    assert_eq!(pr(t3.0, normal.as_ptr(), null_mut()), WnStatus::WnErrNull);
    assert_eq!(
        pr(t3.0, misaligned(normal.as_ptr()), &mut out),
        WnStatus::WnErrAlign
    );
    assert_eq!(out, SENTINEL);

    let p2 = &p[..2];
    assert_eq!(
        multiband(&t2, p2, 0, &[1.0, f32::NAN], -1.0),
        (WnStatus::WnErrWeight, SENTINEL)
    );
    assert_eq!(
        multiband(&t2, p2, 0, &[f32::INFINITY], -1.0).0,
        WnStatus::WnErrWeight
    );
    assert_eq!(
        multiband(&t2, p2, 1000, &w, 1.0),
        (WnStatus::WnErrBandRange, SENTINEL)
    );
    assert_eq!(
        multiband(&t2, p2, -1002, &w, 1.0).0,
        WnStatus::WnErrBandRange
    );
    assert_eq!(multiband(&t2, p2, 999, &w, 1.0).0, WnStatus::WnErrBandRange);
    assert_eq!(multiband(&t2, p2, 998, &w, 1.0).0, OK);
    assert_eq!(
        multiband(&t2, p2, 0, &[1.0; 17], 1.0),
        (WnStatus::WnErrSize, SENTINEL)
    );
    assert_eq!(
        multiband(&t2, &p[..3], 0, &w, 1.0).0,
        WnStatus::WnErrDimension
    );
    let mb = |weights: *const f32, count| unsafe {
        let mut v = SENTINEL;
        let s = wn_multiband(t2.0, p.as_ptr(), 2, 0, weights, count, 1.0, &mut v);
        (s, v)
    };
    assert_eq!(mb(null(), 2), (WnStatus::WnErrNull, SENTINEL));
    // No bands: NULL weights are fine, and the noise is 0.
    assert_eq!(mb(null(), 0), (OK, 0.0));

    let mbp = |t: *const WnTile, n: *const f32, count| unsafe {
        let mut v = SENTINEL;
        let s = wn_multiband_projected(t, p.as_ptr(), n, -2, w.as_ptr(), count, 0.0, &mut v);
        (s, v)
    };
    assert_eq!(
        mbp(t2.0, normal.as_ptr(), 2),
        (WnStatus::WnErrDimension, SENTINEL)
    );
    assert_eq!(mbp(t3.0, null(), 2), (WnStatus::WnErrNull, SENTINEL));
    assert_eq!(
        mbp(t3.0, normal.as_ptr(), 17),
        (WnStatus::WnErrSize, SENTINEL)
    );
    assert_eq!(mbp(t3.0, normal.as_ptr(), 2).0, OK);
}

/// The C multiband equals the core's `Bands<K>` of exactly the given count, bit for bit, for
/// every K (including the zero padding near the top of the band range).
#[test]
fn multiband_equals_bands_of_every_count() {
    let tile = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 5).unwrap();
    let t = Handle::generated(16, 2, 5);
    let tile3 = Tile::<_, 8, 3>::generate(vec![0.0f32; 512], 6).unwrap();
    let t3 = Handle::generated(8, 3, 6);
    let weights: [f32; 16] =
        core::array::from_fn(|i| (0.8f32).powi(i as i32) * if i % 3 == 2 { -1.0 } else { 1.0 });
    let points = [[0.3f64, 7.9], [-1234.5625, 0.001], [1.0e9 + 0.25, -3.75]];
    // Footprints given as widths; `s` is their log2, the documented conversion.
    let widths = [
        0.0,
        f64::NAN,
        0.03,
        0.125,
        libm::exp2(-2.5),
        1.0,
        3.0e3,
        f64::INFINITY,
    ];
    let normal = [0.3f32, -0.4, 0.5];
    macro_rules! check_k {
        ($($k:literal)*) => {$(
            for first in [-8i32, -3, 0, 2, 980, 990, 1000 - $k, -1001] {
                let w: [f32; $k] = core::array::from_fn(|i| weights[i]);
                let Ok(bands) = Bands::<$k>::new(first, w) else {
                    assert_eq!(multiband(&t, &points[0], first, &w, 1.0).0, WnStatus::WnErrBandRange);
                    continue;
                };
                for p in points {
                    for width in widths {
                        let s = if width > 0.0 { libm::log2(width) as f32 } else { f32::NEG_INFINITY };
                        // Footprints that put the fade inside the top bands' range, too.
                        for s in [s, -(first as f32) - 0.25, -(first as f32) - $k as f32 + 0.5] {
                            let width = libm::exp2(f64::from(s));
                            let s = if width > 0.0 { libm::log2(width) as f32 } else { f32::NEG_INFINITY };
                            let want = tile.multiband(p, &bands, s);
                            let (status, got) = multiband(&t, &p, first, &w, width);
                            assert_eq!(status, OK);
                            assert_eq!(got.to_bits(), want.to_bits(), "K = {}, first {first}, p {p:?}, s {s}", $k);
                            let p3 = [p[0], p[1], 0.5 * p[0]];
                            let want = tile3.multiband_projected(p3, normal, &bands, s);
                            let mut got = SENTINEL;
                            assert_eq!(unsafe { wn_multiband_projected(t3.0, p3.as_ptr(), normal.as_ptr(), first, w.as_ptr(), $k, width, &mut got) }, OK);
                            assert_eq!(got.to_bits(), want.to_bits(), "projected K = {}, first {first}", $k);
                        }
                    }
                }
            }
        )*};
    }
    check_k!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
}

#[test]
fn every_mode_equals_the_core() {
    let golden = golden::SAMPLED;
    assert_eq!((golden.tile.n, golden.tile.d), (16, 3));
    let tile = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], golden.tile.seed).unwrap();
    let t = Handle::generated(16, 3, golden.tile.seed);
    let p = golden.point;
    let normal = golden.normal;
    assert_eq!(sample(&t, &p).to_bits(), tile.sample(p).to_bits());
    let (mut v, mut g) = (SENTINEL, [SENTINEL; 3]);
    assert_eq!(
        unsafe { wn_sample_gradient(t.0, p.as_ptr(), 3, &mut v, g.as_mut_ptr()) },
        OK
    );
    assert_eq!((v, g), tile.sample_with_gradient(p));
    let mut pr = SENTINEL;
    assert_eq!(
        unsafe { wn_sample_projected(t.0, p.as_ptr(), normal.as_ptr(), &mut pr) },
        OK
    );
    assert_eq!(pr.to_bits(), tile.sample_projected(p, normal).to_bits());
    // The pinned values (testkit/src/golden.rs, `SAMPLED`), through the C entry points.
    let bands = golden.weights;
    let first = golden.first_band;
    let width = libm::exp2(f64::from(golden.s));
    let (status, mb) = multiband(&t, &p, first, &bands, width);
    assert_eq!(status, OK);
    let mut mbp = SENTINEL;
    assert_eq!(
        unsafe {
            wn_multiband_projected(
                t.0,
                p.as_ptr(),
                normal.as_ptr(),
                first,
                bands.as_ptr(),
                bands.len(),
                width,
                &mut mbp,
            )
        },
        OK
    );
    let (mut var, mut pvar) = (0.0f32, 0.0f32);
    assert_eq!(unsafe { wn_tile_variance(t.0, &mut var, &mut pvar) }, OK);
    let got = [sample(&t, &p), g[2], pr, mb, mbp, var, pvar].map(f32::to_bits);
    assert_eq!(got, golden.bits);
}

#[test]
fn footprint_edges() {
    let t = Handle::generated(16, 2, 1);
    let p = [3.3f64, 4.4];
    let w = [1.0f32, 0.5, 0.25];
    let none = multiband(&t, &p, -2, &w, 0.0).1;
    assert_ne!(none, 0.0);
    for width in [-1.0, -0.0, f64::NAN, f64::NEG_INFINITY, 1.0e-300] {
        assert_eq!(
            multiband(&t, &p, -2, &w, width).1.to_bits(),
            none.to_bits(),
            "{width}"
        );
    }
    assert_eq!(multiband(&t, &p, -2, &w, f64::INFINITY).1, 0.0);
    // Band b is culled completely once s + first_band + b >= 0: here every band at s >= 2.
    assert_eq!(multiband(&t, &p, -2, &w, 4.0).1, 0.0);
    assert_ne!(multiband(&t, &p, -2, &w, 3.9).1, 0.0);
}

fn eval(mode: u32, normal: [f32; 3], first: i32, w: &[f32], footprint: f64) -> WnEval {
    WnEval {
        mode,
        first_band: first,
        normal,
        weights: w.as_ptr(),
        band_count: w.len(),
        footprint,
    }
}

#[test]
fn fills_equal_single_point_calls() {
    // Oblique rows (the core's per-point path) and rows along axis 0 (its batched path, which
    // shares the lattice work of the other axes along a row).
    fills_equal_single_point_calls_at(
        [0.1, -3.7, 1.0e6 + 0.5],
        [0.37, 0.011, -0.25],
        [-0.05, 0.43, 0.125],
    );
    fills_equal_single_point_calls_at(
        [0.1, -3.7, 1.0e6 + 0.5],
        [0.37, 0.0, 0.0],
        [0.0, 0.43, 0.125],
    );
    fills_equal_single_point_calls_at([-7.3, 2.0, 5.5], [0.125, 0.0, 0.0], [0.0, 0.0, -0.25]);
}

/// Plain and multiband fills of 1D, 2D and 4D tiles along axis 0 and obliquely.
#[test]
fn fills_of_other_dimensions_equal_single_point_calls() {
    let w = [1.0f32, 0.5, 0.25, 0.125];
    for d in [1u32, 2, 4] {
        let t = Handle::generated(8, d, 11);
        let dims = d as usize;
        let origin: Vec<f64> = (0..dims).map(|a| 0.3 - 1.7 * a as f64).collect();
        for step in [
            (0..dims)
                .map(|a| if a == 0 { 0.2 } else { 0.0 })
                .collect::<Vec<f64>>(),
            (0..dims).map(|a| 0.2 + 0.05 * a as f64).collect(),
        ] {
            for mode in [WN_EVAL_PLAIN, WN_EVAL_MULTIBAND] {
                let e = eval(mode, [0.0; 3], -2, &w, 0.02);
                let mut row = [SENTINEL; 29];
                let status = unsafe {
                    wn_fill_row(
                        t.0,
                        &e,
                        origin.as_ptr(),
                        step.as_ptr(),
                        dims,
                        29,
                        row.as_mut_ptr(),
                    )
                };
                assert_eq!(status, OK);
                for (i, &v) in row.iter().enumerate() {
                    let p: Vec<f64> = (0..dims).map(|a| origin[a] + i as f64 * step[a]).collect();
                    let want = if mode == WN_EVAL_PLAIN {
                        sample(&t, &p)
                    } else {
                        let (s, v) = multiband(&t, &p, -2, &w, 0.02);
                        assert_eq!(s, OK);
                        v
                    };
                    assert_eq!(v.to_bits(), want.to_bits(), "d {d}, mode {mode}, i {i}");
                }
            }
        }
    }
}

fn fills_equal_single_point_calls_at(origin: [f64; 3], step: [f64; 3], step_v: [f64; 3]) {
    let t = Handle::generated(16, 3, 4);
    let w = [1.0f32, 0.6, 0.3];
    let normal = [0.2f32, 0.9, -0.1];
    let single = |mode: u32, p: [f64; 3]| -> f32 {
        let mut v = SENTINEL;
        let s = unsafe {
            match mode {
                WN_EVAL_PLAIN => wn_sample(t.0, p.as_ptr(), 3, &mut v),
                WN_EVAL_PROJECTED => wn_sample_projected(t.0, p.as_ptr(), normal.as_ptr(), &mut v),
                WN_EVAL_MULTIBAND => {
                    wn_multiband(t.0, p.as_ptr(), 3, -4, w.as_ptr(), 3, 0.01, &mut v)
                }
                _ => wn_multiband_projected(
                    t.0,
                    p.as_ptr(),
                    normal.as_ptr(),
                    -4,
                    w.as_ptr(),
                    3,
                    0.01,
                    &mut v,
                ),
            }
        };
        assert_eq!(s, OK);
        v
    };
    for mode in [
        WN_EVAL_PLAIN,
        WN_EVAL_PROJECTED,
        WN_EVAL_MULTIBAND,
        WN_EVAL_MULTIBAND_PROJECTED,
    ] {
        let e = eval(mode, normal, -4, &w, 0.01);
        let mut row = [SENTINEL; 37];
        assert_eq!(
            unsafe {
                wn_fill_row(
                    t.0,
                    &e,
                    origin.as_ptr(),
                    step.as_ptr(),
                    3,
                    37,
                    row.as_mut_ptr(),
                )
            },
            OK
        );
        for (i, &v) in row.iter().enumerate() {
            let p = core::array::from_fn(|a| origin[a] + i as f64 * step[a]);
            assert_eq!(v.to_bits(), single(mode, p).to_bits(), "mode {mode}, i {i}");
        }
        let (width, height, stride) = (9usize, 5usize, 12usize);
        let mut plane = vec![SENTINEL; (height - 1) * stride + width + 3];
        assert_eq!(
            unsafe {
                wn_fill_plane(
                    t.0,
                    &e,
                    origin.as_ptr(),
                    step.as_ptr(),
                    step_v.as_ptr(),
                    3,
                    width,
                    height,
                    plane.as_mut_ptr(),
                    stride,
                )
            },
            OK
        );
        for j in 0..height {
            for i in 0..stride {
                let v = plane[j * stride + i];
                if i >= width {
                    if j * stride + i < plane.len() {
                        assert_eq!(v, SENTINEL, "gap ({i}, {j}) written");
                    }
                    continue;
                }
                let o: [f64; 3] = core::array::from_fn(|a| origin[a] + j as f64 * step_v[a]);
                let p = core::array::from_fn(|a| o[a] + i as f64 * step[a]);
                assert_eq!(
                    v.to_bits(),
                    single(mode, p).to_bits(),
                    "mode {mode}, ({i}, {j})"
                );
            }
        }
        assert_eq!(
            plane[plane.len() - 3..],
            [SENTINEL; 3],
            "written past the plane"
        );
    }
    // NULL eval: plain.
    let mut a = [SENTINEL; 5];
    let mut b = [SENTINEL; 5];
    let plain = eval(WN_EVAL_PLAIN, normal, 0, &[], 0.0);
    unsafe {
        assert_eq!(
            wn_fill_row(
                t.0,
                null(),
                origin.as_ptr(),
                step.as_ptr(),
                3,
                5,
                a.as_mut_ptr()
            ),
            OK
        );
        assert_eq!(
            wn_fill_row(
                t.0,
                &plain,
                origin.as_ptr(),
                step.as_ptr(),
                3,
                5,
                b.as_mut_ptr()
            ),
            OK
        );
    }
    assert_eq!(a, b);
}

#[test]
fn fill_errors_write_nothing() {
    let t2 = Handle::generated(8, 2, 1);
    let o = [0.0f64; 4];
    let st = [0.5f64; 4];
    let w = [1.0f32, f32::NAN];
    let mut out = vec![SENTINEL; 64];
    let row = |t: *const WnTile, e: *const WnEval, dims, out: *mut f32| unsafe {
        wn_fill_row(t, e, o.as_ptr(), st.as_ptr(), dims, 8, out)
    };
    let o_ = out.as_mut_ptr();
    assert_eq!(row(null(), null(), 2, o_), WnStatus::WnErrNull);
    assert_eq!(row(t2.0, null(), 2, null_mut()), WnStatus::WnErrNull);
    assert_eq!(row(t2.0, null(), 3, o_), WnStatus::WnErrDimension);
    assert_eq!(
        row(t2.0, null(), 2, misaligned_mut(o_)),
        WnStatus::WnErrAlign
    );
    let bad_mode = eval(7, [0.0; 3], 0, &[], 0.0);
    assert_eq!(row(t2.0, &bad_mode, 2, o_), WnStatus::WnErrUnsupported);
    let projected = eval(WN_EVAL_PROJECTED, [0.0, 0.0, 1.0], 0, &[], 0.0);
    assert_eq!(row(t2.0, &projected, 2, o_), WnStatus::WnErrDimension);
    let nan_weight = eval(WN_EVAL_MULTIBAND, [0.0; 3], 0, &w, 0.0);
    assert_eq!(row(t2.0, &nan_weight, 2, o_), WnStatus::WnErrWeight);
    let range = eval(WN_EVAL_MULTIBAND, [0.0; 3], 1000, &w[..1], 0.0);
    assert_eq!(row(t2.0, &range, 2, o_), WnStatus::WnErrBandRange);
    let mut too_many = eval(WN_EVAL_MULTIBAND, [0.0; 3], 0, &w[..1], 0.0);
    too_many.band_count = 17;
    assert_eq!(row(t2.0, &too_many, 2, o_), WnStatus::WnErrSize);
    let mut null_weights = eval(WN_EVAL_MULTIBAND, [0.0; 3], 0, &w[..1], 0.0);
    null_weights.weights = null();
    assert_eq!(row(t2.0, &null_weights, 2, o_), WnStatus::WnErrNull);
    // `weights` is not read by the plain mode: NULL is fine there.
    let plain_null = WnEval {
        weights: null(),
        ..bad_mode
    };
    let plain_null = WnEval {
        mode: WN_EVAL_PLAIN,
        ..plain_null
    };
    assert!(out.iter().all(|&v| v == SENTINEL));
    assert_eq!(row(t2.0, &plain_null, 2, o_), OK);
    out.fill(SENTINEL);
    let o_ = out.as_mut_ptr();
    unsafe {
        assert_eq!(
            wn_fill_row(t2.0, null(), o.as_ptr(), st.as_ptr(), 2, usize::MAX / 2, o_),
            WnStatus::WnErrSize
        );
        let plane = |u: *const f64, v: *const f64, w, h, stride| {
            wn_fill_plane(t2.0, null(), o.as_ptr(), u, v, 2, w, h, o_, stride)
        };
        assert_eq!(plane(st.as_ptr(), null(), 4, 4, 4), WnStatus::WnErrNull);
        assert_eq!(plane(null(), st.as_ptr(), 4, 4, 4), WnStatus::WnErrNull);
        assert_eq!(
            plane(st.as_ptr(), st.as_ptr(), 5, 4, 4),
            WnStatus::WnErrSize
        );
        assert_eq!(
            plane(st.as_ptr(), st.as_ptr(), 4, usize::MAX, 4),
            WnStatus::WnErrSize
        );
        assert_eq!(
            plane(st.as_ptr(), st.as_ptr(), 4, 3, usize::MAX / 2),
            WnStatus::WnErrSize
        );
        assert!(out.iter().all(|&v| v == SENTINEL));
        // Empty fills are fine and write nothing.
        assert_eq!(plane(st.as_ptr(), st.as_ptr(), 0, 4, 0), OK);
        assert_eq!(plane(st.as_ptr(), st.as_ptr(), 4, 0, 4), OK);
        assert_eq!(
            wn_fill_row(t2.0, null(), o.as_ptr(), st.as_ptr(), 2, 0, o_),
            OK
        );
    }
    assert!(out.iter().all(|&v| v == SENTINEL));
}

/// A fill's work is bounded by its output: an empty output (`count`, `width` or `height` 0)
/// returns `WN_OK` at once, writing nothing, whatever the other dimensions. A fill that walked
/// the rows of an empty plane would not return within the test's lifetime (`SIZE_MAX` rows),
/// so the calls run on a thread that has 20 s to report.
#[test]
fn empty_fills_return_at_once_whatever_the_other_dimensions() {
    let (done, finished) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let t = Handle::generated(8, 3, 1);
        let (o, su, sv) = ([0.0f64; 3], [0.5f64, 0.0, 0.0], [0.0f64, 0.5, 0.0]);
        let mut dummy = SENTINEL;
        let d: *mut f32 = &mut dummy;
        let plane = |w, h, stride| unsafe {
            wn_fill_plane(
                t.0,
                null(),
                o.as_ptr(),
                su.as_ptr(),
                sv.as_ptr(),
                3,
                w,
                h,
                d,
                stride,
            )
        };
        let got = [
            plane(0, usize::MAX, 0),
            plane(0, usize::MAX, usize::MAX),
            plane(0, usize::MAX / 4, 1),
            plane(usize::MAX, 0, 0),
            plane(5, 0, usize::MAX),
            unsafe { wn_fill_row(t.0, null(), o.as_ptr(), su.as_ptr(), 3, 0, d) },
        ];
        // The checks that come before the sizes still apply to an empty output.
        let null_step = unsafe {
            wn_fill_plane(
                t.0,
                null(),
                o.as_ptr(),
                su.as_ptr(),
                null(),
                3,
                0,
                usize::MAX,
                d,
                0,
            )
        };
        drop(t);
        done.send((got, null_step, dummy)).unwrap();
    });
    let (got, null_step, dummy) = finished
        .recv_timeout(std::time::Duration::from_secs(20))
        .expect("an empty fill did not return within 20 s");
    assert_eq!(got, [OK; 6]);
    assert_eq!(null_step, WnStatus::WnErrNull);
    assert_eq!(dummy, SENTINEL);
}

/// Every `extern "C"` function runs its body through `guard`/`guard_void`, so none can let a
/// panic escape (the guard itself is tested in src/status.rs).
#[test]
fn every_entry_point_is_guarded() {
    let src = include_str!("../src/lib.rs");
    let mut count = 0;
    for (at, _) in src.match_indices("extern \"C\" fn ") {
        let name: String = src[at + 14..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // Parameters hold no brace: the first one opens the body.
        let body = &src[at + src[at..].find('{').unwrap() + 1..];
        let first_statement = body
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty() && !l.starts_with("let mut message"))
            .unwrap();
        assert!(
            first_statement.starts_with("guard(") || first_statement.starts_with("guard_void("),
            "{name} does not start with guard: {first_statement}"
        );
        count += 1;
    }
    assert_eq!(count, 21, "entry points found");
}

fn curl(t: &Handle, p: &[f64; 3]) -> (WnStatus, [f32; 3]) {
    let mut v = [SENTINEL; 3];
    let s = unsafe { wn_curl(t.0, p.as_ptr(), v.as_mut_ptr()) };
    (s, v)
}

fn curl_footprint(
    t: &Handle,
    p: &[f64; 3],
    first: i32,
    w: &[f32],
    footprint: f64,
) -> (WnStatus, [f32; 3]) {
    let mut v = [SENTINEL; 3];
    let s = unsafe {
        wn_curl_footprint(
            t.0,
            p.as_ptr(),
            first,
            w.as_ptr(),
            w.len(),
            footprint,
            v.as_mut_ptr(),
        )
    };
    (s, v)
}

fn multiband_4d(
    t: &Handle,
    p: &[f64; 3],
    time: f64,
    first: i32,
    w: &[f32],
    footprint: f64,
) -> (WnStatus, f32) {
    let mut v = SENTINEL;
    let s = unsafe {
        wn_multiband_4d(
            t.0,
            p.as_ptr(),
            time,
            first,
            w.as_ptr(),
            w.len(),
            footprint,
            &mut v,
        )
    };
    (s, v)
}

#[test]
fn curl_and_time_equal_the_core_for_every_band_count() {
    use wavelet_noise::{Footprint, FootprintBands};
    let tile3 = Tile::<_, 16, 3>::generate(vec![0.0f32; 4096], 9).unwrap();
    let t3 = Handle::generated(16, 3, 9);
    let tile4 = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 5).unwrap();
    let t4 = Handle::generated(8, 4, 5);
    let weights: [f32; 16] =
        core::array::from_fn(|i| (0.45f32).powi(i as i32) * if i % 3 == 2 { -1.0 } else { 1.0 });
    let points = [
        [2.3f64, 4.1, 7.7],
        [-1234.5625, 0.001, 3.0e9 + 0.125],
        [f64::NAN, 1.0, 2.0],
        [0.0, f64::INFINITY, 0.0],
    ];
    let times = [0.0f64, 0.5, -17.25, 1.0e7 + 0.5, f64::NAN];
    let widths = [
        0.0,
        -1.0,
        f64::NAN,
        0.01,
        0.1 * (1.0 + 1e-12),
        1.0,
        64.0,
        f64::INFINITY,
    ];
    let mut nonzero = 0;
    for p in points {
        let want = tile3.curl(p);
        let (status, got) = curl(&t3, &p);
        assert_eq!(status, OK);
        assert_eq!(
            got.map(f32::to_bits),
            want.map(f32::to_bits),
            "curl at {p:?}"
        );
    }
    macro_rules! check_k {
        ($($k:literal)*) => {$(
            for first in [-6i32, -3, 0, 985, 1000 - $k, -1001] {
                let w: [f32; $k] = core::array::from_fn(|i| weights[i]);
                let Ok(bands) = Bands::<$k>::new(first, w) else {
                    assert_eq!(curl_footprint(&t3, &points[0], first, &w, 1.0).0, WnStatus::WnErrBandRange);
                    assert_eq!(multiband_4d(&t4, &points[0], 0.0, first, &w, 1.0).0, WnStatus::WnErrBandRange);
                    continue;
                };
                let bands = FootprintBands::new(bands);
                for p in points {
                    for width in widths {
                        let footprint = Footprint::Width(if width > 0.0 { width as f32 } else { 0.0 });
                        let want = tile3.curl_footprint(p, &footprint, &bands);
                        let (status, got) = curl_footprint(&t3, &p, first, &w, width);
                        assert_eq!(status, OK);
                        assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "curl K = {}, first {first}, p {p:?}, width {width}", $k);
                        nonzero += usize::from(got != [0.0; 3]);
                        for time in times {
                            let want = tile4.multiband([p[0], p[1], p[2], time], &bands, footprint.log2_width());
                            let (status, got) = multiband_4d(&t4, &p, time, first, &w, width);
                            assert_eq!(status, OK);
                            assert_eq!(got.to_bits(), want.to_bits(), "4D K = {}, first {first}, p {p:?}, t {time}", $k);
                        }
                    }
                }
            }
        )*};
    }
    check_k!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    // The comparison is not between zeros: most cases see flow.
    assert!(nonzero > 200, "{nonzero}");
    // Time changes the 4D noise; the footprint culls it.
    let w = [1.0f32, 0.5, 0.25];
    let at = |time, width| multiband_4d(&t4, &[1.2, 3.4, 5.6], time, -2, &w, width).1;
    assert_ne!(at(0.0, 0.05), at(0.5, 0.05));
    assert_eq!(at(0.0, 64.0), 0.0);
}

#[test]
fn curl_and_time_errors_leave_outputs_alone() {
    let t2 = Handle::generated(16, 2, 3);
    let t3 = Handle::generated(8, 3, 3);
    let t4 = Handle::generated(4, 4, 3);
    let p = [0.5f64, 1.5, 2.5];
    let w = [1.0f32, 0.5];
    let mut out = [SENTINEL; 3];
    let o = out.as_mut_ptr();

    // wn_curl: tile, p, out, then the dimension.
    let c = |t: *const WnTile, p: *const f64, out: *mut f32| unsafe { wn_curl(t, p, out) };
    assert_eq!(c(null(), p.as_ptr(), o), WnStatus::WnErrNull);
    assert_eq!(c(t3.0, null(), o), WnStatus::WnErrNull);
    assert_eq!(c(t3.0, p.as_ptr(), null_mut()), WnStatus::WnErrNull);
    assert_eq!(c(t3.0, misaligned(p.as_ptr()), o), WnStatus::WnErrAlign);
    assert_eq!(c(t3.0, p.as_ptr(), misaligned_mut(o)), WnStatus::WnErrAlign);
    assert_eq!(c(t2.0, p.as_ptr(), o), WnStatus::WnErrDimension);
    assert_eq!(c(t4.0, p.as_ptr(), o), WnStatus::WnErrDimension);
    // NULL before the dimension.
    assert_eq!(c(t2.0, null(), o), WnStatus::WnErrNull);

    // wn_curl_footprint: tile, p, weights, out, dimension, then the bands.
    let cf = |t: *const WnTile, p: *const f64, first, w: *const f32, count, out: *mut f32| unsafe {
        wn_curl_footprint(t, p, first, w, count, 0.1, out)
    };
    assert_eq!(
        cf(null(), p.as_ptr(), -2, w.as_ptr(), 2, o),
        WnStatus::WnErrNull
    );
    assert_eq!(cf(t3.0, null(), -2, w.as_ptr(), 2, o), WnStatus::WnErrNull);
    assert_eq!(cf(t3.0, p.as_ptr(), -2, null(), 2, o), WnStatus::WnErrNull);
    assert_eq!(
        cf(t3.0, p.as_ptr(), -2, w.as_ptr(), 2, null_mut()),
        WnStatus::WnErrNull
    );
    assert_eq!(
        cf(t3.0, p.as_ptr(), -2, misaligned(w.as_ptr()), 2, o),
        WnStatus::WnErrAlign
    );
    assert_eq!(
        cf(t2.0, p.as_ptr(), -2, w.as_ptr(), 2, o),
        WnStatus::WnErrDimension
    );
    assert_eq!(
        cf(t3.0, p.as_ptr(), -2, w.as_ptr(), 17, o),
        WnStatus::WnErrSize
    );
    let bad = [1.0f32, f32::NAN];
    assert_eq!(
        cf(t3.0, p.as_ptr(), -2, bad.as_ptr(), 2, o),
        WnStatus::WnErrWeight
    );
    assert_eq!(
        cf(t3.0, p.as_ptr(), 999, w.as_ptr(), 2, o),
        WnStatus::WnErrBandRange
    );
    // The dimension before the bands; no weights needed for no bands.
    assert_eq!(
        cf(t2.0, p.as_ptr(), 999, w.as_ptr(), 17, o),
        WnStatus::WnErrDimension
    );
    assert_eq!(out, [SENTINEL; 3]);
    assert_eq!(cf(t3.0, p.as_ptr(), -2, null(), 0, o), OK);
    assert_eq!(out, [0.0; 3]);

    // wn_multiband_4d: the same order, for 4D tiles.
    let mut v = SENTINEL;
    let m = |t: *const WnTile, p: *const f64, w: *const f32, count, out: *mut f32| unsafe {
        wn_multiband_4d(t, p, 0.25, -2, w, count, 0.1, out)
    };
    assert_eq!(
        m(null(), p.as_ptr(), w.as_ptr(), 2, &mut v),
        WnStatus::WnErrNull
    );
    assert_eq!(m(t4.0, null(), w.as_ptr(), 2, &mut v), WnStatus::WnErrNull);
    assert_eq!(m(t4.0, p.as_ptr(), null(), 2, &mut v), WnStatus::WnErrNull);
    assert_eq!(
        m(t4.0, p.as_ptr(), w.as_ptr(), 2, null_mut()),
        WnStatus::WnErrNull
    );
    assert_eq!(
        m(t4.0, p.as_ptr(), w.as_ptr(), 2, misaligned_mut(&mut v)),
        WnStatus::WnErrAlign
    );
    assert_eq!(
        m(t3.0, p.as_ptr(), w.as_ptr(), 2, &mut v),
        WnStatus::WnErrDimension
    );
    assert_eq!(
        m(t4.0, p.as_ptr(), w.as_ptr(), 17, &mut v),
        WnStatus::WnErrSize
    );
    assert_eq!(
        m(t4.0, p.as_ptr(), bad.as_ptr(), 2, &mut v),
        WnStatus::WnErrWeight
    );
    assert_eq!(v, SENTINEL);
    assert_eq!(m(t4.0, p.as_ptr(), w.as_ptr(), 2, &mut v), OK);
    assert!(v.is_finite() && v != SENTINEL);
}

/// `wn_fill_seamless` gives the core's `Seamless` texture bit for bit (plain and multiband, 1 to
/// 4 axes), wraps, and writes nothing on an error.
#[test]
fn seamless_fills_equal_the_core() {
    use wavelet_noise::Seamless;
    let w = [1.0f32, 0.5, 0.25, 0.125];
    let bands = Bands::new(-3, w).unwrap();
    let multiband = eval(WN_EVAL_MULTIBAND, [0.0; 3], -3, &w, 123.0);
    let t2 = Handle::generated(16, 2, 5);
    let core2 = Tile::<_, 16, 2>::generate(vec![0.0f32; 256], 5).unwrap();
    let fill = |t: &Handle, e: *const WnEval, origin: &[f64], sizes: &[usize]| {
        let mut out = vec![SENTINEL; sizes.iter().product::<usize>() + 1];
        let s = unsafe {
            wn_fill_seamless(
                t.0,
                e,
                origin.as_ptr(),
                origin.len(),
                sizes.as_ptr(),
                sizes.len(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(out.pop(), Some(SENTINEL), "written past the texture");
        (s, out)
    };
    let (s, plain) = fill(&t2, null(), &[0.5, 0.0], &[30, 7]);
    assert_eq!(s, OK);
    let texture = Seamless::plain(&core2, [0.5, 0.0], [30, 7]).unwrap();
    let mut expected = vec![0.0f32; 210];
    core2
        .fill(texture.grid(), &texture.eval(), &mut expected)
        .unwrap();
    assert_eq!(plain, expected);
    let (s, mb) = fill(&t2, &multiband, &[0.0, 0.0], &[300, 20]);
    assert_eq!(s, OK);
    let texture = Seamless::multiband(&core2, &bands, [0.0, 0.0], [300, 20]).unwrap();
    for j in 0..20 {
        assert_eq!(mb[j * 300], texture.texel(&core2, [300, j]));
        assert_eq!(mb[j * 300 + 299], texture.texel(&core2, [299, j]));
    }
    // A row of a 2D tile, and a looping volume of a 4D tile.
    let (s, row) = fill(&t2, &multiband, &[0.0, 1.5], &[33]);
    assert_eq!(s, OK);
    let texture = Seamless::multiband(&core2, &bands, [0.0, 1.5], [33]).unwrap();
    assert!((0..33).all(|i| row[i] == texture.texel(&core2, [i])));
    let t4 = Handle::generated(8, 4, 6);
    let core4 = Tile::<_, 8, 4>::generate(vec![0.0f32; 4096], 6).unwrap();
    let (s, vol) = fill(&t4, &multiband, &[0.0; 4], &[5, 4, 3, 2]);
    assert_eq!(s, OK);
    let texture = Seamless::multiband(&core4, &bands, [0.0; 4], [5, 4, 3, 2]).unwrap();
    assert_eq!(vol[0], texture.texel(&core4, [5, 4, 3, 2]));
    // Errors: nothing written.
    let untouched = |(s, out): (WnStatus, Vec<f32>)| {
        assert!(out.iter().all(|&v| v == SENTINEL));
        s
    };
    assert_eq!(
        untouched(fill(&t2, null(), &[0.0, 0.0], &[30, 0])),
        WnStatus::WnErrSize
    );
    assert_eq!(
        untouched(fill(&t2, null(), &[0.0, 0.0], &[2, 2, 2])),
        WnStatus::WnErrSize
    );
    assert_eq!(
        untouched(fill(&t2, null(), &[0.0, f64::NAN], &[4])),
        WnStatus::WnErrSize
    );
    assert_eq!(
        untouched(fill(&t2, null(), &[0.0], &[4])),
        WnStatus::WnErrDimension
    );
    let projected = eval(WN_EVAL_PROJECTED, [0.0, 0.0, 1.0], 0, &[], 0.0);
    let t3 = Handle::generated(8, 3, 7);
    assert_eq!(
        untouched(fill(&t3, &projected, &[0.0; 3], &[4, 4])),
        WnStatus::WnErrUnsupported
    );
    let origin = [0.0f64; 2];
    let sizes = [4usize; 2];
    let mut out = [SENTINEL; 16];
    let call = |sizes: *const usize, out: *mut f32| unsafe {
        wn_fill_seamless(t2.0, null(), origin.as_ptr(), 2, sizes, 2, out)
    };
    assert_eq!(call(null(), out.as_mut_ptr()), WnStatus::WnErrNull);
    assert_eq!(call(sizes.as_ptr(), null_mut()), WnStatus::WnErrNull);
    assert_eq!(
        call(misaligned(sizes.as_ptr()), out.as_mut_ptr()),
        WnStatus::WnErrAlign
    );
    assert_eq!(out, [SENTINEL; 16]);
}

/// `wn_multiband_gradient` is `Tile::multiband_with_gradient` bit for bit (and its value
/// `wn_multiband`'s), in every dimension; it checks its pointers and dimension as `wn_multiband`.
#[test]
fn multiband_gradient_is_the_core_call() {
    let w = [1.0f32, 0.5, 0.25, 0.125];
    fn check<const N: usize, const D: usize>(w: &[f32; 4]) {
        let t = Handle::generated(N as u32, D as u32, 7);
        let core = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], 7).unwrap();
        let bands = Bands::new(-3, *w).unwrap();
        for (i, footprint) in [0.0, 0.0625, 0.5, 4.0].into_iter().enumerate() {
            let p: [f64; D] = core::array::from_fn(|a| 1.3 + 2.7 * a as f64 - 0.9 * i as f64);
            let (mut v, mut g) = (SENTINEL, [SENTINEL; 4]);
            let s = unsafe {
                wn_multiband_gradient(
                    t.0,
                    p.as_ptr(),
                    D,
                    -3,
                    w.as_ptr(),
                    4,
                    footprint,
                    &mut v,
                    g.as_mut_ptr(),
                )
            };
            assert_eq!(s, WnStatus::WnOk);
            let log2_width = if footprint > 0.0 {
                footprint.log2() as f32
            } else {
                f32::NEG_INFINITY
            };
            let (cv, cg) = core.multiband_with_gradient(p, &bands, log2_width);
            assert_eq!(v.to_bits(), cv.to_bits());
            assert_eq!(
                g[..D].iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                cg.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
            assert!(g[D..].iter().all(|&x| x.to_bits() == SENTINEL.to_bits()));
            let (s, mv) = multiband(&t, &p, -3, w, footprint);
            assert_eq!((s, mv.to_bits()), (WnStatus::WnOk, v.to_bits()));
        }
        let p = [0.5f64; 4];
        let (mut v, mut g) = (SENTINEL, [SENTINEL; 4]);
        let call = |dims, v: *mut f32, g: *mut f32| unsafe {
            wn_multiband_gradient(t.0, p.as_ptr(), dims, -3, w.as_ptr(), 4, 0.1, v, g)
        };
        assert_eq!(call(D, null_mut(), g.as_mut_ptr()), WnStatus::WnErrNull);
        assert_eq!(call(D, &mut v, null_mut()), WnStatus::WnErrNull);
        assert_eq!(
            call(D + 1, &mut v, g.as_mut_ptr()),
            WnStatus::WnErrDimension
        );
        assert_eq!((v, g), (SENTINEL, [SENTINEL; 4]));
    }
    check::<64, 1>(&w);
    check::<16, 2>(&w);
    check::<16, 3>(&w);
    check::<8, 4>(&w);
}
