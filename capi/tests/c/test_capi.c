/* The C API seen from C: built with the system cc against the static library by
 * capi/run-c-test.sh. Values are compared bit for bit with
 *   - the golden values pinned in testkit/src/golden.rs (the table the Rust tests check),
 *     which capi/examples/expected.rs copies into wn_expected.h as WN_GOLDEN_*, and
 *   - the rest of wn_expected.h, written by capi/examples/expected.rs from the Rust core
 *     directly.
 * Ends with "N passed, N failed"; exit status 0 only if nothing failed. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "wavelet_noise.h"
#include "wn_expected.h"

static int passed, failed;

#define CHECK(cond, ...)                                                                      \
    do {                                                                                      \
        if (cond) {                                                                           \
            passed++;                                                                         \
        } else {                                                                              \
            failed++;                                                                         \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                              \
            fprintf(stderr, __VA_ARGS__);                                                     \
            fputc('\n', stderr);                                                              \
        }                                                                                     \
    } while (0)

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))
#define SENTINEL (-12345.0f)

static uint32_t float_bits(float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static float bits_float(uint32_t u) {
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static double bits_double(uint64_t u) {
    double f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* FNV-1a over the little-endian bytes of each value's bit pattern, as testkit/src/golden.rs. */
static uint64_t fnv1a(const float *v, size_t len) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < len; i++) {
        uint32_t bits = float_bits(v[i]);
        for (int b = 0; b < 4; b++) {
            h ^= (bits >> (8 * b)) & 0xffu;
            h *= 0x100000001b3ull;
        }
    }
    return h;
}

static WnTile *generated(uint32_t n, uint32_t d, uint64_t seed) {
    WnTile *t = NULL;
    WnStatus s = wn_tile_new_generated(n, d, seed, &t);
    CHECK(s == WN_OK && t != NULL, "wn_tile_new_generated(%u, %u, %llu): %s", n, d,
          (unsigned long long)seed, wn_status_message(s));
    return t;
}

/* ------------------------------------------------------------------------------------------ */

static void test_abi(void) {
    CHECK(sizeof(WnEval) == WN_EXPECT_SIZEOF_EVAL, "sizeof(WnEval) %zu", sizeof(WnEval));
    CHECK(offsetof(WnEval, mode) == WN_EXPECT_OFFSETOF_EVAL_MODE, "offsetof mode");
    CHECK(offsetof(WnEval, first_band) == WN_EXPECT_OFFSETOF_EVAL_FIRST_BAND, "first_band");
    CHECK(offsetof(WnEval, normal) == WN_EXPECT_OFFSETOF_EVAL_NORMAL, "offsetof normal");
    CHECK(offsetof(WnEval, weights) == WN_EXPECT_OFFSETOF_EVAL_WEIGHTS, "offsetof weights");
    CHECK(offsetof(WnEval, band_count) == WN_EXPECT_OFFSETOF_EVAL_BAND_COUNT, "band_count");
    CHECK(offsetof(WnEval, footprint) == WN_EXPECT_OFFSETOF_EVAL_FOOTPRINT, "footprint");
    CHECK(sizeof(WnStatus) == WN_EXPECT_SIZEOF_STATUS, "sizeof(WnStatus) %zu", sizeof(WnStatus));

    /* The codes are ABI: their values never change. */
    static const int codes[] = {WN_OK,           WN_ERR_NULL,      WN_ERR_SIZE,
                                WN_ERR_UNSUPPORTED, WN_ERR_WEIGHT, WN_ERR_BAND_RANGE,
                                WN_ERR_PANIC,    WN_ERR_COEFFICIENT, WN_ERR_DIMENSION,
                                WN_ERR_ALIGN,    WN_ERR_ALLOC,     WN_ERR_INTERNAL};
    for (size_t i = 0; i < COUNT(codes); i++) {
        CHECK(codes[i] == (int)i, "status %zu has code %d", i, codes[i]);
        const char *m = wn_status_message(codes[i]);
        CHECK(m != NULL && m[0] != '\0', "message of %zu", i);
        for (size_t j = 0; j < i; j++)
            CHECK(strcmp(m, wn_status_message(codes[j])) != 0, "messages %zu and %zu equal", i, j);
    }
    CHECK(strcmp(wn_status_message(12), "unknown status") == 0, "unknown code 12");
    CHECK(strcmp(wn_status_message(-1), "unknown status") == 0, "unknown code -1");
    CHECK(strcmp(wn_status_message(WN_OK), "ok") == 0, "WN_OK message");
}

/* The pinned tile hashes (testkit/src/golden.rs, TILE_HASHES). */
static void test_golden_hashes(void) {
    const WnExpectTile *golden = WN_GOLDEN_TILES;
    CHECK(COUNT(WN_GOLDEN_TILES) == 4, "%zu golden tiles", COUNT(WN_GOLDEN_TILES));
    for (size_t i = 0; i < COUNT(WN_GOLDEN_TILES); i++) {
        size_t len = 0;
        CHECK(wn_tile_len(golden[i].n, golden[i].d, &len) == WN_OK, "wn_tile_len");
        float *buf = malloc(len * sizeof *buf);
        for (size_t k = 0; k < len; k++) buf[k] = NAN; /* whatever the buffer held */
        WnStatus s = wn_tile_generate(buf, len, golden[i].n, golden[i].d, golden[i].seed);
        CHECK(s == WN_OK, "wn_tile_generate: %s", wn_status_message(s));
        uint64_t h = fnv1a(buf, len);
        CHECK(h == golden[i].hash, "golden hash %zu: 0x%016llx", i, (unsigned long long)h);
        free(buf);
    }
}

/* Every supported (n, d) dispatches to its own instantiation: hashes from the Rust core. */
static void test_every_size(void) {
    for (size_t i = 0; i < COUNT(WN_EXPECT_TILES); i++) {
        const WnExpectTile *e = &WN_EXPECT_TILES[i];
        size_t len = 0, want = 1;
        for (uint32_t k = 0; k < e->d; k++) want *= e->n;
        CHECK(wn_tile_len(e->n, e->d, &len) == WN_OK && len == want, "len of %u^%u", e->n, e->d);
        float *buf = malloc((len + 1) * sizeof *buf);
        buf[len] = SENTINEL;
        WnStatus s = wn_tile_generate(buf, len, e->n, e->d, e->seed);
        CHECK(s == WN_OK, "generate %u^%u: %s", e->n, e->d, wn_status_message(s));
        CHECK(fnv1a(buf, len) == e->hash, "hash of %u^%u seed %llu", e->n, e->d,
              (unsigned long long)e->seed);
        CHECK(buf[len] == SENTINEL, "written past the buffer of %u^%u", e->n, e->d);
        /* The handle path builds the same tile. */
        WnTile *t = generated(e->n, e->d, e->seed);
        const float *data = NULL;
        size_t got_len = 0;
        CHECK(wn_tile_coefficients(t, &data, &got_len) == WN_OK && got_len == len &&
                  memcmp(data, buf, len * sizeof *buf) == 0,
              "wn_tile_new_generated %u^%u differs from wn_tile_generate", e->n, e->d);
        uint32_t n = 0, d = 0;
        CHECK(wn_tile_info(t, &n, &d) == WN_OK && n == e->n && d == e->d, "wn_tile_info");
        wn_tile_free(t);
        free(buf);
    }
    /* Just outside the supported set. */
    static const uint32_t outside[][2] = {{2, 1},    {6, 2},    {8192, 1}, {2048, 2}, {256, 3},
                                          {64, 4},   {8, 0},    {8, 5},    {24, 3},   {0, 1}};
    for (size_t i = 0; i < COUNT(outside); i++) {
        size_t len = 7;
        CHECK(wn_tile_len(outside[i][0], outside[i][1], &len) == WN_ERR_UNSUPPORTED && len == 7,
              "(%u, %u) should be unsupported", outside[i][0], outside[i][1]);
    }
}

/* The pinned values (testkit/src/golden.rs, SAMPLED): tile 16^3 seed 0, point
 * (1.25, -7.5, 1000.0625), normal (0.3, -0.4, 0.5), bands -3 with weights 1, 1/2, 1/4, 1/8
 * at s = -1.5 (a footprint of 2^-1.5). */
static void test_golden_values(void) {
    const WnGoldenValues *e = &WN_GOLDEN_VALUES;
    CHECK(e->n == 16 && e->d == 3, "golden values tile %u^%u", e->n, e->d);
    WnTile *t = generated(e->n, e->d, e->seed);
    double p[3];
    float normal[3], w[4];
    for (int a = 0; a < 3; a++) p[a] = bits_double(e->p[a]);
    for (int a = 0; a < 3; a++) normal[a] = bits_float(e->normal[a]);
    for (int a = 0; a < 4; a++) w[a] = bits_float(e->weights[a]);
    const double footprint = pow(2.0, bits_float(e->s));
    float v = 0, g[3] = {0}, gv = 0, pr = 0, mb = 0, mbp = 0, var = 0, pvar = 0;
    CHECK(wn_sample(t, p, 3, &v) == WN_OK, "wn_sample");
    CHECK(wn_sample_gradient(t, p, 3, &gv, g) == WN_OK, "wn_sample_gradient");
    CHECK(wn_sample_projected(t, p, normal, &pr) == WN_OK, "wn_sample_projected");
    CHECK(wn_multiband(t, p, 3, e->first_band, w, 4, footprint, &mb) == WN_OK, "wn_multiband");
    CHECK(wn_multiband_projected(t, p, normal, e->first_band, w, 4, footprint, &mbp) == WN_OK,
          "wn_multiband_projected");
    CHECK(wn_tile_variance(t, &var, &pvar) == WN_OK, "wn_tile_variance");
    CHECK(float_bits(v) == e->sample, "sample 0x%08x", float_bits(v));
    CHECK(float_bits(gv) == float_bits(v), "gradient call's value");
    CHECK(float_bits(g[2]) == e->gradient_z, "gradient z 0x%08x", float_bits(g[2]));
    CHECK(float_bits(pr) == e->projected, "projected 0x%08x", float_bits(pr));
    CHECK(float_bits(mb) == e->multiband, "multiband 0x%08x", float_bits(mb));
    {
        /* The filtered gradient: its value is wn_multiband's bit for bit, and its gradient
         * agrees with central differences of wn_multiband over 2^-12 (a smoke test across the
         * ABI with a loose tolerance; tests/gradient.rs holds the core to a derived bound, and
         * capi/tests/ffi.rs holds this call to the core's bits). */
        float mv = 0, mg[3] = {0}, hi = 0, lo = 0;
        CHECK(wn_multiband_gradient(t, p, 3, e->first_band, w, 4, footprint, &mv, mg) == WN_OK,
              "wn_multiband_gradient");
        CHECK(float_bits(mv) == float_bits(mb), "multiband gradient's value");
        for (int a = 0; a < 3; a++) {
            double q[3] = {p[0], p[1], p[2]};
            const double h = 1.0 / 4096.0;
            q[a] = p[a] + h;
            CHECK(wn_multiband(t, q, 3, e->first_band, w, 4, footprint, &hi) == WN_OK, "hi");
            q[a] = p[a] - h;
            CHECK(wn_multiband(t, q, 3, e->first_band, w, 4, footprint, &lo) == WN_OK, "lo");
            const double cd = ((double)hi - (double)lo) / (2.0 * h);
            CHECK(fabs(cd - mg[a]) < 1e-2 * (1.0 + fabs(cd)), "gradient %d: %g vs %g", a,
                  (double)mg[a], cd);
        }
        CHECK(wn_multiband_gradient(t, p, 2, e->first_band, w, 4, footprint, &mv, mg) ==
                  WN_ERR_DIMENSION,
              "multiband gradient dims");
    }
    CHECK(float_bits(mbp) == e->multiband_projected, "multiband projected 0x%08x",
          float_bits(mbp));
    CHECK(float_bits(var) == e->variance, "variance 0x%08x", float_bits(var));
    CHECK(float_bits(pvar) == e->projected_variance, "projected variance 0x%08x",
          float_bits(pvar));
    /* float coordinates widen exactly: a float point gives the float point's value. */
    const float pf[3] = {(float)p[0], (float)p[1], (float)p[2]};
    const double pd[3] = {pf[0], pf[1], pf[2]};
    float vf = 0;
    CHECK(wn_sample(t, pd, 3, &vf) == WN_OK && float_bits(vf) == float_bits(v), "float point");
    /* Periodic with period n on every axis, exactly, even far away. */
    const double far[3] = {p[0] + 16.0 * 1e9, p[1] - 16.0 * 3.0, p[2]};
    CHECK(wn_sample(t, far, 3, &vf) == WN_OK && float_bits(vf) == float_bits(v), "periodicity");
    wn_tile_free(t);
}

static void bands_of(const WnExpectBands *b, float w[16]) {
    for (int i = 0; i < 16; i++) w[i] = bits_float(b->weights[i]);
}

/* Sample, gradient, multiband and projected values at many points, against the Rust core. */
static void test_points(void) {
    WnTile *t = NULL;
    uint32_t tn = 0, td = 0;
    uint64_t tseed = 0;
    for (size_t i = 0; i < COUNT(WN_EXPECT_POINTS); i++) {
        const WnExpectPoint *e = &WN_EXPECT_POINTS[i];
        if (t == NULL || tn != e->n || td != e->d || tseed != e->seed) {
            wn_tile_free(t);
            t = generated(e->n, e->d, e->seed);
            tn = e->n, td = e->d, tseed = e->seed;
        }
        double p[4];
        float normal[3], w[16];
        for (int a = 0; a < 4; a++) p[a] = bits_double(e->p[a]);
        for (int a = 0; a < 3; a++) normal[a] = bits_float(e->normal[a]);
        bands_of(&e->bands, w);
        double footprint = bits_double(e->bands.footprint);

        float v = SENTINEL, gv = SENTINEL, g[4] = {SENTINEL, SENTINEL, SENTINEL, SENTINEL};
        CHECK(wn_sample(t, p, e->d, &v) == WN_OK && float_bits(v) == e->sample,
              "point %zu (%u^%u): sample 0x%08x, want 0x%08x", i, e->n, e->d, float_bits(v),
              e->sample);
        CHECK(wn_sample_gradient(t, p, e->d, &gv, g) == WN_OK && float_bits(gv) == e->sample,
              "point %zu: gradient call's value", i);
        for (uint32_t a = 0; a < 4; a++) {
            if (a < e->d)
                CHECK(float_bits(g[a]) == e->gradient[a], "point %zu: gradient[%u]", i, a);
            else
                CHECK(g[a] == SENTINEL, "point %zu: gradient written past d", i);
        }
        float mb = SENTINEL;
        WnStatus s = wn_multiband(t, p, e->d, e->bands.first_band, w, e->bands.count,
                                  footprint, &mb);
        CHECK(s == WN_OK && float_bits(mb) == e->multiband,
              "point %zu: multiband (%d, %u bands) 0x%08x, want 0x%08x: %s", i,
              e->bands.first_band, e->bands.count, float_bits(mb), e->multiband,
              wn_status_message(s));
        float pr = SENTINEL, mbp = SENTINEL;
        if (e->d == 3) {
            CHECK(wn_sample_projected(t, p, normal, &pr) == WN_OK &&
                      float_bits(pr) == e->projected,
                  "point %zu: projected 0x%08x, want 0x%08x", i, float_bits(pr), e->projected);
            s = wn_multiband_projected(t, p, normal, e->bands.first_band, w, e->bands.count,
                                       footprint, &mbp);
            CHECK(s == WN_OK && float_bits(mbp) == e->multiband_projected,
                  "point %zu: multiband projected 0x%08x, want 0x%08x", i, float_bits(mbp),
                  e->multiband_projected);
        } else {
            CHECK(wn_sample_projected(t, p, normal, &pr) == WN_ERR_DIMENSION && pr == SENTINEL,
                  "point %zu: projected on a %uD tile", i, e->d);
        }
    }
    wn_tile_free(t);
}

/* wn_curl, wn_curl_footprint (3D tiles) and wn_multiband_4d (4D tiles), against the Rust core,
 * and each on a tile of the wrong dimension. */
static void test_flows(void) {
    WnTile *t = NULL;
    uint32_t tn = 0, td = 0;
    uint64_t tseed = 0;
    size_t flowing = 0;
    for (size_t i = 0; i < COUNT(WN_EXPECT_FLOWS); i++) {
        const WnExpectFlow *e = &WN_EXPECT_FLOWS[i];
        if (t == NULL || tn != e->n || td != e->d || tseed != e->seed) {
            wn_tile_free(t);
            t = generated(e->n, e->d, e->seed);
            tn = e->n, td = e->d, tseed = e->seed;
        }
        double p[4];
        float w[16];
        for (int a = 0; a < 4; a++) p[a] = bits_double(e->p[a]);
        bands_of(&e->bands, w);
        double footprint = bits_double(e->bands.footprint);
        if (e->d == 3) {
            float c[3] = {SENTINEL, SENTINEL, SENTINEL}, cf[3] = {SENTINEL, SENTINEL, SENTINEL};
            WnStatus s = wn_curl(t, p, c);
            CHECK(s == WN_OK, "flow %zu: wn_curl: %s", i, wn_status_message(s));
            s = wn_curl_footprint(t, p, e->bands.first_band, w, e->bands.count, footprint, cf);
            CHECK(s == WN_OK, "flow %zu: wn_curl_footprint: %s", i, wn_status_message(s));
            for (int a = 0; a < 3; a++) {
                CHECK(float_bits(c[a]) == e->curl[a], "flow %zu: curl[%d] 0x%08x, want 0x%08x", i,
                      a, float_bits(c[a]), e->curl[a]);
                CHECK(float_bits(cf[a]) == e->curl_footprint[a],
                      "flow %zu (%d, %u bands): curl_footprint[%d] 0x%08x, want 0x%08x", i,
                      e->bands.first_band, e->bands.count, a, float_bits(cf[a]),
                      e->curl_footprint[a]);
            }
            flowing += cf[0] != 0.0f;
            float v = SENTINEL;
            CHECK(wn_multiband_4d(t, p, 0.5, e->bands.first_band, w, e->bands.count, footprint,
                                  &v) == WN_ERR_DIMENSION &&
                      v == SENTINEL,
                  "flow %zu: wn_multiband_4d on a 3D tile", i);
        } else {
            float v = SENTINEL;
            WnStatus s = wn_multiband_4d(t, p, p[3], e->bands.first_band, w, e->bands.count,
                                         footprint, &v);
            CHECK(s == WN_OK && float_bits(v) == e->curl[0],
                  "flow %zu (%u^4): multiband_4d 0x%08x, want 0x%08x: %s", i, e->n, float_bits(v),
                  e->curl[0], wn_status_message(s));
            float c[3] = {SENTINEL, SENTINEL, SENTINEL};
            CHECK(wn_curl(t, p, c) == WN_ERR_DIMENSION && c[0] == SENTINEL,
                  "flow %zu: wn_curl on a 4D tile", i);
            CHECK(wn_curl_footprint(t, p, e->bands.first_band, w, e->bands.count, footprint, c) ==
                          WN_ERR_DIMENSION &&
                      c[0] == SENTINEL,
                  "flow %zu: wn_curl_footprint on a 4D tile", i);
        }
    }
    CHECK(flowing > 20, "only %zu curl cases see flow", flowing);
    wn_tile_free(t);
}

/* wn_tile_new copies the coefficients; values match the generated tile's. */
static void test_from_coefficients(void) {
    enum { N = 32, LEN = N * N * N };
    float *buf = malloc(LEN * sizeof *buf);
    CHECK(wn_tile_generate(buf, LEN, N, 3, 77) == WN_OK, "generate");
    WnTile *copy = NULL, *gen = generated(N, 3, 77);
    CHECK(wn_tile_new(buf, LEN, N, 3, &copy) == WN_OK && copy != NULL, "wn_tile_new");
    const double p[3] = {3.3, -17.25, 40.5};
    const float normal[3] = {0.0f, 1.0f, 1.0f};
    float a = 0, b = 0, va = 0, vb = 0, pa = 0, pb = 0;
    CHECK(wn_sample(copy, p, 3, &a) == WN_OK && wn_sample(gen, p, 3, &b) == WN_OK &&
              float_bits(a) == float_bits(b),
          "sample of the copy");
    CHECK(wn_sample_projected(copy, p, normal, &a) == WN_OK &&
              wn_sample_projected(gen, p, normal, &b) == WN_OK && float_bits(a) == float_bits(b),
          "projected sample of the copy");
    CHECK(wn_tile_variance(copy, &va, &pa) == WN_OK && wn_tile_variance(gen, &vb, &pb) == WN_OK &&
              float_bits(va) == float_bits(vb) && float_bits(pa) == float_bits(pb),
          "variances of the copy");
    CHECK(fabsf(va - 0.19f) < 0.02f && fabsf(pa - 0.28f) < 0.03f, "variances %g %g", va, pa);
    float before = 0, after = 0;
    CHECK(wn_sample(copy, p, 3, &before) == WN_OK, "sample");
    for (size_t i = 0; i < LEN; i++) buf[i] = 1000.0f; /* the tile owns a copy */
    free(buf);
    CHECK(wn_sample(copy, p, 3, &after) == WN_OK && float_bits(before) == float_bits(after),
          "the tile must not borrow the caller's buffer");
    wn_tile_free(copy);
    wn_tile_free(gen);

    /* A hand-made 1D tile, the core's doc example: (1, -1, 1, -1) at 0 is 0.75 - 2 * 0.125. */
    const float c[4] = {1.0f, -1.0f, 1.0f, -1.0f};
    WnTile *t = NULL;
    CHECK(wn_tile_new(c, 4, 4, 1, &t) == WN_OK, "wn_tile_new 4^1");
    const double zero = 0.0;
    float v = 0;
    CHECK(wn_sample(t, &zero, 1, &v) == WN_OK && v == 0.5f, "hand-made tile: %g", v);
    wn_tile_free(t);
}

static WnEval eval_of(const WnExpectRow *r, float w[16]) {
    WnEval e;
    memset(&e, 0, sizeof e);
    e.mode = r->mode;
    e.first_band = r->bands.first_band;
    for (int a = 0; a < 3; a++) e.normal[a] = bits_float(r->normal[a]);
    bands_of(&r->bands, w);
    e.weights = w;
    e.band_count = r->bands.count;
    e.footprint = bits_double(r->bands.footprint);
    return e;
}

static float single(const WnTile *t, const WnEval *e, const double *p, uint32_t d) {
    float v = SENTINEL;
    WnStatus s = WN_ERR_INTERNAL;
    switch (e->mode) {
    case WN_EVAL_PLAIN: s = wn_sample(t, p, d, &v); break;
    case WN_EVAL_PROJECTED: s = wn_sample_projected(t, p, e->normal, &v); break;
    case WN_EVAL_MULTIBAND:
        s = wn_multiband(t, p, d, e->first_band, e->weights, e->band_count, e->footprint, &v);
        break;
    case WN_EVAL_MULTIBAND_PROJECTED:
        s = wn_multiband_projected(t, p, e->normal, e->first_band, e->weights, e->band_count,
                                   e->footprint, &v);
        break;
    }
    CHECK(s == WN_OK, "single-point call: %s", wn_status_message(s));
    return v;
}

/* Row and plane fills: against the Rust core, and equal to single-point calls. */
static void test_fills(void) {
    for (size_t r = 0; r < COUNT(WN_EXPECT_ROWS); r++) {
        const WnExpectRow *e = &WN_EXPECT_ROWS[r];
        WnTile *t = generated(e->n, e->d, e->seed);
        float w[16];
        WnEval ev = eval_of(e, w);
        double origin[4], step[4], step_v[4];
        for (int a = 0; a < 4; a++) {
            origin[a] = bits_double(e->origin[a]);
            step[a] = bits_double(e->step[a]);
            step_v[a] = 0.125 * (a + 1) - 0.3;
        }
        float row[WN_EXPECT_ROW + 1];
        row[WN_EXPECT_ROW] = SENTINEL;
        WnStatus s = wn_fill_row(t, &ev, origin, step, e->d, WN_EXPECT_ROW, row);
        CHECK(s == WN_OK, "row %zu: %s", r, wn_status_message(s));
        CHECK(row[WN_EXPECT_ROW] == SENTINEL, "row %zu written past count", r);
        for (int i = 0; i < WN_EXPECT_ROW; i++) {
            CHECK(float_bits(row[i]) == e->values[i], "row %zu [%d]: 0x%08x, want 0x%08x", r, i,
                  float_bits(row[i]), e->values[i]);
            double p[4];
            for (int a = 0; a < 4; a++) p[a] = origin[a] + (double)i * step[a];
            CHECK(float_bits(single(t, &ev, p, e->d)) == float_bits(row[i]),
                  "row %zu [%d] differs from the single-point call", r, i);
        }
        /* A plane of 4 rows into a wider image: row j is the row fill from origin + j*step_v. */
        enum { W = WN_EXPECT_ROW, H = 4, STRIDE = W + 5 };
        float plane[H * STRIDE];
        for (size_t k = 0; k < COUNT(plane); k++) plane[k] = SENTINEL;
        s = wn_fill_plane(t, &ev, origin, step, step_v, e->d, W, H, plane, STRIDE);
        CHECK(s == WN_OK, "plane %zu: %s", r, wn_status_message(s));
        for (int j = 0; j < H; j++) {
            double oj[4];
            for (int a = 0; a < 4; a++) oj[a] = origin[a] + (double)j * step_v[a];
            float expect[W];
            CHECK(wn_fill_row(t, &ev, oj, step, e->d, W, expect) == WN_OK, "row fill");
            CHECK(memcmp(expect, &plane[j * STRIDE], sizeof expect) == 0,
                  "plane %zu row %d differs from its row fill", r, j);
            for (int k = W; k < STRIDE; k++)
                CHECK(plane[j * STRIDE + k] == SENTINEL, "plane %zu: gap written", r);
        }
        CHECK(memcmp(row, plane, sizeof(float) * W) == 0, "plane row 0 is the row");
        wn_tile_free(t);
    }
    /* NULL eval is plain noise. */
    WnTile *t = generated(16, 2, 5);
    const double o[2] = {0.25, 0.5}, st[2] = {0.1, 0.3};
    float a[8], b[8];
    WnEval plain;
    memset(&plain, 0, sizeof plain);
    plain.mode = WN_EVAL_PLAIN;
    CHECK(wn_fill_row(t, NULL, o, st, 2, 8, a) == WN_OK &&
              wn_fill_row(t, &plain, o, st, 2, 8, b) == WN_OK && memcmp(a, b, sizeof a) == 0,
          "NULL eval");
    wn_tile_free(t);
}

/* A fill's work is bounded by its output: an empty output returns WN_OK at once, writing
 * nothing, whatever the other dimensions. A fill that walked the SIZE_MAX rows of an empty
 * plane would not return; the alarm ends the test (and fails it) if a call takes 20 s. */
static void test_empty_fills(void) {
    WnTile *t = generated(8, 3, 1);
    const double o[3] = {0.0, 0.0, 0.0}, su[3] = {0.5, 0.0, 0.0}, sv[3] = {0.0, 0.5, 0.0};
    float dummy = SENTINEL;
    alarm(20);
    CHECK(wn_fill_plane(t, NULL, o, su, sv, 3, 0, SIZE_MAX, &dummy, 0) == WN_OK,
          "empty plane of SIZE_MAX rows");
    CHECK(wn_fill_plane(t, NULL, o, su, sv, 3, 0, SIZE_MAX, &dummy, SIZE_MAX) == WN_OK,
          "empty plane, SIZE_MAX stride");
    CHECK(wn_fill_plane(t, NULL, o, su, sv, 3, SIZE_MAX, 0, &dummy, 0) == WN_OK,
          "plane of no rows");
    CHECK(wn_fill_row(t, NULL, o, su, 3, 0, &dummy) == WN_OK, "empty row");
    CHECK(wn_fill_plane(t, NULL, o, su, NULL, 3, 0, SIZE_MAX, &dummy, 0) == WN_ERR_NULL,
          "an empty plane still checks its pointers");
    alarm(0);
    CHECK(dummy == SENTINEL, "an empty fill wrote");
    wn_tile_free(t);
}

/* Error codes from C; outputs stay unwritten. */
static void test_errors(void) {
    WnTile *t2 = generated(16, 2, 1), *t3 = generated(8, 3, 1);
    const double p[4] = {0.5, 1.5, 2.5, 3.5};
    const float normal[3] = {0.0f, 0.0f, 1.0f};
    const float w[2] = {1.0f, 0.5f}, bad_w[2] = {1.0f, NAN};
    float out = SENTINEL, g[4];
    float buf[64];

    CHECK(wn_tile_generate(NULL, 64, 8, 2, 0) == WN_ERR_NULL, "generate NULL");
    CHECK(wn_tile_generate(buf, 64, 6, 2, 0) == WN_ERR_UNSUPPORTED, "generate 6^2");
    CHECK(wn_tile_generate(buf, 63, 8, 2, 0) == WN_ERR_SIZE, "generate short");
    CHECK(wn_tile_len(8, 2, NULL) == WN_ERR_NULL, "len NULL");

    WnTile *t = (WnTile *)buf; /* garbage the call must overwrite with NULL */
    for (int i = 0; i < 64; i++) buf[i] = 0.0f;
    CHECK(wn_tile_new(NULL, 64, 8, 2, &t) == WN_ERR_NULL && t == NULL, "new NULL coeffs");
    CHECK(wn_tile_new(buf, 64, 8, 2, NULL) == WN_ERR_NULL, "new NULL out");
    CHECK(wn_tile_new(buf, 65, 8, 2, &t) == WN_ERR_SIZE && t == NULL, "new long");
    CHECK(wn_tile_new(buf, 64, 8, 3, &t) == WN_ERR_SIZE && t == NULL, "new 8^3 with 64");
    CHECK(wn_tile_new(buf, 64, 64, 1, &t) == WN_OK && t != NULL, "new 64^1");
    wn_tile_free(t);
    buf[10] = INFINITY;
    CHECK(wn_tile_new(buf, 64, 8, 2, &t) == WN_ERR_COEFFICIENT && t == NULL, "new inf");
    buf[10] = 2e30f;
    CHECK(wn_tile_new(buf, 64, 8, 2, &t) == WN_ERR_COEFFICIENT && t == NULL, "new 2e30");
    CHECK(wn_tile_new_generated(12, 2, 0, &t) == WN_ERR_UNSUPPORTED && t == NULL, "12^2");
    wn_tile_free(NULL);

    CHECK(wn_sample(NULL, p, 2, &out) == WN_ERR_NULL, "sample NULL tile");
    CHECK(wn_sample(t2, NULL, 2, &out) == WN_ERR_NULL, "sample NULL p");
    CHECK(wn_sample(t2, p, 2, NULL) == WN_ERR_NULL, "sample NULL out");
    CHECK(wn_sample(t2, p, 3, &out) == WN_ERR_DIMENSION, "sample dims 3 on 2D");
    CHECK(wn_sample(t2, p, 0, &out) == WN_ERR_DIMENSION, "sample dims 0");
    CHECK(wn_sample_gradient(t2, p, 2, &out, NULL) == WN_ERR_NULL, "gradient NULL");
    CHECK(wn_sample_gradient(t3, p, 2, &out, g) == WN_ERR_DIMENSION, "gradient dims");
    CHECK(wn_sample_projected(t2, p, normal, &out) == WN_ERR_DIMENSION, "projected 2D");
    CHECK(wn_sample_projected(t3, p, NULL, &out) == WN_ERR_NULL, "projected NULL normal");
    CHECK(wn_multiband(t2, p, 2, 0, bad_w, 2, 1.0, &out) == WN_ERR_WEIGHT, "NaN weight");
    CHECK(wn_multiband(t2, p, 2, 999, w, 2, 1.0, &out) == WN_ERR_BAND_RANGE, "band 1001");
    CHECK(wn_multiband(t2, p, 2, -1002, w, 1, 1.0, &out) == WN_ERR_BAND_RANGE, "band -1001");
    CHECK(wn_multiband(t2, p, 2, 0, w, WN_MAX_BANDS + 1, 1.0, &out) == WN_ERR_SIZE, "17 bands");
    CHECK(wn_multiband(t2, p, 2, 0, NULL, 2, 1.0, &out) == WN_ERR_NULL, "NULL weights");
    CHECK(wn_multiband_projected(t2, p, normal, 0, w, 2, 1.0, &out) == WN_ERR_DIMENSION,
          "multiband projected 2D");
    CHECK(wn_multiband_projected(t3, p, normal, 0, bad_w, 2, 1.0, &out) == WN_ERR_WEIGHT,
          "multiband projected NaN weight");
    CHECK(out == SENTINEL, "output written on an error");
    CHECK(wn_multiband(t2, p, 2, 0, NULL, 0, 1.0, &out) == WN_OK && out == 0.0f, "no bands: 0");

    WnEval e;
    memset(&e, 0, sizeof e);
    float row[4] = {SENTINEL, SENTINEL, SENTINEL, SENTINEL};
    e.mode = 9;
    CHECK(wn_fill_row(t2, &e, p, p, 2, 4, row) == WN_ERR_UNSUPPORTED, "unknown mode");
    e.mode = WN_EVAL_PROJECTED;
    CHECK(wn_fill_row(t2, &e, p, p, 2, 4, row) == WN_ERR_DIMENSION, "projected fill on 2D");
    e.mode = WN_EVAL_MULTIBAND;
    e.weights = bad_w;
    e.band_count = 2;
    CHECK(wn_fill_row(t2, &e, p, p, 2, 4, row) == WN_ERR_WEIGHT, "fill NaN weight");
    e.weights = NULL;
    CHECK(wn_fill_row(t2, &e, p, p, 2, 4, row) == WN_ERR_NULL, "fill NULL weights");
    CHECK(wn_fill_row(t2, NULL, p, NULL, 2, 4, row) == WN_ERR_NULL, "fill NULL step");
    CHECK(wn_fill_plane(t2, NULL, p, p, p, 2, 4, 2, row, 3) == WN_ERR_SIZE, "stride < width");
    CHECK(wn_fill_plane(t2, NULL, p, p, NULL, 2, 4, 1, row, 4) == WN_ERR_NULL, "NULL step_v");
    for (int i = 0; i < 4; i++) CHECK(row[i] == SENTINEL, "fill wrote on an error");
    wn_tile_free(t2);
    wn_tile_free(t3);
}

/* Many threads evaluating one tile at once get the single-threaded values. */
enum { THREADS = 4, PLANE_W = 64, PLANE_H = 64 };

typedef struct {
    const WnTile *tile;
    float out[PLANE_W * PLANE_H];
    WnStatus status;
} Job;

static void *fill_job(void *arg) {
    Job *job = arg;
    const double origin[3] = {0.3, -2.1, 5.5}, u[3] = {0.11, 0.02, 0.0}, v[3] = {0.0, 0.13, 0.07};
    const float w[5] = {1.0f, 0.7f, 0.5f, 0.35f, 0.25f};
    WnEval e;
    memset(&e, 0, sizeof e);
    e.mode = WN_EVAL_MULTIBAND_PROJECTED;
    e.first_band = -3;
    e.normal[0] = 0.1f, e.normal[1] = 0.2f, e.normal[2] = 0.97f;
    e.weights = w;
    e.band_count = 5;
    e.footprint = 0.01;
    job->status = wn_fill_plane(job->tile, &e, origin, u, v, 3, PLANE_W, PLANE_H, job->out,
                                PLANE_W);
    return NULL;
}

static void test_threads(void) {
    WnTile *t = generated(32, 3, 8);
    static Job reference, jobs[THREADS];
    reference.tile = t;
    fill_job(&reference);
    CHECK(reference.status == WN_OK, "reference fill");
    pthread_t threads[THREADS];
    for (int i = 0; i < THREADS; i++) {
        jobs[i].tile = t;
        CHECK(pthread_create(&threads[i], NULL, fill_job, &jobs[i]) == 0, "pthread_create");
    }
    for (int i = 0; i < THREADS; i++) {
        pthread_join(threads[i], NULL);
        CHECK(jobs[i].status == WN_OK &&
                  memcmp(jobs[i].out, reference.out, sizeof reference.out) == 0,
              "thread %d differs", i);
    }
    wn_tile_free(t);
}

/* A seamless texture wraps: a 32 x 7 texture of plain noise over the 16-unit period of a
 * 16 x 16 tile, and the same texture with its origin moved by one texel (16 / 32 = 0.5, so
 * every point is exact) is the first shifted by one column, bit for bit, the last column
 * included: its right neighbour is column 0 again. */
static void test_seamless(void) {
    WnTile *t = generated(16, 2, 5);
    enum { W = 32, H = 7 };
    float a[W * H], b[W * H];
    double o1[2] = {0.0, 0.25}, o2[2] = {0.5, 0.25}; /* 0.5 = 16 / 32: one texel */
    size_t sizes[2] = {W, H};
    CHECK(wn_fill_seamless(t, NULL, o1, 2, sizes, 2, a) == WN_OK &&
              wn_fill_seamless(t, NULL, o2, 2, sizes, 2, b) == WN_OK,
          "seamless fills");
    int same = 1;
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++)
            same &= float_bits(b[j * W + i]) == float_bits(a[j * W + (i + 1) % W]);
    CHECK(same, "seamless texture shifted by one texel wraps");
    size_t zero[2] = {W, 0};
    CHECK(wn_fill_seamless(t, NULL, o1, 2, zero, 2, a) == WN_ERR_SIZE, "seamless size 0");
    CHECK(wn_fill_seamless(t, NULL, o1, 2, sizes, 3, a) == WN_ERR_SIZE, "seamless axes > d");
    wn_tile_free(t);
}

/* Decorrelations or-ed into the mode and the gradient modes (d + 1 floats per point): rows
 * against the Rust core, a gradient plane's rows against its row fills, and the modes the
 * library refuses. */
static void test_modes(void) {
    for (size_t r = 0; r < COUNT(WN_EXPECT_MODE_ROWS); r++) {
        const WnExpectModeRow *e = &WN_EXPECT_MODE_ROWS[r];
        WnTile *t = generated(e->n, e->d, e->seed);
        float w[16];
        WnEval ev;
        memset(&ev, 0, sizeof ev);
        ev.mode = e->mode;
        ev.first_band = e->bands.first_band;
        ev.normal[0] = 0.2f;
        ev.normal[1] = 0.9f;
        ev.normal[2] = -0.1f;
        bands_of(&e->bands, w);
        ev.weights = w;
        ev.band_count = e->bands.count;
        ev.footprint = bits_double(e->bands.footprint);
        double origin[4], step[4], step_v[4];
        for (int a = 0; a < 4; a++) {
            origin[a] = bits_double(e->origin[a]);
            step[a] = bits_double(e->step[a]);
            step_v[a] = 0.125 * (a + 1) - 0.3;
        }
        enum { MAX = WN_EXPECT_MODE_ROW * 5 };
        size_t floats = WN_EXPECT_MODE_ROW * e->floats;
        float row[MAX + 1];
        for (size_t k = 0; k <= MAX; k++) row[k] = SENTINEL;
        WnStatus s = wn_fill_row(t, &ev, origin, step, e->d, WN_EXPECT_MODE_ROW, row);
        CHECK(s == WN_OK, "mode row %zu (mode 0x%x): %s", r, e->mode, wn_status_message(s));
        CHECK(row[floats] == SENTINEL, "mode row %zu written past its floats", r);
        for (size_t k = 0; k < floats; k++)
            CHECK(float_bits(row[k]) == e->values[k], "mode row %zu [%zu]: 0x%08x, want 0x%08x", r,
                  k, float_bits(row[k]), e->values[k]);
        /* A plane of 3 rows, each a row's floats plus a gap of 2. */
        enum { H = 3 };
        size_t stride = floats + 2;
        float plane[H * (MAX + 2)];
        for (size_t k = 0; k < COUNT(plane); k++) plane[k] = SENTINEL;
        CHECK(wn_fill_plane(t, &ev, origin, step, step_v, e->d, WN_EXPECT_MODE_ROW, H, plane,
                            floats - 1) == WN_ERR_SIZE,
              "mode plane %zu: a stride below a row's floats", r);
        s = wn_fill_plane(t, &ev, origin, step, step_v, e->d, WN_EXPECT_MODE_ROW, H, plane, stride);
        CHECK(s == WN_OK, "mode plane %zu: %s", r, wn_status_message(s));
        for (int j = 0; j < H; j++) {
            double oj[4];
            float expect[MAX];
            for (int a = 0; a < 4; a++) oj[a] = origin[a] + (double)j * step_v[a];
            CHECK(wn_fill_row(t, &ev, oj, step, e->d, WN_EXPECT_MODE_ROW, expect) == WN_OK,
                  "mode row fill");
            CHECK(memcmp(expect, &plane[j * stride], sizeof(float) * floats) == 0,
                  "mode plane %zu row %d differs from its row fill", r, j);
            CHECK(plane[j * stride + floats] == SENTINEL && plane[j * stride + floats + 1] == SENTINEL,
                  "mode plane %zu: gap written", r);
        }
        wn_tile_free(t);
    }
    WnTile *t = generated(16, 2, 5);
    const double o[2] = {0.25, 0.5}, st[2] = {0.1, 0.3};
    const float w[2] = {1.0f, 0.5f};
    float out[12];
    for (size_t k = 0; k < COUNT(out); k++) out[k] = SENTINEL;
    WnEval e;
    memset(&e, 0, sizeof e);
    e.first_band = -3;
    e.weights = w;
    e.band_count = 2;
    const uint32_t refused[] = {
        WN_EVAL_MULTIBAND | 0x300u,
        WN_EVAL_MULTIBAND | 0x10000u,
        WN_EVAL_PLAIN | WN_DECORRELATION_APERIODIC,
        WN_EVAL_PLAIN_GRADIENT | WN_DECORRELATION_ROTATIONS,
        7u,
    };
    for (size_t k = 0; k < COUNT(refused); k++) {
        e.mode = refused[k];
        CHECK(wn_fill_row(t, &e, o, st, 2, 4, out) == WN_ERR_UNSUPPORTED, "mode 0x%x refused",
              refused[k]);
    }
    e.mode = WN_EVAL_MULTIBAND_PROJECTED_GRADIENT;
    CHECK(wn_fill_row(t, &e, o, st, 2, 4, out) == WN_ERR_DIMENSION, "projected gradient in 2D");
    size_t sizes[2] = {8, 8};
    float texture[64];
    e.mode = WN_EVAL_MULTIBAND | WN_DECORRELATION_APERIODIC;
    CHECK(wn_fill_seamless(t, &e, o, 2, sizes, 2, texture) == WN_ERR_UNSUPPORTED,
          "aperiodic seamless");
    e.mode = WN_EVAL_MULTIBAND | WN_DECORRELATION_ROTATIONS;
    CHECK(wn_fill_seamless(t, &e, o, 2, sizes, 2, texture) == WN_ERR_UNSUPPORTED,
          "rotated seamless in 2D");
    int untouched = 1;
    for (size_t k = 0; k < COUNT(out); k++) untouched &= out[k] == SENTINEL;
    CHECK(untouched, "refused modes write nothing");
    e.mode = WN_EVAL_MULTIBAND_GRADIENT | WN_DECORRELATION_ROTATIONS;
    CHECK(wn_fill_row(t, &e, o, st, 2, 4, out) == WN_OK, "rotated gradient row");
    CHECK(out[11] != SENTINEL, "4 points of 3 floats written");
    wn_tile_free(t);
}

int main(void) {
    test_abi();
    test_golden_hashes();
    test_every_size();
    test_golden_values();
    test_points();
    test_flows();
    test_from_coefficients();
    test_fills();
    test_empty_fills();
    test_errors();
    test_threads();
    test_seamless();
    test_modes();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
