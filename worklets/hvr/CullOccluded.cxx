// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "CullOccluded.h"

#include "BuildPartialComposites.h"
#include "SampleCells.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <vector>

namespace hvr
{

namespace
{

/// Rows of the image a band holds: the pass walks each band's cells in one thread.
constexpr int BandHeight = 16;

/// A cell as the pass reads it, front to back: its footprint, the last depth index in front of
/// its nearest depth (no sample it owns lies in front of it, SampleCells.cxx's RunningBox) and
/// its id.
struct Occludee
{
  CellFootprint Footprint;
  std::int32_t Front;
  std::uint32_t Cell;
};

/// The least opaque log2(1 - opacity) a unit distance that a scalar in [low, high] looks up: the
/// largest of the table entries the lookup interpolates between over that range, one entry more
/// on each side against the rounding of the sampled scalars, and a millionth less opaque against
/// the rounding of the lookup's interpolation. 0 when the range touches a transparent entry. The
/// largest over a range of entries comes from a sparse table (the largest of each run of 2^j
/// entries), two reads a cell.
class LeastOpacity
{
public:
  explicit LeastOpacity(const TransferFunctionTable& table)
    : Table(table)
  {
    this->Levels.push_back(std::vector<float>(Size));
    for (int i = 0; i < Size; ++i)
      this->Levels[0][i] = table.Entry(i)[3];
    for (int run = 2; run <= Size; run *= 2)
    {
      const std::vector<float>& below = this->Levels.back();
      std::vector<float> level(Size - run + 1);
      for (int i = 0; i + run <= Size; ++i)
        level[i] = std::max(below[i], below[i + run / 2]);
      this->Levels.push_back(std::move(level));
    }
  }

  double operator()(float low, float high) const
  {
    const int from = std::max(this->Entry(low) - 1, 0);
    const int to = std::min(this->Entry(high) + 2, Size - 1);
    int j = 0;
    while ((2 << j) <= to - from + 1)
      ++j;
    const float least =
      std::max(this->Levels[j][from], this->Levels[j][to + 1 - (1 << j)]);
    return double(least) * (1.0 - 1e-6);
  }

private:
  static constexpr int Size = TransferFunctionTable::TableSize;
  const TransferFunctionTable& Table;
  std::vector<std::vector<float>> Levels;

  int Entry(float value) const
  {
    const double t = this->Table.ExactPosition(value);
    return t > 0.0 ? (t < double(Size - 1) ? int(t) : Size - 1) : 0;
  }
};

/// One band's pixels: for each, the first depth index from which it is opaque (SamplesPerRay
/// while it is not), the deepest sample counted on it, the log2 of its transmittance bound, and
/// the distance ratio of its samples (BuildPartialComposites.h).
struct Band
{
  int Y0, Y1, Width; ///< rows [Y0, Y1]
  std::vector<std::int32_t> Stop, Deepest;
  /// The largest Stop of each run of BlockWidth pixels of a row: a cell hidden on all the runs
  /// its footprint touches is hidden without a look at its pixels.
  std::vector<std::int32_t> BlockStop;
  static constexpr int BlockWidth = 8;
  std::vector<double> Exponent;
  std::vector<float> Ratio;

  Band(const SampleLattice& l, const TransferFunctionTable& table, int y0, int y1)
    : Y0(y0)
    , Y1(y1)
    , Width(l.Width)
  {
    const std::size_t pixels = std::size_t(l.Width) * std::size_t(y1 - y0 + 1);
    this->Stop.assign(pixels, l.SamplesPerRay);
    this->Deepest.assign(pixels, -1);
    this->Exponent.assign(pixels, 0.0);
    this->Ratio.resize(pixels);
    this->BlockStop.assign(std::size_t(this->Blocks()) * std::size_t(y1 - y0 + 1), l.SamplesPerRay);
    for (int y = y0; y <= y1; ++y)
      for (int x = 0; x < l.Width; ++x)
        this->Ratio[this->Index(x, y)] = worklet::DistanceRatio(l, table, x, y);
  }

  std::size_t Index(int x, int y) const { return std::size_t(y - this->Y0) * this->Width + x; }
  int Blocks() const { return (this->Width + BlockWidth - 1) / BlockWidth; }
  std::int32_t& Block(int x, int y)
  {
    return this->BlockStop[std::size_t(y - this->Y0) * this->Blocks() + x / BlockWidth];
  }
  const std::int32_t& Block(int x, int y) const
  {
    return this->BlockStop[std::size_t(y - this->Y0) * this->Blocks() + x / BlockWidth];
  }

  /// Pixel (x, y) stops at stop: its run's largest stop again.
  void SetStop(int x, int y, std::int32_t stop)
  {
    this->Stop[this->Index(x, y)] = stop;
    const int b0 = x - x % BlockWidth, b1 = std::min(b0 + BlockWidth, this->Width);
    std::int32_t largest = 0;
    for (int i = b0; i < b1; ++i)
      largest = std::max(largest, this->Stop[this->Index(i, y)]);
    this->Block(x, y) = largest;
  }

  /// Does some pixel of the cell's footprint in the band still run at the cell's front?
  bool Reaches(const Occludee& o) const
  {
    const CellFootprint& f = o.Footprint;
    for (int y = std::max(f.Y0, this->Y0); y <= std::min(f.Y1, this->Y1); ++y)
      for (int x = f.X0; x <= f.X1; x += BlockWidth - x % BlockWidth)
        if (this->Block(x, y) > o.Front)
          for (int i = x; i <= std::min(f.X1, x - x % BlockWidth + BlockWidth - 1); ++i)
            if (this->Stop[this->Index(i, y)] > o.Front)
              return true;
    return false;
  }

  /// Counts the samples strictly inside the cell on each running pixel of its footprint into
  /// the pixel's transmittance bound (the header's bound). The rows are clipped to the cell's
  /// silhouette and the b_i computed as SampleCells computes them, four faces in vector lanes
  /// (built for AVX2 and for the baseline, as SampleCells.cxx's hot loops).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  __attribute__((target_clones("avx2", "default"), flatten))
#endif
  void Add(const TetMesh& mesh, const SampleLattice& l, const LeastOpacity& leastOpacity,
    const Occludee& o)
  {
    using Sampler = worklet::SampleCells;
    using Double4 = Sampler::Double4;
    Vec3 v[4], g[4];
    float f[4];
    double a[4];
    if (!worklet::TetrahedronFrame(mesh, o.Cell, l.Eye, v, f, g, a))
      return;
    const double least = leastOpacity(std::min(std::min(f[0], f[1]),
      std::min(f[2], f[3])), std::max(std::max(f[0], f[1]), std::max(f[2], f[3])));
    if (!(least < 0.0))
      return;
    const CellFootprint& fp = o.Footprint;
    const int y0 = std::max(fp.Y0, this->Y0), y1 = std::min(fp.Y1, this->Y1);
    double px[4], py[4];
    bool clip = fp.X1 - fp.X0 >= 2 && y1 > y0;
    for (int i = 0; i < 4 && clip; ++i)
    {
      double depth;
      l.Project(v[i], px[i], py[i], depth);
      clip = depth >= l.Near && std::isfinite(px[i]) && std::isfinite(py[i]);
    }
    const Sampler::Silhouette hull = clip ? Sampler::Silhouette(px, py) : Sampler::Silhouette();
    const Double4 gx = { g[0].X, g[1].X, g[2].X, g[3].X };
    const Double4 gy = { g[0].Y, g[1].Y, g[2].Y, g[3].Y };
    const Double4 gz = { g[0].Z, g[1].Z, g[2].Z, g[3].Z };
    const Double4 gForward = (gx * l.Forward.X + gy * l.Forward.Y) + gz * l.Forward.Z;
    const Double4 gRight = (gx * l.Right.X + gy * l.Right.Y) + gz * l.Right.Z;
    const Double4 gUp = (gx * l.Up.X + gy * l.Up.Y) + gz * l.Up.Z;
    const Double4 av = { a[0], a[1], a[2], a[3] };
    const Double4 one = { 1.0, 1.0, 1.0, 1.0 };
    const Double4 huge = { HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL };
    const Double4 absA = { std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2]), std::fabs(a[3]) };
    const double farthest = std::fabs(l.Depth(l.SamplesPerRay - 1));
    const double limit = std::log2(TerminationTransmittance);
    for (int y = y0; y <= y1; ++y)
    {
      int x0 = fp.X0, x1 = fp.X1;
      if (clip)
        Sampler::RowSpan(hull, y, x0, x1);
      const double sy = ((y + 0.5) * l.TwoOverHeight - 1.0) * l.TanHalfHeight;
      const Double4 rowB = gForward + sy * gUp;
      for (int x = x0; x <= x1; ++x)
      {
        const std::size_t p = this->Index(x, y);
        if (this->Stop[p] < l.SamplesPerRay)
          continue;
        // Where every l_i(s) = a_i + s b_i exceeds a thousand times SampleCells' largest
        // tolerance, 1e-9 (1 + |a_i| + |farthest b_i|), with its very b_i: the cell owns
        // these samples whichever of its tests the sampler makes.
        const double sx = ((x + 0.5) * l.TwoOverWidth - 1.0) * l.TanHalfWidth;
        const Double4 bv = rowB + sx * gRight;
        const Double4 absFarB = { std::fabs(farthest * bv[0]), std::fabs(farthest * bv[1]),
          std::fabs(farthest * bv[2]), std::fabs(farthest * bv[3]) };
        const Double4 margin = 1e-6 * ((one + absA) + absFarB);
        const Double4 bound = (margin - av) / bv;
        const auto parallel = (bv == 0.0) & !(av > margin);
        if (parallel[0] | parallel[1] | parallel[2] | parallel[3])
          continue;
        const double from = Sampler::Max4(bv > 0.0 ? bound : -huge);
        const double to = Sampler::Min4(bv < 0.0 ? bound : huge);
        if (!(from < to))
          continue;
        int k0, k1;
        l.DepthIndexRange(from, to, k0, k1);
        k1 = std::min(k1, l.LastSample(std::size_t(y) * std::size_t(l.Width) + x));
        if (k1 < k0)
          continue;
        this->Exponent[p] += double(k1 - k0 + 1) * double(this->Ratio[p]) * least;
        this->Deepest[p] = std::max(this->Deepest[p], k1);
        if (this->Exponent[p] < limit)
          this->SetStop(x, y, this->Deepest[p] + 1);
      }
    }
  }
};

} // namespace

std::uint64_t CullOccludedCells(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, CellAssessment& assessment)
{
  if (assessment.NearestDepths.empty())
    return 0;
  std::vector<std::uint32_t> visible = assessment.Select(invoker, CellClass::Small);
  {
    const std::vector<std::uint32_t> large = assessment.Select(invoker, CellClass::Large);
    visible.insert(visible.end(), large.begin(), large.end());
  }
  if (visible.empty())
    return 0;
  std::vector<float> computed;
  std::vector<Occludee> cells(visible.size());
  {
    const std::vector<std::uint32_t> ordered = FrontToBack(invoker, mesh, visible, lattice,
      IntegrationMode::Sampled, assessment.NearestDepths.data(), computed);
    std::vector<std::uint32_t>().swap(visible);
    invoker(ordered.size(), [&](std::size_t i) {
      const std::uint32_t cell = ordered[i];
      cells[i] = { assessment.Footprints[cell],
        std::int32_t(FrontIndex(lattice, IntegrationMode::Sampled, assessment.NearestDepths[cell])),
        cell };
    });
  }
  const std::size_t n = cells.size();

  // Each band's cells, still front to back: count them by chunk and band, scan, fill.
  const int bands = (lattice.Height + BandHeight - 1) / BandHeight;
  const std::size_t chunk = 1 << 14, chunks = (n + chunk - 1) / chunk;
  auto bandRange = [&](const CellFootprint& f, int& b0, int& b1) {
    b0 = 0;
    b1 = -1;
    if (f.X0 <= f.X1 && f.Y0 <= f.Y1)
    {
      b0 = f.Y0 / BandHeight;
      b1 = f.Y1 / BandHeight;
    }
  };
  std::vector<std::size_t> counts(std::size_t(bands) * chunks, 0), offsets;
  invoker(chunks, [&](std::size_t c) {
    for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i)
    {
      int b0, b1;
      bandRange(cells[i].Footprint, b0, b1);
      for (int b = b0; b <= b1; ++b)
        ++counts[std::size_t(b) * chunks + c];
    }
  }, 1);
  const std::size_t entries = invoker.ExclusiveScan(counts, offsets);
  std::vector<std::size_t> bandStart(std::size_t(bands) + 1, entries);
  for (int b = 0; b < bands; ++b)
    bandStart[b] = offsets[std::size_t(b) * chunks];
  std::vector<std::uint32_t> bandCells(entries);
  invoker(chunks, [&](std::size_t c) {
    for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i)
    {
      int b0, b1;
      bandRange(cells[i].Footprint, b0, b1);
      for (int b = b0; b <= b1; ++b)
        bandCells[offsets[std::size_t(b) * chunks + c]++] = std::uint32_t(i);
    }
  }, 1);

  // Each band front to back; a cell is kept when it reaches a running pixel in any band.
  const LeastOpacity leastOpacity(table);
  std::unique_ptr<std::atomic<std::uint8_t>[]> kept(new std::atomic<std::uint8_t>[n]);
  for (std::size_t i = 0; i < n; ++i)
    kept[i].store(0, std::memory_order_relaxed);
  invoker(std::size_t(bands), [&](std::size_t b) {
    const int y0 = int(b) * BandHeight;
    Band band(lattice, table, y0, std::min(y0 + BandHeight, lattice.Height) - 1);
    for (std::size_t e = bandStart[b]; e < bandStart[b + 1]; ++e)
    {
      const Occludee& o = cells[bandCells[e]];
      if (!band.Reaches(o))
        continue;
      kept[bandCells[e]].store(1, std::memory_order_relaxed);
      band.Add(mesh, lattice, leastOpacity, o);
    }
  }, 1);

  std::uint64_t culled = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (kept[i].load(std::memory_order_relaxed))
      continue;
    CellClass& c = assessment.Classes[cells[i].Cell];
    (c == CellClass::Small ? assessment.SmallCells : assessment.LargeCells) -= 1;
    c = CellClass::Culled;
    ++culled;
  }
  assessment.CulledCells += culled;
  return culled;
}

} // namespace hvr
