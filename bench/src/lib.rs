//! The cases of the peer comparison, shared by `benches/peers.rs` (criterion) and
//! the `peers` binary (one-run table): the same tiles, points, grids and peer generators.
#![allow(dead_code)]

use fastnoise_lite::{FastNoiseLite, FractalType, NoiseType};
use noise::{Fbm, MultiFractal, Perlin};
use wavelet_noise::{Bands, Grid, Tile};

/// The tile size of every case (a 128^3 tile is 8 MiB: random points miss the caches).
pub const N: usize = 128;
/// Random points per evaluation case.
pub const POINTS: usize = 1 << 16;
/// Side of the volume fills (64^3 points, half a lattice unit apart).
pub const SIDE: usize = 64;

pub type Tile3 = Tile<Vec<f32>, N, 3>;

pub fn tile() -> Tile3 {
    Tile::generate(vec![0.0f32; N * N * N], 2005).unwrap()
}

pub use wavelet_noise_testkit::rng::Points as Uniform;

/// Uniformly random points in [0, 200)^3.
pub fn random_points() -> Vec<[f32; 3]> {
    let mut u = Uniform(0x5eed_0001);
    (0..POINTS)
        .map(|_| [0, 1, 2].map(|_| (u.unit() * 200.0) as f32))
        .collect()
}

/// Unit normals, uniform over the sphere.
pub fn random_normals() -> Vec<[f32; 3]> {
    let mut u = Uniform(0x5eed_0002);
    (0..POINTS)
        .map(|_| {
            let z = 2.0 * u.unit() - 1.0;
            let rho = (1.0 - z * z).max(0.0).sqrt();
            let a = std::f64::consts::TAU * u.unit();
            [(rho * a.cos()) as f32, (rho * a.sin()) as f32, z as f32]
        })
        .collect()
}

/// Eight octaves with an fBm spectrum (amplitude halving per octave), the finest at the
/// lattice of the plain cases: band b is the tile at p * 2^(b - 7).
pub fn bands8() -> Bands<8> {
    Bands::new(
        -8,
        [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625, 0.0078125],
    )
    .unwrap()
}

/// Footprint (log2) at which only the two coarsest of [`bands8`] are visible.
pub const TWO_BANDS_VISIBLE: f32 = 6.0;

const HALF: f64 = 0.5;

/// 4096 points along axis 0, half a lattice unit apart.
pub fn row_grid() -> Grid<3, 1> {
    Grid::row([0.3f64, 7.7, 11.1], [HALF, 0.0, 0.0], 4096)
}

/// 256 x 256 points in a plane of constant z, half a lattice unit apart.
pub fn plane_grid() -> Grid<3, 2> {
    Grid::plane(
        [0.3f64, 0.7, 5.3],
        [[HALF, 0.0, 0.0], [0.0, HALF, 0.0]],
        256,
        256,
    )
}

/// 64^3 points half a lattice unit apart (the finest band of [`bands8`] at its Nyquist rate).
pub fn volume_grid() -> Grid<3, 3> {
    Grid::volume(
        [0.3f64, 0.7, 1.1],
        [[HALF, 0.0, 0.0], [0.0, HALF, 0.0], [0.0, 0.0, HALF]],
        [SIDE; 3],
    )
}

/// The footprint (log2) of a point of the grids above: every band of [`bands8`] visible.
pub const GRID_FOOTPRINT: f32 = -1.0;

/// `f(grid.point(index))` for every point, in fill order: the per-point twin of a fill.
pub fn per_point_volume(grid: &Grid<3, 3>, mut f: impl FnMut([f64; 3]) -> f32, out: &mut [f32]) {
    let [a, b, c] = grid.dims();
    for k in 0..c {
        for j in 0..b {
            for i in 0..a {
                out[i + a * (j + b * k)] = f(grid.point([i, j, k]));
            }
        }
    }
}

pub fn per_point_plane(grid: &Grid<3, 2>, mut f: impl FnMut([f64; 3]) -> f32, out: &mut [f32]) {
    let [a, b] = grid.dims();
    for j in 0..b {
        for i in 0..a {
            out[i + a * j] = f(grid.point([i, j]));
        }
    }
}

pub fn per_point_row(grid: &Grid<3, 1>, mut f: impl FnMut([f64; 3]) -> f32, out: &mut [f32]) {
    for (i, v) in out.iter_mut().enumerate() {
        *v = f(grid.point([i]));
    }
}

/// fastnoise-lite Perlin 3D at frequency 1 (one lattice cell per unit, like the tile).
pub fn fastnoise_perlin() -> FastNoiseLite {
    let mut f = FastNoiseLite::with_seed(2005);
    f.set_noise_type(Some(NoiseType::Perlin));
    f.set_frequency(Some(1.0));
    f
}

/// fastnoise-lite FBm of Perlin 3D, 8 octaves, the coarsest at frequency 2^-7.
pub fn fastnoise_fbm8() -> FastNoiseLite {
    let mut f = fastnoise_perlin();
    f.set_fractal_type(Some(FractalType::FBm));
    f.set_fractal_octaves(Some(8));
    f.set_frequency(Some(1.0 / 128.0));
    f
}

pub fn noise_perlin() -> Perlin {
    Perlin::new(2005)
}

/// noise-rs `Fbm<Perlin>`, 8 octaves, lacunarity 2, the coarsest at frequency 2^-7.
pub fn noise_fbm8() -> Fbm<Perlin> {
    Fbm::<Perlin>::new(2005)
        .set_octaves(8)
        .set_lacunarity(2.0)
        .set_frequency(1.0 / 128.0)
}

/// simdnoise 3D simplex over a 64^3 grid (its own API: it allocates the result; runtime
/// detection picks AVX2 here).
pub fn simd_simplex_volume() -> Vec<f32> {
    simdnoise::NoiseBuilder::gradient_3d(SIDE, SIDE, SIDE)
        .with_seed(2005)
        .with_freq(0.5)
        .generate()
        .0
}

/// simdnoise fbm 3D, 8 octaves, over a 64^3 grid.
pub fn simd_fbm_volume() -> Vec<f32> {
    simdnoise::NoiseBuilder::fbm_3d(SIDE, SIDE, SIDE)
        .with_seed(2005)
        .with_freq(0.5)
        .with_octaves(8)
        .generate()
        .0
}
