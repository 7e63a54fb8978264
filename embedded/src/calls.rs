//! The entry points as the firmware calls them: one non-inlined, unmangled function per entry
//! point and argument type, so that the instruction counts measure exactly that call and the
//! soft-double proof (.ci/soft_double.sh) finds each one by name in the disassembly.
//!
//! `wn_*`: the f32 entry points (f32 points, f32 tiles), which must not reach software double
//! arithmetic once they compute in f32; the proof checks every `wn_` symbol. `f64_*`: the same
//! calls with f64 points, which may use double (the proof reports them, and must find double
//! in them: they show the check can see it).

use wavelet_noise::distribution::{
    inverse_normal_cdf, normal_cdf, retained_std_dev, threshold_for_coverage, to_uniform,
};
use wavelet_noise::{Bands, Error, Eval, Footprint, FootprintBands, Tile};

/// The tile every evaluation reads: 16³, borrowed (from the flash table).
pub type T3 = Tile<&'static [f32], 16, 3>;
/// Three bands.
pub type B3 = Bands<3>;
/// Three bands with a fade window.
pub type F3 = FootprintBands<3>;

macro_rules! calls {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*) => {
        $(
            #[inline(never)]
            #[no_mangle]
            pub fn $name($($arg: $ty),*) -> $ret $body
        )*
    };
}

calls! {
    wn_sample(t: &T3, p: [f32; 3]) -> f32 { t.sample(p) }
    wn_sample_with_gradient(t: &T3, p: [f32; 3]) -> (f32, [f32; 3]) { t.sample_with_gradient(p) }
    wn_multiband(t: &T3, p: [f32; 3], b: &B3, s: f32) -> f32 { t.multiband(p, b, s) }
    wn_footprint_width(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &F3) -> f32 {
        t.multiband_footprint(p, f, b)
    }
    wn_footprint_anisotropic(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &F3) -> f32 {
        t.multiband_footprint(p, f, b)
    }
    wn_curl(t: &T3, p: [f32; 3]) -> [f32; 3] { t.curl(p) }
    wn_curl_footprint(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &F3) -> [f32; 3] {
        t.curl_footprint(p, f, b)
    }
    wn_sample_projected(t: &T3, p: [f32; 3], n: [f32; 3]) -> f32 { t.sample_projected(p, n) }
    wn_multiband_projected(t: &T3, p: [f32; 3], n: [f32; 3], b: &B3, s: f32) -> f32 {
        t.multiband_projected(p, n, b, s)
    }
    wn_fill_plain(t: &T3, p: &[[f32; 3]], out: &mut [f32]) -> Result<(), Error> {
        t.fill(p, &Eval::plain(), out)
    }
    wn_fill_projected(t: &T3, p: &[[f32; 3]], n: [f32; 3], out: &mut [f32]) -> Result<(), Error> {
        t.fill(p, &Eval::projected(n), out)
    }
    wn_fill_multiband(t: &T3, p: &[[f32; 3]], b: &B3, s: f32, out: &mut [f32]) -> Result<(), Error> {
        t.fill(p, &Eval::multiband(b, s), out)
    }
    wn_fill_multiband_projected(
        t: &T3,
        p: &[[f32; 3]],
        n: &[[f32; 3]],
        b: &B3,
        s: f32,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::multiband_projected(n, b, s), out)
    }
    wn_fill_footprint(
        t: &T3,
        p: &[[f32; 3]],
        f: &[Footprint<3>],
        b: &F3,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint(f, b), out)
    }
    wn_fill_footprint_on_surface(
        t: &T3,
        p: &[[f32; 3]],
        f: &[Footprint<3>],
        n: &[[f32; 3]],
        b: &F3,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint_on_surface(f, n, b), out)
    }
    wn_multiband_with_gradient(t: &T3, p: [f32; 3], b: &B3, s: f32) -> (f32, [f32; 3]) {
        t.multiband_with_gradient(p, b, s)
    }
    wn_footprint_with_gradient(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &F3) -> (f32, [f32; 3]) {
        t.multiband_footprint_with_gradient(p, f, b)
    }
    wn_multiband_projected_with_gradient(
        t: &T3,
        p: [f32; 3],
        n: [f32; 3],
        b: &B3,
        s: f32
    ) -> (f32, [f32; 3]) {
        t.multiband_projected_with_gradient(p, n, b, s)
    }
    wn_fill_footprint_on_surface_with_gradient(
        t: &T3,
        p: &[[f32; 3]],
        f: &[Footprint<3>],
        n: &[[f32; 3]],
        b: &F3,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint_on_surface_with_gradient(f, n, b), out)
    }
    wn_sample_points(t: &T3, p: &[[f32; 3]], out: &mut [f32]) -> Result<(), Error> {
        t.sample_points(p, out)
    }
    wn_to_uniform(v: f32) -> f32 { to_uniform(v) }
    wn_threshold_for_coverage(c: f32) -> f32 { threshold_for_coverage(c) }
    wn_inverse_normal_cdf(p: f64) -> f64 { inverse_normal_cdf(p) }
    wn_normal_cdf(x: f64) -> f64 { normal_cdf(x) }
    wn_retained_std_dev(b: &F3, s: f32) -> f32 { retained_std_dev(b, s) }
    wn_generate_8(buf: &mut [f32], seed: u64) -> Result<Tile<&mut [f32], 8, 3>, Error> {
        Tile::generate(buf, seed)
    }
    wn_generate_16(buf: &mut [f32], seed: u64) -> Result<Tile<&mut [f32], 16, 3>, Error> {
        Tile::generate(buf, seed)
    }
    wn_generate_32(buf: &mut [f32], seed: u64) -> Result<Tile<&mut [f32], 32, 3>, Error> {
        Tile::generate(buf, seed)
    }
    wn_from_coefficients_8(c: &'static [f32]) -> Result<Tile<&'static [f32], 8, 3>, Error> {
        Tile::from_coefficients(c)
    }
    wn_from_coefficients_16(c: &'static [f32]) -> Result<T3, Error> {
        Tile::from_coefficients(c)
    }
    wn_from_coefficients_32(c: &'static [f32]) -> Result<Tile<&'static [f32], 32, 3>, Error> {
        Tile::from_coefficients(c)
    }

    f64_sample(t: &T3, p: [f64; 3]) -> f32 { t.sample(p) }
    f64_multiband(t: &T3, p: [f64; 3], b: &B3, s: f32) -> f32 { t.multiband(p, b, s) }
    f64_footprint_width(t: &T3, p: [f64; 3], f: &Footprint<3>, b: &F3) -> f32 {
        t.multiband_footprint(p, f, b)
    }
    f64_curl(t: &T3, p: [f64; 3]) -> [f32; 3] { t.curl(p) }
    f64_sample_projected(t: &T3, p: [f64; 3], n: [f32; 3]) -> f32 { t.sample_projected(p, n) }
    f64_multiband_projected(t: &T3, p: [f64; 3], n: [f32; 3], b: &B3, s: f32) -> f32 {
        t.multiband_projected(p, n, b, s)
    }
}
