//! The pinned modes: every public evaluation path of `f64` points, and the fills over grids
//! (which evaluate in `f64` whatever type built them), each hashed by FNV-1a over the `f32` bits
//! of its values at the hard points of [`determinism`](crate::determinism) on the pinned tiles
//! of [`golden::TILE_HASHES`]. `tests/modes.rs` pins every entry of [`all`] against
//! [`golden::MODES`] and names each mode that moved; the `fingerprints` binary prints them
//! after the fingerprints, so that the runs on other builds and targets compare them too.
//!
//! [`golden::SAMPLED`] and [`golden::FINGERPRINTS`] already pin plain, gradient, projected,
//! `multiband` and `multiband_projected` with [`Bands`] (the paper's window, offsets); this
//! table pins what they leave: the footprint entry points with every [`FadeWindow`], the
//! anisotropic probes, [`Decorrelation::Rotations`], curl, the footprint geometry and the
//! footprint on a surface, every [`Eval`] mode of [`Tile::fill`] over rows, planes, volumes
//! and slices of points, in every dimension 1 to 4 where the mode exists; and the filtered
//! gradients (`multiband_with_gradient`, `multiband_footprint_with_gradient`, projected and on
//! a surface), for `f64` points and, already in `f32` arithmetic, for `f32` points. The slice
//! fills of `lane_points` are the ones the batched lanes take (the others have a coordinate
//! beyond the band lanes' range in their first chunk): plain, multiband and one footprint for
//! every point, as values and with the gradient, of `f64` and `f32` points.
//!
//! # `f32` points
//! Not pinned here, apart from the gradients and the lanes' slice fills: the evaluations of
//! `f32` points (multiband, footprint, curl, projected, the other fills over `f32` point
//! slices) and the distribution functions, which move to `f32` arithmetic with their own
//! pins. Their place is marked in [`all`].

use wavelet_noise::{
    tile_len, Bands, Batch, Decorrelation, Eval, FadeWindow, Footprint, FootprintBands, Grid, Tile,
};

use crate::determinism::{NORMALS, POINTS};
use crate::golden::{Fnv, GoldenTile, TILE_HASHES};

/// A pinned tile, generated again (its hash is [`TILE_HASHES`]'s).
type Pinned<const N: usize, const D: usize> = Tile<Vec<f32>, N, D>;

fn pinned_tile<const N: usize, const D: usize>(g: GoldenTile) -> Pinned<N, D> {
    assert_eq!((g.n, g.d), (N, D), "the pinned tile's shape");
    let len = tile_len(N, D).expect("tile size");
    Tile::generate(vec![0.0f32; len], g.seed).expect("tile")
}

/// The bands of every mode: those of the fingerprints (five bands, a negative weight, one
/// nearly zero), with band exponents -2 to 2.
fn bands() -> Bands<5> {
    Bands::new(-3, [1.0, -0.7, 0.5, 0.35, 1e-3]).expect("bands")
}

fn rotated() -> Bands<5> {
    bands().with_decorrelation(Decorrelation::Rotations)
}

/// The windows the crate offers, a wide custom one and a hard cut.
fn windows() -> [FadeWindow; 5] {
    [
        FadeWindow::PAPER,
        FadeWindow::CENTRED,
        FadeWindow::WIDE,
        FadeWindow::new(-0.25, 2.5).expect("window"),
        FadeWindow::new(0.5, 0.5).expect("window"),
    ]
}

/// Culling variables: every band, fading bands, none, and NaN (every band).
const S_VALUES: [f32; 8] = [
    f32::NEG_INFINITY,
    -3.25,
    -1.5,
    0.0,
    0.6,
    1.75,
    4.0,
    f32::NAN,
];

/// Isotropic footprints: zero (every band), fading ones, one wider than every band, infinite
/// (none) and NaN (every band).
const WIDTHS: [f32; 8] = [0.0, 1e-3, 0.3, 1.0, 2.75, 64.0, f32::INFINITY, f32::NAN];

/// Differentials `[dx, dy]` (the first `D` components are used): square, grazing (64:1),
/// skewed with a time component, thin across axes 0 and 2, parallel (rank 1), zero, so large
/// that no band shows, infinite and NaN.
const DIFFERENTIALS: [[[f32; 4]; 2]; 9] = [
    [[0.1, 0.0, 0.0, 0.0], [0.0, 0.1, 0.0, 0.0]],
    [[0.015_625, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]],
    [[0.3, -0.2, 0.05, 0.0], [0.25, 0.4, -0.1, 0.02]],
    [[1e-4, 0.0, 0.0, 0.0], [0.0, 0.0, 3.0, 0.5]],
    [[0.2, 0.1, 0.0, 0.0], [0.4, 0.2, 0.0, 0.0]],
    [[0.0; 4], [0.0; 4]],
    [[3e5, 0.0, 0.0, 0.0], [0.0, 1e-3, 0.0, 0.0]],
    [[f32::INFINITY, 0.0, 0.0, 0.0], [0.0, 0.1, 0.0, 0.0]],
    [[0.1, f32::NAN, 0.0, 0.0], [0.0, 0.1, 0.0, 0.0]],
];

fn first<const D: usize, T: Copy>(v: &[T; 4]) -> [T; D] {
    core::array::from_fn(|i| v[i])
}

fn points<const D: usize>() -> Vec<[f64; D]> {
    POINTS.iter().map(first).collect()
}

/// The points of the slice fills: [`POINTS`] and three more, so that the lanes of eight
/// points have a tail.
fn slice_points<const D: usize>() -> Vec<[f64; D]> {
    let more = [
        [2.5, -3.75, 0.125, 9.0],
        [-1e-7, 15.999_999, 4.25, -2.0],
        [1e8 + 0.5, 3.0, -7.25, 0.75],
    ];
    POINTS.iter().chain(&more).map(first).collect()
}

fn differentials<const D: usize>() -> Vec<Footprint<D>> {
    DIFFERENTIALS
        .iter()
        .map(|[dx, dy]| Footprint::Differentials {
            dx: first(dx),
            dy: first(dy),
        })
        .collect()
}

/// [`WIDTHS`] then [`DIFFERENTIALS`].
fn footprints<const D: usize>() -> Vec<Footprint<D>> {
    let widths = WIDTHS.iter().map(|&w| Footprint::Width(w));
    widths.chain(differentials()).collect()
}

/// `len` footprints cycling through [`footprints`], for per-point footprints.
fn per_point_footprints<const D: usize>(len: usize) -> Vec<Footprint<D>> {
    footprints().into_iter().cycle().take(len).collect()
}

/// `len` normals cycling through [`NORMALS`], a zero and a NaN normal (no direction: 0).
fn per_point_normals(len: usize) -> Vec<[f32; 3]> {
    let none = [[0.0; 3], [f32::NAN, 0.0, 1.0]];
    NORMALS
        .iter()
        .chain(&none)
        .copied()
        .cycle()
        .take(len)
        .collect()
}

fn write_footprint<const D: usize>(h: &mut Fnv, f: &Footprint<D>) {
    match f {
        Footprint::Width(w) => h.write_f32(*w),
        Footprint::Differentials { dx, dy } => dx.iter().chain(dy).for_each(|&c| h.write_f32(c)),
    }
}

/// The hash of what `write` writes.
fn hash(write: impl FnOnce(&mut Fnv)) -> u64 {
    let mut h = Fnv::new();
    write(&mut h);
    h.finish()
}

/// `value` at every point of [`POINTS`] for every `x` of `xs`, points outermost.
fn at_points<const D: usize, X>(h: &mut Fnv, xs: &[X], mut value: impl FnMut([f64; D], &X) -> f32) {
    for p in points::<D>() {
        for x in xs {
            h.write_f32(value(p, x));
        }
    }
}

/// What a fill mode runs over.
#[derive(Clone, Copy)]
enum On {
    /// Four grids: a row along axis 0 (the row cache), a row far out with a step on every
    /// axis, a plane whose second step also moves along axis 0, and a volume.
    Grids,
    /// A slice of the `f64` points of [`slice_points`].
    Points,
}

/// The most points of a batch of [`fill`]: per-point data this long is cut to each batch's
/// length.
const MAX_BATCH: usize = 24;

/// Hashes `eval(len)` filled over each batch of `on` (of `len` points), in order.
fn fill<'a, const N: usize, const D: usize, const K: usize>(
    h: &mut Fnv,
    tile: &Pinned<N, D>,
    on: On,
    eval: &dyn Fn(usize) -> Eval<'a, D, K>,
) {
    match on {
        On::Grids => {
            let axis = |a: usize, x: f64| -> [f64; D] {
                core::array::from_fn(|i| if i == a { x } else { 0.0 })
            };
            let p: [[f64; D]; 8] = core::array::from_fn(|i| first(&POINTS[i]));
            let skew = first(&[0.1, 0.45, -0.2, 0.3]);
            let steps = [
                axis(0, 0.5),
                axis(D.min(2) - 1, 0.25),
                first(&[0.125, 0.0, 0.5, 0.75]),
            ];
            fill_batch(h, tile, &Grid::row(p[2], axis(0, 0.37), 17), eval);
            let far_step = first(&[0.25, 0.5, -0.125, 0.0625]);
            fill_batch(h, tile, &Grid::row(p[4], far_step, 9), eval);
            fill_batch(
                h,
                tile,
                &Grid::plane(p[7], [axis(0, 0.3), skew], 5, 4),
                eval,
            );
            fill_batch(h, tile, &Grid::volume(p[1], steps, [4, 3, 2]), eval);
        }
        On::Points => fill_batch(h, tile, &slice_points::<D>()[..], eval),
    }
}

fn fill_batch<'a, B, const N: usize, const D: usize, const K: usize>(
    h: &mut Fnv,
    tile: &Pinned<N, D>,
    batch: &B,
    eval: &dyn Fn(usize) -> Eval<'a, D, K>,
) where
    B: Batch<D> + ?Sized,
{
    let len = batch.point_count().expect("batch size");
    assert!(len <= MAX_BATCH, "a batch longer than the per-point data");
    let mut out = vec![0.0f32; len];
    tile.fill(batch, &eval(len), &mut out).expect("fill");
    out.iter().for_each(|&v| h.write_f32(v));
}

/// The modes of every dimension `D`, named by [`dimension_names!`] in the order of
/// [`dimension_modes`]. The names are the keys of the pins in [`golden::MODES`]
/// (`sample_footprint` is `Tile::multiband_footprint`).
const DIMENSION_MODES: usize = 22;

macro_rules! dimension_names {
    ($d:literal) => {
        [
            concat!("D=", $d, " sample_footprint PAPER"),
            concat!("D=", $d, " sample_footprint CENTRED"),
            concat!("D=", $d, " sample_footprint WIDE"),
            concat!("D=", $d, " sample_footprint window -0.25..2.5"),
            concat!("D=", $d, " sample_footprint window 0.5..0.5 (hard cut)"),
            concat!("D=", $d, " sample_footprint WIDE anisotropic 8"),
            concat!("D=", $d, " sample_footprint PAPER anisotropic 64"),
            concat!("D=", $d, " multiband Rotations"),
            concat!("D=", $d, " multiband WIDE Rotations"),
            concat!("D=", $d, " sample_footprint WIDE Rotations anisotropic 8"),
            concat!("D=", $d, " footprint geometry (log2_width, lookups)"),
            concat!("D=", $d, " sample_points"),
            concat!("D=", $d, " fill grids, plain"),
            concat!("D=", $d, " fill grids, multiband"),
            concat!("D=", $d, " fill grids, multiband Rotations"),
            concat!("D=", $d, " fill grids, footprint WIDE"),
            concat!("D=", $d, " fill grids, footprint per point, anisotropic 8"),
            concat!("D=", $d, " fill points, plain"),
            concat!("D=", $d, " fill points, multiband"),
            concat!("D=", $d, " fill points, multiband Rotations"),
            concat!("D=", $d, " fill points, footprint WIDE"),
            concat!("D=", $d, " fill points, footprint per point, anisotropic 8"),
        ]
    };
}

/// The culling variables of the multiband fills.
const FILL_S: [f32; 4] = [f32::NEG_INFINITY, -1.5, 0.6, f32::NAN];

/// The modes every dimension has, on `tile`.
fn dimension_modes<const N: usize, const D: usize>(tile: &Pinned<N, D>) -> [u64; DIMENSION_MODES] {
    let [paper, centred, wide, custom, cut] =
        windows().map(|w| FootprintBands::with_window(bands(), w));
    let anisotropic = wide.with_max_anisotropy(8);
    let rotated_wide = FootprintBands::new(rotated());
    let (fs, diffs) = (footprints::<D>(), differentials::<D>());
    let per_point = per_point_footprints::<D>(MAX_BATCH);

    let footprint = |fs: &[Footprint<D>], b: FootprintBands<5>| {
        hash(|h| at_points(h, fs, |p, f| tile.multiband_footprint(p, f, &b)))
    };
    let geometry = hash(|h| {
        for f in &fs {
            h.write_f32(f.log2_width());
            for b in [anisotropic, paper.with_max_anisotropy(64)] {
                for count in b.lookups(f) {
                    h.write_f32(count as f32);
                }
            }
        }
    });
    let sample_points = hash(|h| {
        let points = slice_points::<D>();
        let mut out = vec![0.0f32; points.len()];
        tile.sample_points(&points, &mut out)
            .expect("sample_points");
        out.iter().for_each(|&v| h.write_f32(v));
    });
    let fills = |on: On| -> [u64; 5] {
        let multiband = |b: Bands<5>| {
            hash(|h| {
                for s in FILL_S {
                    fill(h, tile, on, &|_| Eval::multiband(&b, s));
                }
            })
        };
        [
            hash(|h| fill(h, tile, on, &|_| Eval::plain())),
            multiband(bands()),
            multiband(rotated()),
            hash(|h| {
                for w in [0.0, 0.3, 2.75] {
                    fill(h, tile, on, &|_| {
                        Eval::footprint(Footprint::Width(w), &wide)
                    });
                }
                // Square differentials take a width's path, grazing ones the probes.
                for f in &diffs[..2] {
                    fill(h, tile, on, &|_| Eval::footprint(*f, &anisotropic));
                }
            }),
            hash(|h| {
                fill(h, tile, on, &|len| {
                    Eval::footprint(&per_point[..len], &anisotropic)
                })
            }),
        ]
    };
    let [grid_plain, grid_multiband, grid_rotated, grid_footprint, grid_per_point] =
        fills(On::Grids);
    let [slice_plain, slice_multiband, slice_rotated, slice_footprint, slice_per_point] =
        fills(On::Points);

    [
        footprint(&fs, paper),
        footprint(&fs, centred),
        footprint(&fs, wide),
        footprint(&fs, custom),
        footprint(&fs, cut),
        footprint(&diffs, anisotropic),
        footprint(&diffs, paper.with_max_anisotropy(64)),
        hash(|h| at_points(h, &S_VALUES, |p, &s| tile.multiband(p, &rotated(), s))),
        hash(|h| at_points(h, &S_VALUES, |p, &s| tile.multiband(p, &rotated_wide, s))),
        footprint(&fs, rotated_wide.with_max_anisotropy(8)),
        geometry,
        sample_points,
        grid_plain,
        grid_multiband,
        grid_rotated,
        grid_footprint,
        grid_per_point,
        slice_plain,
        slice_multiband,
        slice_rotated,
        slice_footprint,
        slice_per_point,
    ]
}

/// The modes of 3D tiles only (curl, projected noise, surfaces), in the order of
/// [`surface_modes`].
const SURFACE_NAMES: [&str; 23] = [
    "D=3 curl",
    "D=3 curl_footprint WIDE",
    "D=3 curl_footprint PAPER",
    "D=3 curl_footprint WIDE anisotropic 8",
    "D=3 curl_footprint WIDE Rotations",
    "D=3 curl_footprint WIDE Rotations anisotropic 8",
    "D=3 multiband_projected Rotations",
    "D=3 multiband_projected WIDE",
    "D=3 multiband_projected WIDE Rotations",
    "D=3 Footprint::in_plane",
    "D=3 Footprint::transfer",
    "D=3 fill grids, projected",
    "D=3 fill grids, multiband_projected",
    "D=3 fill grids, multiband_projected Rotations",
    "D=3 fill grids, footprint_on_surface WIDE",
    "D=3 fill grids, footprint_on_surface WIDE Rotations anisotropic 8",
    "D=3 fill grids, footprint_on_surface per point, anisotropic 8",
    "D=3 fill points, projected",
    "D=3 fill points, multiband_projected",
    "D=3 fill points, multiband_projected Rotations",
    "D=3 fill points, footprint_on_surface WIDE",
    "D=3 fill points, footprint_on_surface WIDE Rotations anisotropic 8",
    "D=3 fill points, footprint_on_surface per point, anisotropic 8",
];

/// The arguments of [`Footprint::transfer`]: `(direction, d_direction, distance, normal)`.
type Transfer = ([f32; 3], [[f32; 3]; 2], f32, [f32; 3]);

/// Ray differential transfers. Looking straight
/// down, grazing, oblique with normals and directions not of unit length, along the surface
/// (infinite) and at a NaN distance (infinite).
const TRANSFERS: [Transfer; 5] = [
    (
        [0.0, -1.0, 0.0],
        [[0.01, 0.0, 0.0], [0.0, 0.0, 0.01]],
        2.0,
        [0.0, 1.0, 0.0],
    ),
    (
        [0.0, -0.05, 1.0],
        [[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0]],
        40.0,
        [0.0, 1.0, 0.0],
    ),
    (
        [0.3, -0.8, 0.52],
        [[1e-3, 2e-4, 0.0], [0.0, 1e-3, -3e-4]],
        7.5,
        [0.1, 2.0, -0.3],
    ),
    (
        [1.0, 0.0, 0.0],
        [[0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
        3.0,
        [0.0, 1.0, 0.0],
    ),
    (
        [0.0, -1.0, 0.0],
        [[0.01, 0.0, 0.0], [0.0, 0.0, 0.01]],
        f32::NAN,
        [0.0, 1.0, 0.0],
    ),
];

/// The modes of a 3D tile only, on `tile`.
fn surface_modes<const N: usize>(tile: &Pinned<N, 3>) -> [u64; SURFACE_NAMES.len()] {
    let wide = FootprintBands::new(bands());
    let anisotropic = wide.with_max_anisotropy(8);
    let rotated_wide = FootprintBands::new(rotated());
    let fs = footprints::<3>();
    let diffs = differentials::<3>();
    let per_point = per_point_footprints::<3>(MAX_BATCH);
    let normals = per_point_normals(MAX_BATCH);
    // Each normal of NORMALS with a no-direction normal for the per-point values.
    let all_normals: Vec<[f32; 3]> = per_point_normals(NORMALS.len() + 2);

    let curl = |b: FootprintBands<5>| {
        hash(|h| {
            for p in points::<3>() {
                for f in &fs {
                    tile.curl_footprint(p, f, &b)
                        .iter()
                        .for_each(|&c| h.write_f32(c));
                }
            }
        })
    };
    let projected = |b: FootprintBands<5>| {
        hash(|h| {
            for p in points::<3>() {
                for n in &all_normals {
                    for s in S_VALUES {
                        h.write_f32(tile.multiband_projected(p, *n, &b, s));
                    }
                }
            }
        })
    };
    let in_plane = hash(|h| {
        for f in &fs {
            for n in &all_normals {
                let flat = f.in_plane(*n);
                write_footprint(h, &flat);
                h.write_f32(flat.log2_width());
            }
        }
    });
    let transfer = hash(|h| {
        for (direction, d_direction, distance, normal) in TRANSFERS {
            let f = Footprint::transfer(direction, d_direction, distance, normal);
            write_footprint(h, &f);
            h.write_f32(f.log2_width());
        }
    });
    let fills = |on: On| -> [u64; 6] {
        let multiband_projected = |b: Bands<5>| {
            hash(|h| {
                for n in [NORMALS[2], NORMALS[4]] {
                    for s in [f32::NEG_INFINITY, -1.5, 0.6] {
                        fill(h, tile, on, &|_| Eval::multiband_projected(n, &b, s));
                    }
                }
                fill(h, tile, on, &|len| {
                    Eval::multiband_projected(&normals[..len], &b, -1.5)
                });
            })
        };
        let on_surface = |b: FootprintBands<5>, fs: [Footprint<3>; 3]| {
            hash(|h| {
                for f in fs {
                    for n in [NORMALS[0], NORMALS[2], NORMALS[3]] {
                        fill(h, tile, on, &|_| Eval::footprint_on_surface(f, n, &b));
                    }
                }
            })
        };
        [
            hash(|h| {
                for n in &all_normals {
                    fill(h, tile, on, &|_| Eval::projected(*n));
                }
                fill(h, tile, on, &|len| Eval::projected(&normals[..len]));
            }),
            multiband_projected(bands()),
            multiband_projected(rotated()),
            on_surface(wide, [Footprint::Width(0.05), diffs[0], diffs[2]]),
            on_surface(
                rotated_wide.with_max_anisotropy(8),
                [diffs[1], diffs[2], diffs[3]],
            ),
            hash(|h| {
                fill(h, tile, on, &|len| {
                    Eval::footprint_on_surface(&per_point[..len], &normals[..len], &anisotropic)
                })
            }),
        ]
    };
    let [g0, g1, g2, g3, g4, g5] = fills(On::Grids);
    let [p0, p1, p2, p3, p4, p5] = fills(On::Points);

    [
        hash(|h| {
            for p in points::<3>() {
                tile.curl(p).iter().for_each(|&c| h.write_f32(c));
            }
        }),
        curl(wide),
        curl(FootprintBands::with_window(bands(), FadeWindow::PAPER)),
        curl(anisotropic),
        curl(rotated_wide),
        curl(rotated_wide.with_max_anisotropy(8)),
        hash(|h| {
            for p in points::<3>() {
                for n in &all_normals {
                    for s in S_VALUES {
                        h.write_f32(tile.multiband_projected(p, *n, &rotated(), s));
                    }
                }
            }
        }),
        projected(wide),
        projected(rotated_wide),
        in_plane,
        transfer,
        g0,
        g1,
        g2,
        g3,
        g4,
        g5,
        p0,
        p1,
        p2,
        p3,
        p4,
        p5,
    ]
}

/// The culling arithmetic: [`FadeWindow::fade`] of every window at `j` across and beyond its
/// ramp, and for bands faded by it [`FootprintBands::fade`] and
/// [`visible`](FootprintBands::visible) at [`S_VALUES`]; [`Bands::fade`] and the unit weights.
fn band_fades() -> u64 {
    let js = [
        f64::NEG_INFINITY,
        -2.0,
        -1.0,
        -0.75,
        -0.25,
        0.0,
        0.3,
        0.5,
        1.0,
        2.5,
        3.0,
        f64::INFINITY,
        f64::NAN,
    ];
    hash(|h| {
        for w in windows() {
            js.iter().for_each(|&j| h.write_f32(w.fade(j)));
            let b = FootprintBands::with_window(bands(), w);
            for s in S_VALUES {
                let visible = b.visible(s);
                h.write_f32(visible.start as f32);
                h.write_f32(visible.end as f32);
                (0..5).for_each(|k| h.write_f32(b.fade(k, s)));
            }
        }
        let b = bands();
        for s in S_VALUES {
            (0..5).for_each(|k| h.write_f32(b.fade(k, s)));
        }
        b.unit_weights().iter().for_each(|&w| h.write_f32(w));
    })
}

/// `Decorrelation::Aperiodic`: multiband noise in 1D to 4D (`f64` points, and `f32` points in
/// 2D, whose cells are split in `f32`), projected multiband noise, and a fill of points.
fn aperiodic_modes(
    t1: &Pinned<32, 1>,
    t2: &Pinned<8, 2>,
    t3: &Pinned<16, 3>,
    t4: &Pinned<4, 4>,
) -> Vec<(&'static str, u64)> {
    let bands = bands().with_decorrelation(Decorrelation::Aperiodic);
    let wide = FootprintBands::new(bands);
    vec![
        (
            "D=1 multiband Aperiodic",
            hash(|h| at_points(h, &S_VALUES, |p, &s| t1.multiband(p, &bands, s))),
        ),
        (
            "D=2 multiband Aperiodic",
            hash(|h| at_points(h, &S_VALUES, |p, &s| t2.multiband(p, &bands, s))),
        ),
        (
            "D=2 multiband Aperiodic, f32 points",
            hash(|h| {
                at_points(h, &S_VALUES, |p: [f64; 2], &s| {
                    t2.multiband(p.map(|x| x as f32), &bands, s)
                })
            }),
        ),
        (
            "D=3 multiband WIDE Aperiodic",
            hash(|h| at_points(h, &S_VALUES, |p, &s| t3.multiband(p, &wide, s))),
        ),
        (
            "D=3 multiband_projected Aperiodic",
            hash(|h| {
                for p in points::<3>() {
                    for n in NORMALS {
                        for s in S_VALUES {
                            h.write_f32(t3.multiband_projected(p, n, &bands, s));
                        }
                    }
                }
            }),
        ),
        (
            "D=4 multiband Aperiodic",
            hash(|h| at_points(h, &S_VALUES, |p, &s| t4.multiband(p, &bands, s))),
        ),
        (
            "D=3 fill points, multiband Aperiodic",
            hash(|h| {
                let ps = slice_points::<3>();
                let mut out = vec![0.0f32; ps.len()];
                for s in S_VALUES {
                    t3.fill(&ps[..], &Eval::multiband(&bands, s), &mut out)
                        .expect("fill");
                    for &v in &out {
                        h.write_f32(v);
                    }
                }
            }),
        ),
    ]
}

/// The gradient entry points at every point of [`POINTS`]: `multiband_with_gradient` at
/// [`S_VALUES`] and `multiband_footprint_with_gradient` at every footprint, with offsets,
/// rotations and anisotropic probes, the value and every gradient component; for `f32` points
/// (`f32 == true`) the same calls at the points rounded to `f32`.
fn gradient_modes<const N: usize, const D: usize>(tile: &Pinned<N, D>, f32_points: bool) -> u64 {
    let wide = FootprintBands::new(bands());
    let sets = [
        wide,
        FootprintBands::new(rotated()),
        wide.with_max_anisotropy(8),
    ];
    let fs = footprints::<D>();
    hash(|h| {
        let mut write = |(v, g): (f32, [f32; D])| {
            h.write_f32(v);
            g.iter().for_each(|&x| h.write_f32(x));
        };
        for p in points::<D>() {
            let q = p.map(|x| x as f32);
            for b in &sets {
                for s in S_VALUES {
                    write(if f32_points {
                        tile.multiband_with_gradient(q, b, s)
                    } else {
                        tile.multiband_with_gradient(p, b, s)
                    });
                }
                for f in &fs {
                    write(if f32_points {
                        tile.multiband_footprint_with_gradient(q, f, b)
                    } else {
                        tile.multiband_footprint_with_gradient(p, f, b)
                    });
                }
            }
        }
    })
}

/// Points of the slice fills that the lanes take: finite and within 2^40 periods of every
/// band, two chunks of eight and a tail of three. The origin, negative zero, a point next to
/// the tile's period, a subnormal one, then points on and off the lattice on both sides of
/// zero.
fn lane_points<const D: usize, const N: usize>() -> Vec<[f64; D]> {
    let below_period = N as f64 - 1e-9;
    let special = [0.0, -0.0, below_period, 1e-310];
    (0..19u32)
        .map(|i| {
            core::array::from_fn(|axis| match special.get(i as usize) {
                Some(&x) => x,
                None => {
                    let k = (i * 37 + axis as u32 * 11) % 97;
                    let off_lattice = if i % 3 == 0 { 0.0 } else { f64::from(i) * 1e-3 };
                    f64::from(k) * 0.25 - 12.0 + off_lattice
                }
            })
        })
        .collect()
}

/// `eval` filled over `points`, or (`f32_points`) over the points rounded to `f32`.
fn fill_points<const N: usize, const D: usize, const K: usize>(
    h: &mut Fnv,
    tile: &Pinned<N, D>,
    points: &[[f64; D]],
    f32_points: bool,
    eval: &Eval<'_, D, K>,
) {
    let mut out = vec![0.0f32; points.len() * eval.floats_per_point()];
    if f32_points {
        let narrow: Vec<[f32; D]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
        tile.fill(&narrow[..], eval, &mut out)
    } else {
        tile.fill(points, eval, &mut out)
    }
    .expect("fill");
    out.iter().for_each(|&v| h.write_f32(v));
}

/// The fills over a slice of [`lane_points`] (in the lanes where the target has vector units,
/// else point by point, with the same bits): plain, multiband at [`FILL_S`], one footprint
/// for every point (a width, and differentials with probes), each as values and with the
/// gradient; for `f32` points (`f32_points == true`) the same fills of the points rounded to
/// `f32`.
fn lane_fill_modes<const N: usize, const D: usize>(tile: &Pinned<N, D>, f32_points: bool) -> u64 {
    let wide = FootprintBands::new(bands());
    let anisotropic = wide.with_max_anisotropy(8);
    let skewed = differentials::<D>()[2];
    let points = lane_points::<D, N>();
    hash(|h| {
        let mut run = |eval: &Eval<'_, D, 5>| fill_points(h, tile, &points, f32_points, eval);
        for s in FILL_S {
            run(&Eval::multiband(&wide, s));
            run(&Eval::multiband_with_gradient(&wide, s));
        }
        for (f, b) in [(Footprint::Width(0.3), &wide), (skewed, &anisotropic)] {
            run(&Eval::footprint(f, b));
            run(&Eval::footprint_with_gradient(f, b));
        }
        fill_points(h, tile, &points, f32_points, &Eval::plain());
        fill_points(h, tile, &points, f32_points, &Eval::plain_with_gradient());
    })
}

/// Projected gradients on the 3D tile: `multiband_projected_with_gradient` at every normal and
/// [`S_VALUES`], and the footprint-on-surface gradient fill over a slice of the points with
/// per-point footprints and normals, with offsets, rotations and probes.
fn projected_gradient_modes<const N: usize>(tile: &Pinned<N, 3>) -> u64 {
    let wide = FootprintBands::new(bands());
    let sets = [
        wide,
        FootprintBands::new(rotated()),
        wide.with_max_anisotropy(8),
    ];
    let pts = points::<3>();
    let normals = per_point_normals(pts.len());
    let fs = per_point_footprints::<3>(pts.len());
    hash(|h| {
        for p in &pts {
            for n in per_point_normals(NORMALS.len() + 2) {
                for s in [f32::NEG_INFINITY, -1.5, 0.6] {
                    let (v, g) = tile.multiband_projected_with_gradient(*p, n, &bands(), s);
                    h.write_f32(v);
                    g.iter().for_each(|&x| h.write_f32(x));
                }
            }
        }
        for b in &sets {
            let mut out = vec![0.0f32; pts.len() * 4];
            let eval = Eval::footprint_on_surface_with_gradient(&fs[..], &normals[..], b);
            tile.fill(&pts[..], &eval, &mut out).expect("one per point");
            out.iter().for_each(|&x| h.write_f32(x));
        }
    })
}

/// Every pinned mode, labelled: what `tests/modes.rs` pins and the `fingerprints` binary
/// prints.
pub fn all() -> Vec<(&'static str, u64)> {
    let mut modes = vec![("band fades (windows, visible, Bands::fade)", band_fades())];
    let t1 = pinned_tile::<32, 1>(TILE_HASHES[2]);
    modes.extend(dimension_names!("1").into_iter().zip(dimension_modes(&t1)));
    let t2 = pinned_tile::<8, 2>(TILE_HASHES[1]);
    modes.extend(dimension_names!("2").into_iter().zip(dimension_modes(&t2)));
    let t3 = pinned_tile::<16, 3>(TILE_HASHES[0]);
    modes.extend(dimension_names!("3").into_iter().zip(dimension_modes(&t3)));
    modes.extend(SURFACE_NAMES.into_iter().zip(surface_modes(&t3)));
    let t4 = pinned_tile::<4, 4>(TILE_HASHES[3]);
    modes.extend(dimension_names!("4").into_iter().zip(dimension_modes(&t4)));
    modes.extend(aperiodic_modes(&t1, &t2, &t3, &t4));
    modes.extend([
        ("D=1 multiband gradients", gradient_modes(&t1, false)),
        ("D=2 multiband gradients", gradient_modes(&t2, false)),
        ("D=3 multiband gradients", gradient_modes(&t3, false)),
        ("D=4 multiband gradients", gradient_modes(&t4, false)),
        (
            "D=1 multiband gradients, f32 points",
            gradient_modes(&t1, true),
        ),
        (
            "D=2 multiband gradients, f32 points",
            gradient_modes(&t2, true),
        ),
        (
            "D=3 multiband gradients, f32 points",
            gradient_modes(&t3, true),
        ),
        (
            "D=4 multiband gradients, f32 points",
            gradient_modes(&t4, true),
        ),
        ("D=3 projected gradients", projected_gradient_modes(&t3)),
        ("D=1 fill points in lanes", lane_fill_modes(&t1, false)),
        ("D=2 fill points in lanes", lane_fill_modes(&t2, false)),
        ("D=3 fill points in lanes", lane_fill_modes(&t3, false)),
        ("D=4 fill points in lanes", lane_fill_modes(&t4, false)),
        (
            "D=1 fill points in lanes, f32 points",
            lane_fill_modes(&t1, true),
        ),
        (
            "D=2 fill points in lanes, f32 points",
            lane_fill_modes(&t2, true),
        ),
        (
            "D=3 fill points in lanes, f32 points",
            lane_fill_modes(&t3, true),
        ),
        (
            "D=4 fill points in lanes, f32 points",
            lane_fill_modes(&t4, true),
        ),
    ]);
    // F32 POINTS: the modes of `f32` points (multiband, footprint, curl, projected, the fills
    // over `f32` point slices) and the distribution functions (`to_uniform`,
    // `threshold_for_coverage`, `retained_std_dev`, `Quantiles`) are pinned with the move of
    // those paths to `f32` arithmetic; their entries go here.
    modes
}
