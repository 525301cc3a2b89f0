// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The cost fit (CostFit.h): it recovers known coefficients from synthetic timings.

#include "hvr/CostFit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hvr;

TEST(CostFit, NonNegativeLeastSquaresMatchesTheClosedFormOfAnOrthogonalDesign)
{
  // Orthogonal columns: the unconstrained solution is each column's own projection, and the
  // non-negative one clamps the negative ones to 0 and keeps the rest.
  const std::vector<double> x = { 1, 1, 0, //
    1, -1, 0,                               //
    0, 0, 2,                                //
    0, 0, 0 };
  const std::vector<double> y = { 3, 1, -4, 5 }; // (2, 1, -2) plus a residual on row 4
  const std::vector<double> c = NonNegativeLeastSquares(x, y, 3);
  EXPECT_NEAR(c[0], 2.0, 1e-12);
  EXPECT_NEAR(c[1], 1.0, 1e-12);
  EXPECT_EQ(c[2], 0.0);
}

TEST(CostFit, NonNegativeLeastSquaresRecoversExactCoefficientsOfAnyScale)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<double> truth = { 3e-6, 1.2e-9, 0.0, 4.5e-8 };
  std::vector<double> x, y;
  for (int r = 0; r < 200; ++r)
  {
    const double row[4] = { 1.0, 1e7 * u(random), 1e3 * u(random), 1e5 * u(random) };
    double v = 0;
    for (int i = 0; i < 4; ++i)
    {
      x.push_back(row[i]);
      v += row[i] * truth[i];
    }
    y.push_back(v);
  }
  const std::vector<double> c = NonNegativeLeastSquares(x, y, 4);
  // Within rounding: 1e-8 of each coefficient, or of a part of the values of 1e-14 s.
  const double scale[4] = { 1.0, 1e7, 1e3, 1e5 };
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(c[i], truth[i], 1e-8 * truth[i] + 1e-14 / scale[i]) << i;
}

TEST(CostFit, FitRecoversTheCostsThatMadeTheTimings)
{
  // Ranks whose CPU times are made from known costs, a constant a rank in each group, and 0.5 %
  // of noise; the fit must give those costs back, within the noise.
  using F = RankFigures;
  ThresholdCosts truth;
  truth.PerEstimatedSample = 2.0e-9;
  truth.PerSmallCell = 80e-9;
  truth.PerCellRecord = 120e-9;
  truth.PerTilePixel = 7e-9;
  const double sampleReceived = 300e-9, unpackReceived = 200e-9, packPartial = 6e-9,
               unpackPartial = 4e-9, compositePartial = 9e-9, buildPartial = 15e-9;
  const double rho = 0.5; // partial composites a footprint pixel
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(0.0, 1.0), noise(0.995, 1.005);
  std::vector<F> ranks(400);
  for (F& f : ranks)
  {
    auto& v = f.Values;
    v[F::SmallCells] = std::floor(5000 * u(random));
    v[F::SmallCellPixels] = v[F::SmallCells] * (2 + 20 * u(random));
    v[F::PartialCompositesSent] = rho * v[F::SmallCellPixels];
    v[F::PartialCompositesReceived] = 1e5 * u(random);
    const double ownLarge = 3e4 * u(random); // made at this rank from its large cells
    v[F::PartialCompositesProduced] = v[F::PartialCompositesSent] + ownLarge;
    v[F::ReceivedCells] = std::floor(3000 * u(random));
    v[F::LargeCellsSent] = std::floor(4000 * u(random));
    v[F::EstimatedSamples] = 3e6 * u(random);
    v[F::TilePixels] = std::floor(2e4 * u(random));
    auto& cpu = f.CpuSeconds;
    cpu[F::ObjectOrderSamplingSeconds] = noise(random) *
      (20e-6 + truth.PerEstimatedSample * v[F::EstimatedSamples] +
        truth.PerSmallCell * v[F::SmallCells] + buildPartial * v[F::SmallCellPixels] +
        sampleReceived * v[F::ReceivedCells]);
    // Transfers take half the exchange's wall time; the fit takes the other half.
    v[F::ExchangeSeconds] = 1.0;
    f.TransferSeconds[F::ExchangeSeconds] = 0.5;
    cpu[F::ExchangeSeconds] = 2 * noise(random) *
      (5e-6 + packPartial * v[F::PartialCompositesSent] +
        truth.PerCellRecord * v[F::LargeCellsSent] + unpackReceived * v[F::ReceivedCells] +
        unpackPartial * v[F::PartialCompositesReceived]);
    cpu[F::CompositingSeconds] = noise(random) *
      (3e-6 + compositePartial * (v[F::PartialCompositesReceived] + ownLarge) +
        truth.PerTilePixel * v[F::TilePixels]);
  }
  const CostFit fit = FitThresholdCosts(ranks);
  EXPECT_NEAR(fit.PartialsPerFootprintPixel, rho, 1e-12);
  const ThresholdCosts& k = fit.Costs;
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 0.03 * want); };
  near(k.PerEstimatedSample, truth.PerEstimatedSample);
  near(k.PerSmallCell, truth.PerSmallCell);
  near(k.PerCellRecord, truth.PerCellRecord);
  near(k.PerTilePixel, truth.PerTilePixel);
  near(k.PerReceivedCell, sampleReceived + unpackReceived);
  near(k.PerCompositedPartial, rho * (unpackPartial + compositePartial));
  near(k.PerPartialComposite,
    buildPartial + rho * (packPartial + unpackPartial + compositePartial));
  // The constants are small beside the noise of the largest rows: 1.2e-6 s standard error.
  EXPECT_NEAR(fit.Groups[0].Coefficients[0], 20e-6, 5e-6);
  EXPECT_NEAR(fit.Groups[2].Coefficients[0], 3e-6, 1e-6);
  // What the figures cannot tell stays as given.
  EXPECT_EQ(k.PerGatheredPixel, ThresholdCosts().PerGatheredPixel);
  for (const PhaseGroupFit& g : fit.Groups)
    EXPECT_LT(g.RelativeResidual, 0.01) << g.Group;
}
