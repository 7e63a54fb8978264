/* Built by examples/cmake/CMakeLists.txt against the installed package, and by .ci/plugins.sh
 * through pkg-config. Generates the tile (16, 3, seed 0), prints its FNV-1a hash and one
 * sample; given the pinned hash as its argument, it fails unless the two agree. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wavelet_noise.h"

int main(int argc, char **argv) {
    size_t len = 0;
    if (wn_tile_len(16, 3, &len) != WN_OK) return 1;
    float *coeffs = malloc(len * sizeof *coeffs);
    if (coeffs == NULL || wn_tile_generate(coeffs, len, 16, 3, 0) != WN_OK) return 1;

    /* 64-bit FNV-1a over the little-endian bytes of each float (testkit/src/golden.rs). */
    uint64_t hash = 0xcbf29ce484222325u;
    for (size_t i = 0; i < len; i++) {
        uint32_t bits;
        memcpy(&bits, &coeffs[i], sizeof bits);
        for (int k = 0; k < 4; k++) {
            hash ^= (bits >> (8 * k)) & 0xffu;
            hash *= 0x00000100000001b3u;
        }
    }

    WnTile *tile = NULL;
    float v = 0.0f;
    const double p[3] = {1.25, -7.5, 1000.0625};
    if (wn_tile_new(coeffs, len, 16, 3, &tile) != WN_OK || wn_sample(tile, p, 3, &v) != WN_OK)
        return 1;
    wn_tile_free(tile);
    free(coeffs);

    printf("tile 16^3 seed 0: hash 0x%016" PRIx64 ", sample %.9g\n", hash, v);
    if (argc > 1 && strtoull(argv[1], NULL, 16) != hash) {
        fprintf(stderr, "hash differs from the pinned %s\n", argv[1]);
        return 1;
    }
    return 0;
}
