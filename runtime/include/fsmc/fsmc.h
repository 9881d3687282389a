/*
 * fsmc/fsmc.h - umbrella header of the controller library (fsmc). The host-only simulation
 * (fsmc/sim.h, library fsmc_sim) is not included: a vehicle never needs it.
 */
#ifndef FSMC_FSMC_H
#define FSMC_FSMC_H

#include "fsmc/types.h"
#include "fsmc/fis.h"
#include "fsmc/surface.h"
#include "fsmc/smc.h"
#include "fsmc/pid.h"

#endif /* FSMC_FSMC_H */
