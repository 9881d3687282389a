/*
 * fsmc/thruster.h - a thruster's measured curve: thrust from the normalised command and the supply
 * voltage (bilinear over a table), and its inverse, the allocation (docs/vehicles.md, "Thruster
 * curve"). The Python statement of the same arithmetic is fuzzysmc.vehicles.curve.ThrusterCurve;
 * the T200 table itself is data (src/fuzzysmc/vehicles/data/t200.csv), passed in by the caller
 * (fuzzysmc export-c writes it as C arrays).
 */
#ifndef FSMC_THRUSTER_H
#define FSMC_THRUSTER_H

#include "fsmc/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One thruster's table: thrust[i * n_cmd + j] (N, positive = forward = down) at command cmd[j]
 * (normalised, (PWM - 1500 us) / 400 us, strictly increasing) and supply voltage volt[i] (V,
 * strictly increasing); each row non-decreasing in the command. n_cmd = 0: no curve. */
typedef struct {
    int64_t n_cmd;
    int64_t n_volt;
    const fsmc_real_t *cmd;    /* normalised command, n_cmd values */
    const fsmc_real_t *volt;   /* V, n_volt values */
    const fsmc_real_t *thrust; /* N, n_volt * n_cmd values, row-major by voltage */
} fsmc_curve_t;

/* T(c, v): c clamped to [cmd[0], cmd[n_cmd-1]], v to [volt[0], volt[n_volt-1]]; i the voltage
 * interval (volt[i] <= v, i <= n_volt - 2), a = (v - volt[i]) / (volt[i+1] - volt[i]); j, b the
 * same for the command; t_lo = T[i][j] + b (T[i][j+1] - T[i][j]), t_hi the same on row i + 1,
 * T = t_lo + a (t_hi - t_lo). NaN in, NaN out; a null or empty curve returns c. */
fsmc_real_t fsmc_curve_thrust(const fsmc_curve_t *curve, fsmc_real_t c, fsmc_real_t v);

/* The command giving thrust f (N, one thruster) at supply voltage v: on the row at v,
 * r_j = T[i][j] + a (T[i+1][j] - T[i][j]), f clamped to [r_0, r_last]; c* the exact inverse of
 * the piecewise-linear row (f > 0: segment ending at the first j with r_j >= f; f < 0: segment
 * starting at the last j with r_j <= f); within |f| < blend (N, >= 0), c = c* |f| / blend (a
 * continuous ramp through the dead-band that never asks for more thrust than f). f = 0 gives 0. */
fsmc_real_t fsmc_curve_command(const fsmc_curve_t *curve, fsmc_real_t f, fsmc_real_t v,
                               fsmc_real_t blend);

#ifdef __cplusplus
}
#endif

#endif /* FSMC_THRUSTER_H */
