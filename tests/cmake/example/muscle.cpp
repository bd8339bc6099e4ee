// A C++ translation unit of the example: the public headers and the
// generated model header included from C++, the tick API called, so the
// link fails if any of them lacks extern "C".
#include "appendix_b_model.h"
#include "dmm.h"
#include "dmm_tick.h"

static float state[APPENDIX_B_STATE_LEN], work[APPENDIX_B_WORK_LEN];
static uint16_t index_[APPENDIX_B_INDEX_LEN];
static dmm_tick muscle;

extern "C" float example_run(unsigned ticks);

float example_run(unsigned ticks)
{
    dmm_storage mem = DMM_STORAGE(state, work, index_);
    if (dmm_tick_init(&muscle, &appendix_b_model, &appendix_b_config, &mem) != DMM_OK) {
        return -1.0f;
    }
    for (unsigned k = 1; k <= ticks; k++) {
        /* the generated schedule: the activations the CLI gives */
        if (dmm_tick_step(&muscle, dmm_run_activation(&appendix_b_schedule, k)) != DMM_OK) {
            return -2.0f;
        }
    }
    return dmm_tick_output(&muscle)->muscle_force;
}
