//! Normalised variance: multiband noise normalised by the tile's variance has power 1 within
//! the statistical error of the points, plain (1D to 4D) and projected.

use super::*;

/// The mean of `M²` over `count` well-spread points (an R_d sequence covering `[0, period)^D`
/// with `period` the period of the lowest band) for plain multiband noise, and the standard
/// error that many independent points would have (the quasi-random points do much better:
/// the single-band error, exactly known, comes out below 0.7% where this says 0.8%).
fn plain_power<const N: usize, const D: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, D>,
    bands: &Bands<K>,
    count: u64,
) -> (f64, f64) {
    let period = N as f64 * 2f64.powi(-bands.exponent(0).min(0));
    let rd = Rd::<D>::new();
    mean_and_error((0..count).map(|i| {
        let v =
            f64::from(tile.multiband(rd.point(i).map(|x| x * period), bands, f32::NEG_INFINITY));
        v * v
    }))
}

/// The same for projected multiband noise, at independent uniform points and normals.
fn projected_power<const N: usize, const K: usize>(
    tile: &Tile<Vec<f32>, N, 3>,
    bands: &Bands<K>,
    count: u64,
    seed: u64,
) -> (f64, f64) {
    let period = N as f64 * 2f64.powi(-bands.exponent(0).min(0));
    let mut rng = SplitMix(seed);
    mean_and_error((0..count).map(|_| {
        let p = [
            rng.unit() * period,
            rng.unit() * period,
            rng.unit() * period,
        ];
        let n = sphere(rng.unit(), rng.unit()).map(|x| x as f32);
        let v = f64::from(tile.multiband_projected(p, n, bands, f32::NEG_INFINITY));
        v * v
    }))
}

fn mean_and_error(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut n, mut sum, mut sum_sq) = (0.0, 0.0, 0.0);
    for v in values {
        n += 1.0;
        sum += v;
        sum_sq += v * v;
    }
    let mean = sum / n;
    (mean, ((sum_sq / n - mean * mean).max(0.0) / n).sqrt())
}

/// `|E[M²] - 1|` beyond three standard errors of its own measurement: what the bounds for
/// projected noise are asserted on, since its points are independent and a measurement cannot
/// prove more than it resolves.
fn excess((mean, error): (f64, f64)) -> f64 {
    ((mean - 1.0).abs() - 3.0 * error).max(0.0)
}

/// Normalised variance of plain noise: `E[M²]` for one band (exponent 0) and for four bands
/// (exponents -2..=1, weights 1, 0.7, 0.5, 0.35). Returns the two `|E[M²] - 1|` (no allowance
/// for the quasi-random integration error).
fn plain_variance_error<const N: usize, const D: usize>(seed: u64, count: u64) -> (f64, f64) {
    let tile = generate::<N, D>(seed);
    let a = plain_power(&tile, &Bands::new(-1, [1.0]).unwrap(), count);
    let b = plain_power(
        &tile,
        &Bands::new(-3, [1.0, 0.7, 0.5, 0.35]).unwrap(),
        count,
    );
    println!(
        "stability: variance: plain N={N} D={D}: one band {:.4} ± {:.4}, four bands {:.4} ± {:.4} ({count} points)",
        a.0, a.1, b.0, b.1
    );
    ((a.0 - 1.0).abs(), (b.0 - 1.0).abs())
}

/// The same for projected noise (3D), one band and three bands (exponents -1..=1), at
/// independent points: returns the two [`excess`]es.
fn projected_variance_error<const N: usize>(seed: u64, count: u64) -> (f64, f64) {
    let tile = generate::<N, 3>(seed);
    let a = projected_power(&tile, &Bands::new(-1, [1.0]).unwrap(), count, seed);
    let b = projected_power(
        &tile,
        &Bands::new(-2, [1.0, 0.7, 0.5]).unwrap(),
        count / 2,
        seed + 1,
    );
    println!(
        "stability: variance: projected N={N}: one band {:.4} ± {:.4}, three bands {:.4} ± {:.4} ({count} points)",
        a.0, a.1, b.0, b.1
    );
    (excess(a), excess(b))
}

/// Checks a table of `(N^D, (single, multi))` deviations: single-band normalisation within 3% for
/// every size; several bands within 3% once the tile has at least 4096 coefficients, within 8%
/// below that (a small tile's bands are measurably correlated with each other: the paper's
/// normalisation assumes orthogonal bands).
fn report_variance(what: &str, rows: &[(usize, (f64, f64))]) {
    let single = rows.iter().fold(0.0f64, |m, r| m.max(r.1 .0));
    let large = rows
        .iter()
        .filter(|r| r.0 >= 4096)
        .fold(0.0f64, |m, r| m.max(r.1 .1));
    let small = rows
        .iter()
        .filter(|r| r.0 < 4096)
        .fold(0.0f64, |m, r| m.max(r.1 .1));
    report(&format!("variance: {what}, one band"), single, 0.03);
    report(
        &format!("variance: {what}, several bands, N^D >= 4096"),
        large,
        0.03,
    );
    report(
        &format!("variance: {what}, several bands, N^D < 4096"),
        small,
        0.08,
    );
}

#[test]
fn variance_plain_1d_2d() {
    let rows = [
        (8, plain_variance_error::<8, 1>(161, 1 << 14)),
        (16, plain_variance_error::<16, 1>(162, 1 << 14)),
        (32, plain_variance_error::<32, 1>(163, 1 << 14)),
        (64, plain_variance_error::<64, 1>(164, 1 << 14)),
        (128, plain_variance_error::<128, 1>(165, 1 << 14)),
        (64, plain_variance_error::<8, 2>(166, 1 << 15)),
        (256, plain_variance_error::<16, 2>(167, 1 << 15)),
        (1024, plain_variance_error::<32, 2>(168, 1 << 15)),
        (4096, plain_variance_error::<64, 2>(169, 1 << 15)),
        (16384, plain_variance_error::<128, 2>(170, 1 << 15)),
    ];
    report_variance("plain |E[M²] - 1|, N = 8..128, D = 1, 2", &rows);
}

#[test]
fn variance_plain_3d_4d() {
    let rows = [
        (512, plain_variance_error::<8, 3>(171, 1 << 15)),
        (4096, plain_variance_error::<16, 3>(172, 1 << 15)),
        (32768, plain_variance_error::<32, 3>(173, 1 << 15)),
        (262144, plain_variance_error::<64, 3>(174, 1 << 15)),
        (2097152, plain_variance_error::<128, 3>(175, 1 << 15)),
        (4096, plain_variance_error::<8, 4>(176, 1 << 15)),
        (65536, plain_variance_error::<16, 4>(177, 1 << 15)),
        (1048576, plain_variance_error::<32, 4>(178, 1 << 15)),
    ];
    report_variance("plain |E[M²] - 1|, N = 8..128 in 3D, 8..32 in 4D", &rows);
}

/// 4D tiles of 64^4 (64 MiB, about 20 s to generate in debug):
/// `cargo test --release --test suite stability:: -- --ignored`. (128^4 would take 1 GiB.)
#[test]
#[ignore]
fn variance_plain_4d_64() {
    let rows = [(16777216, plain_variance_error::<64, 4>(179, 1 << 16))];
    report_variance("plain |E[M²] - 1|, N = 64 in 4D", &rows);
}

#[test]
fn variance_projected() {
    let rows = [
        (512, projected_variance_error::<8>(181, 1 << 15)),
        (4096, projected_variance_error::<16>(182, 1 << 15)),
        (32768, projected_variance_error::<32>(183, 1 << 15)),
        (262144, projected_variance_error::<64>(184, 1 << 15)),
        (2097152, projected_variance_error::<128>(185, 1 << 15)),
    ];
    report_variance("projected |E[M²] - 1| - 3σ, N = 8..128", &rows);
}

/// The projected normalisation is computed from the tile (exact for 16^3 up to the kernel's
/// truncation, ~1e-5), so what this measures over 64 tiles of 16^3 (seeds 0..64), each at 2^17
/// independent points and normals, is the measurement's own noise: for Gaussian values the
/// mean of M² over n points has sd sqrt(2 / n) = 0.39% at n = 2^17 (measured: 0.42%), and the
/// mean over 64 tiles has sd 0.05%. The bounds: |mean error| below 0.2% (4 of those sd) and a
/// spread (sd) below 0.6%; an estimated normalisation with a per-tile error of its own, as the
/// former 16384-point estimate had, widens the spread.
/// `cargo test --release --test suite stability:: -- --ignored`.
#[test]
#[ignore]
fn variance_projected_statistics() {
    let one = Bands::new(-1, [1.0]).unwrap();
    let errors: Vec<f64> = (0..64)
        .map(|seed| projected_power(&generate::<16, 3>(seed), &one, 1 << 17, 1000 + seed).0 - 1.0)
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let sd =
        (errors.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / errors.len() as f64).sqrt();
    let worst = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let over = errors.iter().filter(|e| e.abs() > 0.03).count();
    println!("stability: variance: projected normalisation over 64 tiles of 16^3: mean error {mean:+.4}, sd {sd:.4}, worst {worst:.4}, {over} beyond 3%");
    report(
        "variance: projected normalisation, |mean error| over 64 tiles",
        mean.abs(),
        0.002,
    );
    report(
        "variance: projected normalisation, sd of the error over 64 tiles",
        sd,
        0.006,
    );
}
