//! Links only if none of the wrapped entry points can panic (see Cargo.toml). Run with
//! `cargo build --release` from this directory; the binary evaluates each wrapper once on
//! ordinary inputs and prints how many it ran. Every argument of those calls goes through
//! `black_box`: with constant arguments, fat LTO could specialise a wrapper for them and
//! prove only that specialisation (as it did for `Quantiles::apply` on a sorted table).

use core::hint::black_box;

#[cfg(feature = "stack")]
mod stack;

#[cfg_attr(feature = "probe", allow(unused_imports))]
use no_panic::no_panic;
use wavelet_noise::distribution::{
    inverse_normal_cdf, normal_cdf, retained_std_dev, threshold_for_coverage, to_uniform, Quantiles,
};
use wavelet_noise::{Bands, Error, Eval, FadeWindow, Footprint, FootprintBands, Grid, Tile};

type T1 = Tile<[f32; 64], 64, 1>;
type T2 = Tile<[f32; 256], 16, 2>;
type T3 = Tile<[f32; 4096], 16, 3>;
type T4 = Tile<[f32; 4096], 8, 4>;
type B = Bands<6>;
type FB = FootprintBands<6>;

macro_rules! checked {
    ($attr:meta; $list:ident; $($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*) => {
        $(
            #[$attr]
            #[inline(never)]
            fn $name($($arg: $ty),*) -> $ret $body
        )*
        /// The wrappers of this list.
        const $list: &[&str] = &[$(stringify!($name)),*];
    };
}

// Proven: these link under `#[no_panic]` in every CI run.
checked! {
    cfg_attr(not(feature = "probe"), no_panic); PROVEN;
    generate_1d(seed: u64) -> Result<T1, Error> { T1::generate([0.0; 64], seed) }
    bands_new(first: i32, w: [f32; 6]) -> Result<B, Error> { Bands::new(first, w) }
    fade_window_new(a: f32, b: f32) -> Result<FadeWindow, Error> { FadeWindow::new(a, b) }
    sample_1d_f32(t: &T1, p: [f32; 1]) -> f32 { t.sample(p) }
    sample_1d_f64(t: &T1, p: [f64; 1]) -> f32 { t.sample(p) }
    sample_2d_f32(t: &T2, p: [f32; 2]) -> f32 { t.sample(p) }
    sample_2d_f64(t: &T2, p: [f64; 2]) -> f32 { t.sample(p) }
    sample_3d_f32(t: &T3, p: [f32; 3]) -> f32 { t.sample(p) }
    sample_3d_f64(t: &T3, p: [f64; 3]) -> f32 { t.sample(p) }
    sample_4d_f32(t: &T4, p: [f32; 4]) -> f32 { t.sample(p) }
    sample_4d_f64(t: &T4, p: [f64; 4]) -> f32 { t.sample(p) }
    gradient_2d(t: &T2, p: [f32; 2]) -> (f32, [f32; 2]) { t.sample_with_gradient(p) }
    gradient_3d(t: &T3, p: [f64; 3]) -> (f32, [f32; 3]) { t.sample_with_gradient(p) }
    multiband_2d(t: &T2, p: [f32; 2], b: &B, s: f32) -> f32 { t.multiband(p, b, s) }
    multiband_3d(t: &T3, p: [f64; 3], b: &B, s: f32) -> f32 { t.multiband(p, b, s) }
    multiband_4d(t: &T4, p: [f32; 4], b: &FB, s: f32) -> f32 { t.multiband(p, b, s) }
    footprint_2d(t: &T2, p: [f32; 2], f: &Footprint<2>, b: &FB) -> f32 {
        t.multiband_footprint(p, f, b)
    }
    footprint_3d(t: &T3, p: [f64; 3], f: &Footprint<3>, b: &FB) -> f32 {
        t.multiband_footprint(p, f, b)
    }
    to_uniform_f(x: f32) -> f32 { to_uniform(x) }
    threshold(c: f32) -> f32 { threshold_for_coverage(c) }
    cdf(x: f64) -> f64 { normal_cdf(x) }
    inverse_cdf(p: f64) -> f64 { inverse_normal_cdf(p) }
    retained(b: &FB, s: f32) -> f32 { retained_std_dev(b, s) }
    quantiles_apply(q: &Quantiles<17>, u: f32) -> f32 { q.apply(u) }
    curl_3d(t: &T3, p: [f32; 3]) -> [f32; 3] { t.curl(p) }
    curl_footprint_3d(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &FB) -> [f32; 3] {
        t.curl_footprint(p, f, b)
    }
    generate_2d(seed: u64) -> Result<T2, Error> { T2::generate([0.0; 256], seed) }
    generate_3d(seed: u64) -> Result<T3, Error> { T3::generate([0.0; 4096], seed) }
    generate_4d(seed: u64) -> Result<T4, Error> { T4::generate([0.0; 4096], seed) }
    from_coefficients_3d(c: [f32; 4096]) -> Result<T3, Error> { T3::from_coefficients(c) }
    projected_3d(t: &T3, p: [f32; 3], n: [f32; 3]) -> f32 { t.sample_projected(p, n) }
    multiband_projected_3d(t: &T3, p: [f32; 3], n: [f32; 3], b: &B, s: f32) -> f32 {
        t.multiband_projected(p, n, b, s)
    }
    multiband_gradient_2d(t: &T2, p: [f32; 2], b: &B, s: f32) -> (f32, [f32; 2]) {
        t.multiband_with_gradient(p, b, s)
    }
    footprint_gradient_3d(t: &T3, p: [f32; 3], f: &Footprint<3>, b: &FB) -> (f32, [f32; 3]) {
        t.multiband_footprint_with_gradient(p, f, b)
    }
    multiband_projected_gradient_3d(
        t: &T3,
        p: [f32; 3],
        n: [f32; 3],
        b: &B,
        s: f32
    ) -> (f32, [f32; 3]) {
        t.multiband_projected_with_gradient(p, n, b, s)
    }
    fill_points_footprint_gradient_2d(
        t: &T2,
        p: &[[f32; 2]],
        f: &[Footprint<2>],
        b: &FB,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint_with_gradient(f, b), out)
    }
    fill_points_plain_gradient_3d(t: &T3, p: &[[f64; 3]], out: &mut [f32]) -> Result<(), Error> {
        t.fill(p, &Eval::plain_with_gradient(), out)
    }
    fill_points_multiband_gradient_3d(
        t: &T3,
        p: &[[f64; 3]],
        b: &B,
        s: f32,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::multiband_with_gradient(b, s), out)
    }
    fill_points_plain_2d(t: &T2, p: &[[f32; 2]], out: &mut [f32]) -> Result<(), Error> {
        t.fill(p, &Eval::plain(), out)
    }
    fill_points_footprint_3d(
        t: &T3,
        p: &[[f32; 3]],
        f: &[Footprint<3>],
        n: &[[f32; 3]],
        b: &FB,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint_on_surface(f, n, b), out)
    }
    fill_points_projected_3d(
        t: &T3,
        p: &[[f32; 3]],
        n: [f32; 3],
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::projected(n), out)
    }
    sample_points_3d(t: &T3, p: &[[f32; 3]], out: &mut [f32]) -> Result<(), Error> {
        t.sample_points(p, out)
    }
    from_coefficients_4d(c: [f32; 4096]) -> Result<T4, Error> { T4::from_coefficients(c) }
    fill_points_multiband_projected_3d(
        t: &T3,
        p: &[[f32; 3]],
        n: &[[f32; 3]],
        b: &B,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::multiband_projected(n, b, -1.0), out)
    }
    fill_points_footprint_2d(
        t: &T2,
        p: &[[f32; 2]],
        f: &[Footprint<2>],
        b: &FB,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint(f, b), out)
    }
    fill_points_uniform_footprint_3d(
        t: &T3,
        p: &[[f32; 3]],
        f: &Footprint<3>,
        b: &FB,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint(*f, b), out)
    }
    fill_points_uniform_footprint_gradient_3d(
        t: &T3,
        p: &[[f32; 3]],
        f: &Footprint<3>,
        b: &FB,
        out: &mut [f32]
    ) -> Result<(), Error> {
        t.fill(p, &Eval::footprint_with_gradient(*f, b), out)
    }
    log2_width_3d(f: &Footprint<3>) -> f32 { f.log2_width() }
    footprint_in_plane(f: &Footprint<3>, n: [f32; 3]) -> Footprint<3> { f.in_plane(n) }
    footprint_transfer(d: [f32; 3], dd: [[f32; 3]; 2], t: f32, n: [f32; 3]) -> Footprint<3> {
        Footprint::transfer(d, dd, t, n)
    }
    fill_grid_plain_3d(t: &T3, g: &Grid<3, 2>, out: &mut [f32]) -> Result<(), Error> {
        t.fill(g, &Eval::plain(), out)
    }
    fill_grid_multiband_3d(t: &T3, g: &Grid<3, 3>, b: &B, out: &mut [f32]) -> Result<(), Error> {
        t.fill(g, &Eval::multiband(b, -2.0), out)
    }
    fill_grid_projected_3d(t: &T3, g: &Grid<3, 2>, out: &mut [f32]) -> Result<(), Error> {
        t.fill(g, &Eval::projected([0.0, 0.0, 1.0]), out)
    }
}

// Not yet proven (none at present): a new wrapper whose panic paths are still being removed
// goes here first (`--features pending` applies the proof to them too;
// `tools/panic_sites.py` lists where they can panic).
checked! {
    cfg_attr(all(feature = "pending", not(feature = "probe")), no_panic); PENDING;
}

fn main() {
    // `stack` (with the `stack` feature): the stack budgets instead (src/stack.rs); exit
    // status 1 if one is exceeded.
    #[cfg(feature = "stack")]
    if std::env::args().nth(1).as_deref() == Some("stack") {
        std::process::exit(if stack::check() { 0 } else { 1 });
    }
    let t1 = generate_1d(black_box(1)).expect("tile");
    let t2 = generate_2d(black_box(2)).expect("tile");
    let t3 = generate_3d(black_box(3)).expect("tile");
    let t4 = generate_4d(black_box(4)).expect("tile");
    let b = bands_new(
        black_box(-3),
        black_box([1.0, 0.5, 0.25, 0.125, 0.06, 0.03]),
    )
    .expect("bands");
    let fb = FootprintBands::with_window(
        b,
        fade_window_new(black_box(-1.0), black_box(1.0)).expect("window"),
    );
    let f3 = Footprint::Differentials {
        dx: [0.01, 0.0, 0.0],
        dy: [0.0, 0.03, 0.0],
    };
    let mut sum = 0.0f32;
    sum += sample_1d_f32(black_box(&t1), black_box([1.5]))
        + sample_1d_f64(black_box(&t1), black_box([-2.5]));
    sum += sample_2d_f32(black_box(&t2), black_box([1.5, 2.0]))
        + sample_2d_f64(black_box(&t2), black_box([-2.5, 9.0]));
    sum += sample_3d_f32(black_box(&t3), black_box([1.5, 2.0, 3.0]))
        + sample_3d_f64(black_box(&t3), black_box([-2.5, 9.0, 1e9]));
    sum += sample_4d_f32(black_box(&t4), black_box([1.5, 2.0, 3.0, 4.0]))
        + sample_4d_f64(black_box(&t4), black_box([-2.5, 9.0, 1.0, 0.0]));
    sum += gradient_2d(black_box(&t2), black_box([0.3, 0.4])).0
        + gradient_3d(black_box(&t3), black_box([0.3, 0.4, 0.5])).1[2];
    sum += projected_3d(
        black_box(&t3),
        black_box([0.3, 0.4, 0.5]),
        black_box([0.2, 0.3, 0.9]),
    );
    sum += multiband_2d(
        black_box(&t2),
        black_box([0.3, 0.4]),
        black_box(&b),
        black_box(-1.0),
    ) + multiband_3d(
        black_box(&t3),
        black_box([0.3, 0.4, 0.5]),
        black_box(&b),
        black_box(-1.0),
    );
    sum += multiband_4d(
        black_box(&t4),
        black_box([0.3, 0.4, 0.5, 0.6]),
        black_box(&fb),
        black_box(-1.0),
    );
    sum += multiband_projected_3d(
        black_box(&t3),
        black_box([0.3, 0.4, 0.5]),
        black_box([0.2, 0.3, 0.9]),
        black_box(&b),
        black_box(-1.0),
    );
    sum += footprint_2d(
        black_box(&t2),
        black_box([0.3, 0.4]),
        black_box(&Footprint::Width(0.1)),
        black_box(&fb),
    );
    sum += footprint_3d(
        black_box(&t3),
        black_box([0.3, 0.4, 0.5]),
        black_box(&f3),
        black_box(&fb),
    );
    sum += curl_3d(black_box(&t3), black_box([0.3, 0.4, 0.5]))[1]
        + curl_footprint_3d(
            black_box(&t3),
            black_box([0.3, 0.4, 0.5]),
            black_box(&f3),
            black_box(&fb),
        )[0];
    let plane = Grid::plane([0.1f32, 0.2, 0.3], [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]], 8, 8);
    let volume = Grid::volume(
        [0.1f32; 3],
        [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]],
        [4, 4, 4],
    );
    let mut out = [0.0f32; 64];
    fill_grid_plain_3d(black_box(&t3), black_box(&plane), black_box(&mut out)).expect("fill");
    fill_grid_multiband_3d(
        black_box(&t3),
        black_box(&volume),
        black_box(&b),
        black_box(&mut out),
    )
    .expect("fill");
    fill_grid_projected_3d(black_box(&t3), black_box(&plane), black_box(&mut out)).expect("fill");
    let p2 = [[0.5f32, 1.0]; 64];
    fill_points_plain_2d(black_box(&t2), black_box(&p2), black_box(&mut out)).expect("fill");
    let p3 = [[0.5f32, 1.0, 2.0]; 64];
    let fps = [f3; 64];
    let normals = [[0.0f32, 0.0, 1.0]; 64];
    fill_points_footprint_3d(
        black_box(&t3),
        black_box(&p3),
        black_box(&fps),
        black_box(&normals),
        black_box(&fb),
        black_box(&mut out),
    )
    .expect("fill");
    sum += out.iter().sum::<f32>();
    fill_points_projected_3d(
        black_box(&t3),
        black_box(&p3),
        black_box([0.2, 0.3, 0.9]),
        black_box(&mut out),
    )
    .expect("fill");
    sum += out.iter().sum::<f32>();
    sample_points_3d(black_box(&t3), black_box(&p3), black_box(&mut out)).expect("points");
    sum += out.iter().sum::<f32>();
    fill_points_multiband_projected_3d(
        black_box(&t3),
        black_box(&p3),
        black_box(&normals),
        black_box(&b),
        black_box(&mut out),
    )
    .expect("fill");
    sum += out.iter().sum::<f32>();
    let f2 = [Footprint::Width(0.05); 64];
    fill_points_footprint_2d(
        black_box(&t2),
        black_box(&p2),
        black_box(&f2),
        black_box(&fb),
        black_box(&mut out),
    )
    .expect("fill");
    fill_points_uniform_footprint_3d(
        black_box(&t3),
        black_box(&p3),
        black_box(&f3),
        black_box(&fb.with_max_anisotropy(16)),
        black_box(&mut out),
    )
    .expect("fill");
    sum += out.iter().sum::<f32>();
    let mut with_gradient = [0.0f32; 64 * 3];
    fill_points_footprint_gradient_2d(
        black_box(&t2),
        black_box(&p2),
        black_box(&f2),
        black_box(&fb),
        black_box(&mut with_gradient),
    )
    .expect("fill");
    sum += with_gradient.iter().sum::<f32>();
    let mut with_gradient = [0.0f32; 16 * 4];
    let p3_64 = p3.map(|p| p.map(f64::from));
    fill_points_plain_gradient_3d(
        black_box(&t3),
        black_box(&p3_64[..16]),
        black_box(&mut with_gradient),
    )
    .expect("fill");
    sum += with_gradient.iter().sum::<f32>();
    fill_points_multiband_gradient_3d(
        black_box(&t3),
        black_box(&p3_64[..16]),
        black_box(&b),
        black_box(-1.0),
        black_box(&mut with_gradient),
    )
    .expect("fill");
    sum += with_gradient.iter().sum::<f32>();
    fill_points_uniform_footprint_gradient_3d(
        black_box(&t3),
        black_box(&p3[..16]),
        black_box(&f3),
        black_box(&fb.with_max_anisotropy(16)),
        black_box(&mut with_gradient),
    )
    .expect("fill");
    sum += with_gradient.iter().sum::<f32>();
    sum += multiband_gradient_2d(
        black_box(&t2),
        black_box([0.3, 0.4]),
        black_box(&b),
        black_box(-1.0),
    )
    .1[0]
        + footprint_gradient_3d(
            black_box(&t3),
            black_box([0.3, 0.4, 0.5]),
            black_box(&f3),
            black_box(&fb),
        )
        .1[1]
        + multiband_projected_gradient_3d(
            black_box(&t3),
            black_box([0.3, 0.4, 0.5]),
            black_box([0.2, 0.3, 0.9]),
            black_box(&b),
            black_box(-1.0),
        )
        .1[2];
    let moved = footprint_transfer(
        black_box([0.0, -1.0, 0.0]),
        black_box([[0.01, 0.0, 0.0], [0.0, 0.0, 0.01]]),
        black_box(2.0),
        black_box([0.0, 1.0, 0.0]),
    );
    let in_plane = footprint_in_plane(black_box(&moved), black_box([0.0, 1.0, 0.0]));
    sum += log2_width_3d(black_box(&in_plane));
    sum += out.iter().sum::<f32>();
    let _ = from_coefficients_3d(black_box(
        *t3.coefficients().first_chunk::<4096>().expect("len"),
    ));
    let _ = from_coefficients_4d(black_box(
        *t4.coefficients().first_chunk::<4096>().expect("len"),
    ));
    sum += to_uniform_f(black_box(0.3))
        + threshold(black_box(0.2))
        + retained(black_box(&fb), black_box(0.5));
    let _ = (cdf(black_box(0.5)), inverse_cdf(black_box(0.25)));
    let q = Quantiles::<17>::from_values(core::array::from_fn(|i| i as f32)).expect("table");
    sum += quantiles_apply(black_box(&q), black_box(0.4));
    println!(
        "no-panic check: {} entry points proven free of panics, {} pending: {} ({sum})",
        PROVEN.len(),
        PENDING.len(),
        PENDING.join(", ")
    );
}
