/*
 * fsmc/types.h - numeric type, status codes and math shims of the fsmc runtime.
 *
 * fsmc_real_t is double unless FSMC_USE_FLOAT is defined (CMake option FSMC_USE_FLOAT, which
 * propagates the definition to every consumer of the fsmc target). Every struct of the public API
 * is laid out from fsmc_real_t, int32_t, int64_t and int8_t only, so that the same layout can be
 * described by ctypes / numpy structured dtypes.
 */
#ifndef FSMC_TYPES_H
#define FSMC_TYPES_H

#include <math.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef FSMC_USE_FLOAT
typedef float fsmc_real_t;
#define FSMC_R(x) (x##f) /* literal of type fsmc_real_t */
#define FSMC_SIN sinf
#define FSMC_COS cosf
#define FSMC_EXP expf
#define FSMC_TANH tanhf
#define FSMC_FABS fabsf
#define FSMC_SQRT sqrtf
#else
typedef double fsmc_real_t;
#define FSMC_R(x) (x)
#define FSMC_SIN sin
#define FSMC_COS cos
#define FSMC_EXP exp
#define FSMC_TANH tanh
#define FSMC_FABS fabs
#define FSMC_SQRT sqrt
#endif

/* 2*pi exactly as numpy's 2 * np.pi (pi doubled is exact in binary floating point). */
#define FSMC_TWO_PI FSMC_R(6.283185307179586)

/* Return codes of every fallible fsmc function. */
typedef enum {
    FSMC_OK = 0,            /* success */
    FSMC_ERR_NULL = 1,      /* a required pointer argument is NULL */
    FSMC_ERR_CONFIG = 2,    /* a configuration value is out of range (see the function's doc) */
    FSMC_ERR_NONFINITE = 3, /* a NaN/Inf input was rejected; the output is the safe value */
    FSMC_ERR_SIZE = 4       /* an array length / count argument is out of range */
} fsmc_status_t;

#ifdef __cplusplus
}
#endif

#endif /* FSMC_TYPES_H */
