// `pid` in closed loop with lti.process (CVODE BDF, tight tolerances) against the exact solution
// of the sampled-data loop. With a ZOH controller the comparable analytic answer is the response at
// the sampling instants: the plant discretised exactly (x+ = Phi x + Gamma u, Phi = e^{Ah}) closed
// with the discrete PID law gives a linear recursion s+ = M s + N r whose solution is
// s_k = s_inf + M^k (s_0 - s_inf), evaluated here in modal form M^k = V diag(lambda^k) V^-1.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "closed_loop.hpp"
#include "lti_process.hpp"
#include "pid_controller.hpp"

namespace simtune::pid {
namespace {

using testing::make_parameters;
using testing::run_closed_loop;
using testing::Settings;

// y_k = (c^T s_k) for s+ = M s + N r from s_0 = 0.
std::vector<double> modal_response(const Eigen::MatrixXd& m, const Eigen::VectorXd& n_r,
                                   const Eigen::RowVectorXd& c, std::size_t ticks) {
  const Eigen::Index dim = m.rows();
  const Eigen::VectorXd s_inf = (Eigen::MatrixXd::Identity(dim, dim) - m).fullPivLu().solve(n_r);
  Eigen::EigenSolver<Eigen::MatrixXd> eig(m);
  const Eigen::MatrixXcd v = eig.eigenvectors();
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::VectorXcd coeff = v.fullPivLu().solve((-s_inf).cast<std::complex<double>>());
  const Eigen::RowVectorXcd cv = c.cast<std::complex<double>>() * v;
  std::vector<double> y(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    std::complex<double> sum = 0;
    for (Eigen::Index i = 0; i < dim; ++i)
      sum += cv(i) * coeff(i) * std::pow(lambda(i), static_cast<double>(k));
    y[k] = (c * s_inf)(0) + sum.real();
  }
  return y;
}

Settings tight_plant(Settings s) {
  s.push_back({"integrator.method", std::string("bdf")});
  s.push_back({"integrator.rtol", 1e-11});
  s.push_back({"integrator.atol", 1e-13});
  s.push_back({"reference.step_time", 0.0});  // r = 1 from the first tick
  return s;
}

TEST(PidStepResponse, PiOnFirstOrderProcessMatchesTheSampledDataSolution) {
  const double K = 2.0, tau = 0.5, h = 0.01, kp = 1.5, ki = 2.0;
  lti_process::LtiProcess plant(make_parameters(lti_process::LtiProcess::schema(),
                                                tight_plant({{"preset.name", std::string("lag")},
                                                             {"preset.order", std::int64_t{1}},
                                                             {"preset.gain", K},
                                                             {"preset.time_constant", tau},
                                                             {"control_period", h}})));
  PidController pid(make_parameters(PidController::schema(), {{"kp", kp}, {"ki", ki}}));
  const auto samples = run_closed_loop(plant, pid, 500);
  ASSERT_EQ(samples.size(), 500u);

  // s = [y, I]: y+ = a y + b (kp (r - y) + I), I+ = I + h ki (r - y).
  const double a = std::exp(-h / tau), b = K * (1 - a);
  Eigen::MatrixXd m(2, 2);
  m << a - b * kp, b, -h * ki, 1.0;
  Eigen::VectorXd n_r(2);
  n_r << b * kp, h * ki;
  Eigen::RowVectorXd c(2);
  c << 1.0, 0.0;
  const auto expected = modal_response(m, n_r, c, samples.size());
  double worst = 0;
  for (std::size_t k = 0; k < samples.size(); ++k)
    worst = std::max(worst, std::abs(samples[k].q[0] - expected[k]));
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(expected.back(), 1.0, 1e-3);  // integral action: no steady-state error
  std::printf("first-order PI: max |y - y_exact| = %.3g\n", worst);
}

TEST(PidStepResponse, FilteredPidOnSecondOrderProcessMatchesTheSampledDataSolution) {
  // 1/((s+1)(s+2)) = 1/(s+1) - 1/(s+2): two modes with exact ZOH steps.
  const double h = 0.01, kp = 4.0, ki = 3.0, kd = 0.5, tf = 0.05;
  lti_process::LtiProcess plant(make_parameters(
      lti_process::LtiProcess::schema(), tight_plant({{"preset.name", std::string("none")},
                                                      {"num", std::vector<double>{1.0}},
                                                      {"den", std::vector<double>{1.0, 3.0, 2.0}},
                                                      {"control_period", h}})));
  PidController pid(
      make_parameters(PidController::schema(), {{"kp", kp},
                                                {"ki", ki},
                                                {"kd", kd},
                                                {"derivative.time_constant", tf},
                                                {"derivative.on", std::string("measurement")}}));
  const auto samples = run_closed_loop(plant, pid, 800);
  ASSERT_EQ(samples.size(), 800u);

  // s = [x1, x2, I, f, y_prev], y = x1 - x2; f_k = al f - be (y - y_prev), be = (1 - al)/h;
  // u = kp (r - y) + I + kd f_k.
  const double a1 = std::exp(-h), b1 = 1 - a1, a2 = std::exp(-2 * h), b2 = (1 - a2) / 2;
  const double al = tf / (tf + h), be = (1 - al) / h;
  Eigen::RowVectorXd y_row(5), f_row(5), u_row(5);
  y_row << 1, -1, 0, 0, 0;
  f_row << -be, be, 0, al, be;
  u_row = -kp * y_row + kd * f_row;
  u_row(2) += 1.0;
  const double u_r = kp;  // u's dependence on r
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(5, 5);
  Eigen::VectorXd n_r = Eigen::VectorXd::Zero(5);
  m.row(0) = b1 * u_row;
  m(0, 0) += a1;
  n_r(0) = b1 * u_r;
  m.row(1) = b2 * u_row;
  m(1, 1) += a2;
  n_r(1) = b2 * u_r;
  m.row(2) = -h * ki * y_row;
  m(2, 2) += 1.0;
  n_r(2) = h * ki;
  m.row(3) = f_row;
  m.row(4) = y_row;
  const auto expected = modal_response(m, n_r, y_row, samples.size());
  double worst = 0;
  for (std::size_t k = 0; k < samples.size(); ++k)
    worst = std::max(worst, std::abs(samples[k].q[0] - expected[k]));
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(expected.back(), 1.0, 1e-3);
  std::printf("second-order PID: max |y - y_exact| = %.3g\n", worst);
}

TEST(PidAntiWindup, BackCalculationReducesOvershootUnderSaturation) {
  // 1/(1+s)^2 with the actuator at 1.5 (the steady effort is 1) and an aggressive PI.
  auto overshoot = [](const char* method) {
    lti_process::LtiProcess plant(make_parameters(
        lti_process::LtiProcess::schema(), {{"preset.name", std::string("lag")},
                                            {"preset.order", std::int64_t{2}},
                                            {"actuator.limit", 1.5},
                                            {"reference.step_time", 0.0},
                                            {"integrator.method", std::string("exact_zoh")}}));
    PidController pid(
        make_parameters(PidController::schema(),
                        {{"kp", 2.0}, {"ki", 3.0}, {"antiwindup.method", std::string(method)}}));
    const auto samples = run_closed_loop(plant, pid, 4000);
    double peak = 0, saturated = 0;
    for (const auto& s : samples) {
      peak = std::max(peak, s.q[0]);
      saturated += std::abs(s.effort[0]) >= 1.5 ? 1 : 0;
    }
    EXPECT_GT(saturated, 10) << method << ": the test needs saturation";
    EXPECT_NEAR(samples.back().q[0], 1.0, 1e-3) << method;
    return peak - 1.0;
  };
  const double none = overshoot("none");
  const double clamping = overshoot("clamping");
  const double back = overshoot("back_calculation");
  std::printf("overshoot: none %.4f, clamping %.4f, back_calculation %.4f\n", none, clamping, back);
  EXPECT_GT(none, 0.2);
  EXPECT_LT(back, 0.5 * none);
  EXPECT_LT(clamping, none);
}

}  // namespace
}  // namespace simtune::pid
