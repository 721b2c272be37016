// The objectives plugin library: registrations live here, in the MODULE itself, because static
// registrars inside a static library would be dropped by the linker when nothing references them.
#include "simtune/plugin.hpp"

#include "integral_error_cost.hpp"
#include "quadratic_cost.hpp"

using simtune::objectives::IaeCost;
using simtune::objectives::IseCost;
using simtune::objectives::ItaeCost;
using simtune::objectives::QuadraticCost;

SIMTUNE_REGISTER_OBJECTIVE(QuadraticCost, "quadratic_cost", "1.0.0",
                           "The study's J = sum_k p (q - q_ref)^2 + q u^2 over N+1 even samples");
SIMTUNE_REGISTER_OBJECTIVE(IaeCost, "iae_cost", "1.0.0",
                           "Weighted sum of the joints' integral absolute errors");
SIMTUNE_REGISTER_OBJECTIVE(IseCost, "ise_cost", "1.0.0",
                           "Weighted sum of the joints' integral squared errors");
SIMTUNE_REGISTER_OBJECTIVE(ItaeCost, "itae_cost", "1.0.0",
                           "Weighted sum of the joints' integral time-weighted absolute errors");
SIMTUNE_PLUGIN_LIBRARY("objectives");
