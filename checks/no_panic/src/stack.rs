//! Stack budgets: the deepest stack each wrapped entry point reaches, measured by painting and
//! checked against a bound per entry point (`wavelet-noise-no-panic-check stack`).
//!
//! Each entry point runs on a fresh thread. Just before the call, a non-inlined function fills
//! a `PAINT_BYTES` buffer in its own frame with a pattern and returns; that buffer lies
//! directly below the stack pointer of the frame that then makes the call, so the call's
//! frames land on the paint. After the call returns, the lowest word that no longer holds the
//! pattern is the high-water mark, and the stack use is the distance from the caller's stack
//! pointer down to it. Frame sizes alone (`-Z emit-stack-sizes`) would miss the deepest chain;
//! this measures the chain the optimised, LTO-built code actually runs.
//!
//! What is counted: everything below the caller's stack pointer, that is the frames of the
//! entry point and all it calls, plus the frame of the closure that makes the call, which holds
//! the arguments passed by value and the slot of the value returned. A tile built or returned
//! by value (`generate`, `from_coefficients`: a `[f32; 4096]` buffer in, a 16 KiB tile out)
//! therefore counts in full, as it would for a caller keeping it on the stack. What is passed
//! by reference (the tile being sampled, the bands, the point slices, the output buffer, which
//! lives on the heap here) is the caller's storage and is not counted.

use core::hint::black_box;
use std::thread;

use super::*;

/// The paint: an unlikely word, so that an entry point that happens to write it leaves the
/// mark at most a word too shallow.
const PATTERN: u64 = 0xc3a5_5a3c_96e1_1e69;

/// How deep the paint reaches; a measurement that reaches the bottom is refused, not trusted.
const PAINT_BYTES: usize = 256 * 1024;

/// Stack of each measuring thread: the paint, the measuring frames and the thread's own start.
const THREAD_STACK: usize = 1024 * 1024;

/// The bound of each wrapper, in bytes: the value measured when it was set (docs/checks.md,
/// "Budgets") plus 25 % or 128 bytes, whichever is more, rounded up to 64 bytes.
const BOUNDS: &[(&str, usize)] = &[
    ("generate_1d", 7232),
    ("bands_new", 320),
    ("fade_window_new", 256),
    ("sample_1d_f32", 192),
    ("sample_1d_f64", 192),
    ("sample_2d_f32", 192),
    ("sample_2d_f64", 192),
    ("sample_3d_f32", 256),
    ("sample_3d_f64", 256),
    ("sample_4d_f32", 320),
    ("sample_4d_f64", 320),
    ("gradient_2d", 256),
    ("gradient_3d", 960),
    ("multiband_2d", 896),
    ("multiband_3d", 1216),
    ("multiband_4d", 1536),
    ("footprint_2d", 1152),
    // 1656 bytes measured: the anisotropic probes of the band code generic over the point's
    // precision; the bound is the rule's for that figure.
    ("footprint_3d", 2112),
    ("to_uniform_f", 192),
    ("threshold", 192),
    ("cdf", 192),
    ("inverse_cdf", 192),
    ("retained", 192),
    ("quantiles_apply", 192),
    ("curl_3d", 960),
    ("curl_footprint_3d", 1600),
    ("generate_2d", 5632),
    ("generate_3d", 45376),
    ("generate_4d", 43264),
    ("from_coefficients_3d", 44992),
    ("projected_3d", 3904),
    ("multiband_projected_3d", 4544),
    ("fill_grid_plain_3d", 19136),
    ("fill_grid_multiband_3d", 39680),
    ("fill_grid_projected_3d", 5952),
    ("fill_points_plain_2d", 1152),
    ("fill_points_footprint_3d", 5952),
    ("fill_points_projected_3d", 3840),
    ("sample_points_3d", 1536),
    ("from_coefficients_4d", 61760),
    ("fill_points_multiband_projected_3d", 5952),
    ("fill_points_footprint_2d", 2368),
    ("fill_points_uniform_footprint_3d", 7680),
    ("log2_width_3d", 256),
    ("footprint_in_plane", 320),
    ("footprint_transfer", 256),
    ("multiband_gradient_2d", 960),
    ("footprint_gradient_3d", 2304),
    ("multiband_projected_gradient_3d", 4544),
    ("fill_points_footprint_gradient_2d", 1984),
    ("fill_points_plain_gradient_3d", 3904),
    ("fill_points_multiband_gradient_3d", 5952),
    ("fill_points_uniform_footprint_gradient_3d", 13632),
];

/// The bound the rule of [`BOUNDS`] gives for a measurement.
fn rule(measured: usize) -> usize {
    let margin = (measured / 4).max(128);
    (measured + margin).div_ceil(64) * 64
}

/// The inputs the cases read by reference: the same ordinary inputs as `main`.
struct Inputs {
    t1: T1,
    t2: T2,
    t3: T3,
    t4: T4,
    b: B,
    fb: FB,
    f3: Footprint<3>,
    plane: Grid<3, 2>,
    volume: Grid<3, 3>,
    p2: Vec<[f32; 2]>,
    p3: Vec<[f32; 3]>,
    p3_64: Vec<[f64; 3]>,
    fps: Vec<Footprint<3>>,
    normals: Vec<[f32; 3]>,
    f2: Vec<Footprint<2>>,
    q: Quantiles<17>,
}

impl Inputs {
    fn new() -> Self {
        // Through the wrappers, as in `main`: a direct call would give the crate's functions a
        // second caller, which can change what the optimiser inlines into the wrappers, and
        // with it what `#[no_panic]` can prove.
        let b = bands_new(-3, [1.0, 0.5, 0.25, 0.125, 0.06, 0.03]).expect("bands");
        let f3 = Footprint::Differentials {
            dx: [0.01, 0.0, 0.0],
            dy: [0.0, 0.03, 0.0],
        };
        Inputs {
            t1: generate_1d(1).expect("tile"),
            t2: generate_2d(2).expect("tile"),
            t3: generate_3d(3).expect("tile"),
            t4: generate_4d(4).expect("tile"),
            b,
            fb: FootprintBands::with_window(b, fade_window_new(-1.0, 1.0).expect("window")),
            f3,
            plane: Grid::plane([0.1f32, 0.2, 0.3], [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]], 8, 8),
            volume: Grid::volume(
                [0.1f32; 3],
                [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]],
                [4, 4, 4],
            ),
            p2: vec![[0.5, 1.0]; OUT],
            p3: vec![[0.5, 1.0, 2.0]; OUT],
            p3_64: vec![[0.5, 1.0, 2.0]; OUT],
            fps: vec![f3; OUT],
            normals: vec![[0.0, 0.0, 1.0]; OUT],
            f2: vec![Footprint::Width(0.05); OUT],
            q: Quantiles::from_values(core::array::from_fn(|i| i as f32)).expect("table"),
        }
    }
}

/// Values each fill writes (8 x 8, 4 x 4 x 4 and 64 points).
const OUT: usize = 64;

/// One measured call: its wrapper's name and a closure that makes the call, writing into the
/// output buffer it is given.
type Case<'a> = (&'static str, Box<dyn Fn(&mut [f32]) + Sync + 'a>);

/// A case per wrapper: `name(args)` calls the wrapper with each argument through `black_box`,
/// inside a closure whose parameter `$out` is the output buffer.
macro_rules! cases {
    ($out:ident; $($name:ident($($arg:expr),*);)*) => {
        vec![$(
            (
                stringify!($name),
                Box::new(move |$out: &mut [f32]| {
                    let _ = &$out;
                    let _ = black_box($name($(black_box($arg)),*));
                }) as Box<dyn Fn(&mut [f32]) + Sync + '_>,
            )
        ),*]
    };
}

fn cases(i: &Inputs) -> Vec<Case<'_>> {
    let w = [1.0, 0.5, 0.25, 0.125, 0.06, 0.03];
    let t3_coefficients = || *i.t3.coefficients().first_chunk::<4096>().expect("len");
    let t4_coefficients = || *i.t4.coefficients().first_chunk::<4096>().expect("len");
    cases! { out;
        generate_1d(1);
        bands_new(-3, w);
        fade_window_new(-1.0, 1.0);
        sample_1d_f32(&i.t1, [1.5]);
        sample_1d_f64(&i.t1, [-2.5]);
        sample_2d_f32(&i.t2, [1.5, 2.0]);
        sample_2d_f64(&i.t2, [-2.5, 9.0]);
        sample_3d_f32(&i.t3, [1.5, 2.0, 3.0]);
        sample_3d_f64(&i.t3, [-2.5, 9.0, 1e9]);
        sample_4d_f32(&i.t4, [1.5, 2.0, 3.0, 4.0]);
        sample_4d_f64(&i.t4, [-2.5, 9.0, 1.0, 0.0]);
        gradient_2d(&i.t2, [0.3, 0.4]);
        gradient_3d(&i.t3, [0.3, 0.4, 0.5]);
        multiband_2d(&i.t2, [0.3, 0.4], &i.b, -1.0);
        multiband_3d(&i.t3, [0.3, 0.4, 0.5], &i.b, -1.0);
        multiband_4d(&i.t4, [0.3, 0.4, 0.5, 0.6], &i.fb, -1.0);
        footprint_2d(&i.t2, [0.3, 0.4], &Footprint::Width(0.1), &i.fb);
        footprint_3d(&i.t3, [0.3, 0.4, 0.5], &i.f3, &i.fb);
        to_uniform_f(0.3);
        threshold(0.2);
        cdf(0.5);
        inverse_cdf(0.25);
        retained(&i.fb, 0.5);
        quantiles_apply(&i.q, 0.4);
        curl_3d(&i.t3, [0.3, 0.4, 0.5]);
        curl_footprint_3d(&i.t3, [0.3, 0.4, 0.5], &i.f3, &i.fb);
        generate_2d(2);
        generate_3d(3);
        generate_4d(4);
        from_coefficients_3d(t3_coefficients());
        projected_3d(&i.t3, [0.3, 0.4, 0.5], [0.2, 0.3, 0.9]);
        multiband_projected_3d(&i.t3, [0.3, 0.4, 0.5], [0.2, 0.3, 0.9], &i.b, -1.0);
        fill_grid_plain_3d(&i.t3, &i.plane, out);
        fill_grid_multiband_3d(&i.t3, &i.volume, &i.b, out);
        fill_grid_projected_3d(&i.t3, &i.plane, out);
        fill_points_plain_2d(&i.t2, &i.p2, out);
        fill_points_footprint_3d(&i.t3, &i.p3, &i.fps, &i.normals, &i.fb, out);
        fill_points_projected_3d(&i.t3, &i.p3, [0.2, 0.3, 0.9], out);
        sample_points_3d(&i.t3, &i.p3, out);
        from_coefficients_4d(t4_coefficients());
        fill_points_multiband_projected_3d(&i.t3, &i.p3, &i.normals, &i.b, out);
        fill_points_footprint_2d(&i.t2, &i.p2, &i.f2, &i.fb, out);
        fill_points_uniform_footprint_3d(&i.t3, &i.p3, &i.f3, &i.fb.with_max_anisotropy(16), out);
        log2_width_3d(&i.f3);
        footprint_in_plane(&i.f3, [0.0, 1.0, 0.0]);
        footprint_transfer([0.0, -1.0, 0.0], [[0.01, 0.0, 0.0], [0.0, 0.0, 0.01]], 2.0, [0.0, 1.0, 0.0]);
        multiband_gradient_2d(&i.t2, [0.3, 0.4], &i.b, -1.0);
        footprint_gradient_3d(&i.t3, [0.3, 0.4, 0.5], &i.f3, &i.fb);
        multiband_projected_gradient_3d(&i.t3, [0.3, 0.4, 0.5], [0.2, 0.3, 0.9], &i.b, -1.0);
        fill_points_footprint_gradient_2d(&i.t2, &i.p2[..OUT / 3], &i.f2[..OUT / 3], &i.fb, &mut out[..OUT / 3 * 3]);
        fill_points_plain_gradient_3d(&i.t3, &i.p3_64[..OUT / 4], &mut out[..OUT / 4 * 4]);
        fill_points_multiband_gradient_3d(&i.t3, &i.p3_64[..OUT / 4], &i.b, -1.0, &mut out[..OUT / 4 * 4]);
        fill_points_uniform_footprint_gradient_3d(&i.t3, &i.p3[..OUT / 4], &i.f3, &i.fb.with_max_anisotropy(16), &mut out[..OUT / 4 * 4]);
    }
}

/// Fills a buffer in this function's frame, just below the caller's stack pointer, with
/// [`PATTERN`], and returns the address range it covered.
#[inline(never)]
fn paint() -> (usize, usize) {
    let buf = [PATTERN; PAINT_BYTES / 8];
    let range = black_box(&buf).as_ptr_range();
    (range.start as usize, range.end as usize)
}

/// The stack pointer of the calling frame (inlined, so it is the caller's own), where the
/// architecture lets us read it.
#[inline(always)]
fn stack_pointer() -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    {
        let sp: usize;
        // SAFETY: copies the stack pointer into a register; reads and writes no memory and no
        // flags (`nomem, nostack, preserves_flags`) and changes no other register.
        unsafe {
            core::arch::asm!("mov {}, rsp", out(reg) sp, options(nomem, nostack, preserves_flags));
        }
        Some(sp)
    }
    #[cfg(target_arch = "aarch64")]
    {
        let sp: usize;
        // SAFETY: as on x86_64: a register move, no memory, no flags.
        unsafe {
            core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack, preserves_flags));
        }
        Some(sp)
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        None
    }
}

/// The stack `case` uses below this frame's stack pointer, or `None` if it reached the bottom
/// of the paint (the figure would then be a lower bound only).
#[inline(never)]
fn measure(case: &(dyn Fn(&mut [f32]) + Sync), out: &mut [f32]) -> Option<usize> {
    let (low, high) = paint();
    // Through `black_box`, so that the call is not inlined into this frame (which lies above
    // the paint) and runs on the painted words.
    black_box(case)(out);
    // Without the stack pointer, the top of the paint stands in for it: the figure then misses
    // the few bytes of `paint`'s frame above its buffer.
    let top = stack_pointer().unwrap_or(high);
    let mut mark = low;
    while mark < high {
        // SAFETY: `low..high` is the buffer `paint` filled: 8-aligned words inside this
        // thread's stack (allocated with THREAD_STACK > PAINT_BYTES bytes, so they are mapped),
        // which no other thread touches. Its frame has ended, so the words hold whatever the
        // call left there; a volatile read of a `u64` (valid for any bits) takes them as they
        // are, without the compiler assuming anything about the dead buffer's contents.
        let word = unsafe { core::ptr::read_volatile(mark as *const u64) };
        if word != PATTERN {
            break;
        }
        mark += 8;
    }
    (mark > low).then(|| top - mark)
}

/// Bytes the calibration case keeps on the stack.
const CALIBRATION: usize = 8192;

/// A call of known depth: a `CALIBRATION`-byte buffer in its frame, written in full.
#[inline(never)]
fn calibration(out: &mut [f32]) {
    let buf = [1u8; CALIBRATION];
    out[0] = f32::from(black_box(&buf)[CALIBRATION - 1]);
}

/// Runs `case` on a fresh thread with a `THREAD_STACK`-byte stack and measures it.
fn measure_on_thread(case: &(dyn Fn(&mut [f32]) + Sync)) -> Option<usize> {
    thread::scope(|s| {
        thread::Builder::new()
            .stack_size(THREAD_STACK)
            .spawn_scoped(s, || measure(case, &mut vec![0.0f32; OUT]))
            .expect("spawn a measuring thread")
            .join()
            .expect("the measured call returned")
    })
}

/// Measures every wrapper on its own thread, prints the table and checks each bound; false if
/// a measurement exceeds its bound, a wrapper has no bound or a bound names no wrapper.
pub fn check() -> bool {
    let inputs = Inputs::new();
    let cases = cases(&inputs);
    // The method first: a call of known depth must measure that depth plus at most a frame's
    // bookkeeping (return address, saved registers, alignment), or no figure below is trusted.
    let known = measure_on_thread(&calibration);
    let mut ok = known.is_some_and(|m| (CALIBRATION..=CALIBRATION + 256).contains(&m));
    println!(
        "calibration: a {CALIBRATION}-byte frame measures {known:?} bytes ({})",
        if ok { "ok" } else { "WRONG" }
    );
    for name in PROVEN.iter().chain(PENDING) {
        if !cases.iter().any(|(case, _)| case == name) {
            println!("stack: no case measures {name}");
            ok = false;
        }
    }
    println!(
        "{:<26} {:>7} {:>7} {:>9}",
        "entry point", "bytes", "bound", "rule"
    );
    for (name, case) in &cases {
        let bound = BOUNDS.iter().find(|(n, _)| n == name).map(|&(_, b)| b);
        let measured = measure_on_thread(case.as_ref());
        let verdict = match (measured, bound) {
            (None, _) => "reached the bottom of the paint",
            (_, None) => "no bound",
            (Some(m), Some(b)) if m > b => "OVER",
            _ => "ok",
        };
        ok &= verdict == "ok";
        let shown = measured.map_or(String::from(">paint"), |m| m.to_string());
        let bound = bound.map_or(String::from("-"), |b| b.to_string());
        let suggested = measured.map_or(0, rule);
        println!("{name:<26} {shown:>7} {bound:>7} {suggested:>9}  {verdict}");
    }
    for (name, _) in BOUNDS {
        if !cases.iter().any(|(case, _)| case == name) {
            println!("stack: the bound of {name} names no wrapper");
            ok = false;
        }
    }
    ok
}
