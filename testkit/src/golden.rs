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
    ("N=2 D=3 seed=5", 0xba64_701c_2fa9_18cb),
    ("N=6 D=3 seed=2005", 0x801c_7430_a191_2e87),
    ("N=32 D=3 seed=7", 0xca09_8dd0_18d6_4108),
    ("N=4 D=4 seed=3", 0x863f_d025_625a_1713),
    ("N=8 D=4 seed=u64::MAX", 0x2478_32df_3780_02a2),
];

/// Pinned values of the evaluations of an `f32` point, which compute in `f32` end to end (band
/// points, band sums, footprints, projected windows), on the tile of [`SAMPLED`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoldenF32 {
    /// The tile (`16^3`, seed 0: [`TILE_HASHES`]`[0]`).
    pub tile: GoldenTile,
    /// The point ([`SAMPLED`]'s, exact in `f32`).
    pub point: [f32; 3],
    /// The normal of the projected modes.
    pub normal: [f32; 3],
    /// The exponent of the first band of the multiband modes.
    pub first_band: i32,
    /// The band weights of the multiband modes.
    pub weights: [f32; 4],
    /// The footprint exponent `s` of the multiband modes.
    pub s: f32,
    /// The width of the isotropic footprint.
    pub width: f32,
    /// The differentials `dx`, `dy` of the anisotropic footprint.
    pub differentials: [[f32; 3]; 2],
    /// The most probes of the anisotropic footprint.
    pub max_anisotropy: u32,
    /// The bit patterns of the values, in the order of [`SAMPLED_F32_NAMES`].
    pub bits: [u32; 13],
    /// [`fnv1a`] of `fill` over [`FILL_POINTS_F32`] for each mode of [`FILL_F32_NAMES`].
    pub fills: [u64; 6],
}

/// What each entry of [`GoldenF32::bits`] is.
pub const SAMPLED_F32_NAMES: [&str; 13] = [
    "multiband",
    "multiband, rotations",
    "sample_footprint, width",
    "sample_footprint, anisotropic",
    "curl x",
    "curl y",
    "curl z",
    "curl_footprint x (anisotropic)",
    "sample_projected",
    "multiband_projected",
    "to_uniform(0.3)",
    "threshold_for_coverage(0.3)",
    "retained_std_dev",
];

/// The `Eval` modes of [`GoldenF32::fills`], in order.
pub const FILL_F32_NAMES: [&str; 6] = [
    "plain",
    "projected",
    "multiband",
    "multiband_projected",
    "footprint (anisotropic)",
    "footprint_on_surface (anisotropic)",
];

/// The `f32` points the fills of [`GoldenF32::fills`] evaluate: far out, negative, on the
/// lattice, next to zero.
pub const FILL_POINTS_F32: [[f32; 3]; 8] = [
    [1.25, -7.5, 1000.0625],
    [0.0, 0.0, 0.0],
    [-0.3, 0.7, 1.1],
    [123.456, -654.321, 42.0],
    [16_777_218.0, -16_777_216.0, 8_388_609.5],
    [7.999_999, 8.0, -8.0],
    [1e-30, -1e-7, 3.5],
    [-1234.5, 0.125, 77.75],
];

/// The pinned values of the `f32` paths.
pub const SAMPLED_F32: GoldenF32 = GoldenF32 {
    tile: TILE_HASHES[0],
    point: [1.25, -7.5, 1000.0625],
    normal: [0.3, -0.4, 0.5],
    first_band: -3,
    weights: [1.0, 0.5, 0.25, 0.125],
    s: -1.5,
    width: 0.3,
    differentials: [[0.01, 0.0, 0.002], [0.0, 0.4, 0.1]],
    max_anisotropy: 8,
    bits: [
        0x3f53_da98,
        0x3f50_cd22,
        0x3f53_da98,
        0x3f59_6f03,
        0x3fbf_495a,
        0x3f1f_ee42,
        0x3f99_e28f,
        0xbf8f_55e7,
        0xbeb2_6b94,
        0xbe47_e290,
        0x3f1e_2f71,
        0x3f06_3f1c,
        0x3f80_0000,
    ],
    fills: [
        0x3073_47c5_37aa_0572,
        0x5416_d1b3_5f07_8b37,
        0x8d92_fb30_fc4a_bcb7,
        0xdcbc_20a9_b290_fe3f,
        0x2448_84b7_98ab_8579,
        0x9c27_9184_4113_77c9,
    ],
};
