#pragma once
// Expected improvement for minimisation and its numerically stable logarithm.
//
// EI(x) = sigma * h(u), h(u) = phi(u) + u * Phi(u), u = (f* - mu - xi) / sigma (BoTorch
// analytic.py). log h(u) follows Ament et al., "Unexpected Improvements to Expected Improvement for
// Bayesian Optimization", NeurIPS 2023 (BoTorch logei.py), in an erfc-only form (docs/sources.md,
// GP expected improvement): exact for u > -1, phi(u) * (1 - |u| Phi(u)/phi(u)) via log1mexp for -25
// < u <= -1, and the Mills-ratio asymptotic series below. It stays finite and strictly increasing
// for every finite u, where the naive form underflows to 0 (and its gradient with it) below u ~
// -38.
namespace simtune::gp_ei {

double log_normal_pdf(double u);  // log phi(u)
double log_normal_cdf(double u);  // log Phi(u), accurate far in both tails
double log1mexp(double x);        // log(1 - exp(x)) for x < 0 (Maechler 2012)
double log_h(double u);           // log(phi(u) + u Phi(u))
double d_log_h(double u);         // d/du log h(u) = Phi(u) / h(u)
double inverse_mills(double u);   // phi(u) / Phi(u), d/du log Phi(u)

// Naive forms, for tests and for readers.
double naive_h(double u);
double naive_expected_improvement(double mean, double sigma, double incumbent, double xi);

}  // namespace simtune::gp_ei
