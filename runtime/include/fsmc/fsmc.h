/*
 * fsmc/fsmc.h - umbrella header of the controller library (fsmc): the step interface of every
 * controller (fsmc/ctrl.h), FIS, nominal model, surface, SMC, PID, estimators and the baseline
 * controllers. The host-only simulation
 * (fsmc/sim.h, library fsmc_sim) is not included: a vehicle never needs it.
 */
#ifndef FSMC_FSMC_H
#define FSMC_FSMC_H

#include "fsmc/types.h"
#include "fsmc/ctrl.h"
#include "fsmc/fis.h"
#include "fsmc/nominal.h"
#include "fsmc/surface.h"
#include "fsmc/smc.h"
#include "fsmc/pid.h"
#include "fsmc/estimators.h"
#include "fsmc/baselines.h"
#include "fsmc/thruster.h"

#endif /* FSMC_FSMC_H */
