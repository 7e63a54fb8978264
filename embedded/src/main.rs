//! Firmware for a Cortex-M4F (thumbv7em-none-eabihf, the MPS2-AN386 board as qemu-system-arm
//! models it), run by .ci/firmware.sh. It
//! 1. checks that the clock counts instructions (`-icount shift=0`) and that the stack paint
//!    measures a frame of known size;
//! 2. generates the 16³ tile of the golden table into a static buffer at boot and checks its
//!    hash and the pinned sampled values (f64 points, as tests/suite/basics.rs checks them);
//! 3. wraps the flash-baked table (src/flash.rs) with `Tile::from_coefficients` and checks it
//!    is the generated tile, bit for bit;
//! 4. prints, for each entry point of src/calls.rs, the instructions per call and the stack it
//!    used, one `entry NAME INSTRUCTIONS STACK` line each, which the CI script checks against
//!    its budgets.
//!
//! Exit status (through semihosting, as qemu's own): 0 when every check held, 1 for a wrong
//! hash or value, 2 when the clock or the stack paint fails its calibration, 3 on a fault.
#![no_std]
#![no_main]

mod calls;
mod clock;
mod flash;
mod host;
mod stack;

use core::hint::black_box as bb;

use cortex_m_rt::{entry, exception, ExceptionFrame};
use wavelet_noise::{Bands, Footprint, FootprintBands, Tile};
use wavelet_noise_testkit::golden;

use calls::*;
use flash::FLASH_TABLE;

/// Points per fill and `sample_points` call; their figures are per point.
const BATCH: usize = 16;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    println!("firmware: panic");
    host::exit(101)
}

/// Measures `f` (instructions per call, stack bytes) and prints its `entry` line.
/// `per` divides the instructions (points per call of a batched entry point).
fn entry(name: &str, per: u64, f: &mut dyn FnMut()) -> bool {
    let mut once = 0;
    let Some(stack) = stack::used(&mut || once = clock::once(f)) else {
        println!("firmware: {name} reached the bottom of the stack paint");
        return false;
    };
    let instructions = if once >= clock::SPAN {
        once
    } else {
        clock::per_call(f, once)
    };
    println!("entry {name} {} {stack}", instructions / per);
    true
}

/// A fault (a bad address, an undefined instruction) ends the run with status 3 instead of
/// cortex-m-rt's default of spinning until CI's timeout.
#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    println!("firmware: hard fault at pc {:#010x}", frame.pc());
    host::exit(3)
}

#[entry]
fn main() -> ! {
    static mut TILE8: [f32; 512] = [0.0; 512];
    static mut TILE16: [f32; 4096] = [0.0; 4096];
    static mut TILE32: [f32; 32768] = [0.0; 32768];
    static mut OUT: [f32; BATCH] = [0.0; BATCH];
    host::exit(run(TILE8, TILE16, TILE32, OUT))
}

fn run(
    tile8: &'static mut [f32; 512],
    tile16: &'static mut [f32; 4096],
    tile32: &'static mut [f32; 32768],
    out: &'static mut [f32; BATCH],
) -> u32 {
    println!("firmware: wavelet-noise on a Cortex-M4F (thumbv7em-none-eabihf)");

    // 1. The instruments.
    clock::start();
    match clock::calibrate() {
        Ok(n) => println!("clock: a loop of 2000000 instructions measures {n}"),
        Err(n) => {
            println!(
                "firmware: a loop of 2000000 instructions measures {n}: is -icount shift=0 set?"
            );
            return 2;
        }
    }
    if !stack::check_room() {
        println!("firmware: no room below the stack pointer for the paint");
        return 2;
    }
    match stack::used(&mut stack::known_frame) {
        Some(n) if (4096..=4096 + 256).contains(&n) => {
            println!("stack: a 4096-byte frame measures {n}")
        }
        other => {
            println!("firmware: a 4096-byte frame measures {other:?} bytes of stack");
            return 2;
        }
    }
    let mut ok = true;

    // 2. The tile generated at boot, against the pins.
    let pin = golden::TILE_HASHES[0];
    ok &= entry("generate_16", 4096, &mut || {
        let _ = bb(wn_generate_16(bb(&mut tile16[..]), bb(pin.seed)));
    });
    let generated: &'static [f32] = tile16;
    let hash = golden::fnv1a(generated);
    println!(
        "tile 16^3 seed {} generated at boot: hash {hash:#018x} ({})",
        pin.seed,
        if hash == pin.hash {
            "matches the pin"
        } else {
            "DIFFERS from the pin"
        }
    );
    ok &= hash == pin.hash;
    let Ok(tile) = Tile::<&'static [f32], 16, 3>::from_coefficients(generated) else {
        println!("firmware: from_coefficients refused the generated tile");
        return 1;
    };
    let g = golden::SAMPLED;
    let Ok(bands) = Bands::new(g.first_band, g.weights) else {
        return 1;
    };
    let p = bb(g.point);
    let got = [
        tile.sample(p),
        tile.sample_with_gradient(p).1[2],
        tile.sample_projected(p, g.normal),
        tile.multiband(p, &bands, g.s),
        tile.multiband_projected(p, g.normal, &bands, g.s),
        tile.variance(),
        tile.projected_variance(),
    ]
    .map(f32::to_bits);
    for ((name, got), want) in golden::SAMPLED_NAMES.iter().zip(got).zip(g.bits) {
        if got != want {
            println!("firmware: {name} is {got:#010x}, pinned {want:#010x}");
            ok = false;
        }
    }
    if got == g.bits {
        println!(
            "sampled values: all {} pinned values match (f64 point)",
            got.len()
        );
    }

    // 3. The flash-baked tile: the same bits, no RAM for the coefficients.
    let table: &'static [f32] = &FLASH_TABLE;
    let flash_hash = golden::fnv1a(table);
    let Ok(baked) = wn_from_coefficients_16(table) else {
        println!("firmware: from_coefficients refused the flash table");
        return 1;
    };
    let same = flash_hash == hash
        && baked.variance().to_bits() == tile.variance().to_bits()
        && baked.projected_variance().to_bits() == tile.projected_variance().to_bits();
    println!(
        "flash table at {:#010x} ({}): hash {flash_hash:#018x}, {}",
        table.as_ptr() as usize,
        if (table.as_ptr() as usize) < 0x2000_0000 {
            "flash"
        } else {
            "RAM"
        },
        if same {
            "the generated tile"
        } else {
            "DIFFERS from the generated tile"
        }
    );
    ok &= same;

    // 4. Instructions per call and stack, f32 points on the flash tile.
    let t = &baked;
    let points: [[f32; 3]; BATCH] = core::array::from_fn(|i| {
        let i = i as f32;
        [1.3 + 0.37 * i, 2.7 + 0.91 * i, 3.1 + 0.53 * i]
    });
    let points64 = points.map(|p| p.map(f64::from));
    let normal = [0.3f32, -0.4, 0.5];
    let normals = [normal; BATCH];
    let Ok(b3) = Bands::new(-2, [1.0, 0.5, 0.25]) else {
        return 1;
    };
    let s = -4.0;
    let fb = FootprintBands::new(b3);
    let fb_aniso = fb.with_max_anisotropy(4);
    let width = Footprint::Width(0.05);
    // Axes 0.02 and 0.32: the two coarser bands take one lookup, the finest two.
    let aniso = Footprint::Differentials {
        dx: [0.02, 0.0, 0.0],
        dy: [0.0, 0.32, 0.0],
    };
    let widths = [width; BATCH];
    let mut i = 0usize;
    let mut next = move || {
        i = i.wrapping_add(1);
        i % BATCH
    };

    ok &= entry("sample", 1, &mut || {
        bb(wn_sample(bb(t), bb(points[next()])));
    });
    ok &= entry("sample_with_gradient", 1, &mut || {
        bb(wn_sample_with_gradient(bb(t), bb(points[next()])));
    });
    ok &= entry("multiband", 1, &mut || {
        bb(wn_multiband(bb(t), bb(points[next()]), bb(&b3), bb(s)));
    });
    ok &= entry("footprint_width", 1, &mut || {
        bb(wn_footprint_width(
            bb(t),
            bb(points[next()]),
            bb(&width),
            bb(&fb),
        ));
    });
    ok &= entry("footprint_anisotropic", 1, &mut || {
        bb(wn_footprint_anisotropic(
            bb(t),
            bb(points[next()]),
            bb(&aniso),
            bb(&fb_aniso),
        ));
    });
    ok &= entry("curl", 1, &mut || {
        bb(wn_curl(bb(t), bb(points[next()])));
    });
    ok &= entry("curl_footprint", 1, &mut || {
        bb(wn_curl_footprint(
            bb(t),
            bb(points[next()]),
            bb(&width),
            bb(&fb),
        ));
    });
    ok &= entry("sample_projected", 1, &mut || {
        bb(wn_sample_projected(bb(t), bb(points[next()]), bb(normal)));
    });
    ok &= entry("multiband_projected", 1, &mut || {
        bb(wn_multiband_projected(
            bb(t),
            bb(points[next()]),
            bb(normal),
            bb(&b3),
            bb(s),
        ));
    });
    ok &= entry("multiband_with_gradient", 1, &mut || {
        bb(wn_multiband_with_gradient(
            bb(t),
            bb(points[next()]),
            bb(&b3),
            bb(s),
        ));
    });
    ok &= entry("footprint_with_gradient", 1, &mut || {
        bb(wn_footprint_with_gradient(
            bb(t),
            bb(points[next()]),
            bb(&aniso),
            bb(&fb_aniso),
        ));
    });
    ok &= entry("multiband_projected_with_gradient", 1, &mut || {
        bb(wn_multiband_projected_with_gradient(
            bb(t),
            bb(points[next()]),
            bb(normal),
            bb(&b3),
            bb(s),
        ));
    });
    let per = BATCH as u64;
    // The value and the three derivatives of each point.
    let mut gradients = [0.0f32; 4 * BATCH];
    ok &= entry("fill_footprint_on_surface_with_gradient", per, &mut || {
        let _ = bb(wn_fill_footprint_on_surface_with_gradient(
            bb(t),
            bb(&points),
            bb(&widths),
            bb(&normals),
            bb(&fb),
            bb(&mut gradients[..]),
        ));
    });
    ok &= entry("fill_plain", per, &mut || {
        let _ = bb(wn_fill_plain(bb(t), bb(&points), bb(&mut out[..])));
    });
    ok &= entry("fill_projected", per, &mut || {
        let _ = bb(wn_fill_projected(
            bb(t),
            bb(&points),
            bb(normal),
            bb(&mut out[..]),
        ));
    });
    ok &= entry("fill_multiband", per, &mut || {
        let _ = bb(wn_fill_multiband(
            bb(t),
            bb(&points),
            bb(&b3),
            bb(s),
            bb(&mut out[..]),
        ));
    });
    ok &= entry("fill_multiband_projected", per, &mut || {
        let _ = bb(wn_fill_multiband_projected(
            bb(t),
            bb(&points),
            bb(&normals),
            bb(&b3),
            bb(s),
            bb(&mut out[..]),
        ));
    });
    ok &= entry("fill_footprint", per, &mut || {
        let _ = bb(wn_fill_footprint(
            bb(t),
            bb(&points),
            bb(&widths),
            bb(&fb),
            bb(&mut out[..]),
        ));
    });
    ok &= entry("fill_footprint_on_surface", per, &mut || {
        let _ = bb(wn_fill_footprint_on_surface(
            bb(t),
            bb(&points),
            bb(&widths),
            bb(&normals),
            bb(&fb),
            bb(&mut out[..]),
        ));
    });
    ok &= entry("sample_points", per, &mut || {
        let _ = bb(wn_sample_points(bb(t), bb(&points), bb(&mut out[..])));
    });
    let mut k = 0u32;
    let mut unit = move || {
        k = k.wrapping_add(1);
        (k % 97) as f32 / 97.0 + 0.004
    };
    ok &= entry("to_uniform", 1, &mut || {
        bb(wn_to_uniform(bb(unit() * 6.0 - 3.0)));
    });
    ok &= entry("threshold_for_coverage", 1, &mut || {
        bb(wn_threshold_for_coverage(bb(unit())));
    });
    ok &= entry("inverse_normal_cdf", 1, &mut || {
        bb(wn_inverse_normal_cdf(bb(f64::from(unit()))));
    });
    ok &= entry("normal_cdf", 1, &mut || {
        bb(wn_normal_cdf(bb(f64::from(unit() * 6.0 - 3.0))));
    });
    ok &= entry("retained_std_dev", 1, &mut || {
        bb(wn_retained_std_dev(bb(&fb), bb(unit() * 8.0 - 6.0)));
    });

    // The same calls with f64 points.
    ok &= entry("f64_sample", 1, &mut || {
        bb(f64_sample(bb(t), bb(points64[next()])));
    });
    ok &= entry("f64_multiband", 1, &mut || {
        bb(f64_multiband(bb(t), bb(points64[next()]), bb(&b3), bb(s)));
    });
    ok &= entry("f64_footprint_width", 1, &mut || {
        bb(f64_footprint_width(
            bb(t),
            bb(points64[next()]),
            bb(&width),
            bb(&fb),
        ));
    });
    ok &= entry("f64_curl", 1, &mut || {
        bb(f64_curl(bb(t), bb(points64[next()])));
    });
    ok &= entry("f64_sample_projected", 1, &mut || {
        bb(f64_sample_projected(
            bb(t),
            bb(points64[next()]),
            bb(normal),
        ));
    });
    ok &= entry("f64_multiband_projected", 1, &mut || {
        bb(f64_multiband_projected(
            bb(t),
            bb(points64[next()]),
            bb(normal),
            bb(&b3),
            bb(s),
        ));
    });

    // 5. Tile sizes: generating at boot (RAM) against wrapping a table (flash), per coefficient.
    ok &= entry("generate_8", 512, &mut || {
        let _ = bb(wn_generate_8(bb(&mut tile8[..]), bb(1)));
    });
    ok &= entry("generate_32", 32768, &mut || {
        let _ = bb(wn_generate_32(bb(&mut tile32[..]), bb(1)));
    });
    let tile8: &'static [f32] = tile8;
    let tile32: &'static [f32] = tile32;
    ok &= entry("from_coefficients_8", 512, &mut || {
        let _ = bb(wn_from_coefficients_8(bb(tile8)));
    });
    ok &= entry("from_coefficients_16", 4096, &mut || {
        let _ = bb(wn_from_coefficients_16(bb(table)));
    });
    ok &= entry("from_coefficients_32", 32768, &mut || {
        let _ = bb(wn_from_coefficients_32(bb(tile32)));
    });

    println!(
        "stack: high-water mark {} bytes below the reset stack pointer",
        stack::deepest()
    );
    if ok {
        println!("firmware: every check passed");
        0
    } else {
        println!("firmware: FAILED");
        1
    }
}
