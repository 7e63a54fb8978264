# A C program built against the installed package (capi/install.sh), twice: linked to the shared
# and to the static library. .ci/plugins.sh configures it with -DCMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.16)
project(wavelet_noise_example C)

set(WAVELET_NOISE_VERSION 0.1 CACHE STRING "the package version to ask find_package for")
find_package(wavelet_noise ${WAVELET_NOISE_VERSION} REQUIRED)

add_executable(example_shared main.c)
target_link_libraries(example_shared PRIVATE wavelet_noise::shared)

add_executable(example_static main.c)
target_link_libraries(example_static PRIVATE wavelet_noise::static)
