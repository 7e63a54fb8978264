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

/// The pins of every other evaluation path of `f64` points (the footprint entry points with
/// each fade window, anisotropic probes, rotations, curl, the footprint geometry and on a
/// surface, every `Eval` mode of the fills over grids and point slices, in 1 to 4 dimensions):
/// FNV-1a over each mode's values at hard points on the tiles of [`TILE_HASHES`], labelled as
/// [`modes`](crate::modes) labels them (which says what each evaluates).
pub const MODES: [(&str, u64); 112] = [
    (
        "band fades (windows, visible, Bands::fade)",
        0x1e9a_6a38_b5c0_0d45,
    ),
    ("D=1 sample_footprint PAPER", 0x78a3_2565_f8f8_9478),
    ("D=1 sample_footprint CENTRED", 0xa1c4_52df_9bd5_e183),
    ("D=1 sample_footprint WIDE", 0xca85_0773_8a86_5100),
    (
        "D=1 sample_footprint window -0.25..2.5",
        0xe38b_ffa3_0601_a6db,
    ),
    (
        "D=1 sample_footprint window 0.5..0.5 (hard cut)",
        0x1594_4191_f682_9ddc,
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
        0x4d3f_51f8_608c_e52f,
    ),
    (
        "D=1 footprint geometry (log2_width, lookups)",
        0xbf64_c61f_ada6_68a4,
    ),
    ("D=1 sample_points", 0xf5a7_bedd_4713_0659),
    ("D=1 fill grids, plain", 0xdb8a_ae7e_6826_c4b7),
    ("D=1 fill grids, multiband", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, multiband Rotations", 0xdc18_f252_411a_1b95),
    ("D=1 fill grids, footprint WIDE", 0x9084_9a0a_2f25_b554),
    (
        "D=1 fill grids, footprint per point, anisotropic 8",
        0xb0dc_a2cb_8cdd_945d,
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
        0x70c7_d4ca_b948_5342,
    ),
    ("D=2 sample_footprint PAPER", 0x9e1b_cb18_b1d2_c78a),
    ("D=2 sample_footprint CENTRED", 0x4ccb_da58_5253_f7f2),
    ("D=2 sample_footprint WIDE", 0x75f5_d742_6e18_b4d1),
    (
        "D=2 sample_footprint window -0.25..2.5",
        0x52d8_64b8_191e_02c0,
    ),
    (
        "D=2 sample_footprint window 0.5..0.5 (hard cut)",
        0x29ac_859c_25d9_8904,
    ),
    (
        "D=2 sample_footprint WIDE anisotropic 8",
        0xe54f_f420_babe_c65a,
    ),
    (
        "D=2 sample_footprint PAPER anisotropic 64",
        0x29a5_2185_0d48_04e9,
    ),
    ("D=2 multiband Rotations", 0x328f_048f_d6c5_b506),
    ("D=2 multiband WIDE Rotations", 0x750a_5960_48e8_b0d0),
    (
        "D=2 sample_footprint WIDE Rotations anisotropic 8",
        0xad08_ddba_ffa9_fddf,
    ),
    (
        "D=2 footprint geometry (log2_width, lookups)",
        0x1f39_ca50_6117_5f89,
    ),
    ("D=2 sample_points", 0xf0c1_a465_459b_0f4b),
    ("D=2 fill grids, plain", 0x3c7f_9b6b_5837_875f),
    ("D=2 fill grids, multiband", 0xc62e_16eb_fde2_a1cb),
    ("D=2 fill grids, multiband Rotations", 0xb538_6c0b_b3b7_e014),
    ("D=2 fill grids, footprint WIDE", 0xe775_d9a9_430e_f883),
    (
        "D=2 fill grids, footprint per point, anisotropic 8",
        0x8332_01aa_dedd_e601,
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
        0xb789_730c_83a0_9f64,
    ),
    ("D=3 sample_footprint PAPER", 0xc04d_60ab_c45c_2327),
    ("D=3 sample_footprint CENTRED", 0xd614_7f06_d415_99a7),
    ("D=3 sample_footprint WIDE", 0x1a41_1c13_e64d_5869),
    (
        "D=3 sample_footprint window -0.25..2.5",
        0x8797_d554_3e5f_33c7,
    ),
    (
        "D=3 sample_footprint window 0.5..0.5 (hard cut)",
        0xe11f_d1d4_d0f4_c07f,
    ),
    (
        "D=3 sample_footprint WIDE anisotropic 8",
        0xb546_3179_f4e7_f0f7,
    ),
    (
        "D=3 sample_footprint PAPER anisotropic 64",
        0x9897_a23f_22cc_d4ef,
    ),
    ("D=3 multiband Rotations", 0x2c43_b693_86cb_130c),
    ("D=3 multiband WIDE Rotations", 0x5396_05ed_83c3_46b8),
    (
        "D=3 sample_footprint WIDE Rotations anisotropic 8",
        0x83cf_df81_1afb_160e,
    ),
    (
        "D=3 footprint geometry (log2_width, lookups)",
        0xb60f_b7e6_9f09_ef41,
    ),
    ("D=3 sample_points", 0x4489_4a4c_2c20_7050),
    ("D=3 fill grids, plain", 0x5cfd_a52e_896d_894a),
    ("D=3 fill grids, multiband", 0x4307_426b_0ca3_567a),
    ("D=3 fill grids, multiband Rotations", 0xf9d2_e132_f03a_0a50),
    ("D=3 fill grids, footprint WIDE", 0xf1ef_abd3_3eef_3f06),
    (
        "D=3 fill grids, footprint per point, anisotropic 8",
        0x504e_95dd_2f01_29cb,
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
        0xde64_6000_d239_0aae,
    ),
    ("D=3 curl", 0x23e3_7332_54f8_7b0f),
    ("D=3 curl_footprint WIDE", 0x5285_16ea_6993_ead8),
    ("D=3 curl_footprint PAPER", 0x371f_9ec3_43cc_a360),
    (
        "D=3 curl_footprint WIDE anisotropic 8",
        0x2659_2bb6_b7c8_c862,
    ),
    ("D=3 curl_footprint WIDE Rotations", 0x5c2f_346b_49cb_584c),
    (
        "D=3 curl_footprint WIDE Rotations anisotropic 8",
        0x6667_8c4e_7b48_d073,
    ),
    ("D=3 multiband_projected Rotations", 0x24e7_d3be_d4c9_efe8),
    ("D=3 multiband_projected WIDE", 0x4984_1687_5dab_a7fd),
    (
        "D=3 multiband_projected WIDE Rotations",
        0x86f8_d0b7_8f09_c4bc,
    ),
    ("D=3 Footprint::in_plane", 0x3b28_5beb_d1e9_056c),
    ("D=3 Footprint::transfer", 0x925e_25c3_dcd9_dda8),
    ("D=3 fill grids, projected", 0xe074_889b_d23d_2841),
    ("D=3 fill grids, multiband_projected", 0xb6df_8569_3e2f_942c),
    (
        "D=3 fill grids, multiband_projected Rotations",
        0x8ec3_3331_1aa8_b558,
    ),
    (
        "D=3 fill grids, footprint_on_surface WIDE",
        0x83b8_d3f6_7b94_cfa2,
    ),
    (
        "D=3 fill grids, footprint_on_surface WIDE Rotations anisotropic 8",
        0x9dbc_d228_c080_8ba6,
    ),
    (
        "D=3 fill grids, footprint_on_surface per point, anisotropic 8",
        0x3339_9c8c_df23_762c,
    ),
    ("D=3 fill points, projected", 0x5435_1580_f5b0_48a6),
    (
        "D=3 fill points, multiband_projected",
        0xb530_6fb4_43b8_61a3,
    ),
    (
        "D=3 fill points, multiband_projected Rotations",
        0x2b9f_60a7_86a2_e5ad,
    ),
    (
        "D=3 fill points, footprint_on_surface WIDE",
        0x679b_f00a_1142_a179,
    ),
    (
        "D=3 fill points, footprint_on_surface WIDE Rotations anisotropic 8",
        0x30eb_4a5b_34a2_8d0e,
    ),
    (
        "D=3 fill points, footprint_on_surface per point, anisotropic 8",
        0x9f08_a733_a661_3014,
    ),
    ("D=4 sample_footprint PAPER", 0x37f6_27d7_f250_b0c1),
    ("D=4 sample_footprint CENTRED", 0x94a7_c1ad_f6e7_577d),
    ("D=4 sample_footprint WIDE", 0x5c61_9bef_a0da_416a),
    (
        "D=4 sample_footprint window -0.25..2.5",
        0xab3c_5f47_9705_b4f6,
    ),
    (
        "D=4 sample_footprint window 0.5..0.5 (hard cut)",
        0xd9bb_4205_cb69_925b,
    ),
    (
        "D=4 sample_footprint WIDE anisotropic 8",
        0x1e18_ce37_a246_e6ef,
    ),
    (
        "D=4 sample_footprint PAPER anisotropic 64",
        0xd6ce_2ca2_434b_39d1,
    ),
    ("D=4 multiband Rotations", 0x9bd5_ea2c_28cf_7e49),
    ("D=4 multiband WIDE Rotations", 0xc74f_4fd7_1d50_8b0b),
    (
        "D=4 sample_footprint WIDE Rotations anisotropic 8",
        0xe1da_c9ef_d4f3_6f31,
    ),
    (
        "D=4 footprint geometry (log2_width, lookups)",
        0x3ae4_155e_ec58_d165,
    ),
    ("D=4 sample_points", 0x09e1_549a_a37e_e163),
    ("D=4 fill grids, plain", 0x8e23_ce40_f097_dd11),
    ("D=4 fill grids, multiband", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, multiband Rotations", 0x0b7d_6fbf_6e59_350d),
    ("D=4 fill grids, footprint WIDE", 0x8d98_0aa8_a196_9329),
    (
        "D=4 fill grids, footprint per point, anisotropic 8",
        0x0e80_6bfb_3095_1fe0,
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
        0xe23c_9fc3_bedc_c752,
    ),
];
