// The C# binding (../WaveletNoise.cs) under Mono against the values the Rust core computes
// (Expected, written by capi/examples/expected.rs with wn_expected.h): the pinned golden table
// and every point, flow and fill case of the C test, bit for bit; the error statuses; four
// threads on one tile; and the handle's lifetime (disposal, finalization, a dispose racing a
// call). Built and run by .ci/plugins.sh:
//   mcs -out:test.exe ../WaveletNoise.cs TestWaveletNoise.cs WnExpected.cs && mono test.exe
// It ends with "N passed, M failed" and exits non-zero if anything failed.

using System;
using System.IO;
using System.Runtime.InteropServices;
using System.Threading;

namespace WaveletNoise.Tests
{
    static class Program
    {
        static int passed, failed;

        static void Check(bool ok, string what)
        {
            if (ok)
            {
                passed++;
            }
            else
            {
                failed++;
                if (failed <= 50)
                    Console.WriteLine("FAIL: " + what);
            }
        }

        // The status of a call that must throw WaveletNoiseException.
        static Status StatusOf(Action call)
        {
            try
            {
                call();
            }
            catch (WaveletNoiseException e)
            {
                return e.Status;
            }
            return Status.Ok;
        }

        static bool Throws<E>(Action call) where E : Exception
        {
            try
            {
                call();
            }
            catch (E)
            {
                return true;
            }
            return false;
        }

        static uint Bits(float v) { return BitConverter.ToUInt32(BitConverter.GetBytes(v), 0); }
        static float F(uint bits) { return BitConverter.ToSingle(BitConverter.GetBytes(bits), 0); }
        static double Dbl(ulong bits) { return BitConverter.Int64BitsToDouble((long)bits); }

        static float[] Floats(uint[] bits)
        {
            var v = new float[bits.Length];
            for (int i = 0; i < bits.Length; i++)
                v[i] = F(bits[i]);
            return v;
        }

        static Point PointOf(double[] p, int d)
        {
            switch (d)
            {
                case 1: return new Point(p[0]);
                case 2: return new Point(p[0], p[1]);
                case 3: return new Point(p[0], p[1], p[2]);
                default: return new Point(p[0], p[1], p[2], p[3]);
            }
        }

        static Point PointOf(ulong[] bits, int d)
        {
            var p = new double[4];
            for (int a = 0; a < 4; a++)
                p[a] = Dbl(bits[a]);
            return PointOf(p, d);
        }

        static Bands BandsOf(BandCase b) { return new Bands(b.First, Floats(b.Weights)); }
        static Footprint FootprintOf(BandCase b) { return new Footprint(Dbl(b.Footprint)); }
        static Float3 Float3Of(uint[] b) { return new Float3(F(b[0]), F(b[1]), F(b[2])); }

        // FNV-1a over the little-endian bytes of each float's bits (testkit/src/golden.rs).
        static ulong Fnv1a(float[] values, int offset, int count)
        {
            ulong h = 0xcbf29ce484222325UL;
            for (int i = offset; i < offset + count; i++)
            {
                uint b = Bits(values[i]);
                for (int k = 0; k < 4; k++)
                {
                    h ^= (b >> (8 * k)) & 0xff;
                    h *= 0x00000100000001b3UL;
                }
            }
            return h;
        }

        const float Sentinel = -12345.0f;

        static float[] Filled(int len, float v)
        {
            var a = new float[len];
            for (int i = 0; i < len; i++)
                a[i] = v;
            return a;
        }

        static void TestLayoutAndStatuses()
        {
            Type eval = typeof(Native.WnEval);
            Check(Marshal.SizeOf(eval) == Expected.SizeofEval, "sizeof WnEval " + Marshal.SizeOf(eval));
            Check((int)Marshal.OffsetOf(eval, "Mode") == Expected.OffsetofEvalMode, "offset of mode");
            Check((int)Marshal.OffsetOf(eval, "FirstBand") == Expected.OffsetofEvalFirstBand, "offset of first_band");
            Check((int)Marshal.OffsetOf(eval, "Normal") == Expected.OffsetofEvalNormal, "offset of normal");
            Check((int)Marshal.OffsetOf(eval, "Weights") == Expected.OffsetofEvalWeights, "offset of weights");
            Check((int)Marshal.OffsetOf(eval, "BandCount") == Expected.OffsetofEvalBandCount, "offset of band_count");
            Check((int)Marshal.OffsetOf(eval, "Footprint") == Expected.OffsetofEvalFootprint, "offset of footprint");
            Check(Marshal.SizeOf(Enum.GetUnderlyingType(typeof(Status))) == Expected.SizeofStatus, "sizeof WnStatus");
            // The enum is exactly the library's codes: 0..11 all known to it, 12 not.
            var values = (Status[])Enum.GetValues(typeof(Status));
            Check(values.Length == 12, "12 statuses");
            for (int i = 0; i < values.Length; i++)
            {
                Check((int)values[i] == i, "status " + values[i] + " is " + i);
                Check(Native.Message(values[i]) != "unknown status", "the library knows " + values[i]);
            }
            Check(Native.Message((Status)12) == "unknown status", "code 12 unknown");
            Check(Native.Message(Status.Ok) == "ok", "Ok's message");
            var e = new WaveletNoiseException(Status.Weight);
            Check(e.Status == Status.Weight && e.Message.StartsWith(Native.Message(Status.Weight)),
                  "exception message: " + e.Message);
        }

        static void TestTiles()
        {
            foreach (var g in Expected.GoldenTiles)
            {
                int len = Tile.Length(g.N, g.D);
                var buf = Filled(len, float.NaN); // whatever the buffer held
                Tile.GenerateInto(buf, 0, len, g.N, g.D, g.Seed);
                Check(Fnv1a(buf, 0, len) == g.Hash, "golden hash " + g.N + "^" + g.D + " seed " + g.Seed);
            }
            foreach (var e in Expected.Tiles)
            {
                int len = 1;
                for (int a = 0; a < e.D; a++)
                    len *= e.N;
                Check(Tile.IsSupported(e.N, e.D) && Tile.Length(e.N, e.D) == len, "length of " + e.N + "^" + e.D);
                // Into the middle of a larger array: the floats around it are not touched.
                var buf = Filled(len + 5, Sentinel);
                Tile.GenerateInto(buf, 3, len, e.N, e.D, e.Seed);
                Check(Fnv1a(buf, 3, len) == e.Hash, "hash of " + e.N + "^" + e.D + " seed " + e.Seed);
                Check(buf[0] == Sentinel && buf[1] == Sentinel && buf[2] == Sentinel && buf[len + 3] == Sentinel
                      && buf[len + 4] == Sentinel, "written outside [offset, offset + count) of " + e.N + "^" + e.D);
                if (len > 1 << 16)
                    continue; // the other paths on the smaller tiles of each dimension (time)
                using (var t = Tile.Generate(e.N, e.D, e.Seed))
                {
                    Check(t.N == e.N && t.D == e.D && t.CoefficientCount == len, "tile info " + e.N + "^" + e.D);
                    var copy = new float[len];
                    t.CopyCoefficients(copy, 0);
                    Check(Fnv1a(copy, 0, len) == e.Hash, "handle's coefficients " + e.N + "^" + e.D);
                    Check(t.CoefficientsAddress != IntPtr.Zero, "coefficient address");
                }
#if !WAVELET_NOISE_NO_SPAN
                var span = new float[len + 2];
                Tile.GenerateInto(new Span<float>(span, 1, len), e.N, e.D, e.Seed);
                Check(Fnv1a(span, 1, len) == e.Hash && span[0] == 0 && span[len + 1] == 0, "span generate " + e.N + "^" + e.D);
#endif
            }
            // A tile over given coefficients is the generated tile (the same variance and values).
            var tileCase = Expected.GoldenValuesTile;
            int n3 = Tile.Length(tileCase.N, tileCase.D);
            var coeffs = new float[n3 + 1];
            Tile.GenerateInto(coeffs, 1, n3, tileCase.N, tileCase.D, tileCase.Seed);
            using (var a = Tile.FromCoefficients(coeffs, 1, n3, tileCase.N, tileCase.D))
            using (var b = Tile.Generate(tileCase.N, tileCase.D, tileCase.Seed))
            {
                var p = new Point(0.3, 1.7, -2.2);
                Check(Bits(a.Sample(p)) == Bits(b.Sample(p)), "FromCoefficients samples as Generate");
#if !WAVELET_NOISE_NO_SPAN
                using (var c = Tile.FromCoefficients(new ReadOnlySpan<float>(coeffs, 1, n3), tileCase.N, tileCase.D))
                    Check(Bits(c.Sample(p)) == Bits(b.Sample(p)), "FromCoefficients(span) samples as Generate");
#endif
            }
        }

        static void TestGoldenValues()
        {
            var g = Expected.GoldenValuesTile;
            using (var t = Tile.Generate(g.N, g.D, g.Seed))
            {
                var p = new Point(Dbl(Expected.GoldenPoint[0]), Dbl(Expected.GoldenPoint[1]), Dbl(Expected.GoldenPoint[2]));
                var normal = Float3Of(Expected.GoldenNormal);
                var bands = new Bands(Expected.GoldenFirstBand, Floats(Expected.GoldenWeights));
                var footprint = new Footprint(Math.Pow(2.0, F(Expected.GoldenS)));
                Float4 gradient;
                float gv = t.SampleGradient(p, out gradient);
                float plain, projected;
                t.Variance(out plain, out projected);
                var got = new float[] {
                    t.Sample(p), gradient.Z, t.SampleProjected(p, normal), t.Multiband(p, bands, footprint),
                    t.MultibandProjected(p, normal, bands, footprint), plain, projected,
                };
                for (int i = 0; i < got.Length; i++)
                    Check(Bits(got[i]) == Expected.GoldenBits[i],
                          "golden " + Expected.GoldenNames[i] + " 0x" + Bits(got[i]).ToString("x8"));
                Check(Bits(gv) == Bits(got[0]), "the gradient call's value");
            }
        }

        static void TestPoints()
        {
            Tile t = null;
            foreach (var e in Expected.Points)
            {
                if (t == null || t.N != e.N || t.D != e.D)
                {
                    if (t != null)
                        t.Dispose();
                    t = Tile.Generate(e.N, e.D, e.Seed);
                }
                string at = "point " + e.N + "^" + e.D + " seed " + e.Seed + ": ";
                var p = PointOf(e.P, e.D);
                var normal = Float3Of(e.Normal);
                Check(Bits(t.Sample(p)) == e.Sample, at + "sample");
                Float4 g;
                float gv = t.SampleGradient(p, out g);
                var ga = new float[] { g.X, g.Y, g.Z, g.W };
                Check(Bits(gv) == e.Sample, at + "gradient call's value");
                for (int a = 0; a < e.D; a++)
                    Check(Bits(ga[a]) == e.Gradient[a], at + "gradient " + a);
                float mb = t.Multiband(p, BandsOf(e.Bands), FootprintOf(e.Bands));
                Check(Bits(mb) == e.Multiband, at + "multiband 0x" + Bits(mb).ToString("x8"));
                if (e.D == 3)
                {
                    Check(Bits(t.SampleProjected(p, normal)) == e.Projected, at + "projected");
                    Check(Bits(t.MultibandProjected(p, normal, BandsOf(e.Bands), FootprintOf(e.Bands)))
                          == e.MultibandProjected, at + "multiband projected");
                }
                else
                {
                    var p3 = new Point(p.X, p.Y, p.Z);
                    Check(StatusOf(() => t.SampleProjected(p3, normal)) == Status.Dimension, at + "projected on a non-3D tile");
                }
            }
            t.Dispose();
        }

        static void TestFlows()
        {
            Tile t = null;
            foreach (var e in Expected.Flows)
            {
                if (t == null || t.N != e.N || t.D != e.D)
                {
                    if (t != null)
                        t.Dispose();
                    t = Tile.Generate(e.N, e.D, e.Seed);
                }
                string at = "flow " + e.N + "^" + e.D + ": ";
                var p = PointOf(e.P, 3);
                var bands = BandsOf(e.Bands);
                var fp = FootprintOf(e.Bands);
                if (e.D == 3)
                {
                    Float3 c = t.Curl(p), cf = t.CurlFootprint(p, bands, fp);
                    Check(Bits(c.X) == e.Curl[0] && Bits(c.Y) == e.Curl[1] && Bits(c.Z) == e.Curl[2], at + "curl");
                    Check(Bits(cf.X) == e.CurlFootprint[0] && Bits(cf.Y) == e.CurlFootprint[1]
                          && Bits(cf.Z) == e.CurlFootprint[2], at + "curl footprint");
                    Check(StatusOf(() => t.Multiband4D(p, 0.5, bands, fp)) == Status.Dimension, at + "4D call on a 3D tile");
                }
                else
                {
                    float v = t.Multiband4D(p, Dbl(e.P[3]), bands, fp);
                    Check(Bits(v) == e.Curl[0], at + "multiband 4D 0x" + Bits(v).ToString("x8"));
                    Check(StatusOf(() => t.Curl(p)) == Status.Dimension, at + "curl on a 4D tile");
                }
            }
            t.Dispose();
        }

        static Eval EvalOf(RowCase e)
        {
            return new Eval
            {
                Mode = (EvalMode)e.Mode,
                Normal = Float3Of(e.Normal),
                Bands = BandsOf(e.Bands),
                Footprint = FootprintOf(e.Bands),
            };
        }

        static float Single(Tile t, Eval ev, Point p)
        {
            switch (ev.Mode)
            {
                case EvalMode.Plain: return t.Sample(p);
                case EvalMode.Projected: return t.SampleProjected(p, ev.Normal);
                case EvalMode.Multiband: return t.Multiband(p, ev.Bands, ev.Footprint);
                default: return t.MultibandProjected(p, ev.Normal, ev.Bands, ev.Footprint);
            }
        }

        static void TestFills()
        {
            foreach (var e in Expected.Rows)
            {
                using (var t = Tile.Generate(e.N, e.D, e.Seed))
                {
                    string at = "row " + e.N + "^" + e.D + " mode " + e.Mode + ": ";
                    var ev = EvalOf(e);
                    var o = new double[4];
                    var s = new double[4];
                    var sv = new double[4];
                    for (int a = 0; a < 4; a++)
                    {
                        o[a] = Dbl(e.Origin[a]);
                        s[a] = Dbl(e.Step[a]);
                        sv[a] = 0.125 * (a + 1) - 0.3;
                    }
                    Point origin = PointOf(o, e.D), step = PointOf(s, e.D), stepV = PointOf(sv, e.D);
                    int w = e.Values.Length;
                    var row = Filled(w + 2, Sentinel);
                    t.FillRow(ev, origin, step, row, 1, w);
                    bool same = row[0] == Sentinel && row[w + 1] == Sentinel, single = true;
                    for (int i = 0; i < w; i++)
                    {
                        same &= Bits(row[1 + i]) == e.Values[i];
                        var pi = new double[4];
                        for (int a = 0; a < 4; a++)
                            pi[a] = o[a] + (double)i * s[a];
                        single &= Bits(Single(t, ev, PointOf(pi, e.D))) == Bits(row[1 + i]);
                    }
                    Check(same, at + "row fill (array, offset) equals the core");
                    Check(single, at + "row fill equals the single-point calls");
#if !WAVELET_NOISE_NO_SPAN
                    var spanRow = new float[w];
                    t.FillRow(ev, origin, step, new Span<float>(spanRow));
                    bool spanSame = true;
                    for (int i = 0; i < w; i++)
                        spanSame &= Bits(spanRow[i]) == e.Values[i];
                    Check(spanSame, at + "row fill (span) equals the core");
#endif
                    // Four rows into a wider image: row j is the row fill from origin + j * stepV.
                    const int H = 4;
                    int stride = w + 5;
                    var plane = Filled(2 + H * stride, Sentinel);
                    t.FillPlane(ev, origin, step, stepV, w, H, plane, 2, stride);
                    bool rowsOk = true, gapsOk = plane[0] == Sentinel && plane[1] == Sentinel;
                    for (int j = 0; j < H; j++)
                    {
                        var oj = new double[4];
                        for (int a = 0; a < 4; a++)
                            oj[a] = o[a] + (double)j * sv[a];
                        var expect = new float[w];
                        t.FillRow(ev, PointOf(oj, e.D), step, expect, 0, w);
                        for (int i = 0; i < stride; i++)
                        {
                            float got = plane[2 + j * stride + i];
                            if (i < w)
                                rowsOk &= Bits(got) == Bits(expect[i]);
                            else
                                gapsOk &= got == Sentinel;
                        }
                    }
                    Check(rowsOk, at + "plane rows equal row fills");
                    Check(gapsOk, at + "plane leaves the floats between rows");
#if !WAVELET_NOISE_NO_SPAN
                    var spanPlane = Filled(H * stride, Sentinel);
                    t.FillPlane(ev, origin, step, stepV, w, H, new Span<float>(spanPlane), stride);
                    bool planesSame = true;
                    for (int k = 0; k < spanPlane.Length; k++)
                        planesSame &= Bits(spanPlane[k]) == Bits(plane[2 + k]);
                    Check(planesSame, at + "plane fill (span) equals the array fill");
#endif
                }
            }
        }

        static void TestErrors()
        {
            Tile none;
            Status status;
            Check(!Tile.TryGenerate(6, 2, 1, out none, out status) && none == null && status == Status.Unsupported,
                  "TryGenerate(6, 2): false, Unsupported");
            Check(StatusOf(() => Tile.Generate(256, 3, 1)) == Status.Unsupported, "Generate(256, 3) throws Unsupported");
            Check(StatusOf(() => Tile.Generate(-4, 1, 1)) == Status.Unsupported, "Generate(-4, 1) throws Unsupported");
            Check(StatusOf(() => Tile.Length(8, 5)) == Status.Unsupported, "Length(8, 5)");
            Check(!Tile.IsSupported(2, 1) && !Tile.IsSupported(8192, 1) && Tile.IsSupported(4096, 1), "IsSupported");
            var small = Filled(64, Sentinel);
            Check(StatusOf(() => Tile.GenerateInto(small, 0, 63, 4, 3, 0)) == Status.Size && small[0] == Sentinel,
                  "GenerateInto: a count that is not n^d is Size, nothing written");
            Check(Throws<ArgumentOutOfRangeException>(() => Tile.GenerateInto(small, 1, 64, 4, 3, 0)),
                  "GenerateInto past the array's end");
            Check(Throws<ArgumentOutOfRangeException>(() => Tile.GenerateInto(small, -1, 4, 4, 1, 0)),
                  "GenerateInto at a negative offset");
            var bad = new float[64];
            bad[5] = float.NaN;
            Check(!Tile.TryFromCoefficients(bad, 0, 64, 4, 3, out none, out status) && status == Status.Coefficient,
                  "TryFromCoefficients with a NaN: false, Coefficient");
            Check(StatusOf(() => Tile.FromCoefficients(new float[65], 0, 65, 4, 3)) == Status.Size, "FromCoefficients 65 for 4^3");

            using (var t = Tile.Generate(16, 3, 0))
            {
                var p = new Point(0.5, 0.5, 0.5);
                var fp = Footprint.None;
                Check(StatusOf(() => t.Sample(new Point(0.5, 0.5))) == Status.Dimension, "2D point on a 3D tile");
                Check(StatusOf(() => t.Multiband(p, new Bands(0, new float[17]), fp)) == Status.Size, "17 bands");
                Check(StatusOf(() => t.Multiband(p, new Bands(0, 1.0f, float.NaN), fp)) == Status.Weight, "NaN weight");
                Check(StatusOf(() => t.Multiband(p, new Bands(0, float.PositiveInfinity), fp)) == Status.Weight, "infinite weight");
                Check(StatusOf(() => t.Multiband(p, new Bands(999, 1.0f, 1.0f), fp)) == Status.BandRange, "band 1001");
                Check(StatusOf(() => t.CurlFootprint(p, new Bands(-1002, 1.0f), fp)) == Status.BandRange, "band -1001");
                Check(t.Multiband(p, new Bands(0), fp) == 0.0f, "no bands give 0");
                Check(StatusOf(() => t.SampleProjected(new Point(1, 2), new Float3(0, 0, 1))) == Status.Dimension,
                      "projected of a 2D point");
                var row = Filled(8, Sentinel);
                var origin = new Point(0, 0, 0);
                var step = new Point(0.1, 0, 0);
                var unknown = new Eval { Mode = (EvalMode)7 };
                Check(StatusOf(() => t.FillRow(unknown, origin, step, row, 0, 8)) == Status.Unsupported && row[0] == Sentinel,
                      "unknown eval mode: Unsupported, nothing written");
                var nanWeight = Eval.Multiband(new Bands(-2, 1.0f, float.NaN), fp);
                Check(StatusOf(() => t.FillRow(nanWeight, origin, step, row, 0, 8)) == Status.Weight && row[7] == Sentinel,
                      "fill with a NaN weight: Weight, nothing written");
                Check(StatusOf(() => t.FillRow(Eval.Plain, origin, new Point(0.1, 0), row, 0, 8)) == Status.Dimension,
                      "origin and step of different dimensions");
                Check(StatusOf(() => t.FillPlane(Eval.Plain, origin, step, step, 4, 2, row, 0, 3)) == Status.Size
                      && row[0] == Sentinel, "row stride below the width: Size, nothing written");
                Check(Throws<ArgumentOutOfRangeException>(() => t.FillPlane(Eval.Plain, origin, step, step, 4, 2, row, 1, 4)),
                      "plane past the array's end");
                Check(Throws<ArgumentOutOfRangeException>(() => t.FillRow(Eval.Plain, origin, step, row, 4, 5)),
                      "row past the array's end");
                t.FillRow(Eval.Plain, origin, step, row, 8, 0);
                Check(row[7] == Sentinel, "an empty row writes nothing");
                var flat = Tile.Generate(32, 2, 1);
                Check(StatusOf(() => flat.FillRow(Eval.Projected(new Float3(0, 0, 1)), new Point(0, 0), new Point(1, 0), row, 0, 8))
                      == Status.Dimension, "projected fill on a 2D tile");
                flat.Dispose();
            }

            // Disposal: twice is harmless, and a disposed tile throws instead of reaching freed memory.
            var d = Tile.Generate(8, 2, 3);
            d.Dispose();
            d.Dispose();
            Check(d.IsDisposed, "IsDisposed after Dispose");
            Check(Throws<ObjectDisposedException>(() => d.Sample(new Point(0.5, 0.5))), "Sample after Dispose");
            Check(Throws<ObjectDisposedException>(() => d.FillRow(Eval.Plain, new Point(0, 0), new Point(1, 0), new float[4], 0, 4)),
                  "FillRow after Dispose");
            Check(Throws<ObjectDisposedException>(() => d.CopyCoefficients(new float[64], 0)), "CopyCoefficients after Dispose");
        }

        // Four threads fill and sample one tile at once and get the single-threaded bits.
        static void TestThreads()
        {
            const int Threads = 4, W = 96, H = 64;
            using (var t = Tile.Generate(32, 3, 2005))
            {
                var ev = Eval.Multiband(new Bands(-3, 1.0f, 0.5f, 0.25f, 0.125f, 0.0625f), new Footprint(1.0 / 64));
                Func<int, float[]> job = k =>
                {
                    var origin = new Point(0.25 * k, -3.5, 0.5 + k);
                    var plane = new float[W * H + 16];
                    t.FillPlane(ev, origin, new Point(1.0 / 16, 0, 0), new Point(0, 1.0 / 16, 0.01), W, H, plane, 0, W);
                    for (int i = 0; i < 16; i++)
                        plane[W * H + i] = t.Multiband(new Point(0.1 * i, k, -0.3 * i), ev.Bands, ev.Footprint);
                    return plane;
                };
                var serial = new float[Threads][];
                for (int k = 0; k < Threads; k++)
                    serial[k] = job(k);
                var parallel = new float[Threads][];
                var threads = new Thread[Threads];
                for (int k = 0; k < Threads; k++)
                {
                    int kk = k;
                    threads[k] = new Thread(() =>
                    {
                        for (int round = 0; round < 3; round++)
                            parallel[kk] = job(kk);
                    });
                }
                foreach (var th in threads)
                    th.Start();
                foreach (var th in threads)
                    th.Join();
                for (int k = 0; k < Threads; k++)
                {
                    bool same = parallel[k] != null;
                    for (int i = 0; same && i < serial[k].Length; i++)
                        same = Bits(serial[k][i]) == Bits(parallel[k][i]);
                    Check(same, "thread " + k + " gets the single-threaded values");
                }
            }
        }

        static long ResidentBytes()
        {
            // /proc/self/statm: size resident ... in pages.
            string[] f = File.ReadAllText("/proc/self/statm").Split(' ');
            return long.Parse(f[1]) * 4096;
        }

        // The handle's lifetime: a dispose during a call waits for the call, and abandoned tiles
        // are freed by the finalizer (their memory is reused, not leaked).
        static void TestLifetime()
        {
            const int W = 512, H = 512;
            var ev = Eval.Multiband(new Bands(-4, 1.0f, 0.5f, 0.25f, 0.125f, 0.0625f, 0.03f), Footprint.None);
            var reference = new float[W * H];
            using (var r = Tile.Generate(64, 3, 9))
                r.FillPlane(ev, new Point(0, 0, 0.5), new Point(0.01, 0, 0), new Point(0, 0.01, 0), W, H, reference, 0, W);
            var t = Tile.Generate(64, 3, 9);
            var raced = new float[W * H];
            var started = new ManualResetEvent(false);
            var filler = new Thread(() =>
            {
                started.Set();
                t.FillPlane(ev, new Point(0, 0, 0.5), new Point(0.01, 0, 0), new Point(0, 0.01, 0), W, H, raced, 0, W);
            });
            filler.Start();
            started.WaitOne();
            Thread.Sleep(5);
            t.Dispose(); // returns at once; the tile is freed when the fill returns
            filler.Join();
            bool same = true;
            for (int i = 0; i < reference.Length; i++)
                same &= Bits(reference[i]) == Bits(raced[i]);
            Check(same, "a fill racing Dispose completes with the right values");
            Check(Throws<ObjectDisposedException>(() => t.Sample(new Point(0, 0, 0))), "the raced tile is disposed after");

            // 48 abandoned 128^3 tiles (8 MiB each, 384 MiB if leaked), copied from one array.
            const int Tiles = 48;
            const long TileBytes = 4L * 128 * 128 * 128;
            var coefficients = new float[TileBytes / 4];
            Tile.GenerateInto(coefficients, 0, coefficients.Length, 128, 3, 1);
            Abandon(coefficients, 2);
            long before = ResidentBytes();
            Abandon(coefficients, Tiles);
            long grown = ResidentBytes() - before;
            Check(grown < 8 * TileBytes,
                  "abandoned tiles are freed: resident memory grew " + (grown >> 20) + " MiB over " + Tiles + " tiles of "
                  + (TileBytes >> 20) + " MiB");
        }

        static void Abandon(float[] coefficients, int count)
        {
            for (int i = 0; i < count; i++)
            {
                Tile.FromCoefficients(coefficients, 0, coefficients.Length, 128, 3);
                GC.Collect();
                GC.WaitForPendingFinalizers();
            }
        }

        // The decorrelations and gradient modes of the C test's mode rows, bit for bit, through
        // the array and span fills; a gradient plane; the modes the library refuses.
        static void TestModes()
        {
            foreach (var e in Expected.ModeRows)
            {
                using (var t = Tile.Generate(e.N, e.D, e.Seed))
                {
                    string at = "mode row " + e.N + "^" + e.D + " mode 0x" + e.Mode.ToString("x") + ": ";
                    var ev = new Eval
                    {
                        Mode = (EvalMode)(e.Mode & 0xffu),
                        Normal = new Float3(0.2f, 0.9f, -0.1f),
                        Bands = BandsOf(e.Bands),
                        Footprint = FootprintOf(e.Bands),
                    }.With((Decorrelation)(e.Mode & ~0xffu));
                    Check(ev.FloatsPerPoint(e.D) == e.Floats, at + "floats per point");
                    Point origin = PointOf(e.Origin, e.D), step = PointOf(e.Step, e.D);
                    int floats = Expected.ModeRow * e.Floats;
                    float[] row = Filled(floats + 2, Sentinel);
                    t.FillRow(ev, origin, step, row, 1, Expected.ModeRow);
                    bool same = row[0] == Sentinel && row[floats + 1] == Sentinel;
                    for (int k = 0; k < floats; k++)
                        same &= Bits(row[k + 1]) == e.Values[k];
                    Check(same, at + "row fill equals the core");
#if !WAVELET_NOISE_NO_SPAN
                    var span = new float[floats];
                    t.FillRow(ev, origin, step, new Span<float>(span));
                    bool spanSame = true;
                    for (int k = 0; k < floats; k++)
                        spanSame &= Bits(span[k]) == e.Values[k];
                    Check(spanSame, at + "span fill equals the core");
                    Check(Throws<ArgumentException>(() => t.FillRow(ev, origin, step, new Span<float>(new float[floats + (e.Floats > 1 ? 1 : 0)])))
                          == (e.Floats > 1), at + "a span of no whole number of points");
#endif
                    // Two rows a row's floats plus 3 apart.
                    int stride = floats + 3;
                    float[] plane = Filled(2 * stride, Sentinel);
                    t.FillPlane(ev, origin, step, step, Expected.ModeRow, 2, plane, 0, stride);
                    bool rows = true, gaps = true;
                    for (int k = 0; k < floats; k++)
                        rows &= Bits(plane[k]) == e.Values[k];
                    for (int k = floats; k < stride; k++)
                        gaps &= plane[k] == Sentinel;
                    Check(rows && gaps, at + "plane row 0 is the row, the gap untouched");
                    Check(StatusOf(() => t.FillPlane(ev, origin, step, step, Expected.ModeRow, 2, plane, 0, floats - 1))
                          == Status.Size, at + "a stride below a row's floats");
                    Check(Throws<ArgumentOutOfRangeException>(() => t.FillRow(ev, origin, step, new float[floats - 1], 0, Expected.ModeRow)),
                          at + "an array too short for the points' floats");
                }
            }
            using (var t = Tile.Generate(16, 2, 5))
            {
                var bands = new Bands(-3, 1.0f, 0.5f);
                var p = new Point(0.25, 0.5);
                var step = new Point(0.1, 0.3);
                var out4 = Filled(12, Sentinel);
                Check(StatusOf(() => t.FillRow(Eval.Plain.With(Decorrelation.Aperiodic), p, step, out4, 0, 4))
                      == Status.Unsupported, "a decorrelation without bands refused");
                Check(StatusOf(() => t.FillRow(Eval.Plain.With(Decorrelation.Rotations), p, step, out4, 0, 4))
                      == Status.Unsupported, "a decorrelation without bands refused");
                Check(StatusOf(() => t.FillRow(Eval.Multiband(bands, Footprint.None).With((Decorrelation)0x300u), p, step, out4, 0, 4))
                      == Status.Unsupported, "an unknown decorrelation refused");
                bool untouched = true;
                foreach (float v in out4)
                    untouched &= v == Sentinel;
                Check(untouched, "refused modes write nothing");
                // The single-point gradient call is the gradient fill's first point.
                Float4 g;
                float v0 = t.MultibandGradient(p, bands, new Footprint(0.05), out g);
                t.FillRow(Eval.MultibandGradient(bands, new Footprint(0.05)), p, step, out4, 0, 4);
                Check(Bits(v0) == Bits(out4[0]) && Bits(g.X) == Bits(out4[1]) && Bits(g.Y) == Bits(out4[2]),
                      "MultibandGradient equals the gradient fill");
                Check(Bits(v0) == Bits(t.Multiband(p, bands, new Footprint(0.05))), "MultibandGradient's value is Multiband's");
            }
        }

        // FillSeamless: the texels are the single-point calls at origin + (i * period) / size, the
        // texture wraps, and aperiodic and rotated (2D) bands are refused.
        static void TestSeamless()
        {
            using (var t = Tile.Generate(16, 2, 5))
            {
                int[] sizes = { 12, 5 };
                var origin = new Point(0.25, -1.5);
                float[] a = Filled(60 + 2, Sentinel);
                t.FillSeamless(Eval.Plain, origin, sizes, a, 1);
                bool same = a[0] == Sentinel && a[61] == Sentinel;
                for (int j = 0; j < 5; j++)
                    for (int i = 0; i < 12; i++)
                    {
                        var q = new Point(0.25 + (i * 16.0) / 12, -1.5 + (j * 16.0) / 5);
                        same &= Bits(a[1 + i + 12 * j]) == Bits(t.Sample(q));
                    }
                Check(same, "seamless plain texels are the samples at their points");
                var bands = new Bands(-2, 1.0f, 0.5f, 0.25f);
                var b = new float[60];
                var c = new float[60];
                t.FillSeamless(Eval.Multiband(bands, Footprint.None), origin, sizes, b, 0);
                // One texel along axis 0 is period / 12 = 32 / 12 units: the same texture shifted.
                var shifted = new Point(0.25 + 32.0 / 12, -1.5);
                t.FillSeamless(Eval.Multiband(bands, Footprint.None), shifted, sizes, c, 0);
                bool wraps = true;
                for (int j = 0; j < 5; j++)
                    for (int i = 0; i < 12; i++)
                        wraps &= Math.Abs(c[i + 12 * j] - b[(i + 1) % 12 + 12 * j]) < 1e-4f;
                Check(wraps, "seamless multiband texture wraps");
#if !WAVELET_NOISE_NO_SPAN
                var span = new float[60];
                t.FillSeamless(Eval.Multiband(bands, Footprint.None), origin, sizes, new Span<float>(span));
                bool spanSame = true;
                for (int k = 0; k < 60; k++)
                    spanSame &= Bits(span[k]) == Bits(b[k]);
                Check(spanSame, "seamless span fill equals the array fill");
#endif
                Check(StatusOf(() => t.FillSeamless(Eval.Multiband(bands, Footprint.None).With(Decorrelation.Aperiodic), origin, sizes, b, 0))
                      == Status.Unsupported, "aperiodic seamless refused");
                Check(StatusOf(() => t.FillSeamless(Eval.Multiband(bands, Footprint.None).With(Decorrelation.Rotations), origin, sizes, b, 0))
                      == Status.Unsupported, "rotated seamless refused in 2D");
                Check(StatusOf(() => t.FillSeamless(Eval.Plain, origin, new int[] { 12, 0 }, b, 0)) == Status.Size, "seamless size 0");
                Check(Throws<ArgumentOutOfRangeException>(() => t.FillSeamless(Eval.Plain, origin, sizes, new float[59], 0)),
                      "seamless array too short");
            }
        }

        static int Main()
        {
            TestLayoutAndStatuses();
            TestTiles();
            TestGoldenValues();
            TestPoints();
            TestFlows();
            TestFills();
            TestModes();
            TestSeamless();
            TestErrors();
            TestThreads();
            TestLifetime();
            Console.WriteLine(passed + " passed, " + failed + " failed");
            return failed == 0 ? 0 : 1;
        }
    }
}
