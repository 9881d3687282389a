/*
 * nominal.c - the nominal heave model's check and force (fsmc/nominal.h).
 */
#include "fsmc/nominal.h"

fsmc_status_t fsmc_model_check(const fsmc_model_t *model)
{
    if (model == 0) {
        return FSMC_ERR_NULL;
    }
    if (!isfinite(model->m_hat) || !(model->m_hat > FSMC_R(0.0)) || !isfinite(model->c_hat) ||
        !(model->c_hat >= FSMC_R(0.0)) || !isfinite(model->d_hat) ||
        !isfinite(model->d_l_hat) || !(model->d_l_hat >= FSMC_R(0.0)) ||
        !isfinite(model->net_weight_hat)) {
        return FSMC_ERR_CONFIG;
    }
    return FSMC_OK;
}

fsmc_real_t fsmc_model_force(const fsmc_model_t *model, fsmc_real_t w)
{
    fsmc_real_t f = model->c_hat * w * FSMC_FABS(w); /* N */
    if (model->d_l_hat != FSMC_R(0.0)) {
        f = f + model->d_l_hat * w;
    }
    if (model->net_weight_hat != FSMC_R(0.0)) {
        f = f - model->net_weight_hat;
    }
    return f;
}
