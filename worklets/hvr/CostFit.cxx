// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "CostFit.h"

#include "Error.h"

#include <algorithm>
#include <cmath>

namespace hvr
{

namespace
{
/// Solves a x = b (n x n, row-major) by Gaussian elimination with partial pivoting; false when a
/// is singular.
bool Solve(std::vector<double> a, std::vector<double> b, int n, std::vector<double>& x)
{
  for (int k = 0; k < n; ++k)
  {
    int pivot = k;
    for (int i = k + 1; i < n; ++i)
      if (std::fabs(a[i * n + k]) > std::fabs(a[pivot * n + k]))
        pivot = i;
    if (!(std::fabs(a[pivot * n + k]) > 1e-12))
      return false;
    for (int j = 0; j < n; ++j)
      std::swap(a[k * n + j], a[pivot * n + j]);
    std::swap(b[k], b[pivot]);
    for (int i = k + 1; i < n; ++i)
    {
      const double m = a[i * n + k] / a[k * n + k];
      for (int j = k; j < n; ++j)
        a[i * n + j] -= m * a[k * n + j];
      b[i] -= m * b[k];
    }
  }
  x.assign(n, 0.0);
  for (int i = n - 1; i >= 0; --i)
  {
    double s = b[i];
    for (int j = i + 1; j < n; ++j)
      s -= a[i * n + j] * x[j];
    x[i] = s / a[i * n + i];
  }
  return true;
}

const std::vector<std::vector<std::string>> GroupCounts = {
  { "constant", "EstimatedSamples", "SmallCells", "SmallCellPixels", "ReceivedCells" },
  { "constant", "PartialCompositesSent", "LargeCellsSent", "ReceivedCells",
    "PartialCompositesReceived" },
  { "constant", "PartialCompositesComposited", "TilePixels" },
};
const char* const GroupNames[] = { "sampling", "exchange", "compositing" };
} // namespace

std::vector<double> NonNegativeLeastSquares(
  const std::vector<double>& x, const std::vector<double>& y, int columns)
{
  const int k = columns;
  if (k < 1 || k > 12 || x.size() != y.size() * std::size_t(k))
    throw Error("a non-negative least-squares fit needs 1 to 12 columns and one row a value");
  // Columns scaled to unit norm, so that counts of any size weigh alike in the pivoting.
  std::vector<double> scale(k, 0.0), gram(std::size_t(k) * k, 0.0), xy(k, 0.0);
  for (std::size_t r = 0; r < y.size(); ++r)
    for (int i = 0; i < k; ++i)
      scale[i] += x[r * k + i] * x[r * k + i];
  for (double& s : scale)
    s = s > 0 ? 1.0 / std::sqrt(s) : 0.0;
  for (std::size_t r = 0; r < y.size(); ++r)
    for (int i = 0; i < k; ++i)
    {
      const double xi = x[r * k + i] * scale[i];
      xy[i] += xi * y[r];
      for (int j = 0; j < k; ++j)
        gram[i * k + j] += xi * x[r * k + j] * scale[j];
    }
  // |X c - y|^2 = c'G c - 2 c'X'y + y'y: the last term is the same for every c.
  std::vector<double> best(k, 0.0);
  double bestResidual = 0; // c = 0
  for (unsigned subset = 1; subset < (1u << k); ++subset)
  {
    std::vector<int> in;
    for (int i = 0; i < k; ++i)
      if (subset >> i & 1u)
        in.push_back(i);
    const int n = int(in.size());
    std::vector<double> g(std::size_t(n) * n), b(n), c;
    for (int i = 0; i < n; ++i)
    {
      b[i] = xy[in[i]];
      for (int j = 0; j < n; ++j)
        g[i * n + j] = gram[in[i] * k + in[j]];
    }
    if (!Solve(g, b, n, c))
      continue;
    bool negative = false;
    for (double v : c)
      negative = negative || v < 0;
    if (negative)
      continue;
    // At the normal equations' solution c'G c = c'X'y, so the residual is y'y - c'X'y.
    double residual = 0;
    for (int i = 0; i < n; ++i)
      residual -= c[i] * b[i];
    if (residual < bestResidual)
    {
      bestResidual = residual;
      best.assign(k, 0.0);
      for (int i = 0; i < n; ++i)
        best[in[i]] = c[i];
    }
  }
  for (int i = 0; i < k; ++i)
    best[i] *= scale[i];
  return best;
}

void CostFitRow(const RankFigures& f, int group, std::vector<double>& counts, double& seconds)
{
  using F = RankFigures;
  const auto& v = f.Values;
  const auto& cpu = f.CpuSeconds;
  switch (group)
  {
    case 0:
      counts = { 1.0, v[F::EstimatedSamples], v[F::SmallCells], v[F::SmallCellPixels],
        v[F::ReceivedCells] };
      seconds = cpu[F::ObjectOrderSamplingSeconds] + cpu[F::ImageOrderSamplingSeconds] +
        cpu[F::PartialCompositeSeconds] + cpu[F::EarlyRayTerminationSeconds] +
        cpu[F::ShadingSeconds];
      return;
    case 1:
    {
      counts = { 1.0, v[F::PartialCompositesSent], v[F::LargeCellsSent], v[F::ReceivedCells],
        v[F::PartialCompositesReceived] };
      // The exchange's transfers are the network model's; the rest is this rank's compute.
      const double wall = v[F::ExchangeSeconds];
      const double moving = wall > 0 ? f.TransferSeconds[F::ExchangeSeconds] / wall : 0.0;
      seconds = cpu[F::ExchangeSeconds] * (1.0 - std::min(1.0, moving));
      return;
    }
    default:
      // Composited: those received, and those the rank made of its own large cells.
      counts = { 1.0,
        v[F::PartialCompositesReceived] + v[F::PartialCompositesProduced] -
          v[F::PartialCompositesSent],
        v[F::TilePixels] };
      seconds = cpu[F::CompositingSeconds];
      return;
  }
}

CostFit FitThresholdCosts(const std::vector<RankFigures>& ranks, const ThresholdCosts& base)
{
  CostFit fit;
  double sent = 0, pixels = 0;
  for (const RankFigures& f : ranks)
  {
    sent += f.Values[RankFigures::PartialCompositesSent];
    pixels += f.Values[RankFigures::SmallCellPixels];
  }
  fit.PartialsPerFootprintPixel = pixels > 0 ? sent / pixels : 0.0;
  for (int g = 0; g < 3; ++g)
  {
    PhaseGroupFit group;
    group.Group = GroupNames[g];
    group.Counts = GroupCounts[g];
    const int k = int(group.Counts.size());
    std::vector<double> x, y, counts;
    double seconds;
    for (const RankFigures& f : ranks)
    {
      CostFitRow(f, g, counts, seconds);
      x.insert(x.end(), counts.begin(), counts.end());
      y.push_back(seconds);
    }
    group.Coefficients = NonNegativeLeastSquares(x, y, k);
    double residual = 0, norm = 0;
    for (std::size_t r = 0; r < y.size(); ++r)
    {
      double predicted = 0;
      for (int i = 0; i < k; ++i)
        predicted += x[r * k + i] * group.Coefficients[i];
      residual += (predicted - y[r]) * (predicted - y[r]);
      norm += y[r] * y[r];
    }
    group.Rows = double(y.size());
    group.RelativeResidual = norm > 0 ? std::sqrt(residual / norm) : 0.0;
    fit.Groups.push_back(group);
  }
  const std::vector<double>& s = fit.Groups[0].Coefficients;
  const std::vector<double>& x = fit.Groups[1].Coefficients;
  const std::vector<double>& c = fit.Groups[2].Coefficients;
  const double rho = fit.PartialsPerFootprintPixel;
  ThresholdCosts& k = fit.Costs;
  k = base;
  k.PerEstimatedSample = s[1];
  k.PerSmallCell = s[2];
  k.PerCompositedPartial = rho * (x[4] + c[1]);
  k.PerPartialComposite = s[3] + rho * x[1] + k.PerCompositedPartial;
  k.PerCellRecord = x[2];
  k.PerReceivedCell = s[4] + x[3];
  k.PerTilePixel = c[2];
  return fit;
}

} // namespace hvr
