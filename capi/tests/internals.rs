//! The C API's internal conversions and guards (tile sizes, bands, footprints, status codes,
//! the panic guard), through the crate's hidden `internals` module: tests of the library's own
//! parts, kept out of the library so that `cargo test` does not compile the library (every
//! entry point for every tile size) a second time as a unit-test harness.

use wavelet_noise::{Error, Footprint, Tile};
use wavelet_noise_capi::internals::{
    footprint_log2, footprint_width, generate_into, guard, is_supported, padded_bands, tile_len,
    ALL_STATUSES,
};
use wavelet_noise_capi::{
    WnStatus, WN_MAX_BANDS, WN_MAX_N_1D, WN_MAX_N_2D, WN_MAX_N_3D, WN_MAX_N_4D, WN_MIN_N,
};

fn max_n(d: u32) -> u32 {
    match d {
        1 => WN_MAX_N_1D,
        2 => WN_MAX_N_2D,
        3 => WN_MAX_N_3D,
        4 => WN_MAX_N_4D,
        _ => 0,
    }
}

#[test]
fn supported_sizes_follow_the_documented_rule() {
    let mut count = 0;
    for d in 0..=6u32 {
        for n in 0..=9000u32 {
            let rule = n.is_power_of_two() && n >= WN_MIN_N && n <= max_n(d);
            assert_eq!(is_supported(n, d), rule, "n = {n}, d = {d}");
            assert_eq!(tile_len(n, d).is_ok(), rule);
            if rule {
                assert_eq!(tile_len(n, d), Ok((n as usize).pow(d)));
                count += 1;
            }
        }
    }
    assert_eq!(count, 30);
    for (n, d) in [(u32::MAX, 1), (1 << 31, 2), (8, u32::MAX)] {
        assert!(!is_supported(n, d));
    }
}

#[test]
fn generate_into_checks_size_and_length() {
    let mut buf = vec![0.0f32; 64];
    assert_eq!(
        generate_into(&mut buf, 6, 2, 0),
        Err(WnStatus::WnErrUnsupported)
    );
    assert_eq!(
        generate_into(&mut buf[..63], 8, 2, 0),
        Err(WnStatus::WnErrSize)
    );
    assert_eq!(generate_into(&mut buf, 8, 2, 0), Ok(()));
    let direct = Tile::<_, 8, 2>::generate(vec![0.0f32; 64], 0).unwrap();
    assert_eq!(buf.as_slice(), direct.coefficients());
}

#[test]
fn footprint_conversion() {
    assert_eq!(footprint_log2(0.25), -2.0);
    assert_eq!(footprint_log2(8.0), 3.0);
    assert_eq!(footprint_log2(libm::exp2(-1.5)), -1.5);
    assert_eq!(footprint_log2(0.0), f32::NEG_INFINITY);
    assert_eq!(footprint_log2(-0.0), f32::NEG_INFINITY);
    assert_eq!(footprint_log2(-3.0), f32::NEG_INFINITY);
    assert_eq!(footprint_log2(f64::NAN), f32::NEG_INFINITY);
    assert_eq!(footprint_log2(f64::INFINITY), f32::INFINITY);
    assert_eq!(footprint_log2(f64::from_bits(1)), -1074.0);
}

#[test]
fn footprint_width_conversion() {
    let s = |w: f64| footprint_width(w).log2_width();
    assert_eq!(s(0.25), -2.0);
    assert_eq!(s(0.0), f32::NEG_INFINITY);
    assert_eq!(s(-3.0), f32::NEG_INFINITY);
    assert_eq!(s(f64::NAN), f32::NEG_INFINITY);
    assert_eq!(s(f64::INFINITY), f32::INFINITY);
    assert_eq!(s(1e300), f32::INFINITY);
    // Rounded to float first: a width between two floats takes the nearer one's log2.
    let w = f64::from(0.1f32) * (1.0 + 1e-12);
    assert_eq!(s(w), Footprint::<3>::Width(0.1f32).log2_width());
}

#[test]
fn padded_bands_fail_like_the_core() {
    assert_eq!(
        padded_bands(0, &[1.0, f32::NAN]),
        Err(WnStatus::WnErrWeight)
    );
    // Weights are checked before the range, as in `Bands::new`.
    assert_eq!(
        padded_bands(5000, &[f32::INFINITY]),
        Err(WnStatus::WnErrWeight)
    );
    assert_eq!(padded_bands(1000, &[1.0]), Err(WnStatus::WnErrBandRange));
    assert_eq!(padded_bands(-1002, &[1.0]), Err(WnStatus::WnErrBandRange));
    assert_eq!(
        padded_bands(i32::MAX, &[1.0]),
        Err(WnStatus::WnErrBandRange)
    );
    assert_eq!(
        padded_bands(i32::MIN, &[1.0]),
        Err(WnStatus::WnErrBandRange)
    );
    assert_eq!(padded_bands(0, &[1.0; 17]), Err(WnStatus::WnErrSize));
    // The edges the core accepts.
    assert!(padded_bands(999, &[1.0]).is_ok());
    assert!(padded_bands(-1001, &[1.0]).is_ok());
    assert!(padded_bands(984, &[1.0; 16]).is_ok());
    assert!(padded_bands(998, &[1.0, 2.0]).is_ok());
    // No bands: any first band, like `Bands::<0>::new`.
    assert!(padded_bands(i32::MIN, &[]).is_ok());
}

#[test]
fn padding_keeps_exponents_and_unit_weights() {
    for (first, weights) in [
        (-3, &[1.0f32, 0.5, 0.25][..]),
        (995, &[2.0, -1.0][..]),
        (-1001, &[1.0; 16][..]),
        (984, &[0.5; 16][..]),
    ] {
        let padded = padded_bands(first, weights).unwrap();
        let live: Vec<(i32, f32)> = (0..WN_MAX_BANDS)
            .filter(|&b| padded.unit_weights()[b] != 0.0)
            .map(|b| (padded.exponent(b), padded.unit_weights()[b]))
            .collect();
        let norm = weights.iter().map(|w| w * w).sum::<f32>().sqrt();
        assert_eq!(live.len(), weights.len());
        for (b, (exponent, unit)) in live.iter().enumerate() {
            assert_eq!(*exponent, first + b as i32 + 1);
            assert!((unit - weights[b] / norm).abs() < 1e-6);
        }
    }
}

#[test]
fn codes_are_dense_and_ordered() {
    for (i, s) in ALL_STATUSES.iter().enumerate() {
        assert_eq!(*s as i32, i as i32);
        assert_eq!(WnStatus::from_code(i as i32), Some(*s));
    }
    assert_eq!(WnStatus::from_code(-1), None);
    assert_eq!(WnStatus::from_code(ALL_STATUSES.len() as i32), None);
}

#[test]
fn messages_are_distinct_and_non_empty() {
    for (i, a) in ALL_STATUSES.iter().enumerate() {
        assert!(!a.message().is_empty());
        for b in &ALL_STATUSES[i + 1..] {
            assert_ne!(a.message(), b.message(), "{a:?} and {b:?}");
        }
    }
}

#[test]
fn guard_turns_a_panic_into_a_status() {
    assert_eq!(guard(|| Ok(())), WnStatus::WnOk);
    assert_eq!(guard(|| Err(WnStatus::WnErrSize)), WnStatus::WnErrSize);
    let index = std::hint::black_box(7usize);
    let status = guard(|| {
        let v = [1.0f32; 3];
        // An out-of-bounds index: the panic a bug in the library would raise.
        if v[index] > 0.0 {
            return Ok(());
        }
        Ok(())
    });
    assert_eq!(status, WnStatus::WnErrPanic);
}

#[test]
fn guard_survives_a_payload_whose_drop_panics() {
    struct Bomb;
    impl Drop for Bomb {
        fn drop(&mut self) {
            panic!("payload destructor");
        }
    }
    let status = guard(|| std::panic::panic_any(Bomb));
    assert_eq!(status, WnStatus::WnErrPanic);
}

#[test]
fn core_errors_map_to_their_codes() {
    let cases = [
        (
            Error::BufferLength {
                expected: 4,
                actual: 3,
            },
            WnStatus::WnErrSize,
        ),
        (
            Error::InvalidCoefficient { index: 0 },
            WnStatus::WnErrCoefficient,
        ),
        (Error::NonFiniteWeight { index: 0 }, WnStatus::WnErrWeight),
        (
            Error::BandOutOfRange {
                first_band: 0,
                count: 1,
            },
            WnStatus::WnErrBandRange,
        ),
        (Error::ZeroStride, WnStatus::WnErrInternal),
    ];
    for (e, s) in cases {
        assert_eq!(WnStatus::from(e), s);
    }
}
