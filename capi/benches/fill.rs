//! The C ABI's fills against the same points evaluated one call at a time through the C ABI:
//! what a C or C++ caller gains by handing a whole row or plane to the library.
//!
//! `cargo bench --manifest-path capi/Cargo.toml --bench fill`
#![allow(clippy::undocumented_unsafe_blocks)] // every call below passes valid, live pointers

use std::hint::black_box;
use std::ptr::null_mut;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use wavelet_noise_capi::*;

const WIDTH: usize = 256;
const HEIGHT: usize = 64;

struct Handle(*mut WnTile);

impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { wn_tile_free(self.0) };
    }
}

fn tile() -> Handle {
    let mut t = null_mut();
    assert_eq!(
        unsafe { wn_tile_new_generated(64, 3, 7, &mut t) },
        WnStatus::WnOk
    );
    Handle(t)
}

const WEIGHTS: [f32; 6] = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];

fn eval(mode: u32) -> WnEval {
    WnEval {
        mode,
        first_band: -3,
        normal: [0.0, 0.0, 1.0],
        weights: WEIGHTS.as_ptr(),
        band_count: WEIGHTS.len(),
        footprint: 0.0,
    }
}

/// A plane of a texture: rows along x, 1/4 unit apart, at a fixed height.
const ORIGIN: [f64; 3] = [0.125, 3.5, 10.25];
const STEP_U: [f64; 3] = [0.25, 0.0, 0.0];
const STEP_V: [f64; 3] = [0.0, 0.25, 0.0];

/// The plane one `wn_sample` / `wn_multiband` call at a time, at the points `wn_fill_plane`
/// evaluates.
fn per_point(t: &Handle, mode: u32, out: &mut [f32]) {
    for j in 0..HEIGHT {
        let o: [f64; 3] = core::array::from_fn(|a| ORIGIN[a] + j as f64 * STEP_V[a]);
        for i in 0..WIDTH {
            let p: [f64; 3] = core::array::from_fn(|a| o[a] + i as f64 * STEP_U[a]);
            let v = &mut out[j * WIDTH + i];
            let status = unsafe {
                match mode {
                    WN_EVAL_PLAIN => wn_sample(t.0, p.as_ptr(), 3, v),
                    _ => wn_multiband(
                        t.0,
                        p.as_ptr(),
                        3,
                        -3,
                        WEIGHTS.as_ptr(),
                        WEIGHTS.len(),
                        0.0,
                        v,
                    ),
                }
            };
            debug_assert_eq!(status, WnStatus::WnOk);
        }
    }
}

fn fill_plane(t: &Handle, e: &WnEval, out: &mut [f32]) {
    let status = unsafe {
        wn_fill_plane(
            t.0,
            e,
            ORIGIN.as_ptr(),
            STEP_U.as_ptr(),
            STEP_V.as_ptr(),
            3,
            WIDTH,
            HEIGHT,
            out.as_mut_ptr(),
            WIDTH,
        )
    };
    debug_assert_eq!(status, WnStatus::WnOk);
}

fn fills(c: &mut Criterion) {
    let t = tile();
    let mut out = vec![0.0f32; WIDTH * HEIGHT];
    for (label, mode) in [("plain", WN_EVAL_PLAIN), ("multiband 6", WN_EVAL_MULTIBAND)] {
        // The two must agree before their times mean anything.
        let mut check = vec![0.0f32; WIDTH * HEIGHT];
        fill_plane(&t, &eval(mode), &mut out);
        per_point(&t, mode, &mut check);
        assert_eq!(out, check, "{label}: fill and per-point calls differ");

        let mut g = c.benchmark_group(format!("capi_plane_256x64_{label}"));
        g.throughput(Throughput::Elements((WIDTH * HEIGHT) as u64));
        let e = eval(mode);
        g.bench_function("wn_fill_plane", |b| {
            b.iter(|| fill_plane(&t, black_box(&e), &mut out))
        });
        g.bench_function("per-point calls", |b| {
            b.iter(|| per_point(&t, black_box(mode), &mut out))
        });
        g.finish();
    }
}

criterion_group!(benches, fills);
criterion_main!(benches);
