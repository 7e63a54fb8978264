//! Gives the shared library (the `cdylib`) a versioned soname on Linux:
//! `libwavelet_noise_capi.so.<ABI>`, so that programs linked against it record the ABI they
//! were built for and a future incompatible ABI can be installed beside this one.
//!
//! `ABI` is the C ABI's major version, not the crate's version: it changes only when a
//! function's signature, a struct's layout or a status value changes incompatibly (adding a
//! function keeps it). `capi/install.sh` reads the soname back from the built library, so this
//! is the one place it is written.

/// The C ABI's major version.
const ABI: u32 = 0;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    // ELF with GNU-style linkers only. Android keeps the unversioned name (APKs ship only
    // lib*.so files); macOS and Windows name their libraries differently (docs/capi.md).
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libwavelet_noise_capi.so.{ABI}");
    }
}
