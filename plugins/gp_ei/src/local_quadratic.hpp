#pragma once
// A quadratic model of the objective around a centre, fitted to evaluated points, and its
// minimiser inside a box trust region: the local step of gp_hybrid.
//
// In scaled coordinates s = (x - centre) / radius the model is
//   m(s) = c + g's + s'Hs / 2,
// fitted by least squares to the nearest evaluated points. With fewer points than the
// (d + 1)(d + 2) / 2 coefficients a small ridge on the Hessian entries picks, among the models
// that fit, the one with the least Frobenius norm of H: the choice of Powell's NEWUOA/BOBYQA
// (M. J. D. Powell, "The BOBYQA algorithm for bound constrained optimization without
// derivatives", Cambridge DAMTP 2009/NA06), made here by regularised least squares so that with
// more points than coefficients noisy costs are smoothed rather than interpolated.
#include <Eigen/Dense>
#include <cstddef>
#include <optional>
#include <random>
#include <vector>

namespace simtune::gp_ei {

struct QuadraticStep {
  std::vector<double> x;          // proposed point, unit coordinates, inside the box and [0, 1]
  double predicted_decrease = 0;  // m(0) - m(s), in cost units
  double model_centre = 0;        // m(0)
  std::size_t fitted_points = 0;  // points used by the fit
};

// Fits the model to (points, costs) around `centre` with trust-region half-width `radius`
// (unit-cube units, max-norm) and minimises it over the box |s|_inf <= 1 intersected with the
// unit cube (multi-start bounded L-BFGS on the exact quadratic). Returns nothing when fewer than
// d + 2 points are available.
std::optional<QuadraticStep> quadratic_step(const std::vector<std::vector<double>>& points,
                                            const std::vector<double>& costs,
                                            const std::vector<double>& centre, double radius,
                                            std::mt19937_64& rng);

// The 2d points of BOBYQA's initial interpolation set around `centre`: centre + radius e_i for
// i = 1..d, then centre - radius e_i; where one of them would leave [0, 1], both go to the other
// side (radius and 2 radius), as in BOBYQA. With the centre, these 2d + 1 points determine the
// gradient and the diagonal of the Hessian of a quadratic, whatever else is known.
std::vector<std::vector<double>> coordinate_design(const std::vector<double>& centre,
                                                   double radius);

// A point of the trust region (box of half-width `radius` around `centre`, inside [0, 1]^d)
// far from every evaluated point: best of random candidates by distance to the nearest one. It
// improves the geometry of the next fit when the model step would repeat a known point.
std::vector<double> geometry_point(const std::vector<std::vector<double>>& points,
                                   const std::vector<double>& centre, double radius,
                                   std::mt19937_64& rng);

}  // namespace simtune::gp_ei
