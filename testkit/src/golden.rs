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

/// The pins of every other evaluation path of `f64` points (the footprint entry points with
/// each fade window, anisotropic probes, rotations, curl, the footprint geometry and on a
/// surface, every `Eval` mode of the fills over grids and point slices, in 1 to 4 dimensions):
/// FNV-1a over each mode's values at hard points on the tiles of [`TILE_HASHES`], labelled as
/// [`modes`](crate::modes) labels them (which says what each evaluates).
pub const MODES: [(&str, u64); 121] = [
    (
        "band fades (windows, visible, Bands::fade)",
        0x1e9a_6a38_b5c0_0d45,
    ),
    ("D=1 sample_footprint PAPER", 0x3b2c_d64d_c14d_b218),
    ("D=1 sample_footprint CENTRED", 0x1702_e4f6_da52_9c33),
    ("D=1 sample_footprint WIDE", 0xb082_d1f7_2ecb_5f40),
    (
        "D=1 sample_footprint window -0.25..2.5",
        0xfa6d_3f03_1abf_853b,
    ),
    (
        "D=1 sample_footprint window 0.5..0.5 (hard cut)",
        0x946b_5703_081c_1dd4,
    ),
    (
        "D=1 sample_footprint WIDE anisotropic 8",
        0x8db0_bc7f_a300_fa0e,
    ),
    (
        "D=1 sample_footprint PAPER anisotropic 64",
        0xbde3_4a12_bdf6_28c9,
    ),
    ("D=1 multiband Rotations", 0xe69f_9200_aa93_4d32),
    ("D=1 multiband WIDE Rotations", 0xf83b_8dd7_deb7_bbea),
    (
        "D=1 sample_footprint WIDE Rotations anisotropic 8",
        0xd350_640b_23aa_529b,
    ),
    (
        "D=1 footprint geometry (log2_width, lookups)",
        0x590d_438e_8ff7_06e4,
    ),
    ("D=1 sample_points", 0xf5a7_bedd_4713_0659),
    ("D=1 fill grids, plain", 0xdb8a_ae7e_6826_c4b7),
    ("D=1 fill grids, multiband", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, multiband Rotations", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, footprint WIDE", 0x9084_9a0a_2f25_b554),
    (
        "D=1 fill grids, footprint per point, anisotropic 8",
        0xc426_8aed_039b_d981,
    ),
    ("D=1 fill points, plain", 0xf5a7_bedd_4713_0659),
    ("D=1 fill points, multiband", 0x007e_b50f_22c8_4e7d),
    (
        "D=1 fill points, multiband Rotations",
        0x007e_b50f_22c8_4e7d,
    ),
    ("D=1 fill points, footprint WIDE", 0xe18b_53e8_fa59_c2c4),
    (
        "D=1 fill points, footprint per point, anisotropic 8",
        0x7324_790c_8fa9_ec8b,
    ),
    ("D=2 sample_footprint PAPER", 0x0d9f_e702_70e2_554a),
    ("D=2 sample_footprint CENTRED", 0x9e12_3b22_bca9_b5f2),
    ("D=2 sample_footprint WIDE", 0xb08c_12d5_e5bf_3591),
    (
        "D=2 sample_footprint window -0.25..2.5",
        0x20fa_dd99_7026_3b20,
    ),
    (
        "D=2 sample_footprint window 0.5..0.5 (hard cut)",
        0xd401_59e0_3bbc_0dec,
    ),
    (
        "D=2 sample_footprint WIDE anisotropic 8",
        0x0fa0_fee5_c4a5_1200,
    ),
    (
        "D=2 sample_footprint PAPER anisotropic 64",
        0x3b99_3d80_8a79_211f,
    ),
    ("D=2 multiband Rotations", 0x328f_048f_d6c5_b506),
    ("D=2 multiband WIDE Rotations", 0x750a_5960_48e8_b0d0),
    (
        "D=2 sample_footprint WIDE Rotations anisotropic 8",
        0x2350_7799_8c59_808b,
    ),
    (
        "D=2 footprint geometry (log2_width, lookups)",
        0xafe3_24b6_a842_1409,
    ),
    ("D=2 sample_points", 0xf0c1_a465_459b_0f4b),
    ("D=2 fill grids, plain", 0x3c7f_9b6b_5837_875f),
    ("D=2 fill grids, multiband", 0xc62e_16eb_fde2_a1cb),
    ("D=2 fill grids, multiband Rotations", 0xb538_6c0b_b3b7_e014),
    ("D=2 fill grids, footprint WIDE", 0xe775_d9a9_430e_f883),
    (
        "D=2 fill grids, footprint per point, anisotropic 8",
        0x7f4d_3069_4ee2_9317,
    ),
    ("D=2 fill points, plain", 0xf0c1_a465_459b_0f4b),
    ("D=2 fill points, multiband", 0xa37c_3bfa_547a_f920),
    (
        "D=2 fill points, multiband Rotations",
        0x6995_6128_1602_1e47,
    ),
    ("D=2 fill points, footprint WIDE", 0xb2f7_d808_50e0_2a1b),
    (
        "D=2 fill points, footprint per point, anisotropic 8",
        0x9feb_cdc1_b37b_dd2a,
    ),
    ("D=3 sample_footprint PAPER", 0x43cd_d963_aee6_8d07),
    ("D=3 sample_footprint CENTRED", 0xbe9a_bc38_eb02_e9b7),
    ("D=3 sample_footprint WIDE", 0xd89a_3230_21ee_dc19),
    (
        "D=3 sample_footprint window -0.25..2.5",
        0x545e_fb1b_9408_36d7,
    ),
    (
        "D=3 sample_footprint window 0.5..0.5 (hard cut)",
        0x5edc_d157_e3c7_ca57,
    ),
    (
        "D=3 sample_footprint WIDE anisotropic 8",
        0xd28f_fbb3_f340_af80,
    ),
    (
        "D=3 sample_footprint PAPER anisotropic 64",
        0xb7f6_a9ee_a594_0f04,
    ),
    ("D=3 multiband Rotations", 0x2c43_b693_86cb_130c),
    ("D=3 multiband WIDE Rotations", 0x5396_05ed_83c3_46b8),
    (
        "D=3 sample_footprint WIDE Rotations anisotropic 8",
        0x34a7_8db4_4894_a942,
    ),
    (
        "D=3 footprint geometry (log2_width, lookups)",
        0x7a9a_1f47_6435_eec1,
    ),
    ("D=3 sample_points", 0x4489_4a4c_2c20_7050),
    ("D=3 fill grids, plain", 0x5cfd_a52e_896d_894a),
    ("D=3 fill grids, multiband", 0x4307_426b_0ca3_567a),
    ("D=3 fill grids, multiband Rotations", 0xf9d2_e132_f03a_0a50),
    ("D=3 fill grids, footprint WIDE", 0xf1ef_abd3_3eef_3f06),
    (
        "D=3 fill grids, footprint per point, anisotropic 8",
        0xd980_adc2_a038_56fe,
    ),
    ("D=3 fill points, plain", 0x4489_4a4c_2c20_7050),
    ("D=3 fill points, multiband", 0x71ff_f3a1_272b_a2f5),
    (
        "D=3 fill points, multiband Rotations",
        0x690d_a46f_f67e_f06c,
    ),
    ("D=3 fill points, footprint WIDE", 0xc217_c422_5936_6e74),
    (
        "D=3 fill points, footprint per point, anisotropic 8",
        0xf195_8446_c48c_5d79,
    ),
    ("D=3 curl", 0x23e3_7332_54f8_7b0f),
    ("D=3 curl_footprint WIDE", 0x9dd3_4b58_0f4f_3bf4),
    ("D=3 curl_footprint PAPER", 0x0904_c515_050e_8f34),
    (
        "D=3 curl_footprint WIDE anisotropic 8",
        0x1c84_d728_7df4_aece,
    ),
    ("D=3 curl_footprint WIDE Rotations", 0x04a7_a8d8_9170_cfc8),
    (
        "D=3 curl_footprint WIDE Rotations anisotropic 8",
        0x1f1b_114f_3158_515b,
    ),
    ("D=3 multiband_projected Rotations", 0x17fb_3d24_c8cf_6e1a),
    ("D=3 multiband_projected WIDE", 0x6da4_6a2d_00dc_1b3c),
    (
        "D=3 multiband_projected WIDE Rotations",
        0x2514_5887_5310_df99,
    ),
    ("D=3 Footprint::in_plane", 0x361f_801c_8b9b_f49e),
    ("D=3 Footprint::transfer", 0x925e_25c3_dcd9_dda8),
    ("D=3 fill grids, projected", 0xe074_889b_d23d_2841),
    ("D=3 fill grids, multiband_projected", 0x9b71_ff21_a2d9_ea3c),
    (
        "D=3 fill grids, multiband_projected Rotations",
        0x103e_d55f_5e2f_0615,
    ),
    (
        "D=3 fill grids, footprint_on_surface WIDE",
        0x77c2_0647_347f_e610,
    ),
    (
        "D=3 fill grids, footprint_on_surface WIDE Rotations anisotropic 8",
        0x2ed0_91a3_34cf_abf1,
    ),
    (
        "D=3 fill grids, footprint_on_surface per point, anisotropic 8",
        0x842c_b662_4cf6_26a3,
    ),
    ("D=3 fill points, projected", 0x5435_1580_f5b0_48a6),
    (
        "D=3 fill points, multiband_projected",
        0xdb63_28f5_2b50_7a0c,
    ),
    (
        "D=3 fill points, multiband_projected Rotations",
        0x52f1_31df_5e0e_7e6c,
    ),
    (
        "D=3 fill points, footprint_on_surface WIDE",
        0x6168_88a6_7de4_5b52,
    ),
    (
        "D=3 fill points, footprint_on_surface WIDE Rotations anisotropic 8",
        0xc835_8c0c_2027_1305,
    ),
    (
        "D=3 fill points, footprint_on_surface per point, anisotropic 8",
        0x6ea5_529a_ae50_d992,
    ),
    ("D=4 sample_footprint PAPER", 0x9505_86ba_3f21_e081),
    ("D=4 sample_footprint CENTRED", 0xe540_db64_dbcc_2d85),
    ("D=4 sample_footprint WIDE", 0x9a66_867e_9292_b58e),
    (
        "D=4 sample_footprint window -0.25..2.5",
        0x1323_158a_7114_251e,
    ),
    (
        "D=4 sample_footprint window 0.5..0.5 (hard cut)",
        0xf335_0918_dfaf_c293,
    ),
    (
        "D=4 sample_footprint WIDE anisotropic 8",
        0xcda9_fc35_42e4_e432,
    ),
    (
        "D=4 sample_footprint PAPER anisotropic 64",
        0x469c_5960_af8c_17c0,
    ),
    ("D=4 multiband Rotations", 0x9bd5_ea2c_28cf_7e49),
    ("D=4 multiband WIDE Rotations", 0xc74f_4fd7_1d50_8b0b),
    (
        "D=4 sample_footprint WIDE Rotations anisotropic 8",
        0x87c9_ca86_bdc8_166d,
    ),
    (
        "D=4 footprint geometry (log2_width, lookups)",
        0x67c5_08b5_d8ed_9165,
    ),
    ("D=4 sample_points", 0x09e1_549a_a37e_e163),
    ("D=4 fill grids, plain", 0x8e23_ce40_f097_dd11),
    ("D=4 fill grids, multiband", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, multiband Rotations", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, footprint WIDE", 0x8d98_0aa8_a196_9329),
    (
        "D=4 fill grids, footprint per point, anisotropic 8",
        0x57a8_22c8_a9ea_d97d,
    ),
    ("D=4 fill points, plain", 0x09e1_549a_a37e_e163),
    ("D=4 fill points, multiband", 0xa517_636e_1be1_8799),
    (
        "D=4 fill points, multiband Rotations",
        0xa517_636e_1be1_8799,
    ),
    ("D=4 fill points, footprint WIDE", 0x74ef_af3d_0065_719e),
    (
        "D=4 fill points, footprint per point, anisotropic 8",
        0x10ed_ae8a_78b0_78ba,
    ),
    ("D=1 multiband gradients", 0x8f9f_d336_5aee_16a3),
    ("D=2 multiband gradients", 0x3923_ec8d_df57_3208),
    ("D=3 multiband gradients", 0x2077_e8f2_91f4_183f),
    ("D=4 multiband gradients", 0x68ae_11a3_500c_2eb6),
    ("D=1 multiband gradients, f32 points", 0x873d_9f57_a67d_122c),
    ("D=2 multiband gradients, f32 points", 0xedb4_39f5_dc8a_8fe2),
    ("D=3 multiband gradients, f32 points", 0x7faf_5b9b_4279_0966),
    ("D=4 multiband gradients, f32 points", 0x585c_c8f0_e8ce_b15d),
    ("D=3 projected gradients", 0x2179_7286_67f4_484a),
];
