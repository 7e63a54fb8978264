//! The determinism fingerprints, pinned by `tests/suite/stability/` against
//! [`golden::FINGERPRINTS`](crate::golden::FINGERPRINTS) and printed by the `fingerprints`
//! binary (which `.ci/determinism.sh` runs in debug, release and release with
//! `-C target-cpu=native`, and `.ci/cross.sh` on the other targets): FNV-1a over the `f32` bit
//! patterns of tiles and of values sampled from them at hard points.

use wavelet_noise::{Bands, Tile};

use crate::golden::Fnv;

/// Points that exercise every path of the evaluation: lattice points, cell boundaries, seams,
/// huge `f64`, an `f32` beyond 2^24, subnormals, negatives.
pub(crate) const POINTS: [[f64; 4]; 8] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.5, 1.5, 2.5, 3.5],
    [1.25, -2.75, 3.125, -0.0625],
    [7.999_999_999, 8.0, -8.0, 1e-40],
    [1e15 + 0.375, -1e15 - 0.625, 1e30, -3.0e10],
    [16_777_218.0, -16_777_216.0, 8_388_609.5, 0.1],
    [123.456, -654.321, 42.0, 1e-300],
    [-0.3, 0.7, 1.1, -1.9],
];

/// Normals of the projected modes: along an axis, next to one, unit, not of unit length.
pub(crate) const NORMALS: [[f32; 3]; 5] = [
    [0.0, 0.0, 1.0],
    [1.0, 1e-7, 0.0],
    [0.267_261_24, 0.534_522_5, 0.801_783_7],
    [-0.6, 0.0, 0.8],
    [3.0, -4.0, 12.0],
];

fn point<const D: usize>(p: &[f64; 4]) -> [f64; D] {
    core::array::from_fn(|i| p[i])
}

/// The fingerprint of the tile `(N, D, seed)`: its coefficients, its variances, and plain,
/// gradient and multiband values at [`POINTS`] (plus projected values in 3D).
pub fn tile_hash<const N: usize, const D: usize>(seed: u64) -> u64 {
    let len = wavelet_noise::tile_len(N, D).expect("tile size");
    let tile = Tile::<_, N, D>::generate(vec![0.0f32; len], seed).expect("tile");
    let mut h = Fnv::new();
    for &c in tile.coefficients() {
        h.write_f32(c);
    }
    h.write_f32(tile.variance());
    h.write_f32(tile.projected_variance());
    let bands = Bands::new(-3, [1.0, -0.7, 0.5, 0.35, 1e-3]).expect("bands");
    for p in &POINTS {
        let p = point::<D>(p);
        h.write_f32(tile.sample(p));
        let (v, g) = tile.sample_with_gradient(p);
        h.write_f32(v);
        g.iter().for_each(|&g| h.write_f32(g));
        h.write_f32(tile.sample(p.map(|x| x as f32)));
        for s in [f32::NEG_INFINITY, -2.5, 0.0, 1.75] {
            h.write_f32(tile.multiband(p, &bands, s));
        }
    }
    h.finish()
}

/// [`tile_hash`] plus projected and multiband projected values (3D only).
pub fn tile_hash_3d<const N: usize>(seed: u64) -> u64 {
    let tile = Tile::<_, N, 3>::generate(vec![0.0f32; N * N * N], seed).expect("tile");
    let mut h = Fnv::resume(tile_hash::<N, 3>(seed));
    let bands = Bands::new(-2, [1.0, 0.5, 0.25]).expect("bands");
    for p in &POINTS {
        let p = point::<3>(p);
        for n in &NORMALS {
            h.write_f32(tile.sample_projected(p, *n));
            h.write_f32(tile.multiband_projected(p, *n, &bands, -1.5));
        }
    }
    h.finish()
}

/// Every fingerprint, labelled: what the example prints and what the tests pin.
pub fn all() -> Vec<(&'static str, u64)> {
    vec![
        ("N=8 D=1 seed=0", tile_hash::<8, 1>(0)),
        ("N=4096 D=1 seed=1", tile_hash::<4096, 1>(1)),
        ("N=16 D=2 seed=1", tile_hash::<16, 2>(1)),
        ("N=10 D=2 seed=42", tile_hash::<10, 2>(42)),
        ("N=48 D=2 seed=9", tile_hash::<48, 2>(9)),
        ("N=2 D=3 seed=5", tile_hash_3d::<2>(5)),
        ("N=6 D=3 seed=2005", tile_hash_3d::<6>(2005)),
        ("N=32 D=3 seed=7", tile_hash_3d::<32>(7)),
        ("N=4 D=4 seed=3", tile_hash::<4, 4>(3)),
        ("N=8 D=4 seed=u64::MAX", tile_hash::<8, 4>(u64::MAX)),
    ]
}
