/*
 * hostile_classes.c - the hostile length classes (hostile_classes.h).
 */
#include "hostile_classes.h"

#include <math.h>

static const char *const hostile_names[HOSTILE_CLASSES] = {
    "gait+noise", "steps-2%", "stretch-10ms", "random-1.5%",
    "shorten-20ms", "stretch-relax", "jumps-5%", "steps-20%"};

const char *hostile_class_name(int cls)
{
    return cls >= 0 && cls < HOSTILE_CLASSES ? hostile_names[cls] : "?";
}

void hostile_start(hostile_gen *g, int cls)
{
    g->cls = cls;
    g->seed = 777u + (uint32_t)cls;
}

static float hostile_rand(hostile_gen *g) /* uniform in [0, 1) */
{
    g->seed = g->seed * 1664525u + 1013904223u;
    return (float)(g->seed >> 8) * (1.0f / 16777216.0f);
}

static float hostile_ramp(float t, float t0, float width)
{
    float x = (t - t0) / width;
    return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
}

void hostile_input(hostile_gen *g, int k, float l0, float *len, float *x)
{
    float t = (float)k * 0.001f;
    *len = l0;
    *x = 0.5f;
    switch (g->cls) {
    case HOSTILE_GAIT_NOISE:
        *len = l0 * (1.0f + 0.05f * sinf(6.2831853f * t) + 0.005f * (hostile_rand(g) - 0.5f));
        *x = 0.5f + 0.4f * cosf(6.2831853f * t) + 0.1f * (hostile_rand(g) - 0.5f);
        break;
    case HOSTILE_STEPS:
        *len = l0 * (1.0f + 0.02f * (float)((k / 100) % 3 - 1));
        *x = (k / 150) % 2 != 0 ? 1.0f : 0.1f;
        break;
    case HOSTILE_STRETCH:
        *len = l0 * (1.0f + 0.1f * hostile_ramp(t, 0.5f, 0.01f));
        *x = 1.0f;
        break;
    case HOSTILE_RANDOM:
        *len = l0 * (1.0f + 0.03f * (hostile_rand(g) - 0.5f));
        *x = hostile_rand(g);
        break;
    case HOSTILE_SHORTEN:
        *len = l0 * (1.0f - 0.2f * hostile_ramp(t, 0.5f, 0.02f));
        *x = 1.0f;
        break;
    case HOSTILE_STRETCH_RELAX:
        *len = l0 * (1.0f + 0.08f * hostile_ramp(t, 0.2f, 0.005f));
        *x = t < 1.0f ? 1.0f : 0.0f;
        break;
    case HOSTILE_STEP20:
        *len = l0 * (k < 300 ? 1.0f : (k < 600 ? 0.8f : (k < 900 ? 1.2f : 1.0f)));
        *x = (k / 450) % 2 != 0 ? 1.0f : 0.3f;
        break;
    default:
        *len = l0 * (1.0f + 0.1f * (hostile_rand(g) - 0.5f));
        *x = hostile_rand(g);
        break;
    }
    *x = *x < 0.0f ? 0.0f : (*x > 1.0f ? 1.0f : *x);
}
