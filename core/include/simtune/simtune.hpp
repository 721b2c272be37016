#pragma once
// Everything a plugin needs.
#include "simtune/controller.hpp"
#include "simtune/error.hpp"
#include "simtune/input.hpp"
#include "simtune/log.hpp"
#include "simtune/objective.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"
#include "simtune/plugin.hpp"
#include "simtune/signals.hpp"
#include "simtune/trace.hpp"
#include "simtune/version.hpp"
