/*
 * hostile_classes.h - harsh but valid inputs of a muscle driven by its
 * muscle-tendon length (a limb's sensors and reflexes beyond the
 * benchmark's classes, bench_classes.h): what tests/unit/test_tick_hostile.c
 * asserts on and tools/bench/hostile.c measures, tick by tick at 1 kHz.
 * The generator is caller-owned: one per run.
 */
#ifndef HOSTILE_CLASSES_H
#define HOSTILE_CLASSES_H

#include <stdint.h>

typedef enum {
    HOSTILE_GAIT_NOISE,   /* +-5 % at 1 Hz, 0.5 % peak-to-peak noise; excitation
                             0.5 +- 0.4, 0.1 noise */
    HOSTILE_STEPS,        /* the length stepped by 2 % every 0.1 s, excitation 1 / 0.1 */
    HOSTILE_STRETCH,      /* stretched 10 % in 10 ms at full excitation */
    HOSTILE_RANDOM,       /* length within +-1.5 % and excitation at random every tick */
    HOSTILE_SHORTEN,      /* shortened 20 % in 20 ms at full excitation, then held */
    HOSTILE_STRETCH_RELAX, /* stretched 8 % in 5 ms, excitation off at 1 s */
    HOSTILE_JUMPS,        /* length within +-5 % and excitation at random every tick */
    HOSTILE_STEP20,       /* the length stepped in one tick to 0.8, 1.2 and back to
                             1 of its rest length, 0.3 s each; excitation 0.3 / 1 */
    HOSTILE_CLASSES
} hostile_class;

typedef struct {
    int cls;
    uint32_t seed;
} hostile_gen;

/* The class's name ("gait+noise", ...). */
const char *hostile_class_name(int cls);

/* A generator for class cls (its own seed: the same inputs every run). */
void hostile_start(hostile_gen *g, int cls);

/* The inputs of tick k (t = k ms) for a muscle of rest length l0 (mm):
 * *len its muscle-tendon length (mm), *x its excitation in [0, 1]. */
void hostile_input(hostile_gen *g, int k, float l0, float *len, float *x);

#endif /* HOSTILE_CLASSES_H */
