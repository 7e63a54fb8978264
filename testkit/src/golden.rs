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
        0x3f55_2b8f,
        0x3fbf_495a,
        0x3f1f_ee42,
        0x3f99_e28f,
        0xbf90_bfc2,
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
        0xc41d_62fb_1dbc_f0b5,
        0x6cb3_4920_952c_57b2,
    ],
};

/// The pins of every other evaluation path of `f64` points (the footprint entry points with
/// each fade window, anisotropic probes, rotations, curl, the footprint geometry and on a
/// surface, every `Eval` mode of the fills over grids and point slices, in 1 to 4 dimensions):
/// FNV-1a over each mode's values at hard points on the tiles of [`TILE_HASHES`], labelled as
/// [`modes`](crate::modes) labels them (which says what each evaluates).
pub const MODES: [(&str, u64); 136] = [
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
        0x8891_4c08_d42b_12ae,
    ),
    (
        "D=1 sample_footprint PAPER anisotropic 64",
        0x8891_4c08_d42b_12ae,
    ),
    ("D=1 multiband Rotations", 0xe69f_9200_aa93_4d32),
    ("D=1 multiband WIDE Rotations", 0xf83b_8dd7_deb7_bbea),
    (
        "D=1 sample_footprint WIDE Rotations anisotropic 8",
        0x97e5_ae0b_c15a_cecb,
    ),
    (
        "D=1 footprint geometry (log2_width, lookups)",
        0x137b_4287_ee08_c474,
    ),
    ("D=1 sample_points", 0xf5a7_bedd_4713_0659),
    ("D=1 fill grids, plain", 0xdb8a_ae7e_6826_c4b7),
    ("D=1 fill grids, multiband", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, multiband Rotations", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, footprint WIDE", 0x299d_924e_7315_5dca),
    (
        "D=1 fill grids, footprint per point, anisotropic 8",
        0xf145_a3ca_0939_a423,
    ),
    ("D=1 fill points, plain", 0xf5a7_bedd_4713_0659),
    ("D=1 fill points, multiband", 0x007e_b50f_22c8_4e7d),
    (
        "D=1 fill points, multiband Rotations",
        0x007e_b50f_22c8_4e7d,
    ),
    ("D=1 fill points, footprint WIDE", 0xfd23_89e6_63e1_1851),
    (
        "D=1 fill points, footprint per point, anisotropic 8",
        0xafe5_0ab5_0311_7c56,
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
        0xaf04_ed43_f82e_a9f5,
    ),
    (
        "D=2 sample_footprint PAPER anisotropic 64",
        0x4f1e_8ed3_a069_7979,
    ),
    ("D=2 multiband Rotations", 0x328f_048f_d6c5_b506),
    ("D=2 multiband WIDE Rotations", 0x750a_5960_48e8_b0d0),
    (
        "D=2 sample_footprint WIDE Rotations anisotropic 8",
        0xc7c9_2f87_abd1_f6ab,
    ),
    (
        "D=2 footprint geometry (log2_width, lookups)",
        0xd7a1_5894_95ac_2004,
    ),
    ("D=2 sample_points", 0xf0c1_a465_459b_0f4b),
    ("D=2 fill grids, plain", 0x3c7f_9b6b_5837_875f),
    ("D=2 fill grids, multiband", 0xc62e_16eb_fde2_a1cb),
    ("D=2 fill grids, multiband Rotations", 0xb538_6c0b_b3b7_e014),
    ("D=2 fill grids, footprint WIDE", 0x7bd0_024e_2de2_711e),
    (
        "D=2 fill grids, footprint per point, anisotropic 8",
        0x5607_e3c0_ffb2_d70f,
    ),
    ("D=2 fill points, plain", 0xf0c1_a465_459b_0f4b),
    ("D=2 fill points, multiband", 0xa37c_3bfa_547a_f920),
    (
        "D=2 fill points, multiband Rotations",
        0x6995_6128_1602_1e47,
    ),
    ("D=2 fill points, footprint WIDE", 0xe196_ae50_cd5b_97ff),
    (
        "D=2 fill points, footprint per point, anisotropic 8",
        0xb685_a8e6_e3a2_33de,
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
        0x20d0_d032_2039_9a00,
    ),
    (
        "D=3 sample_footprint PAPER anisotropic 64",
        0xf8c7_d9fe_0ad3_a5ce,
    ),
    ("D=3 multiband Rotations", 0x2c43_b693_86cb_130c),
    ("D=3 multiband WIDE Rotations", 0x5396_05ed_83c3_46b8),
    (
        "D=3 sample_footprint WIDE Rotations anisotropic 8",
        0xe8e0_7e4f_97e9_11fb,
    ),
    (
        "D=3 footprint geometry (log2_width, lookups)",
        0xd594_f216_15be_4997,
    ),
    ("D=3 sample_points", 0x4489_4a4c_2c20_7050),
    ("D=3 fill grids, plain", 0x5cfd_a52e_896d_894a),
    ("D=3 fill grids, multiband", 0x4307_426b_0ca3_567a),
    ("D=3 fill grids, multiband Rotations", 0xf9d2_e132_f03a_0a50),
    ("D=3 fill grids, footprint WIDE", 0x0d56_4f52_f247_5eb1),
    (
        "D=3 fill grids, footprint per point, anisotropic 8",
        0x1105_96d0_0f44_785d,
    ),
    ("D=3 fill points, plain", 0x4489_4a4c_2c20_7050),
    ("D=3 fill points, multiband", 0x71ff_f3a1_272b_a2f5),
    (
        "D=3 fill points, multiband Rotations",
        0x690d_a46f_f67e_f06c,
    ),
    ("D=3 fill points, footprint WIDE", 0x74f6_ba2b_1c8b_8a4c),
    (
        "D=3 fill points, footprint per point, anisotropic 8",
        0xaf51_2dba_698d_dbd9,
    ),
    ("D=3 curl", 0x23e3_7332_54f8_7b0f),
    ("D=3 curl_footprint WIDE", 0x9dd3_4b58_0f4f_3bf4),
    ("D=3 curl_footprint PAPER", 0x0904_c515_050e_8f34),
    (
        "D=3 curl_footprint WIDE anisotropic 8",
        0x9e6c_bd91_2e37_f49c,
    ),
    ("D=3 curl_footprint WIDE Rotations", 0x04a7_a8d8_9170_cfc8),
    (
        "D=3 curl_footprint WIDE Rotations anisotropic 8",
        0x4ed3_f6f9_a687_5b4f,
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
        0x4269_7321_b30c_83c0,
    ),
    (
        "D=3 fill grids, footprint_on_surface per point, anisotropic 8",
        0x0eb0_8056_be59_6490,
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
        0x77dd_0b00_e10a_384a,
    ),
    (
        "D=3 fill points, footprint_on_surface per point, anisotropic 8",
        0xc2b9_34a7_3f03_ddcd,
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
        0xa3f3_1bbf_dc2a_3656,
    ),
    (
        "D=4 sample_footprint PAPER anisotropic 64",
        0xa043_49d2_dc28_7067,
    ),
    ("D=4 multiband Rotations", 0x9bd5_ea2c_28cf_7e49),
    ("D=4 multiband WIDE Rotations", 0xc74f_4fd7_1d50_8b0b),
    (
        "D=4 sample_footprint WIDE Rotations anisotropic 8",
        0xcf49_2217_80c1_7901,
    ),
    (
        "D=4 footprint geometry (log2_width, lookups)",
        0xe0f2_7d4b_b9d5_8008,
    ),
    ("D=4 sample_points", 0x09e1_549a_a37e_e163),
    ("D=4 fill grids, plain", 0x8e23_ce40_f097_dd11),
    ("D=4 fill grids, multiband", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, multiband Rotations", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, footprint WIDE", 0x4c8d_471b_cfc2_e03c),
    (
        "D=4 fill grids, footprint per point, anisotropic 8",
        0xc6ca_575b_2c35_1f43,
    ),
    ("D=4 fill points, plain", 0x09e1_549a_a37e_e163),
    ("D=4 fill points, multiband", 0xa517_636e_1be1_8799),
    (
        "D=4 fill points, multiband Rotations",
        0xa517_636e_1be1_8799,
    ),
    ("D=4 fill points, footprint WIDE", 0x79a8_6706_d61e_c154),
    (
        "D=4 fill points, footprint per point, anisotropic 8",
        0xa620_5f69_115b_856e,
    ),
    ("D=1 multiband Aperiodic", 0x5559_c421_708a_bdf1),
    ("D=2 multiband Aperiodic", 0xdb90_27b5_1b4e_d3de),
    ("D=2 multiband Aperiodic, f32 points", 0xa8aa_a614_451a_39b7),
    ("D=3 multiband WIDE Aperiodic", 0xd986_4264_7cc4_4ca7),
    ("D=3 multiband_projected Aperiodic", 0x4896_7764_48be_e7c9),
    ("D=4 multiband Aperiodic", 0x3798_8054_dcf7_492f),
    (
        "D=3 fill points, multiband Aperiodic",
        0xf20b_e99a_6eb0_054f,
    ),
    ("D=1 multiband gradients", 0x41a2_c905_2c20_14f2),
    ("D=2 multiband gradients", 0xa769_c2b1_dd35_0f02),
    ("D=3 multiband gradients", 0xd1ab_de2b_eb16_6727),
    ("D=4 multiband gradients", 0x44cb_66c2_d1a2_d239),
    ("D=1 multiband gradients, f32 points", 0x6446_83de_4d4c_0d8c),
    ("D=2 multiband gradients, f32 points", 0x7928_27bd_b561_9ffc),
    ("D=3 multiband gradients, f32 points", 0x7723_c94d_fa01_a3d1),
    ("D=4 multiband gradients, f32 points", 0x8721_9e0b_9fa9_2472),
    ("D=3 projected gradients", 0x2179_7286_67f4_484a),
    ("D=1 fill points in lanes", 0xcf60_f5bc_98e1_902f),
    ("D=2 fill points in lanes", 0xceba_a0b7_fbbd_0d83),
    ("D=3 fill points in lanes", 0x0306_1f5f_a094_e649),
    ("D=4 fill points in lanes", 0x09d5_d8f2_0bb5_cd38),
    (
        "D=1 fill points in lanes, f32 points",
        0x14c1_aac2_fb00_4452,
    ),
    (
        "D=2 fill points in lanes, f32 points",
        0xd4e4_19a2_8c1d_4f38,
    ),
    (
        "D=3 fill points in lanes, f32 points",
        0x82bb_4c20_15bc_4b9e,
    ),
    (
        "D=4 fill points in lanes, f32 points",
        0x3350_e610_4c5d_b4c9,
    ),
];
