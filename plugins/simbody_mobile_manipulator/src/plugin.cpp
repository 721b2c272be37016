// The simbody_mobile_manipulator plugin library: one Plant.
#include "simtune/plugin.hpp"

#include "mobile_manipulator_plant.hpp"

SIMTUNE_REGISTER_PLANT(simtune::mobile_manipulator::MobileManipulatorPlant,
                       "simbody.mobile_manipulator", "0.1.0",
                       "UR5 on a prescribed MiR100 base with BH282 hand and drill payload "
                       "(Simbody, URDF, scenario YAML, FCL clearance)");
SIMTUNE_PLUGIN_LIBRARY("simbody_mobile_manipulator");
