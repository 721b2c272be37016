// GP posterior against a hand-computed two-point case, and analytic gradients (posterior,
// marginal likelihood, acquisition) against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "acquisition.hpp"
#include "gaussian_process.hpp"
#include "hyperparameter_fit.hpp"

namespace simtune::gp_ei {
namespace {

TEST(GaussianProcess, PosteriorMatchesHandComputedTwoPointCase) {
  // 1-D SE kernel, l = 0.5, sf2 = 2, sn2 = 0.1; data (0, 1) and (1, -1); query x = 0.25.
  const double l = 0.5, sf2 = 2.0, sn2 = 0.1;
  GaussianProcess gp(KernelFamily::kSquaredExponential, {{l}, sf2, sn2}, 1);
  Eigen::MatrixXd X(1, 2);
  X << 0.0, 1.0;
  Eigen::VectorXd y(2);
  y << 1.0, -1.0;
  gp.fit(X, y);

  auto k = [&](double a, double b) { return sf2 * std::exp(-0.5 * (a - b) * (a - b) / (l * l)); };
  const double a = k(0, 0) + sn2, c = k(0, 1);  // K = [[a, c], [c, a]]
  const double det = a * a - c * c;
  const double k0 = k(0.25, 0.0), k1 = k(0.25, 1.0);
  // K^-1 = [[a, -c], [-c, a]] / det.
  const double w0 = (a * k0 - c * k1) / det, w1 = (-c * k0 + a * k1) / det;  // K^-1 k*
  const double mean = w0 * 1.0 + w1 * -1.0;
  const double var = sf2 - (k0 * w0 + k1 * w1);

  double m = 0, v = 0;
  const double x = 0.25;
  gp.predict(&x, m, v);
  EXPECT_NEAR(m, mean, 1e-13);
  EXPECT_NEAR(v, var, 1e-13);

  // Log marginal likelihood: -y^T K^-1 y / 2 - log det K / 2 - log(2 pi).
  const double quad = (a * 1.0 - 2.0 * c * 1.0 * -1.0 + a * 1.0) / det;
  const double lml = -0.5 * quad - 0.5 * std::log(det) - std::log(2.0 * M_PI);
  MarginalLikelihood likelihood(KernelFamily::kSquaredExponential, false, X, y);
  const double theta[3] = {std::log(l), std::log(sf2), std::log(sn2)};
  EXPECT_NEAR(likelihood.evaluate(theta, nullptr), lml, 1e-8);
}

struct Data {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

Data random_data(std::size_t d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Data data{Eigen::MatrixXd(d, n), Eigen::VectorXd(n)};
  for (std::size_t c = 0; c < n; ++c) {
    double s = 0;
    for (std::size_t i = 0; i < d; ++i) {
      data.X(i, c) = unit(rng);
      s += std::sin(3.0 * data.X(i, c) * (1.0 + i));
    }
    data.y(c) = s;
  }
  return data;
}

class GpGradients : public ::testing::TestWithParam<KernelFamily> {};

TEST_P(GpGradients, PosteriorGradientMatchesFiniteDifferences) {
  const Data data = random_data(3, 12, 1);
  GaussianProcess gp(GetParam(), {{0.3, 0.5, 0.8}, 1.3, 1e-3}, 3);
  gp.fit(data.X, data.y);
  double x[3] = {0.41, 0.27, 0.66};
  double m, v, dm[3], dv[3];
  gp.predict_with_gradient(x, m, v, dm, dv);
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6;
    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
    xp[i] += h;
    xm[i] -= h;
    double mp, vp, mm, vm;
    gp.predict(xp, mp, vp);
    gp.predict(xm, mm, vm);
    EXPECT_NEAR(dm[i], (mp - mm) / (2 * h), 1e-6);
    EXPECT_NEAR(dv[i], (vp - vm) / (2 * h), 1e-6);
  }
}

TEST_P(GpGradients, MarginalLikelihoodGradientMatchesFiniteDifferences) {
  const Data data = random_data(2, 15, 2);
  for (bool ard : {false, true}) {
    MarginalLikelihood likelihood(GetParam(), ard, data.X, data.y);
    std::vector<double> theta =
        ard ? std::vector<double>{-1.0, -0.5, 0.2, -3.0} : std::vector<double>{-0.8, 0.1, -2.5};
    std::vector<double> grad(theta.size());
    likelihood.evaluate(theta.data(), grad.data());
    for (std::size_t j = 0; j < theta.size(); ++j) {
      const double h = 1e-6;
      auto tp = theta, tm = theta;
      tp[j] += h;
      tm[j] -= h;
      const double fd =
          (likelihood.evaluate(tp.data(), nullptr) - likelihood.evaluate(tm.data(), nullptr)) /
          (2 * h);
      EXPECT_NEAR(grad[j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "ard=" << ard << " j=" << j;
    }
  }
}

TEST_P(GpGradients, AcquisitionGradientMatchesFiniteDifferences) {
  const Data data = random_data(2, 10, 3);
  GaussianProcess gp(GetParam(), {{0.25, 0.4}, 1.0, 1e-4}, 2);
  gp.fit(data.X, data.y);
  GaussianProcess classifier(KernelFamily::kSquaredExponential, {{0.2}, 1.0, 0.01}, 2);
  Eigen::VectorXd labels(10);
  for (int c = 0; c < 10; ++c) labels(c) = data.X(0, c) > 0.6 ? -1.0 : 1.0;
  classifier.fit(data.X, labels);
  const std::vector<LocalPenalty> penalties{{{0.5, 0.5}, 0.2, 0.3}};
  const Acquisition acq(gp, data.y.minCoeff(), 0.01, &classifier, 0.3, penalties, 2.0,
                        data.y.minCoeff());
  for (const auto& x : std::vector<std::vector<double>>{{0.13, 0.71}, {0.77, 0.21}, {0.45, 0.52}}) {
    double grad[2];
    acq.evaluate(x.data(), grad);
    for (int i = 0; i < 2; ++i) {
      const double h = 1e-7;
      auto xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const double fd =
          (acq.evaluate(xp.data(), nullptr) - acq.evaluate(xm.data(), nullptr)) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-4 * std::max(1.0, std::abs(fd)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, GpGradients,
                         ::testing::Values(KernelFamily::kSquaredExponential,
                                           KernelFamily::kMatern52));

TEST(HyperparameterFit, ImprovesOnTheStartAndStaysInBounds) {
  const Data data = random_data(2, 20, 4);
  Eigen::VectorXd y = (data.y.array() - data.y.mean()) /
                      std::sqrt((data.y.array() - data.y.mean()).square().mean());
  const auto priors = HyperparameterPriors::for_dimension(2);
  HyperparameterBounds bounds;
  std::mt19937_64 rng(5);
  const auto fitted = fit_hyperparameters(KernelFamily::kMatern52, true, data.X, y, priors, bounds,
                                          std::nullopt, FitOptions{}, rng);
  ASSERT_EQ(fitted.lengthscales.size(), 2u);
  for (double l : fitted.lengthscales) {
    EXPECT_GE(l, bounds.lengthscale_min * (1 - 1e-12));
    EXPECT_LE(l, bounds.lengthscale_max * (1 + 1e-12));
  }
  EXPECT_GE(fitted.noise_variance, bounds.noise_min * (1 - 1e-12));
  MarginalLikelihood likelihood(KernelFamily::kMatern52, true, data.X, y);
  const auto theta = to_theta(fitted);
  const double start[4] = {std::log(0.3 * std::sqrt(2.0)), std::log(0.3 * std::sqrt(2.0)), 0.0,
                           -4.0};
  EXPECT_GT(likelihood.evaluate(theta.data(), nullptr), likelihood.evaluate(start, nullptr));
  // The data vary faster along x2 (frequency 6) than x1 (frequency 3): ARD must see it.
  EXPECT_LT(fitted.lengthscales[1], fitted.lengthscales[0]);
}

}  // namespace
}  // namespace simtune::gp_ei
