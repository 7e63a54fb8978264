// C# binding of the wavelet-noise C ABI (capi/include/wavelet_noise.h) for Unity (Mono and
// IL2CPP), Mono and .NET. Drop this file into Assets/ and the native library into
// Assets/Plugins/ (docs/capi.md, "Unity and C#"). Safe code only: no "Allow unsafe code" needed.
//
// Spans: the Span<float> overloads need System.Span (Unity 2021.2 or newer, Mono 6, .NET Core
// 2.1 or newer). On older runtimes define WAVELET_NOISE_NO_SPAN (a scripting define symbol):
// the float[] overloads with an offset and a count remain, and neither copies.
//
// Errors: a status other than Ok from the library is a WaveletNoiseException carrying the
// Status; an array range outside its array is an ArgumentOutOfRangeException, a disposed tile an
// ObjectDisposedException. Tile.TryGenerate and Tile.TryFromCoefficients return false and the
// Status instead of throwing it.

using System;
using System.Runtime.InteropServices;
using Microsoft.Win32.SafeHandles;

namespace WaveletNoise
{
    /// <summary>The WnStatus codes of the C ABI (their values never change).</summary>
    public enum Status : int
    {
        Ok = 0,
        Null = 1,
        Size = 2,
        Unsupported = 3,
        Weight = 4,
        BandRange = 5,
        Panic = 6,
        Coefficient = 7,
        Dimension = 8,
        Align = 9,
        Alloc = 10,
        Internal = 11,
    }

    /// <summary>A call into the library answered a status other than Ok.</summary>
    public sealed class WaveletNoiseException : Exception
    {
        /// <summary>The status the library answered.</summary>
        public Status Status { get; private set; }

        public WaveletNoiseException(Status status)
            : base(Native.Message(status) + " (" + status + ")")
        {
            Status = status;
        }

        internal static void Check(Status status)
        {
            if (status != Status.Ok)
                throw new WaveletNoiseException(status);
        }
    }

    /// <summary>A point of 1 to 4 coordinates (the tile's dimension); unused ones are ignored.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Point
    {
        // Passed by reference: the library reads Dims doubles from X on.
        public double X, Y, Z, W;
        public int Dims;

        public Point(double x) { X = x; Y = 0; Z = 0; W = 0; Dims = 1; }
        public Point(double x, double y) { X = x; Y = y; Z = 0; W = 0; Dims = 2; }
        public Point(double x, double y, double z) { X = x; Y = y; Z = z; W = 0; Dims = 3; }
        public Point(double x, double y, double z, double w) { X = x; Y = y; Z = z; W = w; Dims = 4; }
    }

    /// <summary>Three floats: a surface normal (any length), or a curl vector.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Float3
    {
        public float X, Y, Z;

        public Float3(float x, float y, float z) { X = x; Y = y; Z = z; }
    }

    /// <summary>Up to four floats: a gradient (the tile's dimension many are set).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Float4
    {
        public float X, Y, Z, W;
    }

    /// <summary>
    /// Band parameters of the multiband calls: band b of Weights.Length (at most MaxCount) is the
    /// tile at p * 2^(FirstBand + b + 1), weighted by Weights[b]. Null Weights means no bands.
    /// </summary>
    public struct Bands
    {
        /// <summary>WN_MAX_BANDS.</summary>
        public const int MaxCount = 16;

        public int FirstBand;
        public float[] Weights;

        public Bands(int firstBand, params float[] weights)
        {
            FirstBand = firstBand;
            Weights = weights;
        }

        public int Count { get { return Weights == null ? 0 : Weights.Length; } }
    }

    /// <summary>
    /// The isotropic width of a pixel's (or particle cell's, or texel's) footprint in the units of
    /// the points: bands finer than it fade out. A width &lt;= 0 or NaN culls nothing.
    /// </summary>
    public struct Footprint
    {
        public double Width;

        public Footprint(double width) { Width = width; }

        /// <summary>An unfiltered lookup: every band is kept.</summary>
        public static Footprint None { get { return new Footprint(0.0); } }
    }

    /// <summary>
    /// The WnEval modes. The gradient modes write D + 1 floats per point (4 for
    /// MultibandProjectedGradient): the value, then the derivative along each axis.
    /// </summary>
    public enum EvalMode : uint
    {
        Plain = 0,
        Projected = 1,
        Multiband = 2,
        MultibandProjected = 3,
        PlainGradient = 4,
        MultibandGradient = 5,
        MultibandProjectedGradient = 6,
    }

    /// <summary>
    /// How the bands of a multiband mode are kept off each other's lattice (WN_DECORRELATION_*,
    /// or-ed into the mode): fixed offsets (the default), offsets and rotations (2D and 3D tiles),
    /// or noise that does not repeat (not in the gradient modes, not seamless).
    /// </summary>
    public enum Decorrelation : uint
    {
        Offsets = 0,
        Rotations = 0x100,
        Aperiodic = 0x200,
    }

    /// <summary>What a fill evaluates at each point (the WnEval of the C ABI).</summary>
    public struct Eval
    {
        public EvalMode Mode;
        /// <summary>The surface normal of the projected modes.</summary>
        public Float3 Normal;
        /// <summary>The bands of the multiband modes.</summary>
        public Bands Bands;
        /// <summary>The footprint of the multiband modes.</summary>
        public Footprint Footprint;
        /// <summary>The decorrelation of the multiband modes (Offsets in the others).</summary>
        public Decorrelation Decorrelation;

        public static Eval Plain { get { return new Eval(); } }

        public static Eval PlainGradient { get { return new Eval { Mode = EvalMode.PlainGradient }; } }

        public static Eval MultibandGradient(Bands bands, Footprint footprint)
        {
            return new Eval { Mode = EvalMode.MultibandGradient, Bands = bands, Footprint = footprint };
        }

        public static Eval MultibandProjectedGradient(Float3 normal, Bands bands, Footprint footprint)
        {
            return new Eval
            {
                Mode = EvalMode.MultibandProjectedGradient,
                Normal = normal,
                Bands = bands,
                Footprint = footprint,
            };
        }

        /// <summary>This evaluation with its bands decorrelated by decorrelation.</summary>
        public Eval With(Decorrelation decorrelation)
        {
            Eval e = this;
            e.Decorrelation = decorrelation;
            return e;
        }

        /// <summary>The floats a fill writes per point on a tile of dimension d: 1, or d + 1 in a gradient mode.</summary>
        public int FloatsPerPoint(int d)
        {
            switch (Mode)
            {
                case EvalMode.PlainGradient:
                case EvalMode.MultibandGradient:
                case EvalMode.MultibandProjectedGradient:
                    return d + 1;
                default:
                    return 1;
            }
        }

        public static Eval Projected(Float3 normal)
        {
            return new Eval { Mode = EvalMode.Projected, Normal = normal };
        }

        public static Eval Multiband(Bands bands, Footprint footprint)
        {
            return new Eval { Mode = EvalMode.Multiband, Bands = bands, Footprint = footprint };
        }

        public static Eval MultibandProjected(Float3 normal, Bands bands, Footprint footprint)
        {
            return new Eval
            {
                Mode = EvalMode.MultibandProjected,
                Normal = normal,
                Bands = bands,
                Footprint = footprint,
            };
        }
    }

    /// <summary>
    /// Owns one WnTile*. The runtime releases it exactly once (Dispose or the finalizer), and
    /// never while a call that was passed it is still running on another thread.
    /// </summary>
    public sealed class TileHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        // The coefficient bytes reported to the GC, so that abandoned tiles get collected.
        long pressure;

        // The marshaller creates handles for the out parameters of wn_tile_new*.
        TileHandle() : base(true) { }

        internal void AddPressure(long bytes)
        {
            pressure = bytes;
            GC.AddMemoryPressure(bytes);
        }

        protected override bool ReleaseHandle()
        {
            Native.wn_tile_free(handle);
            if (pressure > 0)
                GC.RemoveMemoryPressure(pressure);
            return true;
        }
    }

    /// <summary>
    /// An immutable noise tile: n^d coefficients the library owns. Any number of threads may use
    /// one tile at the same time. Dispose it (or let the GC finalize it) to free the memory.
    /// </summary>
    public sealed class Tile : IDisposable
    {
        readonly TileHandle handle;

        /// <summary>The side n and the dimension d.</summary>
        public readonly int N, D;

        Tile(TileHandle handle)
        {
            this.handle = handle;
            uint n, d;
            WaveletNoiseException.Check(Native.wn_tile_info(handle, out n, out d));
            N = (int)n;
            D = (int)d;
            handle.AddPressure(4L * CoefficientCount);
        }

        /// <summary>The number of coefficients, n^d.</summary>
        public int CoefficientCount
        {
            get
            {
                int len = 1;
                for (int a = 0; a < D; a++)
                    len *= N;
                return len;
            }
        }

        public void Dispose()
        {
            handle.Dispose();
        }

        /// <summary>True once Dispose ran (calls then throw ObjectDisposedException).</summary>
        public bool IsDisposed { get { return handle.IsClosed; } }

        // ---- creation -------------------------------------------------------------------

        /// <summary>n^d, if (n, d) is a supported size (see IsSupported).</summary>
        public static int Length(int n, int d)
        {
            UIntPtr len;
            WaveletNoiseException.Check(Native.wn_tile_len(Unsigned(n), Unsigned(d), out len));
            return (int)len.ToUInt64();
        }

        /// <summary>
        /// Whether (n, d) is supported: n a power of two from 4 to 4096 (d = 1), 1024 (d = 2),
        /// 128 (d = 3) or 32 (d = 4).
        /// </summary>
        public static bool IsSupported(int n, int d)
        {
            UIntPtr len;
            return Native.wn_tile_len(Unsigned(n), Unsigned(d), out len) == Status.Ok;
        }

        /// <summary>The tile (n, d, seed), the same bits on every platform.</summary>
        public static Tile Generate(int n, int d, ulong seed)
        {
            Tile tile;
            Status status;
            if (!TryGenerate(n, d, seed, out tile, out status))
                throw new WaveletNoiseException(status);
            return tile;
        }

        /// <summary>Generate, answering false and the status (Unsupported, Alloc) instead of throwing.</summary>
        public static bool TryGenerate(int n, int d, ulong seed, out Tile tile, out Status status)
        {
            TileHandle h;
            status = Native.wn_tile_new_generated(Unsigned(n), Unsigned(d), seed, out h);
            return Created(status, h, out tile);
        }

        /// <summary>
        /// A tile over a copy of coefficients[offset .. offset + count) (count must be n^d), e.g.
        /// a tile loaded from disk. The array may be changed as soon as this returns.
        /// </summary>
        public static Tile FromCoefficients(float[] coefficients, int offset, int count, int n, int d)
        {
            Tile tile;
            Status status;
            if (!TryFromCoefficients(coefficients, offset, count, n, d, out tile, out status))
                throw new WaveletNoiseException(status);
            return tile;
        }

        /// <summary>
        /// FromCoefficients, answering false and the status (Unsupported, Size, Coefficient,
        /// Alloc) instead of throwing it (array ranges outside the array still throw).
        /// </summary>
        public static bool TryFromCoefficients(
            float[] coefficients, int offset, int count, int n, int d, out Tile tile, out Status status)
        {
            CheckRange(coefficients, offset, count);
            TileHandle h;
            status = Native.wn_tile_new(
                ref Target(coefficients, count)[count == 0 ? 0 : offset],
                (UIntPtr)(uint)count, Unsigned(n), Unsigned(d), out h);
            return Created(status, h, out tile);
        }

#if !WAVELET_NOISE_NO_SPAN
        /// <summary>A tile over a copy of the coefficients (exactly n^d of them).</summary>
        public static Tile FromCoefficients(ReadOnlySpan<float> coefficients, int n, int d)
        {
            TileHandle h;
            Status status = Native.wn_tile_new(
                ref MemoryMarshal.GetReference(coefficients.IsEmpty ? new ReadOnlySpan<float>(Empty) : coefficients),
                (UIntPtr)(uint)coefficients.Length, Unsigned(n), Unsigned(d), out h);
            Tile tile;
            if (!Created(status, h, out tile))
                throw new WaveletNoiseException(status);
            return tile;
        }
#endif

        static bool Created(Status status, TileHandle h, out Tile tile)
        {
            tile = null;
            if (status == Status.Ok)
                tile = new Tile(h);
            else if (h != null)
                h.Dispose(); // holds NULL: nothing to free
            return tile != null;
        }

        /// <summary>
        /// Write the tile (n, d, seed) into buffer[offset .. offset + count) (count must be
        /// n^d) without creating a handle: the library allocates nothing.
        /// </summary>
        public static void GenerateInto(float[] buffer, int offset, int count, int n, int d, ulong seed)
        {
            CheckRange(buffer, offset, count);
            WaveletNoiseException.Check(Native.wn_tile_generate(
                ref Target(buffer, count)[count == 0 ? 0 : offset],
                (UIntPtr)(uint)count, Unsigned(n), Unsigned(d), seed));
        }

#if !WAVELET_NOISE_NO_SPAN
        /// <summary>Write the tile (n, d, seed) into buffer (exactly n^d floats).</summary>
        public static void GenerateInto(Span<float> buffer, int n, int d, ulong seed)
        {
            WaveletNoiseException.Check(Native.wn_tile_generate(
                ref MemoryMarshal.GetReference(NonEmpty(buffer)),
                (UIntPtr)(uint)buffer.Length, Unsigned(n), Unsigned(d), seed));
        }
#endif

        // ---- the tile's data --------------------------------------------------------------

        /// <summary>The mean of the squared plain noise, and of the squared projected noise (3D).</summary>
        public void Variance(out float plain, out float projected)
        {
            WaveletNoiseException.Check(Native.wn_tile_variance(handle, out plain, out projected));
        }

        /// <summary>
        /// The address of the n^d coefficients (axis 0 fastest), e.g. for
        /// Texture3D.SetPixelData or LoadRawTextureData. Valid until the tile is disposed: keep
        /// the tile referenced (GC.KeepAlive) while the address is in use.
        /// </summary>
        public IntPtr CoefficientsAddress
        {
            get
            {
                IntPtr data;
                UIntPtr len;
                WaveletNoiseException.Check(Native.wn_tile_coefficients(handle, out data, out len));
                return data;
            }
        }

        /// <summary>Copy the n^d coefficients into destination[offset ..].</summary>
        public void CopyCoefficients(float[] destination, int offset)
        {
            int len = CoefficientCount;
            CheckRange(destination, offset, len);
            bool added = false;
            try
            {
                handle.DangerousAddRef(ref added);
                Marshal.Copy(CoefficientsAddress, destination, offset, len);
            }
            finally
            {
                if (added)
                    handle.DangerousRelease();
            }
        }

        // ---- single points -----------------------------------------------------------------

        /// <summary>The plain noise at p (p.Dims must equal D).</summary>
        public float Sample(Point p)
        {
            float v;
            WaveletNoiseException.Check(Native.wn_sample(handle, ref p, Dims(p), out v));
            return v;
        }

        /// <summary>The plain noise at p and its gradient (the first D components).</summary>
        public float SampleGradient(Point p, out Float4 gradient)
        {
            float v;
            WaveletNoiseException.Check(Native.wn_sample_gradient(handle, ref p, Dims(p), out v, out gradient));
            return v;
        }

        /// <summary>Projected noise on a surface with this normal (3D tiles, 3D points).</summary>
        public float SampleProjected(Point p, Float3 normal)
        {
            Check3(p);
            float v;
            WaveletNoiseException.Check(Native.wn_sample_projected(handle, ref p, ref normal, out v));
            return v;
        }

        /// <summary>Multiband noise at p, culled by the footprint.</summary>
        public float Multiband(Point p, Bands bands, Footprint footprint)
        {
            float v;
            WaveletNoiseException.Check(Native.wn_multiband(
                handle, ref p, Dims(p), bands.FirstBand, bands.Weights, Count(bands), footprint.Width, out v));
            return v;
        }

        /// <summary>Multiband noise at p (Multiband's value) and its gradient (the first D components).</summary>
        public float MultibandGradient(Point p, Bands bands, Footprint footprint, out Float4 gradient)
        {
            float v;
            WaveletNoiseException.Check(Native.wn_multiband_gradient(
                handle, ref p, Dims(p), bands.FirstBand, bands.Weights, Count(bands), footprint.Width,
                out v, out gradient));
            return v;
        }

        /// <summary>Multiband projected noise (3D tiles, 3D points).</summary>
        public float MultibandProjected(Point p, Float3 normal, Bands bands, Footprint footprint)
        {
            Check3(p);
            float v;
            WaveletNoiseException.Check(Native.wn_multiband_projected(
                handle, ref p, ref normal, bands.FirstBand, bands.Weights, Count(bands), footprint.Width, out v));
            return v;
        }

        /// <summary>Curl noise at p, a divergence-free field (3D tiles, 3D points).</summary>
        public Float3 Curl(Point p)
        {
            Check3(p);
            Float3 v;
            WaveletNoiseException.Check(Native.wn_curl(handle, ref p, out v));
            return v;
        }

        /// <summary>Multiband curl noise culled by a particle's cell width (3D tiles, 3D points).</summary>
        public Float3 CurlFootprint(Point p, Bands bands, Footprint footprint)
        {
            Check3(p);
            Float3 v;
            WaveletNoiseException.Check(Native.wn_curl_footprint(
                handle, ref p, bands.FirstBand, bands.Weights, Count(bands), footprint.Width, out v));
            return v;
        }

        /// <summary>Time-varying multiband noise of a 4D tile at (p.X, p.Y, p.Z, time) (3D points).</summary>
        public float Multiband4D(Point p, double time, Bands bands, Footprint footprint)
        {
            Check3(p);
            float v;
            WaveletNoiseException.Check(Native.wn_multiband_4d(
                handle, ref p, time, bands.FirstBand, bands.Weights, Count(bands), footprint.Width, out v));
            return v;
        }

        // ---- fills ------------------------------------------------------------------------

        /// <summary>
        /// output[offset + i] = eval at origin + i * step, for i &lt; count (each point computed
        /// in double from i, so no error accumulates). A gradient mode writes
        /// eval.FloatsPerPoint(D) floats per point: count times that from offset on.
        /// </summary>
        public void FillRow(Eval eval, Point origin, Point step, float[] output, int offset, int count)
        {
            if (count < 0)
                throw new ArgumentOutOfRangeException("count");
            long floats = (long)count * eval.FloatsPerPoint(D);
            if (floats > int.MaxValue)
                throw new ArgumentOutOfRangeException("count");
            CheckRange(output, offset, (int)floats);
            FillRow(eval, origin, step, ref Target(output, floats)[floats == 0 ? 0 : offset], count);
        }

        /// <summary>
        /// A width x height plane: output[offset + j * rowStride + i] = eval at
        /// origin + j * stepV + i * stepU (in a gradient mode point i of row j starts at
        /// offset + j * rowStride + i * eval.FloatsPerPoint(D), and rowStride counts floats).
        /// The floats between rows are not touched.
        /// </summary>
        public void FillPlane(Eval eval, Point origin, Point stepU, Point stepV,
                              int width, int height, float[] output, int offset, int rowStride)
        {
            long extent = PlaneExtent(width, height, rowStride, eval.FloatsPerPoint(D));
            if (output == null)
                throw new ArgumentNullException("output");
            if (offset < 0 || offset > output.Length || extent > output.Length - offset)
                throw new ArgumentOutOfRangeException("offset", "the plane does not fit in the array");
            FillPlane(eval, origin, stepU, stepV, width, height,
                      ref Target(output, extent)[extent == 0 ? 0 : offset], rowStride);
        }

#if !WAVELET_NOISE_NO_SPAN
        /// <summary>
        /// output[i] = eval at origin + i * step, for every i of output (in a gradient mode the
        /// points are output.Length / eval.FloatsPerPoint(D), which must divide it).
        /// </summary>
        public void FillRow(Eval eval, Point origin, Point step, Span<float> output)
        {
            int floats = eval.FloatsPerPoint(D);
            if (output.Length % floats != 0)
                throw new ArgumentException("not a whole number of points", "output");
            FillRow(eval, origin, step, ref MemoryMarshal.GetReference(NonEmpty(output)), output.Length / floats);
        }

        /// <summary>The plane of the array overload into output (at least the plane's extent).</summary>
        public void FillPlane(Eval eval, Point origin, Point stepU, Point stepV,
                              int width, int height, Span<float> output, int rowStride)
        {
            long extent = PlaneExtent(width, height, rowStride, eval.FloatsPerPoint(D));
            if (extent > output.Length)
                throw new ArgumentOutOfRangeException("output", "the plane does not fit in the span");
            FillPlane(eval, origin, stepU, stepV, width, height,
                      ref MemoryMarshal.GetReference(extent == 0 ? new Span<float>(Empty) : output), rowStride);
        }
#endif

        /// <summary>
        /// A seamless texture of sizes.Length (1 to D) axes that spans one period of the noise
        /// and wraps, into output[offset ..] (the product of the sizes floats, axis 0 fastest):
        /// Eval.Plain, or Eval.Multiband with Offsets (Rotations on 1D and 4D tiles), culled by
        /// the texel's size (eval.Footprint is not used).
        /// </summary>
        public void FillSeamless(Eval eval, Point origin, int[] sizes, float[] output, int offset)
        {
            long floats = SeamlessFloats(sizes);
            if (output == null)
                throw new ArgumentNullException("output");
            if (offset < 0 || offset > output.Length || floats > output.Length - offset)
                throw new ArgumentOutOfRangeException("offset", "the texture does not fit in the array");
            FillSeamless(eval, origin, sizes, ref Target(output, floats)[floats == 0 ? 0 : offset]);
        }

#if !WAVELET_NOISE_NO_SPAN
        /// <summary>The seamless texture of the array overload into output (at least the product of the sizes).</summary>
        public void FillSeamless(Eval eval, Point origin, int[] sizes, Span<float> output)
        {
            long floats = SeamlessFloats(sizes);
            if (floats > output.Length)
                throw new ArgumentOutOfRangeException("output", "the texture does not fit in the span");
            FillSeamless(eval, origin, sizes, ref MemoryMarshal.GetReference(NonEmpty(output)));
        }
#endif

        void FillSeamless(Eval eval, Point origin, int[] sizes, ref float output)
        {
            var native = new UIntPtr[sizes.Length == 0 ? 1 : sizes.Length];
            for (int g = 0; g < sizes.Length; g++)
                native[g] = (UIntPtr)(uint)sizes[g];
            GCHandle pin;
            Native.WnEval e = Lower(eval, out pin);
            try
            {
                WaveletNoiseException.Check(Native.wn_fill_seamless(
                    handle, ref e, ref origin, Dims(origin), native, (UIntPtr)(uint)sizes.Length, ref output));
            }
            finally
            {
                if (pin.IsAllocated)
                    pin.Free();
            }
        }

        // The floats of a seamless texture; the library reports a size of 0 and too many axes.
        static long SeamlessFloats(int[] sizes)
        {
            if (sizes == null)
                throw new ArgumentNullException("sizes");
            long floats = 1;
            foreach (int size in sizes)
            {
                if (size < 0)
                    throw new ArgumentOutOfRangeException("sizes", "a negative size");
                floats *= size;
                if (floats > int.MaxValue)
                    throw new ArgumentOutOfRangeException("sizes", "more texels than an array holds");
            }
            return floats;
        }

        void FillRow(Eval eval, Point origin, Point step, ref float output, int count)
        {
            CheckSameDims(origin, step);
            GCHandle pin;
            Native.WnEval native = Lower(eval, out pin);
            try
            {
                WaveletNoiseException.Check(Native.wn_fill_row(
                    handle, ref native, ref origin, ref step, Dims(origin), (UIntPtr)(uint)count, ref output));
            }
            finally
            {
                if (pin.IsAllocated)
                    pin.Free();
            }
        }

        void FillPlane(Eval eval, Point origin, Point stepU, Point stepV,
                       int width, int height, ref float output, int rowStride)
        {
            CheckSameDims(origin, stepU);
            CheckSameDims(origin, stepV);
            GCHandle pin;
            Native.WnEval native = Lower(eval, out pin);
            try
            {
                WaveletNoiseException.Check(Native.wn_fill_plane(
                    handle, ref native, ref origin, ref stepU, ref stepV, Dims(origin),
                    (UIntPtr)(uint)width, (UIntPtr)(uint)height, ref output, (UIntPtr)(uint)rowStride));
            }
            finally
            {
                if (pin.IsAllocated)
                    pin.Free();
            }
        }

        // The WnEval of eval, with its weights pinned until pin is freed.
        static Native.WnEval Lower(Eval eval, out GCHandle pin)
        {
            pin = default(GCHandle);
            var native = new Native.WnEval
            {
                Mode = (uint)eval.Mode | (uint)eval.Decorrelation,
                FirstBand = eval.Bands.FirstBand,
                Normal = eval.Normal,
                Weights = IntPtr.Zero,
                BandCount = Count(eval.Bands),
                Footprint = eval.Footprint.Width,
            };
            if (eval.Bands.Count > 0)
            {
                pin = GCHandle.Alloc(eval.Bands.Weights, GCHandleType.Pinned);
                native.Weights = pin.AddrOfPinnedObject();
            }
            return native;
        }

        // ---- argument checks done here: the library cannot see a managed array's bounds ---

        // What an empty range passes: a valid address the library reads and writes nothing at.
        static readonly float[] Empty = new float[1];

        static float[] Target(float[] array, long count)
        {
            return count == 0 ? Empty : array;
        }

#if !WAVELET_NOISE_NO_SPAN
        static Span<float> NonEmpty(Span<float> span)
        {
            return span.IsEmpty ? new Span<float>(Empty) : span;
        }
#endif

        static uint Unsigned(int v)
        {
            // A negative size is no supported size; the library answers Unsupported for 0.
            return v < 0 ? 0u : (uint)v;
        }

        static UIntPtr Count(Bands bands)
        {
            return (UIntPtr)(uint)bands.Count;
        }

        static UIntPtr Dims(Point p)
        {
            return (UIntPtr)(uint)(p.Dims < 0 ? 0 : p.Dims);
        }

        static void Check3(Point p)
        {
            if (p.Dims != 3)
                throw new WaveletNoiseException(Status.Dimension);
        }

        static void CheckSameDims(Point origin, Point step)
        {
            if (origin.Dims != step.Dims)
                throw new WaveletNoiseException(Status.Dimension);
        }

        static void CheckRange(float[] array, int offset, int count)
        {
            if (array == null)
                throw new ArgumentNullException("array");
            if (offset < 0 || offset > array.Length)
                throw new ArgumentOutOfRangeException("offset");
            if (count < 0 || count > array.Length - offset)
                throw new ArgumentOutOfRangeException("count");
        }

        // The floats a plane spans (floatsPerPoint per point); the library reports a stride
        // below a row's floats (Size).
        static long PlaneExtent(int width, int height, int rowStride, int floatsPerPoint)
        {
            if (width < 0 || height < 0 || rowStride < 0)
                throw new ArgumentOutOfRangeException("width", "negative plane size or stride");
            long row = (long)width * floatsPerPoint;
            if (width == 0 || height == 0 || rowStride < row)
                return 0;
            return (long)(height - 1) * rowStride + row;
        }
    }

    /// <summary>The C functions, one to one.</summary>
    static class Native
    {
        // iOS and WebGL players link native plugins statically into the executable (IL2CPP).
#if (UNITY_IOS || UNITY_WEBGL) && !UNITY_EDITOR
        const string Library = "__Internal";
#else
        const string Library = "wavelet_noise_capi";
#endif

        [StructLayout(LayoutKind.Sequential)]
        internal struct WnEval
        {
            public uint Mode;
            public int FirstBand;
            public Float3 Normal;
            public IntPtr Weights;
            public UIntPtr BandCount;
            public double Footprint;
        }

        internal static string Message(Status status)
        {
            // A static string owned by the library: read it, never let the marshaller free it.
            return Marshal.PtrToStringAnsi(wn_status_message((int)status));
        }

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern IntPtr wn_status_message(int status);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_len(uint n, uint d, out UIntPtr len);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_generate(ref float buf, UIntPtr len, uint n, uint d, ulong seed);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_new(ref float coeffs, UIntPtr len, uint n, uint d, out TileHandle tile);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_new_generated(uint n, uint d, ulong seed, out TileHandle tile);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern void wn_tile_free(IntPtr tile);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_info(TileHandle tile, out uint n, out uint d);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_variance(TileHandle tile, out float plain, out float projected);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_tile_coefficients(TileHandle tile, out IntPtr data, out UIntPtr len);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_sample(TileHandle tile, ref Point p, UIntPtr dims, out float value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_sample_gradient(
            TileHandle tile, ref Point p, UIntPtr dims, out float value, out Float4 gradient);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_sample_projected(TileHandle tile, ref Point p, ref Float3 normal, out float value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_multiband(
            TileHandle tile, ref Point p, UIntPtr dims, int firstBand, float[] weights, UIntPtr count,
            double footprint, out float value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_multiband_gradient(
            TileHandle tile, ref Point p, UIntPtr dims, int firstBand, float[] weights, UIntPtr count,
            double footprint, out float value, out Float4 gradient);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_multiband_projected(
            TileHandle tile, ref Point p, ref Float3 normal, int firstBand, float[] weights, UIntPtr count,
            double footprint, out float value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_curl(TileHandle tile, ref Point p, out Float3 value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_curl_footprint(
            TileHandle tile, ref Point p, int firstBand, float[] weights, UIntPtr count, double footprint,
            out Float3 value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_multiband_4d(
            TileHandle tile, ref Point p, double time, int firstBand, float[] weights, UIntPtr count,
            double footprint, out float value);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_fill_row(
            TileHandle tile, ref WnEval eval, ref Point origin, ref Point step, UIntPtr dims, UIntPtr count,
            ref float output);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_fill_plane(
            TileHandle tile, ref WnEval eval, ref Point origin, ref Point stepU, ref Point stepV, UIntPtr dims,
            UIntPtr width, UIntPtr height, ref float output, UIntPtr rowStride);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        internal static extern Status wn_fill_seamless(
            TileHandle tile, ref WnEval eval, ref Point origin, UIntPtr dims, UIntPtr[] sizes, UIntPtr axes,
            ref float output);
    }
}
