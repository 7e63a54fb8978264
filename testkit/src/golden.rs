//! The pinned bits: the hash every pin uses (64-bit FNV-1a over the little-endian bytes of each
//! `f32`'s bit pattern) and the tables of golden values. A change to any value here changes
//! every user's tiles or sampled values and is a breaking change.
//!
//! Read by the integration tests, the C ABI's tests and expected-values generator (`capi/`),
//! the no_std check (`checks/no_std/`) and the fingerprints binary, so that no value or hash is
//! written twice. The no_std check has neither std nor alloc: this module uses `core` only.

/// A running 64-bit FNV-1a hash of `f32` bit patterns.
#[derive(Clone, Copy)]
pub struct Fnv(u64);

impl Default for Fnv {
    /// [`Fnv::new`].
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv {
    /// The FNV-1a offset basis: the hash of nothing.
    pub const fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    /// Carries on from an earlier [`finish`](Self::finish): hashing `a` then `b` in one run and
    /// hashing `b` into the state `a` finished with give the same hash.
    pub const fn resume(hash: u64) -> Self {
        Fnv(hash)
    }

    /// Hashes the four little-endian bytes of `v`'s bit pattern (so `0.0` and `-0.0`, and
    /// NaNs of different payloads, hash differently).
    pub fn write_f32(&mut self, v: f32) {
        for byte in v.to_bits().to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The hash so far.
    pub const fn finish(self) -> u64 {
        self.0
    }
}

/// FNV-1a over the bit patterns of a slice of `f32`, in order.
pub fn fnv1a(values: &[f32]) -> u64 {
    let mut h = Fnv::new();
    for &v in values {
        h.write_f32(v);
    }
    h.finish()
}

/// A pinned tile: `fnv1a` of the coefficients of `Tile::<_, n, d>::generate(_, seed)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GoldenTile {
    /// Tile side.
    pub n: usize,
    /// Dimension.
    pub d: usize,
    /// Seed.
    pub seed: u64,
    /// FNV-1a of the coefficients.
    pub hash: u64,
}

/// The pinned tiles, one per dimension. The first (`16^3`, seed 0) is also the tile of
/// [`SAMPLED`] and the one the no_std check builds.
pub const TILE_HASHES: [GoldenTile; 4] = [
    GoldenTile {
        n: 16,
        d: 3,
        seed: 0,
        hash: 0x6760_337c_c2a2_e6d5,
    },
    GoldenTile {
        n: 8,
        d: 2,
        seed: 42,
        hash: 0xcdbd_9292_3a63_2c27,
    },
    GoldenTile {
        n: 32,
        d: 1,
        seed: 7,
        hash: 0xabfd_214b_4fb5_7065,
    },
    GoldenTile {
        n: 4,
        d: 4,
        seed: 1,
        hash: 0xc68a_8ce2_20ef_c338,
    },
];

/// Pinned evaluated values of every evaluation mode at one point of one tile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoldenValues {
    /// The tile (`16^3`, seed 0: [`TILE_HASHES`]`[0]`).
    pub tile: GoldenTile,
    /// The point, far enough out on the last axis to need the periodic reduction.
    pub point: [f64; 3],
    /// The normal of the projected modes (not of unit length: the kernel normalises it).
    pub normal: [f32; 3],
    /// The exponent of the first band of the multiband modes.
    pub first_band: i32,
    /// The band weights of the multiband modes.
    pub weights: [f32; 4],
    /// The footprint exponent `s` of the multiband modes (a footprint width of `2^s`).
    pub s: f32,
    /// The bit patterns of the values, in the order of [`SAMPLED_NAMES`].
    pub bits: [u32; 7],
}

/// What each entry of [`GoldenValues::bits`] is.
pub const SAMPLED_NAMES: [&str; 7] = [
    "sample",
    "gradient_z",
    "projected",
    "multiband",
    "multiband_projected",
    "variance",
    "projected_variance",
];

/// The pinned values: plain, the gradient's last component, projected, multiband, multiband
/// projected, and the tile's variance and projected variance.
pub const SAMPLED: GoldenValues = GoldenValues {
    tile: TILE_HASHES[0],
    point: [1.25, -7.5, 1000.0625],
    normal: [0.3, -0.4, 0.5],
    first_band: -3,
    weights: [1.0, 0.5, 0.25, 0.125],
    s: -1.5,
    bits: [
        0x3e46_e4b8,
        0x3e8e_4168,
        0xbeb2_6b93,
        0x3f53_da99,
        0xbe47_e289,
        0x3e46_8e59,
        0x3e97_299d,
    ],
};

/// The determinism fingerprints of [`determinism`](crate::determinism) (tile bits, variances, plain,
/// gradient, multiband and projected values at hard points), labelled as it labels them.
pub const FINGERPRINTS: [(&str, u64); 10] = [
    ("N=8 D=1 seed=0", 0xcd9b_0637_3c8f_bc1b),
    ("N=4096 D=1 seed=1", 0xd7c0_237f_900f_6ac2),
    ("N=16 D=2 seed=1", 0xbe74_1fd8_24fc_6f6e),
    ("N=10 D=2 seed=42", 0xf853_e65a_8a51_b95c),
    ("N=48 D=2 seed=9", 0x8714_6731_c4ad_2d9b),
    ("N=2 D=3 seed=5", 0x3fe4_4e2a_4e96_f904),
    ("N=6 D=3 seed=2005", 0xc03c_4847_6af6_361a),
    ("N=32 D=3 seed=7", 0xca09_8dd0_18d6_4108),
    ("N=4 D=4 seed=3", 0x863f_d025_625a_1713),
    ("N=8 D=4 seed=u64::MAX", 0x2478_32df_3780_02a2),
];
