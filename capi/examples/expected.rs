//! Writes the values the C test (tests/c/test_capi.c) expects, as a C header: every value is
//! computed here by the core (`wavelet_noise::Tile`, `Bands<K>` of the exact band count)
//! directly, never through the C API, so the C test compares the FFI path against Rust.
//!
//! The header also carries the pinned golden values (the test kit's table, the one the
//! Rust tests check) so that the C test checks the same pins without a copy of its own.
//!
//! With a second path it also writes the same values as C# (`WnExpected.cs`, for the C# binding's
//! test under Mono, capi/bindings/csharp/tests): one computation, two renderings.
//!
//! `cargo run --release --example expected -- OUT.h [OUT.cs]` (run-c-test.sh writes the header,
//! .ci/plugins.sh both).

use std::fmt::Write as _;

use wavelet_noise::{Bands, Decorrelation, Footprint, FootprintBands, Tile};

use wavelet_noise_testkit::golden;

use golden::fnv1a;

/// The documented footprint conversion: `s = (float)log2(width)` for `width > 0`, else `-inf`.
fn s_of(width: f64) -> f32 {
    if width > 0.0 {
        libm::log2(width) as f32
    } else {
        f32::NEG_INFINITY
    }
}

/// Band parameters as C passes them.
#[derive(Clone)]
struct BandCase {
    first: i32,
    weights: Vec<f32>,
    footprint: f64,
}

fn band_cases() -> Vec<BandCase> {
    let sixteen: Vec<f32> = (0..16)
        .map(|i| 0.8f32.powi(i) * if i % 3 == 2 { -1.0 } else { 1.0 })
        .collect();
    let four = vec![1.0f32, 0.5, 0.25, 0.125];
    vec![
        BandCase {
            first: -3,
            weights: four.clone(),
            footprint: libm::exp2(-1.5),
        },
        BandCase {
            first: -5,
            weights: sixteen.clone(),
            footprint: 0.0,
        },
        BandCase {
            first: 0,
            weights: vec![1.0],
            footprint: 1.0e-3,
        },
        // Near the top of the band range: the C API pads these bands at the front.
        BandCase {
            first: 990,
            weights: vec![1.0, -0.5, 0.25, 0.7, 0.1, 0.3, 0.2],
            footprint: libm::exp2(-994.3),
        },
        BandCase {
            first: -2,
            weights: vec![],
            footprint: 1.0,
        },
        BandCase {
            first: -4,
            weights: four.clone(),
            footprint: f64::NAN,
        },
        BandCase {
            first: -4,
            weights: four,
            footprint: f64::INFINITY,
        },
        BandCase {
            first: -8,
            weights: sixteen,
            footprint: 0.02,
        },
    ]
}

/// `f(Bands::<K>::new(first, weights))` with `K` the exact count.
fn with_bands<R>(case: &BandCase, f: impl BandsFn<R>) -> R {
    fn go<const K: usize, R>(case: &BandCase, f: impl BandsFn<R>) -> R {
        let w: [f32; K] = core::array::from_fn(|i| case.weights[i]);
        f.call(&Bands::new(case.first, w).expect("valid bands"))
    }
    match case.weights.len() {
        0 => go::<0, R>(case, f),
        1 => go::<1, R>(case, f),
        3 => go::<3, R>(case, f),
        4 => go::<4, R>(case, f),
        7 => go::<7, R>(case, f),
        16 => go::<16, R>(case, f),
        k => panic!("no Bands<{k}> instantiated here"),
    }
}

/// A closure generic over the band count.
trait BandsFn<R> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> R;
}

struct Multiband<'a, const N: usize, const D: usize> {
    tile: &'a Tile<Vec<f32>, N, D>,
    p: [f64; D],
    s: f32,
}

impl<const N: usize, const D: usize> BandsFn<f32> for Multiband<'_, N, D> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> f32 {
        self.tile.multiband(self.p, bands, self.s)
    }
}

struct MultibandProjected<'a, const N: usize> {
    tile: &'a Tile<Vec<f32>, N, 3>,
    p: [f64; 3],
    normal: [f32; 3],
    s: f32,
}

impl<const N: usize> BandsFn<f32> for MultibandProjected<'_, N> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> f32 {
        self.tile
            .multiband_projected(self.p, self.normal, bands, self.s)
    }
}

/// The footprint of the curl and 4D time entry points: the width rounded to `f32`, a width
/// `<= 0` or NaN as zero.
fn footprint_of(width: f64) -> Footprint<3> {
    Footprint::Width(if width > 0.0 { width as f32 } else { 0.0 })
}

struct CurlFootprint<'a, const N: usize> {
    tile: &'a Tile<Vec<f32>, N, 3>,
    p: [f64; 3],
    footprint: Footprint<3>,
}

impl<const N: usize> BandsFn<[f32; 3]> for CurlFootprint<'_, N> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> [f32; 3] {
        self.tile
            .curl_footprint(self.p, &self.footprint, &FootprintBands::new(*bands))
    }
}

struct Time<'a, const N: usize> {
    tile: &'a Tile<Vec<f32>, N, 4>,
    p: [f64; 4],
    footprint: Footprint<3>,
}

impl<const N: usize> BandsFn<f32> for Time<'_, N> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> f32 {
        self.tile.multiband(
            self.p,
            &FootprintBands::new(*bands),
            self.footprint.log2_width(),
        )
    }
}

/// Curl (3D tiles) and 4D time values at every point, each with a band case.
struct FlowCase {
    n: usize,
    d: usize,
    seed: u64,
    p: [f64; 4],
    bands: BandCase,
    /// `curl` and `curl_footprint` for 3D tiles, the time-varying multiband value in
    /// `curl[0]` for 4D tiles.
    curl: [f32; 3],
    curl_footprint: [f32; 3],
}

fn curl_cases<const N: usize>(seed: u64, out: &mut Vec<FlowCase>) {
    let tile =
        Tile::<_, N, 3>::generate(vec![0.0f32; Tile::<Vec<f32>, N, 3>::LEN], seed).expect("tile");
    let bands = band_cases();
    for (i, p4) in POINTS.iter().enumerate() {
        let p = [p4[0], p4[1], p4[2]];
        // Every band case at every point: cheap, and it covers the padded and empty sets.
        for band in bands.iter().skip(i % 2).step_by(2) {
            let footprint = footprint_of(band.footprint);
            out.push(FlowCase {
                n: N,
                d: 3,
                seed,
                p: *p4,
                bands: band.clone(),
                curl: tile.curl(p),
                curl_footprint: with_bands(
                    band,
                    CurlFootprint {
                        tile: &tile,
                        p,
                        footprint,
                    },
                ),
            });
        }
    }
}

fn time_cases<const N: usize>(seed: u64, out: &mut Vec<FlowCase>) {
    let tile =
        Tile::<_, N, 4>::generate(vec![0.0f32; Tile::<Vec<f32>, N, 4>::LEN], seed).expect("tile");
    let bands = band_cases();
    for (i, p) in POINTS.iter().enumerate() {
        for band in bands.iter().skip(i % 2).step_by(2) {
            let footprint = footprint_of(band.footprint);
            let v = with_bands(
                band,
                Time {
                    tile: &tile,
                    p: *p,
                    footprint,
                },
            );
            out.push(FlowCase {
                n: N,
                d: 4,
                seed,
                p: *p,
                bands: band.clone(),
                curl: [v, 0.0, 0.0],
                curl_footprint: [0.0; 3],
            });
        }
    }
}

const POINTS: [[f64; 4]; 11] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.5, 1.5, 2.5, 3.5],
    [1.25, -7.5, 1000.0625, 3.3],
    [-0.1, 2.9, 15.999, -31.5],
    [1.0e9 + 0.25, -2.0e9 - 0.75, 3.0e9 + 0.125, 7.0],
    [1.0e15 + 0.5, 0.3, -1.0e15 - 0.25, 1.0e15],
    [f64::NAN, 1.0, 2.0, 3.0],
    [1.0, f64::INFINITY, 2.0, 3.0],
    [-1.0e-310, 1.0e-40, 5.0e-324, -0.0],
    [f32::MAX as f64, -(f32::MAX as f64), 1.0e30, 1.0e300],
    [12.7, 0.33, -5.9, 2.2],
];

const NORMALS: [[f32; 3]; 6] = [
    [0.0, 0.0, 1.0],
    [0.3, -0.4, 0.5],
    [1.0e-20, 2.0e-20, -1.0e-20],
    [0.0, 0.0, 0.0],
    [f32::INFINITY, 1.0, 0.0],
    [10.0, 10.0, 10.0],
];

struct PointCase {
    n: usize,
    d: usize,
    seed: u64,
    p: [f64; 4],
    normal: [f32; 3],
    bands: BandCase,
    sample: f32,
    gradient: [f32; 4],
    projected: f32,
    multiband: f32,
    multiband_projected: f32,
}

fn point_cases<const N: usize, const D: usize>(
    seed: u64,
    projected: impl Fn(&Tile<Vec<f32>, N, D>, [f64; D], [f32; 3], &BandCase) -> (f32, f32),
    out: &mut Vec<PointCase>,
) {
    let tile =
        Tile::<_, N, D>::generate(vec![0.0f32; Tile::<Vec<f32>, N, D>::LEN], seed).expect("tile");
    let bands = band_cases();
    for (i, p4) in POINTS.iter().enumerate() {
        let p: [f64; D] = core::array::from_fn(|a| p4[a]);
        let normal = NORMALS[i % NORMALS.len()];
        // Shifted by D so that every band case meets finite points on some tile.
        let band = bands[(i + D) % bands.len()].clone();
        let (value, g) = tile.sample_with_gradient(p);
        assert_eq!(value.to_bits(), tile.sample(p).to_bits());
        let mut gradient = [0.0f32; 4];
        gradient[..D].copy_from_slice(&g);
        let multiband = with_bands(
            &band,
            Multiband {
                tile: &tile,
                p,
                s: s_of(band.footprint),
            },
        );
        let (pr, mbp) = projected(&tile, p, normal, &band);
        out.push(PointCase {
            n: N,
            d: D,
            seed,
            p: *p4,
            normal,
            bands: band,
            sample: value,
            gradient,
            projected: pr,
            multiband,
            multiband_projected: mbp,
        });
    }
}

fn no_projection<const N: usize, const D: usize>(
    _: &Tile<Vec<f32>, N, D>,
    _: [f64; D],
    _: [f32; 3],
    _: &BandCase,
) -> (f32, f32) {
    (0.0, 0.0)
}

fn projection<const N: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    p: [f64; 3],
    normal: [f32; 3],
    band: &BandCase,
) -> (f32, f32) {
    let s = s_of(band.footprint);
    (
        tile.sample_projected(p, normal),
        with_bands(band, MultibandProjected { tile, p, normal, s }),
    )
}

const WN_EVAL_PLAIN: u32 = 0;
const WN_EVAL_PROJECTED: u32 = 1;
const WN_EVAL_MULTIBAND: u32 = 2;
const WN_EVAL_MULTIBAND_PROJECTED: u32 = 3;
const ROW: usize = 32;

struct RowCase {
    n: usize,
    d: usize,
    seed: u64,
    mode: u32,
    normal: [f32; 3],
    bands: BandCase,
    origin: [f64; 4],
    step: [f64; 4],
    values: [f32; ROW],
}

/// The row's points by the documented formula `origin[a] + (double)i * step[a]`.
fn row_points<const D: usize>(origin: [f64; 4], step: [f64; 4]) -> [[f64; D]; ROW] {
    core::array::from_fn(|i| core::array::from_fn(|a| origin[a] + i as f64 * step[a]))
}

fn row_case<const N: usize, const D: usize>(
    seed: u64,
    mode: u32,
    bands: BandCase,
    origin: [f64; 4],
    step: [f64; 4],
    eval: impl Fn(&Tile<Vec<f32>, N, D>, [f64; D]) -> f32,
) -> RowCase {
    let tile =
        Tile::<_, N, D>::generate(vec![0.0f32; Tile::<Vec<f32>, N, D>::LEN], seed).expect("tile");
    let values = row_points::<D>(origin, step).map(|p| eval(&tile, p));
    RowCase {
        n: N,
        d: D,
        seed,
        mode,
        normal: ROW_NORMAL,
        bands,
        origin,
        step,
        values,
    }
}

const ROW_NORMAL: [f32; 3] = [0.2, 0.9, -0.1];

fn row_cases() -> Vec<RowCase> {
    let mb = BandCase {
        first: -4,
        weights: vec![1.0, 0.6, 0.3],
        footprint: 0.01,
    };
    let many = band_cases()[1].clone();
    let none = BandCase {
        first: 0,
        weights: vec![],
        footprint: 0.0,
    };
    let o3 = [0.1, -3.7, 1.0e6 + 0.5, 0.0];
    let s3 = [0.37, 0.011, -0.25, 0.0];
    vec![
        row_case::<64, 1>(
            2,
            WN_EVAL_PLAIN,
            none.clone(),
            [-5.5, 0.0, 0.0, 0.0],
            [0.77, 0.0, 0.0, 0.0],
            |t, p| t.sample(p),
        ),
        row_case::<32, 2>(
            11,
            WN_EVAL_PLAIN,
            none.clone(),
            [0.1, -3.3, 0.0, 0.0],
            [0.37, 0.05, 0.0, 0.0],
            |t, p| t.sample(p),
        ),
        row_case::<16, 3>(0, WN_EVAL_PROJECTED, none, o3, s3, |t, p| {
            t.sample_projected(p, ROW_NORMAL)
        }),
        row_case::<16, 3>(0, WN_EVAL_MULTIBAND, mb.clone(), o3, s3, |t, p| {
            with_bands(
                &mb,
                Multiband {
                    tile: t,
                    p,
                    s: s_of(mb.footprint),
                },
            )
        }),
        row_case::<16, 3>(
            0,
            WN_EVAL_MULTIBAND_PROJECTED,
            mb.clone(),
            o3,
            s3,
            |t, p| {
                with_bands(
                    &mb,
                    MultibandProjected {
                        tile: t,
                        p,
                        normal: ROW_NORMAL,
                        s: s_of(mb.footprint),
                    },
                )
            },
        ),
        row_case::<8, 4>(
            1,
            WN_EVAL_MULTIBAND,
            many.clone(),
            [0.3, 0.6, 0.9, 1.2],
            [0.1, -0.2, 0.3, 0.45],
            |t, p| {
                with_bands(
                    &many,
                    Multiband {
                        tile: t,
                        p,
                        s: s_of(many.footprint),
                    },
                )
            },
        ),
    ]
}

const WN_EVAL_PLAIN_GRADIENT: u32 = 4;
const WN_EVAL_MULTIBAND_GRADIENT: u32 = 5;
const WN_EVAL_MULTIBAND_PROJECTED_GRADIENT: u32 = 6;
const WN_DECORRELATION_ROTATIONS: u32 = 0x100;
const WN_DECORRELATION_APERIODIC: u32 = 0x200;
/// The points of a row of the decorrelation and gradient modes.
const MODE_ROW: usize = 8;

/// A row of `MODE_ROW` points in a mode with a decorrelation or a gradient: `floats` per point.
struct ModeRow {
    n: usize,
    d: usize,
    seed: u64,
    mode: u32,
    bands: BandCase,
    origin: [f64; 4],
    step: [f64; 4],
    floats: usize,
    values: Vec<f32>,
}

/// The core's value (and gradient) of `mode` at each point, with `Bands<K>` of the exact count
/// and the mode's decorrelation.
struct ModeValues<'a, const N: usize, const D: usize> {
    tile: &'a Tile<Vec<f32>, N, D>,
    points: &'a [[f64; D]],
    mode: u32,
}

impl<const N: usize, const D: usize> ModeValues<'_, N, D> {
    fn decorrelation(&self) -> Decorrelation {
        match self.mode & !0xff {
            WN_DECORRELATION_ROTATIONS => Decorrelation::Rotations,
            WN_DECORRELATION_APERIODIC => Decorrelation::Aperiodic,
            _ => Decorrelation::Offsets,
        }
    }
}

impl<const N: usize, const D: usize> BandsFn<Vec<f32>> for ModeValues<'_, N, D> {
    fn call<const K: usize>(self, bands: &Bands<K>) -> Vec<f32> {
        let bands = bands.with_decorrelation(self.decorrelation());
        let mut out = Vec::new();
        for &p in self.points {
            out.extend(mode_value(self.tile, p, self.mode, &bands));
        }
        out
    }
}

/// The core's floats of `mode` at one point of a mode row.
fn mode_value<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    p: [f64; D],
    mode: u32,
    bands: &Bands<K>,
) -> Vec<f32> {
    let s = s_of(MODE_FOOTPRINT);
    let p3 = || [p[0], p[1], p[2]];
    let tile3 = || {
        (tile as &dyn core::any::Any)
            .downcast_ref::<Tile<Vec<f32>, N, 3>>()
            .expect("a projected mode on a 3D tile")
    };
    match mode & 0xff {
        WN_EVAL_MULTIBAND => vec![tile.multiband(p, bands, s)],
        WN_EVAL_MULTIBAND_PROJECTED => {
            vec![tile3().multiband_projected(p3(), ROW_NORMAL, bands, s)]
        }
        WN_EVAL_PLAIN_GRADIENT => {
            let (v, g) = tile.sample_with_gradient(p);
            core::iter::once(v).chain(g).collect()
        }
        WN_EVAL_MULTIBAND_GRADIENT => {
            let (v, g) = tile.multiband_with_gradient(p, bands, s);
            core::iter::once(v).chain(g).collect()
        }
        WN_EVAL_MULTIBAND_PROJECTED_GRADIENT => {
            let (v, g) = tile3().multiband_projected_with_gradient(p3(), ROW_NORMAL, bands, s);
            core::iter::once(v).chain(g).collect()
        }
        m => panic!("mode {m} has no mode row"),
    }
}

/// The footprint of every mode row.
const MODE_FOOTPRINT: f64 = 0.01;

fn mode_row<const N: usize, const D: usize>(seed: u64, mode: u32, weights: &[f32]) -> ModeRow {
    let tile =
        Tile::<_, N, D>::generate(vec![0.0f32; Tile::<Vec<f32>, N, D>::LEN], seed).expect("tile");
    let origin = [0.1, -3.7, 1.0e3 + 0.5, 2.25];
    let step = [0.37, 0.011, -0.25, 0.125];
    let points: Vec<[f64; D]> = (0..MODE_ROW)
        .map(|i| core::array::from_fn(|a| origin[a] + i as f64 * step[a]))
        .collect();
    let bands = BandCase {
        first: -4,
        weights: weights.to_vec(),
        footprint: MODE_FOOTPRINT,
    };
    let values = with_bands(
        &bands,
        ModeValues {
            tile: &tile,
            points: &points,
            mode,
        },
    );
    let floats = values.len() / MODE_ROW;
    ModeRow {
        n: N,
        d: D,
        seed,
        mode,
        bands,
        origin,
        step,
        floats,
        values,
    }
}

/// Every decorrelation in the value modes and every gradient mode, in each dimension.
fn mode_rows() -> Vec<ModeRow> {
    let three = [1.0f32, 0.6, 0.3];
    let sixteen: Vec<f32> = band_cases()[1].weights.clone();
    let (rot, ap) = (WN_DECORRELATION_ROTATIONS, WN_DECORRELATION_APERIODIC);
    vec![
        mode_row::<64, 1>(2, WN_EVAL_MULTIBAND | ap, &three),
        mode_row::<32, 2>(11, WN_EVAL_MULTIBAND | rot, &three),
        mode_row::<32, 2>(11, WN_EVAL_MULTIBAND | ap, &three),
        mode_row::<16, 3>(0, WN_EVAL_MULTIBAND | ap, &sixteen),
        mode_row::<16, 3>(0, WN_EVAL_MULTIBAND_PROJECTED | rot, &three),
        mode_row::<16, 3>(0, WN_EVAL_MULTIBAND_PROJECTED | ap, &three),
        mode_row::<8, 4>(1, WN_EVAL_MULTIBAND | ap, &sixteen),
        mode_row::<32, 2>(11, WN_EVAL_PLAIN_GRADIENT, &[]),
        mode_row::<64, 1>(2, WN_EVAL_MULTIBAND_GRADIENT | rot, &three),
        mode_row::<16, 3>(0, WN_EVAL_MULTIBAND_GRADIENT | rot, &three),
        mode_row::<16, 3>(0, WN_EVAL_MULTIBAND_PROJECTED_GRADIENT, &three),
        mode_row::<8, 4>(1, WN_EVAL_MULTIBAND_GRADIENT, &sixteen),
    ]
}

macro_rules! all_sizes {
    ($($n:literal x $d:literal),* $(,)?) => {
        vec![$(($n, $d, size_seed($n, $d), {
            let tile = Tile::<_, $n, $d>::generate(
                vec![0.0f32; Tile::<Vec<f32>, $n, $d>::LEN],
                size_seed($n, $d),
            )
            .expect("tile");
            fnv1a(tile.coefficients())
        })),*]
    };
}

fn size_seed(n: u64, d: u64) -> u64 {
    n * 131 + d
}

fn hex_floats(values: &[f32]) -> String {
    values
        .iter()
        .map(|v| format!("0x{:08x}u", v.to_bits()))
        .collect::<Vec<_>>()
        .join(", ")
}

fn hex_doubles(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("0x{:016x}ull", v.to_bits()))
        .collect::<Vec<_>>()
        .join(", ")
}

fn bands_fields(b: &BandCase) -> String {
    let mut w = [0.0f32; 16];
    w[..b.weights.len()].copy_from_slice(&b.weights);
    format!(
        "{}, {}, {{{}}}, 0x{:016x}ull",
        b.first,
        b.weights.len(),
        hex_floats(&w),
        b.footprint.to_bits()
    )
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: expected OUT.h [OUT.cs]");
    let cs_path = std::env::args().nth(2);
    let mut h = String::new();
    writeln!(
        h,
        "/* Generated by capi/examples/expected.rs: values computed by the Rust core"
    )
    .unwrap();
    writeln!(
        h,
        " * directly (not through the C API). Floats and doubles are bit patterns. */"
    )
    .unwrap();
    writeln!(h, "#include <stddef.h>\n#include <stdint.h>\n").unwrap();

    // The layout of WnEval as Rust sees it (repr(C)); the C compiler must agree.
    use core::mem::{offset_of, size_of};
    use wavelet_noise_capi::WnEval;
    for (name, value) in [
        ("SIZEOF_EVAL", size_of::<WnEval>()),
        ("OFFSETOF_EVAL_MODE", offset_of!(WnEval, mode)),
        ("OFFSETOF_EVAL_FIRST_BAND", offset_of!(WnEval, first_band)),
        ("OFFSETOF_EVAL_NORMAL", offset_of!(WnEval, normal)),
        ("OFFSETOF_EVAL_WEIGHTS", offset_of!(WnEval, weights)),
        ("OFFSETOF_EVAL_BAND_COUNT", offset_of!(WnEval, band_count)),
        ("OFFSETOF_EVAL_FOOTPRINT", offset_of!(WnEval, footprint)),
        ("SIZEOF_STATUS", size_of::<wavelet_noise_capi::WnStatus>()),
    ] {
        writeln!(h, "#define WN_EXPECT_{name} {value}u").unwrap();
    }

    let sizes: Vec<(u64, u64, u64, u64)> = all_sizes![
        4 x 1, 8 x 1, 16 x 1, 32 x 1, 64 x 1, 128 x 1, 256 x 1, 512 x 1, 1024 x 1, 2048 x 1, 4096 x 1,
        4 x 2, 8 x 2, 16 x 2, 32 x 2, 64 x 2, 128 x 2, 256 x 2, 512 x 2, 1024 x 2,
        4 x 3, 8 x 3, 16 x 3, 32 x 3, 64 x 3, 128 x 3,
        4 x 4, 8 x 4, 16 x 4, 32 x 4,
    ];
    writeln!(
        h,
        "\ntypedef struct {{ uint32_t n, d; uint64_t seed, hash; }} WnExpectTile;"
    )
    .unwrap();
    writeln!(h, "static const WnExpectTile WN_EXPECT_TILES[] = {{").unwrap();
    for (n, d, seed, hash) in &sizes {
        writeln!(h, "    {{{n}u, {d}u, {seed}ull, 0x{hash:016x}ull}},").unwrap();
    }
    writeln!(h, "}};").unwrap();

    writeln!(
        h,
        "\n/* Pinned in testkit/src/golden.rs, not computed: the table the Rust tests check. */"
    )
    .unwrap();
    writeln!(h, "static const WnExpectTile WN_GOLDEN_TILES[] = {{").unwrap();
    for g in &golden::TILE_HASHES {
        writeln!(
            h,
            "    {{{}u, {}u, {}ull, 0x{:016x}ull}},",
            g.n, g.d, g.seed, g.hash
        )
        .unwrap();
    }
    writeln!(h, "}};").unwrap();
    let g = &golden::SAMPLED;
    let names: Vec<String> = golden::SAMPLED_NAMES
        .iter()
        .map(|name| format!("uint32_t {name};"))
        .collect();
    writeln!(h, "typedef struct {{\n    uint32_t n, d; uint64_t seed; uint64_t p[3]; uint32_t normal[3];\n    int32_t first_band; uint32_t weights[4]; uint32_t s;\n    {}\n}} WnGoldenValues;", names.join(" ")).unwrap();
    writeln!(
        h,
        "static const WnGoldenValues WN_GOLDEN_VALUES = {{\n    {}u, {}u, {}ull, {{{}}}, {{{}}},\n    {}, {{{}}}, {},\n    {}\n}};",
        g.tile.n,
        g.tile.d,
        g.tile.seed,
        hex_doubles(&g.point),
        hex_floats(&g.normal),
        g.first_band,
        hex_floats(&g.weights),
        hex_floats(&[g.s]),
        g.bits
            .iter()
            .map(|b| format!("0x{b:08x}u"))
            .collect::<Vec<_>>()
            .join(", "),
    )
    .unwrap();

    writeln!(h, "\ntypedef struct {{ int32_t first_band; uint32_t count; uint32_t weights[16]; uint64_t footprint; }} WnExpectBands;").unwrap();
    writeln!(h, "typedef struct {{\n    uint32_t n, d; uint64_t seed;\n    uint64_t p[4]; uint32_t normal[3]; WnExpectBands bands;\n    uint32_t sample, gradient[4], projected, multiband, multiband_projected;\n}} WnExpectPoint;").unwrap();
    let mut points = Vec::new();
    point_cases::<16, 1>(21, no_projection, &mut points);
    point_cases::<32, 2>(22, no_projection, &mut points);
    point_cases::<16, 3>(0, projection, &mut points);
    point_cases::<128, 3>(23, projection, &mut points);
    point_cases::<8, 4>(24, no_projection, &mut points);
    writeln!(h, "static const WnExpectPoint WN_EXPECT_POINTS[] = {{").unwrap();
    for c in &points {
        writeln!(
            h,
            "    {{{}u, {}u, {}ull, {{{}}}, {{{}}}, {{{}}}, {}, {{{}}}, {}, {}, {}}},",
            c.n,
            c.d,
            c.seed,
            hex_doubles(&c.p),
            hex_floats(&c.normal),
            bands_fields(&c.bands),
            hex_floats(&[c.sample]),
            hex_floats(&c.gradient),
            hex_floats(&[c.projected]),
            hex_floats(&[c.multiband]),
            hex_floats(&[c.multiband_projected]),
        )
        .unwrap();
    }
    writeln!(h, "}};").unwrap();

    writeln!(h, "\n/* wn_curl and wn_curl_footprint (d = 3), wn_multiband_4d (d = 4: the value in curl[0], time = p[3]). */").unwrap();
    writeln!(h, "typedef struct {{\n    uint32_t n, d; uint64_t seed; uint64_t p[4]; WnExpectBands bands;\n    uint32_t curl[3], curl_footprint[3];\n}} WnExpectFlow;").unwrap();
    let mut flows = Vec::new();
    curl_cases::<16>(0, &mut flows);
    curl_cases::<128>(23, &mut flows);
    time_cases::<8>(24, &mut flows);
    time_cases::<32>(25, &mut flows);
    writeln!(h, "static const WnExpectFlow WN_EXPECT_FLOWS[] = {{").unwrap();
    for c in &flows {
        writeln!(
            h,
            "    {{{}u, {}u, {}ull, {{{}}}, {{{}}}, {{{}}}, {{{}}}}},",
            c.n,
            c.d,
            c.seed,
            hex_doubles(&c.p),
            bands_fields(&c.bands),
            hex_floats(&c.curl),
            hex_floats(&c.curl_footprint),
        )
        .unwrap();
    }
    writeln!(h, "}};").unwrap();

    writeln!(h, "\n#define WN_EXPECT_ROW {ROW}").unwrap();
    writeln!(h, "typedef struct {{\n    uint32_t n, d; uint64_t seed; uint32_t mode; uint32_t normal[3]; WnExpectBands bands;\n    uint64_t origin[4], step[4]; uint32_t values[WN_EXPECT_ROW];\n}} WnExpectRow;").unwrap();
    writeln!(h, "static const WnExpectRow WN_EXPECT_ROWS[] = {{").unwrap();
    let rows = row_cases();
    for r in &rows {
        writeln!(
            h,
            "    {{{}u, {}u, {}ull, {}u, {{{}}}, {{{}}}, {{{}}}, {{{}}}, {{{}}}}},",
            r.n,
            r.d,
            r.seed,
            r.mode,
            hex_floats(&r.normal),
            bands_fields(&r.bands),
            hex_doubles(&r.origin),
            hex_doubles(&r.step),
            hex_floats(&r.values),
        )
        .unwrap();
    }
    writeln!(h, "}};").unwrap();
    writeln!(h, "\n/* Decorrelations (WN_DECORRELATION_* in the mode) and gradient modes: `floats` per point. */").unwrap();
    writeln!(h, "#define WN_EXPECT_MODE_ROW {MODE_ROW}").unwrap();
    writeln!(h, "typedef struct {{\n    uint32_t n, d; uint64_t seed; uint32_t mode; WnExpectBands bands;\n    uint64_t origin[4], step[4]; uint32_t floats; uint32_t values[WN_EXPECT_MODE_ROW * 5];\n}} WnExpectModeRow;").unwrap();
    writeln!(h, "static const WnExpectModeRow WN_EXPECT_MODE_ROWS[] = {{").unwrap();
    let mode_rows = mode_rows();
    for r in &mode_rows {
        let mut values = r.values.clone();
        values.resize(MODE_ROW * 5, 0.0);
        writeln!(
            h,
            "    {{{}u, {}u, {}ull, 0x{:x}u, {{{}}}, {{{}}}, {{{}}}, {}u, {{{}}}}},",
            r.n,
            r.d,
            r.seed,
            r.mode,
            bands_fields(&r.bands),
            hex_doubles(&r.origin),
            hex_doubles(&r.step),
            r.floats,
            hex_floats(&values),
        )
        .unwrap();
    }
    writeln!(h, "}};").unwrap();
    std::fs::write(&path, h).expect("write the expected-values header");
    if let Some(cs_path) = &cs_path {
        let cs = csharp(&sizes, &points, &flows, &rows, &mode_rows);
        std::fs::write(cs_path, cs).expect("write the expected-values C# file");
        println!("expected values, C#: the same tables -> {cs_path}");
    }
    println!(
        "expected values: {} tile sizes, {} points, {} curl and time cases, {} rows, {} mode rows -> {path}",
        sizes.len(),
        points.len(),
        flows.len(),
        rows.len(),
        mode_rows.len()
    );
}

/// C# literals of bit patterns.
fn cs_floats(values: &[f32]) -> String {
    let v: Vec<String> = values
        .iter()
        .map(|v| format!("0x{:08x}u", v.to_bits()))
        .collect();
    format!("new uint[] {{{}}}", v.join(", "))
}

fn cs_doubles(values: &[f64]) -> String {
    let v: Vec<String> = values
        .iter()
        .map(|v| format!("0x{:016x}UL", v.to_bits()))
        .collect();
    format!("new ulong[] {{{}}}", v.join(", "))
}

fn cs_bands(b: &BandCase) -> String {
    format!(
        "B({}, {}, 0x{:016x}UL)",
        b.first,
        cs_floats(&b.weights),
        b.footprint.to_bits()
    )
}

/// The tables of the C header as C# (namespace `WaveletNoise.Tests`, class `Expected`): the same
/// cases in the same order, weights at their exact count rather than padded to 16.
fn csharp(
    sizes: &[(u64, u64, u64, u64)],
    points: &[PointCase],
    flows: &[FlowCase],
    rows: &[RowCase],
    mode_rows: &[ModeRow],
) -> String {
    use core::mem::{offset_of, size_of};
    use wavelet_noise_capi::WnEval;
    let mut c = String::new();
    let w = &mut c;
    writeln!(
        w,
        "// Generated by capi/examples/expected.rs: values computed by the Rust core directly"
    )
    .unwrap();
    writeln!(w, "// (not through the C API), the tables of wn_expected.h. Floats and doubles are bit patterns.").unwrap();
    writeln!(w, "namespace WaveletNoise.Tests\n{{").unwrap();
    writeln!(w, "    sealed class BandCase {{ public int First; public uint[] Weights; public ulong Footprint; }}").unwrap();
    writeln!(
        w,
        "    sealed class TileCase {{ public int N, D; public ulong Seed, Hash; }}"
    )
    .unwrap();
    writeln!(w, "    sealed class PointCase {{ public int N, D; public ulong Seed; public ulong[] P; public uint[] Normal; public BandCase Bands; public uint Sample; public uint[] Gradient; public uint Projected, Multiband, MultibandProjected; }}").unwrap();
    writeln!(w, "    // d = 3: Curl and CurlFootprint; d = 4: the time-varying multiband value in Curl[0], time = P[3].").unwrap();
    writeln!(w, "    sealed class FlowCase {{ public int N, D; public ulong Seed; public ulong[] P; public BandCase Bands; public uint[] Curl, CurlFootprint; }}").unwrap();
    writeln!(w, "    sealed class RowCase {{ public int N, D; public ulong Seed; public uint Mode; public uint[] Normal; public BandCase Bands; public ulong[] Origin, Step; public uint[] Values; }}").unwrap();
    writeln!(w, "    sealed class ModeRowCase {{ public int N, D; public ulong Seed; public uint Mode; public BandCase Bands; public ulong[] Origin, Step; public int Floats; public uint[] Values; }}").unwrap();
    writeln!(w, "    static class Expected\n    {{").unwrap();
    for (name, value) in [
        ("SizeofEval", size_of::<WnEval>()),
        ("OffsetofEvalMode", offset_of!(WnEval, mode)),
        ("OffsetofEvalFirstBand", offset_of!(WnEval, first_band)),
        ("OffsetofEvalNormal", offset_of!(WnEval, normal)),
        ("OffsetofEvalWeights", offset_of!(WnEval, weights)),
        ("OffsetofEvalBandCount", offset_of!(WnEval, band_count)),
        ("OffsetofEvalFootprint", offset_of!(WnEval, footprint)),
        ("SizeofStatus", size_of::<wavelet_noise_capi::WnStatus>()),
    ] {
        writeln!(w, "        public const int {name} = {value};").unwrap();
    }
    let tile =
        |n: u64, d: u64, seed: u64, hash: u64| format!("T({n}, {d}, {seed}UL, 0x{hash:016x}UL)");
    writeln!(w, "        public static readonly TileCase[] Tiles = {{").unwrap();
    for &(n, d, seed, hash) in sizes {
        writeln!(w, "            {},", tile(n, d, seed, hash)).unwrap();
    }
    writeln!(w, "        }};").unwrap();
    writeln!(
        w,
        "        // Pinned in testkit/src/golden.rs, not computed: the table the Rust tests check."
    )
    .unwrap();
    writeln!(
        w,
        "        public static readonly TileCase[] GoldenTiles = {{"
    )
    .unwrap();
    for g in &golden::TILE_HASHES {
        writeln!(
            w,
            "            {},",
            tile(g.n as u64, g.d as u64, g.seed, g.hash)
        )
        .unwrap();
    }
    writeln!(w, "        }};").unwrap();
    let g = &golden::SAMPLED;
    let names: Vec<String> = golden::SAMPLED_NAMES
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect();
    writeln!(
        w,
        "        public static readonly TileCase GoldenValuesTile = {};",
        tile(g.tile.n as u64, g.tile.d as u64, g.tile.seed, g.tile.hash)
    )
    .unwrap();
    writeln!(
        w,
        "        public static readonly ulong[] GoldenPoint = {};",
        cs_doubles(&g.point)
    )
    .unwrap();
    writeln!(
        w,
        "        public static readonly uint[] GoldenNormal = {};",
        cs_floats(&g.normal)
    )
    .unwrap();
    writeln!(
        w,
        "        public const int GoldenFirstBand = {};",
        g.first_band
    )
    .unwrap();
    writeln!(
        w,
        "        public static readonly uint[] GoldenWeights = {};",
        cs_floats(&g.weights)
    )
    .unwrap();
    writeln!(
        w,
        "        public const uint GoldenS = 0x{:08x}u;",
        g.s.to_bits()
    )
    .unwrap();
    writeln!(
        w,
        "        public static readonly string[] GoldenNames = {{{}}};",
        names.join(", ")
    )
    .unwrap();
    let bits: Vec<String> = g.bits.iter().map(|b| format!("0x{b:08x}u")).collect();
    writeln!(
        w,
        "        public static readonly uint[] GoldenBits = {{{}}};",
        bits.join(", ")
    )
    .unwrap();

    writeln!(w, "        public static readonly PointCase[] Points = {{").unwrap();
    for p in points {
        writeln!(
            w,
            "            new PointCase {{ N = {}, D = {}, Seed = {}UL, P = {}, Normal = {}, Bands = {}, Sample = 0x{:08x}u, Gradient = {}, Projected = 0x{:08x}u, Multiband = 0x{:08x}u, MultibandProjected = 0x{:08x}u }},",
            p.n, p.d, p.seed, cs_doubles(&p.p), cs_floats(&p.normal), cs_bands(&p.bands),
            p.sample.to_bits(), cs_floats(&p.gradient), p.projected.to_bits(), p.multiband.to_bits(),
            p.multiband_projected.to_bits()
        )
        .unwrap();
    }
    writeln!(w, "        }};").unwrap();
    writeln!(w, "        public static readonly FlowCase[] Flows = {{").unwrap();
    for f in flows {
        writeln!(
            w,
            "            new FlowCase {{ N = {}, D = {}, Seed = {}UL, P = {}, Bands = {}, Curl = {}, CurlFootprint = {} }},",
            f.n, f.d, f.seed, cs_doubles(&f.p), cs_bands(&f.bands), cs_floats(&f.curl), cs_floats(&f.curl_footprint)
        )
        .unwrap();
    }
    writeln!(w, "        }};").unwrap();
    writeln!(w, "        public static readonly RowCase[] Rows = {{").unwrap();
    for r in rows {
        writeln!(
            w,
            "            new RowCase {{ N = {}, D = {}, Seed = {}UL, Mode = {}u, Normal = {}, Bands = {}, Origin = {}, Step = {}, Values = {} }},",
            r.n, r.d, r.seed, r.mode, cs_floats(&r.normal), cs_bands(&r.bands), cs_doubles(&r.origin),
            cs_doubles(&r.step), cs_floats(&r.values)
        )
        .unwrap();
    }
    writeln!(w, "        }};").unwrap();
    writeln!(w, "        public const int ModeRow = {MODE_ROW};").unwrap();
    writeln!(
        w,
        "        public static readonly ModeRowCase[] ModeRows = {{"
    )
    .unwrap();
    for r in mode_rows {
        writeln!(
            w,
            "            new ModeRowCase {{ N = {}, D = {}, Seed = {}UL, Mode = 0x{:x}u, Bands = {}, Origin = {}, Step = {}, Floats = {}, Values = {} }},",
            r.n, r.d, r.seed, r.mode, cs_bands(&r.bands), cs_doubles(&r.origin), cs_doubles(&r.step), r.floats,
            cs_floats(&r.values)
        )
        .unwrap();
    }
    writeln!(w, "        }};").unwrap();
    writeln!(w, "        static TileCase T(int n, int d, ulong seed, ulong hash) {{ return new TileCase {{ N = n, D = d, Seed = seed, Hash = hash }}; }}").unwrap();
    writeln!(w, "        static BandCase B(int first, uint[] weights, ulong footprint) {{ return new BandCase {{ First = first, Weights = weights, Footprint = footprint }}; }}").unwrap();
    writeln!(w, "    }}\n}}").unwrap();
    c
}
