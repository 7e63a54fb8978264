fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("hlsl") => print!("{}", wavelet_noise_gpu::hlsl().unwrap()),
        _ => print!("{}", wavelet_noise_gpu::glsl().unwrap()),
    }
}
