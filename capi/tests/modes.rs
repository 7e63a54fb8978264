//! The decorrelations (`WN_DECORRELATION_*`, or-ed into `WnEval::mode`) and the gradient modes
//! (`WN_EVAL_*_GRADIENT`) of the fills: equal bit for bit to the core's `Bands<K>` of the exact
//! count with that decorrelation and to its `*_with_gradient` calls, in every dimension; the
//! gradient layout (`d + 1` floats per point); aperiodic bands in the gradient modes too
//! (the core's gradients take them as offsets); and every invalid mode refused with
//! `WN_ERR_UNSUPPORTED` (or `WN_ERR_DIMENSION`, `WN_ERR_SIZE`) with nothing written.
#![allow(clippy::undocumented_unsafe_blocks)] // every call below passes valid, live pointers

use std::ptr::null_mut;

use wavelet_noise::{Bands, Decorrelation, Seamless, Tile};
use wavelet_noise_capi::*;

const OK: WnStatus = WnStatus::WnOk;
const SENTINEL: f32 = -12345.0;

struct Handle(*mut WnTile);

impl Handle {
    fn generated(n: u32, d: u32, seed: u64) -> Handle {
        let mut t = null_mut();
        assert_eq!(unsafe { wn_tile_new_generated(n, d, seed, &mut t) }, OK);
        Handle(t)
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { wn_tile_free(self.0) };
    }
}

const DECORRELATIONS: [(u32, Decorrelation); 3] = [
    (WN_DECORRELATION_OFFSETS, Decorrelation::Offsets),
    (WN_DECORRELATION_ROTATIONS, Decorrelation::Rotations),
    (WN_DECORRELATION_APERIODIC, Decorrelation::Aperiodic),
];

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

/// The documented footprint conversion.
fn s_of(width: f64) -> f32 {
    if width > 0.0 {
        libm::log2(width) as f32
    } else {
        f32::NEG_INFINITY
    }
}

/// `wn_fill_row` of `count` points into a buffer one float longer than the output, whose last
/// float must stay untouched.
fn fill_row(
    t: &Handle,
    e: &WnEval,
    origin: &[f64],
    step: &[f64],
    count: usize,
    fpp: usize,
) -> Vec<f32> {
    let mut out = vec![SENTINEL; count * fpp + 1];
    let s = unsafe {
        wn_fill_row(
            t.0,
            e,
            origin.as_ptr(),
            step.as_ptr(),
            origin.len(),
            count,
            out.as_mut_ptr(),
        )
    };
    assert_eq!(s, OK, "mode {:#x}", e.mode);
    assert_eq!(out.pop(), Some(SENTINEL), "written past the output");
    out
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every decorrelation, value and gradient, on a tile of `D` dimensions with `K` bands from
/// `first`: the fill equals the core at each point of an oblique row and of a row along axis 0
/// (the batched path). Returns the values, one row per decorrelation.
fn check_multiband<const N: usize, const D: usize, const K: usize>(
    first: i32,
    width: f64,
) -> Vec<Vec<f32>> {
    let seed = 40 + D as u64;
    let t = Handle::generated(N as u32, D as u32, seed);
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], seed).unwrap();
    let w: [f32; K] =
        core::array::from_fn(|i| 0.8f32.powi(i as i32) * if i % 3 == 2 { -1.0 } else { 1.0 });
    let s = s_of(width);
    let origin: [f64; D] =
        core::array::from_fn(|a| 0.3 - 1.7 * a as f64 + if a == 1 { 1.0e5 } else { 0.0 });
    let oblique: [f64; D] = core::array::from_fn(|a| 0.23 + 0.05 * a as f64);
    let along: [f64; D] = core::array::from_fn(|a| if a == 0 { 0.19 } else { 0.0 });
    const COUNT: usize = 13;
    let mut rows = Vec::new();
    for (flag, decorrelation) in DECORRELATIONS {
        let bands = Bands::new(first, w)
            .unwrap()
            .with_decorrelation(decorrelation);
        for step in [oblique, along] {
            let at =
                |i: usize| -> [f64; D] { core::array::from_fn(|a| origin[a] + i as f64 * step[a]) };
            let e = eval(WN_EVAL_MULTIBAND | flag, [0.0; 3], first, &w, width);
            let got = fill_row(&t, &e, &origin, &step, COUNT, 1);
            let want: Vec<f32> = (0..COUNT)
                .map(|i| tile.multiband(at(i), &bands, s))
                .collect();
            assert_eq!(
                bits(&got),
                bits(&want),
                "D {D}, K {K}, first {first}, {decorrelation:?}"
            );
            if step == oblique {
                rows.push(got);
            }
            let e = eval(
                WN_EVAL_MULTIBAND_GRADIENT | flag,
                [0.0; 3],
                first,
                &w,
                width,
            );
            let got = fill_row(&t, &e, &origin, &step, COUNT, D + 1);
            let want: Vec<f32> = (0..COUNT)
                .flat_map(|i| {
                    let (v, g) = tile.multiband_with_gradient(at(i), &bands, s);
                    core::iter::once(v).chain(g)
                })
                .collect();
            assert_eq!(
                bits(&got),
                bits(&want),
                "gradient D {D}, K {K}, first {first}, {decorrelation:?}"
            );
        }
    }
    rows
}

/// For 3D tiles also the projected modes, value and gradient.
fn check_projected<const N: usize, const K: usize>(first: i32, width: f64) {
    let t = Handle::generated(N as u32, 3, 9);
    let tile = Tile::<_, N, 3>::generate(vec![0.0f32; N * N * N], 9).unwrap();
    let w: [f32; K] = core::array::from_fn(|i| 1.0 / (1.0 + i as f32));
    let normal = [0.2f32, 0.9, -0.1];
    let s = s_of(width);
    let origin = [0.1, -3.7, 1.0e6 + 0.5];
    let step = [0.37, 0.011, -0.25];
    const COUNT: usize = 9;
    let at = |i: usize| -> [f64; 3] { core::array::from_fn(|a| origin[a] + i as f64 * step[a]) };
    for (flag, decorrelation) in DECORRELATIONS {
        let bands = Bands::new(first, w)
            .unwrap()
            .with_decorrelation(decorrelation);
        let e = eval(WN_EVAL_MULTIBAND_PROJECTED | flag, normal, first, &w, width);
        let got = fill_row(&t, &e, &origin, &step, COUNT, 1);
        let want: Vec<f32> = (0..COUNT)
            .map(|i| tile.multiband_projected(at(i), normal, &bands, s))
            .collect();
        assert_eq!(
            bits(&got),
            bits(&want),
            "projected K {K}, {decorrelation:?}"
        );
        let e = eval(
            WN_EVAL_MULTIBAND_PROJECTED_GRADIENT | flag,
            normal,
            first,
            &w,
            width,
        );
        let got = fill_row(&t, &e, &origin, &step, COUNT, 4);
        let want: Vec<f32> = (0..COUNT)
            .flat_map(|i| {
                let (v, g) = tile.multiband_projected_with_gradient(at(i), normal, &bands, s);
                core::iter::once(v).chain(g)
            })
            .collect();
        assert_eq!(
            bits(&got),
            bits(&want),
            "projected gradient K {K}, {decorrelation:?}"
        );
    }
}

#[test]
fn decorrelated_fills_equal_the_core_in_every_dimension() {
    for width in [0.0, 0.01, 0.3] {
        let rows = [
            check_multiband::<64, 1, 4>(-4, width),
            check_multiband::<16, 2, 4>(-4, width),
            check_multiband::<16, 3, 4>(-4, width),
            check_multiband::<8, 4, 4>(-4, width),
        ];
        // The decorrelation reaches the core: offsets, rotations and aperiodic bands differ
        // (rotations are the offsets alone in 1D and 4D).
        for (d, rows) in rows.iter().enumerate() {
            assert_ne!(rows[0], rows[2], "aperiodic = offsets, d = {}", d + 1);
            if d == 1 || d == 2 {
                assert_ne!(rows[0], rows[1], "rotations = offsets, d = {}", d + 1);
            } else {
                assert_eq!(bits(&rows[0]), bits(&rows[1]), "d = {}", d + 1);
            }
        }
        check_projected::<16, 3>(-3, width);
    }
}

/// Every band count, also near the top of the band range where the C API pads in front: the
/// padded bands evaluate as `Bands<K>` with each decorrelation.
#[test]
fn decorrelated_fills_equal_bands_of_every_count() {
    macro_rules! check_k {
        ($($k:literal)*) => {$(
            for first in [-6i32, 999 - $k, -1001] {
                check_multiband::<16, 2, $k>(first, 0.05);
            }
        )*};
    }
    check_k!(1 2 3 5 8 13 16);
    check_projected::<8, 16>(-5, 0.0);
    check_projected::<8, 2>(996, 0.0);
}

/// `WN_EVAL_PLAIN_GRADIENT` writes `[value, gradient]` per point, `wn_sample_gradient`'s bits.
#[test]
fn plain_gradient_fills_are_sample_gradient() {
    fn check<const N: usize, const D: usize>() {
        let t = Handle::generated(N as u32, D as u32, 3);
        let origin: [f64; D] = core::array::from_fn(|a| -2.1 + 0.7 * a as f64);
        let step: [f64; D] = core::array::from_fn(|a| 0.31 - 0.04 * a as f64);
        let e = eval(WN_EVAL_PLAIN_GRADIENT, [0.0; 3], 0, &[], 0.0);
        let got = fill_row(&t, &e, &origin, &step, 11, D + 1);
        for i in 0..11 {
            let p: [f64; D] = core::array::from_fn(|a| origin[a] + i as f64 * step[a]);
            let (mut v, mut g) = (SENTINEL, [SENTINEL; 4]);
            assert_eq!(
                unsafe { wn_sample_gradient(t.0, p.as_ptr(), D, &mut v, g.as_mut_ptr()) },
                OK
            );
            let want: Vec<f32> = core::iter::once(v).chain(g[..D].iter().copied()).collect();
            assert_eq!(
                bits(&got[i * (D + 1)..(i + 1) * (D + 1)]),
                bits(&want),
                "D {D}, i {i}"
            );
        }
    }
    check::<64, 1>();
    check::<16, 2>();
    check::<16, 3>();
    check::<8, 4>();
}

/// A gradient plane: rows of `(d + 1) * width` floats, `row_stride` floats apart, the gaps
/// untouched; a stride below a row's floats is `WN_ERR_SIZE`.
#[test]
fn gradient_planes_lay_out_rows_of_d_plus_one_floats() {
    let t = Handle::generated(16, 2, 8);
    let w = [1.0f32, 0.5, 0.25];
    let origin = [0.4f64, -1.3];
    let (su, sv) = ([0.21f64, 0.03], [-0.02f64, 0.17]);
    let (width, height) = (7usize, 4usize);
    for (flag, _) in &DECORRELATIONS[..2] {
        let e = eval(WN_EVAL_MULTIBAND_GRADIENT | flag, [0.0; 3], -3, &w, 0.02);
        let plane = |out: &mut [f32], stride: usize| unsafe {
            wn_fill_plane(
                t.0,
                &e,
                origin.as_ptr(),
                su.as_ptr(),
                sv.as_ptr(),
                2,
                width,
                height,
                out.as_mut_ptr(),
                stride,
            )
        };
        let stride = 3 * width + 2;
        let mut out = vec![SENTINEL; (height - 1) * stride + 3 * width + 1];
        assert_eq!(plane(&mut out, 3 * width - 1), WnStatus::WnErrSize);
        assert!(out.iter().all(|&v| v == SENTINEL));
        assert_eq!(plane(&mut out, stride), OK);
        assert_eq!(out[out.len() - 1], SENTINEL);
        for j in 0..height {
            let o: Vec<f64> = (0..2).map(|a| origin[a] + j as f64 * sv[a]).collect();
            let row = fill_row(&t, &e, &o, &su, width, 3);
            assert_eq!(
                bits(&out[j * stride..j * stride + 3 * width]),
                bits(&row),
                "row {j}"
            );
            if j + 1 < height {
                assert_eq!(out[j * stride + 3 * width..(j + 1) * stride], [SENTINEL; 2]);
            }
        }
        // A stride of exactly a row's floats is dense.
        let mut dense = vec![SENTINEL; height * 3 * width];
        assert_eq!(plane(&mut dense, 3 * width), OK);
        for j in 0..height {
            assert_eq!(
                bits(&dense[j * 3 * width..(j + 1) * 3 * width]),
                bits(&out[j * stride..j * stride + 3 * width])
            );
        }
    }
}

/// Unknown decorrelations, a decorrelation in a mode without bands and unknown modes are
/// `WN_ERR_UNSUPPORTED`; the projected gradient mode needs a 3D tile; a gradient output beyond
/// the address space is `WN_ERR_SIZE`. Nothing is written.
#[test]
fn invalid_modes_are_refused_and_write_nothing() {
    let t2 = Handle::generated(8, 2, 1);
    let t3 = Handle::generated(8, 3, 1);
    let w = [1.0f32, 0.5];
    let o = [0.0f64; 3];
    let st = [0.5f64; 3];
    let mut out = vec![SENTINEL; 64];
    let row = |t: &Handle, mode: u32, dims: usize, count: usize, out: &mut [f32]| unsafe {
        let e = eval(mode, [0.0, 0.0, 1.0], -2, &w, 0.1);
        wn_fill_row(
            t.0,
            &e,
            o.as_ptr(),
            st.as_ptr(),
            dims,
            count,
            out.as_mut_ptr(),
        )
    };
    let unsupported = [
        WN_EVAL_MULTIBAND | 0x300,
        WN_EVAL_MULTIBAND | 0x400,
        WN_EVAL_MULTIBAND | 0x1_0000,
        WN_EVAL_MULTIBAND | 0x8000_0000,
        WN_EVAL_MULTIBAND_GRADIENT | 0xff00,
        WN_EVAL_MULTIBAND | WN_DECORRELATION_ROTATIONS | WN_DECORRELATION_APERIODIC,
        WN_EVAL_PLAIN | WN_DECORRELATION_ROTATIONS,
        WN_EVAL_PLAIN | WN_DECORRELATION_APERIODIC,
        WN_EVAL_PLAIN_GRADIENT | WN_DECORRELATION_APERIODIC,
        7,
        0xff,
        7 | WN_DECORRELATION_APERIODIC,
        u32::MAX,
    ];
    for mode in unsupported {
        assert_eq!(
            row(&t2, mode, 2, 4, &mut out),
            WnStatus::WnErrUnsupported,
            "{mode:#x}"
        );
    }
    for mode in [
        WN_EVAL_PROJECTED | WN_DECORRELATION_APERIODIC,
        WN_EVAL_PROJECTED | 0x300,
    ] {
        assert_eq!(
            row(&t3, mode, 3, 4, &mut out),
            WnStatus::WnErrUnsupported,
            "{mode:#x}"
        );
    }
    for mode in [
        WN_EVAL_MULTIBAND_PROJECTED_GRADIENT,
        WN_EVAL_MULTIBAND_PROJECTED_GRADIENT | WN_DECORRELATION_APERIODIC,
    ] {
        assert_eq!(
            row(&t2, mode, 2, 4, &mut out),
            WnStatus::WnErrDimension,
            "{mode:#x}"
        );
    }
    // (d + 1) * count overflows, or passes the address space.
    for count in [usize::MAX / 2, usize::MAX / 3 + 1, isize::MAX as usize / 8] {
        assert_eq!(
            row(&t2, WN_EVAL_PLAIN_GRADIENT, 2, count, &mut out),
            WnStatus::WnErrSize,
            "{count}"
        );
    }
    // The band errors hold with a decorrelation too.
    let nan = [f32::NAN];
    let e = eval(
        WN_EVAL_MULTIBAND | WN_DECORRELATION_APERIODIC,
        [0.0; 3],
        0,
        &nan,
        0.0,
    );
    let s = unsafe { wn_fill_row(t2.0, &e, o.as_ptr(), st.as_ptr(), 2, 4, out.as_mut_ptr()) };
    assert_eq!(s, WnStatus::WnErrWeight);
    let e = eval(
        WN_EVAL_MULTIBAND_GRADIENT | WN_DECORRELATION_ROTATIONS,
        [0.0; 3],
        1000,
        &w,
        0.0,
    );
    let s = unsafe { wn_fill_row(t2.0, &e, o.as_ptr(), st.as_ptr(), 2, 4, out.as_mut_ptr()) };
    assert_eq!(s, WnStatus::WnErrBandRange);
    assert!(out.iter().all(|&v| v == SENTINEL));
    // The same modes with known decorrelations pass.
    assert_eq!(
        row(
            &t2,
            WN_EVAL_MULTIBAND | WN_DECORRELATION_APERIODIC,
            2,
            4,
            &mut out
        ),
        OK
    );
    assert_eq!(
        row(
            &t2,
            WN_EVAL_PLAIN | WN_DECORRELATION_OFFSETS,
            2,
            4,
            &mut out
        ),
        OK
    );
    assert_eq!(row(&t2, WN_EVAL_PLAIN_GRADIENT, 2, 4, &mut out), OK);
    assert!(out[..12].iter().all(|&v| v != SENTINEL) && out[12..].iter().all(|&v| v == SENTINEL));
}

/// Seamless textures: offsets everywhere and rotations on 1D and 4D tiles (where they are the
/// offsets alone) equal the core's `Seamless`; aperiodic bands, rotations on 2D and 3D tiles and
/// the gradient modes are `WN_ERR_UNSUPPORTED`, before the sizes are looked at.
#[test]
fn seamless_fills_take_the_periodic_decorrelations_only() {
    let w = [1.0f32, 0.5, 0.25];
    fn core_texture<const N: usize, const D: usize>(
        decorrelation: Decorrelation,
        sizes: [usize; 1],
    ) -> Vec<f32> {
        let tile = Tile::<_, N, D>::generate(vec![0.0f32; N.pow(D as u32)], 5).unwrap();
        let bands = Bands::new(-3, [1.0f32, 0.5, 0.25])
            .unwrap()
            .with_decorrelation(decorrelation);
        let texture = Seamless::multiband(&tile, &bands, [0.25; D], sizes).unwrap();
        let mut out = vec![0.0f32; sizes[0]];
        tile.fill(texture.grid(), &texture.eval(), &mut out)
            .unwrap();
        out
    }
    let seamless = |t: &Handle, mode: u32, d: usize, sizes: &[usize], out: &mut [f32]| unsafe {
        let e = eval(mode, [0.0, 0.0, 1.0], -3, &w, 0.0);
        let origin = [0.25f64; 4];
        wn_fill_seamless(
            t.0,
            &e,
            origin.as_ptr(),
            d,
            sizes.as_ptr(),
            sizes.len(),
            out.as_mut_ptr(),
        )
    };
    let t1 = Handle::generated(32, 1, 5);
    let t4 = Handle::generated(8, 4, 5);
    for (flag, decorrelation) in &DECORRELATIONS[..2] {
        let mut out = vec![SENTINEL; 24];
        assert_eq!(
            seamless(&t1, WN_EVAL_MULTIBAND | flag, 1, &[24], &mut out),
            OK
        );
        assert_eq!(
            bits(&out),
            bits(&core_texture::<32, 1>(*decorrelation, [24]))
        );
        assert_eq!(
            seamless(&t4, WN_EVAL_MULTIBAND | flag, 4, &[24], &mut out),
            OK
        );
        assert_eq!(
            bits(&out),
            bits(&core_texture::<8, 4>(*decorrelation, [24]))
        );
    }
    let mut out = vec![SENTINEL; 64];
    for (t, d) in [
        (&t1, 1),
        (&Handle::generated(16, 2, 5), 2),
        (&Handle::generated(8, 3, 5), 3),
        (&t4, 4),
    ] {
        let mut refused = vec![
            WN_EVAL_MULTIBAND | WN_DECORRELATION_APERIODIC,
            WN_EVAL_PLAIN_GRADIENT,
            WN_EVAL_MULTIBAND_GRADIENT,
            WN_EVAL_MULTIBAND | 0x300,
        ];
        if d == 2 || d == 3 {
            refused.push(WN_EVAL_MULTIBAND | WN_DECORRELATION_ROTATIONS);
        }
        for mode in refused {
            // Sizes of 0: refused for the mode, not for the size.
            assert_eq!(
                seamless(t, mode, d, &[0], &mut out),
                WnStatus::WnErrUnsupported,
                "d {d}, {mode:#x}"
            );
            assert_eq!(
                seamless(t, mode, d, &[8], &mut out),
                WnStatus::WnErrUnsupported,
                "d {d}, {mode:#x}"
            );
        }
        assert_eq!(
            seamless(t, WN_EVAL_MULTIBAND, d, &[0], &mut out),
            WnStatus::WnErrSize
        );
    }
    assert!(out.iter().all(|&v| v == SENTINEL));
}
