/* ActiveArm speed from C (issue 6, benchmarks 2, 4 and 5), in one run:
 *
 *  - the FMU binary loaded with dlopen, stepped with fmi2DoStep through the
 *    fast flexion (target 0.2 -> 1.8 rad at t = 0.1 s, back to 0.2 rad once
 *    the elbow is within 0.05 rad of 1.8 rad, decided between DoSteps) at
 *    communication steps of 1 ms, 0.1 ms and 10 ms;
 *  - accuracy: the elbow angle error of the default settings against a
 *    reference run with 100x smaller internal steps;
 *  - MuJoCo (libmujoco from the PyPI wheel) on the MJCF model of the same
 *    arm written by benches/simulation.rs, with the same PID controller in
 *    mjcb_control and its states integrated by MuJoCo's RK4: the cost per
 *    step at RK4 and 1 ms, and the step it needs for the same error.
 *
 * Every figure is the best of REPEATS runs, wall clock (CLOCK_MONOTONIC) and
 * thread CPU time each (the CPU time is the steadier when the machine is shared).
 * Usage: bench LIB GUID MJCF MJCF_FRICTIONLESS VR...  (VRs in the order of
 * VR_NAMES; scripts/bench.sh builds and runs this). With BENCH_PROFILE=s set,
 * only s simulated seconds of the FMU at the defaults (for callgrind, perf). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"
#include <mujoco/mujoco.h>

#define REPEATS 5
#define SPEED_TIME 10.0   /* s simulated per speed run */
#define ACCURACY_TIME 2.0 /* s: the flexion, the return and settling */
#define SAMPLE 1e-3       /* s: communication / comparison step of the accuracy runs */
#define TOLERANCE 1e-5    /* rad: the accuracy target of issue 6 */

enum { TARGET, ANGLE, SOLVER_STEP, E_KP, E_KI, E_KD, F_KP, F_KI, F_KD, FILTER_TIME, N_VR };
static const char *VR_NAMES[N_VR] = {
    "elbow.target", "elbow.angle", "solver.step_size", "pid.elbow.kp", "pid.elbow.ki",
    "pid.elbow.kd", "pid.forearm.kp", "pid.forearm.ki", "pid.forearm.kd",
    "pid.derivative_filter_time"};
static fmi2ValueReference vr[N_VR];

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* CPU time of this thread: less disturbed than the wall clock when other
 * processes share the machine (printed beside it). */
static double cpu_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* ---------------------------------------------------------------- scenario */

typedef struct {
    int returned;
    double switch_time; /* when the target went back to 0.2 rad */
} Scenario;

static double scenario_target(Scenario *s, double t, double angle) {
    if (t < 0.1 - 1e-12 || s->returned) return 0.2;
    if (fabs(angle - 1.8) <= 0.05) {
        s->returned = 1;
        s->switch_time = t;
        return 0.2;
    }
    return 1.8;
}

/* --------------------------------------------------------------------- FMU */

static struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization;
    fmi2ExitInitializationModeTYPE *exit_initialization;
    fmi2TerminateTYPE *terminate;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
    fmi2DoStepTYPE *do_step;
} fmi;
static const char *guid;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    if (status < fmi2Warning) return;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "%s [%s]: ", name, category);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "bench: %s not exported\n", name);
        exit(1);
    }
    return f;
}

static void load_fmu(const char *path) {
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "bench: %s\n", dlerror());
        exit(1);
    }
    fmi.instantiate = symbol(lib, "fmi2Instantiate");
    fmi.free_instance = symbol(lib, "fmi2FreeInstance");
    fmi.setup_experiment = symbol(lib, "fmi2SetupExperiment");
    fmi.enter_initialization = symbol(lib, "fmi2EnterInitializationMode");
    fmi.exit_initialization = symbol(lib, "fmi2ExitInitializationMode");
    fmi.terminate = symbol(lib, "fmi2Terminate");
    fmi.get_real = symbol(lib, "fmi2GetReal");
    fmi.set_real = symbol(lib, "fmi2SetReal");
    fmi.do_step = symbol(lib, "fmi2DoStep");
}

static void check(fmi2Status status, const char *what) {
    if (status != fmi2OK) {
        fprintf(stderr, "bench: %s returned %d\n", what, (int)status);
        exit(1);
    }
}

static fmi2Component new_instance(double solver_step) {
    static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c =
        fmi.instantiate("bench", fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "bench: fmi2Instantiate failed\n");
        exit(1);
    }
    check(fmi.setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    if (solver_step > 0) check(fmi.set_real(c, &vr[SOLVER_STEP], 1, &solver_step), "set step");
    check(fmi.enter_initialization(c), "fmi2EnterInitializationMode");
    check(fmi.exit_initialization(c), "fmi2ExitInitializationMode");
    return c;
}

typedef struct {
    double wall;         /* s in the stepping loop (GetReal + SetReal + DoStep) */
    double do_step_wall; /* s inside fmi2DoStep alone */
    double cpu;          /* thread CPU s in the stepping loop */
    long steps;
    double switch_time;
} Run;

/* Each figure's best (least disturbed) value over the repeats, separately. */
static void keep_best(Run *best, Run run) {
    best->wall = fmin(best->wall, run.wall);
    best->do_step_wall = fmin(best->do_step_wall, run.do_step_wall);
    best->cpu = fmin(best->cpu, run.cpu);
    best->steps = run.steps;
    best->switch_time = run.switch_time;
}

/* The fast flexion over [0, duration] at communication step h; solver_step
 * 0 keeps the default. With `angles`, records the elbow angle every SAMPLE. */
static Run run_fmu(double h, double duration, double solver_step, double *angles) {
    fmi2Component c = new_instance(solver_step);
    Scenario scenario = {0, NAN};
    long steps = lround(duration / h), every = lround(SAMPLE / h);
    double in_step = 0.0, start = now(), cpu = cpu_now();
    for (long k = 0; k < steps; k++) {
        double t = k * h, angle, target;
        check(fmi.get_real(c, &vr[ANGLE], 1, &angle), "fmi2GetReal");
        if (angles && k % every == 0) angles[k / every] = angle;
        target = scenario_target(&scenario, t, angle);
        check(fmi.set_real(c, &vr[TARGET], 1, &target), "fmi2SetReal");
        double t0 = now();
        check(fmi.do_step(c, t, h, fmi2True), "fmi2DoStep");
        in_step += now() - t0;
    }
    Run run = {now() - start, in_step, cpu_now() - cpu, steps, scenario.switch_time};
    fmi.terminate(c);
    fmi.free_instance(c);
    return run;
}

static Run best_fmu(double h, double duration, double solver_step) {
    Run best = {INFINITY, INFINITY, INFINITY, 0, NAN};
    for (int r = 0; r < REPEATS; r++) keep_best(&best, run_fmu(h, duration, solver_step, NULL));
    return best;
}

static double get_start(int which) {
    fmi2Component c = new_instance(0);
    double value;
    check(fmi.get_real(c, &vr[which], 1, &value), "fmi2GetReal");
    fmi.free_instance(c);
    return value;
}

static double worst_time; /* s: where the last max_difference was found */

static double max_difference(const double *a, const double *b, long n) {
    double worst = 0.0;
    for (long i = 0; i < n; i++) {
        if (fabs(a[i] - b[i]) > worst) {
            worst = fabs(a[i] - b[i]);
            worst_time = i * SAMPLE;
        }
    }
    return worst;
}

/* ------------------------------------------------------------------ MuJoCo */

/* The same controller as ActiveArm's `paper` mode (src/model/controller):
 * one PID per DOF on the clamped target minus the angle, derivative
 * filtered, continuous conditional-integration anti-windup, outputs split
 * over the muscles by role. Its four states are the activations of four
 * integrator actuators, so MuJoCo's RK4 integrates them with the joints. */
#define MUSCLES 9
static const double ROLE[MUSCLES][2] = {{1, -1}, {1, -1}, {-1, 0}, {-1, 0}, {-1, 0},
                                        {1, 0},  {1, 0},  {1, 1},  {0, -1}};
static struct {
    double kp[2], ki[2], kd[2], filter_time;
    double target[2];
    long calls;
} pid;

typedef struct {
    double output, integral_rate, filter_rate;
} PidOut;

static PidOut pid_eval(int dof, double error, double integral, double filtered) {
    double derivative = (error - filtered) / pid.filter_time;
    double raw = pid.kp[dof] * error + pid.ki[dof] * integral + pid.kd[dof] * derivative;
    double saturation = fmin(fmax((fabs(raw) - 1.0) / 0.1, 0.0), 1.0);
    PidOut out = {fmin(fmax(raw, -1.0), 1.0), error, derivative};
    if (error * raw > 0.0) out.integral_rate = error * (1.0 - saturation);
    return out;
}

static void control(const mjModel *m, mjData *d) {
    pid.calls++;
    const double *act = d->act + m->actuator_actadr[MUSCLES];
    double elbow_target = fmin(fmax(pid.target[0], 0.0), 2.5);
    double forearm_target = fmin(fmax(pid.target[1], -1.4), 1.4);
    PidOut e = pid_eval(0, elbow_target - d->qpos[0], act[0], act[1]);
    PidOut f = pid_eval(1, forearm_target - d->qpos[1], act[2], act[3]);
    for (int i = 0; i < MUSCLES; i++) {
        double x = ROLE[i][0] * e.output + ROLE[i][1] * f.output;
        d->ctrl[i] = fmin(fmax(x, 0.0), 1.0);
    }
    d->ctrl[MUSCLES + 0] = e.integral_rate;
    d->ctrl[MUSCLES + 1] = e.filter_rate;
    d->ctrl[MUSCLES + 2] = f.integral_rate;
    d->ctrl[MUSCLES + 3] = f.filter_rate;
}

/* The fast flexion in MuJoCo at RK4 step h (<= 1 ms, dividing it), the
 * target decided every 1 ms as for the FMU. */
static Run run_mujoco(mjModel *m, mjData *d, double h, double duration, double *angles) {
    m->opt.timestep = h;
    mj_resetData(m, d);
    d->qpos[0] = 0.2;
    pid.target[0] = 0.2;
    pid.target[1] = 0.0;
    mj_forward(m, d);
    Scenario scenario = {0, NAN};
    long samples = lround(duration / SAMPLE), per = lround(SAMPLE / h);
    double start = now(), cpu = cpu_now();
    for (long k = 0; k < samples; k++) {
        if (angles) angles[k] = d->qpos[0];
        pid.target[0] = scenario_target(&scenario, k * SAMPLE, d->qpos[0]);
        for (long i = 0; i < per; i++) mj_step(m, d);
    }
    double wall = now() - start;
    Run run = {wall, wall, cpu_now() - cpu, samples * per, scenario.switch_time};
    return run;
}

static Run best_mujoco(mjModel *m, mjData *d, double h, double duration) {
    Run best = {INFINITY, INFINITY, INFINITY, 0, NAN};
    for (int r = 0; r < REPEATS; r++) keep_best(&best, run_mujoco(m, d, h, duration, NULL));
    return best;
}

/* ------------------------------------------------------------------ report */

static void print_fmu(const char *label, Run r, double duration) {
    printf("  %-34s %6.0f simulated s per wall s (%6.0f per CPU s), %7.0f ns per fmi2DoStep, "
           "%7.0f ns per communication step with GetReal/SetReal\n",
           label, duration / r.wall, duration / r.cpu, 1e9 * r.do_step_wall / r.steps,
           1e9 * r.wall / r.steps);
}

typedef struct {
    Run per_step;          /* RK4 at 1 ms, 10 s */
    double step_needed;    /* the largest candidate step meeting TOLERANCE, or NAN */
    double error;          /* its error */
    Run end_to_end;        /* 10 s at step_needed */
} MujocoResult;

/* Speed and accuracy of one MJCF variant. `run`, `ref`: buffers of n samples. */
static MujocoResult mujoco_section(const char *path, const char *label, double *run, double *ref,
                                   long n) {
    char error[1000] = "";
    mjModel *m = mj_loadXML(path, NULL, error, sizeof error);
    if (!m) {
        fprintf(stderr, "bench: MuJoCo cannot load %s: %s\n", path, error);
        exit(1);
    }
    mjData *d = mj_makeData(m);
    MujocoResult result = {.step_needed = NAN, .error = NAN};
    printf("\n== MuJoCo %s, %s (%s), same controller, fast flexion %.0f s, best of %d\n",
           mj_versionString(), label, path, SPEED_TIME, REPEATS);
    pid.calls = 0;
    result.per_step = best_mujoco(m, d, 1e-3, SPEED_TIME);
    Run r = result.per_step;
    printf("  RK4, timestep 1 ms: %6.0f simulated s per wall s (%6.0f per CPU s), %7.0f ns per "
           "mj_step (%.1f control calls per step)\n",
           SPEED_TIME / r.wall, SPEED_TIME / r.cpu, 1e9 * r.wall / r.steps,
           (double)pid.calls / (REPEATS * r.steps));
    /* The step for the accuracy target, each against its own 100x finer reference. */
    static const double candidates[] = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5};
    size_t count = sizeof candidates / sizeof *candidates;
    for (size_t i = 0; i < count; i++) {
        double h = candidates[i];
        Run r1 = run_mujoco(m, d, h, ACCURACY_TIME, run);
        Run r2 = run_mujoco(m, d, h / 100, ACCURACY_TIME, ref);
        double e = max_difference(run, ref, n);
        printf("  RK4, timestep %7.4g ms: max |error| %.3g rad at t = %.3f s vs %.4g ms "
               "(switch back %.3f/%.3f s)\n",
               h * 1e3, e, worst_time, h * 10, r1.switch_time, r2.switch_time);
        if (e <= TOLERANCE) {
            result.step_needed = h;
            result.error = e;
            break;
        }
    }
    if (isnan(result.step_needed)) {
        printf("  %.0e rad not reached at timestep >= %.4g ms\n", TOLERANCE,
               candidates[count - 1] * 1e3);
    } else {
        result.end_to_end = best_mujoco(m, d, result.step_needed, SPEED_TIME);
        r = result.end_to_end;
        printf("  RK4, timestep %.4g ms: %6.0f simulated s per wall s (%6.0f per CPU s)\n",
               result.step_needed * 1e3, SPEED_TIME / r.wall, SPEED_TIME / r.cpu);
    }
    run_mujoco(m, d, result.step_needed > 0 ? result.step_needed / 100 : 1e-5, ACCURACY_TIME, run);
    run_fmu(SAMPLE, ACCURACY_TIME, 1e-5, ref);
    printf("  (MuJoCo vs ActiveArm, both at fine steps: max elbow difference %.3g rad at t = %.3f s;"
           " the models are comparable, not identical)\n",
           max_difference(run, ref, n), worst_time);
    mj_deleteData(d);
    mj_deleteModel(m);
    return result;
}

static void print_ratios(const char *label, MujocoResult mj, Run fmu_rk4_1ms, Run fmu_default,
                         double fmu_error, Run fmu_accurate, double fmu_step_needed) {
    double aa = fmu_rk4_1ms.do_step_wall / fmu_rk4_1ms.steps, aa_cpu = fmu_rk4_1ms.cpu / fmu_rk4_1ms.steps;
    double mj_wall = mj.per_step.wall / mj.per_step.steps, mj_cpu = mj.per_step.cpu / mj.per_step.steps;
    printf("  vs MuJoCo %s:\n", label);
    printf("    per step, RK4 at 1 ms: ActiveArm fmi2DoStep %.0f ns / mj_step %.0f ns = %.3f wall "
           "(%.3f CPU) (target <= 0.3)\n",
           aa * 1e9, mj_wall * 1e9, aa / mj_wall, aa_cpu / mj_cpu);
    if (isnan(mj.step_needed)) {
        printf("    end to end: MuJoCo did not reach %.0e rad; no ratio\n", TOLERANCE);
    } else {
        printf("    end to end, MuJoCo at %.4g ms (error %.2g rad): %.0f simulated s/s (%.0f per CPU s)\n",
               mj.step_needed * 1e3, mj.error, SPEED_TIME / mj.end_to_end.wall,
               SPEED_TIME / mj.end_to_end.cpu);
        printf("      ActiveArm default (error %.2g rad%s): %.0f simulated s/s: ratio %.2f wall "
               "(%.2f CPU) (target >= 5)\n",
               fmu_error, fmu_error <= TOLERANCE ? "" : ", misses 1e-5", SPEED_TIME / fmu_default.wall,
               mj.end_to_end.wall / fmu_default.wall, mj.end_to_end.cpu / fmu_default.cpu);
        if (fmu_error > TOLERANCE && !isnan(fmu_step_needed))
            printf("      ActiveArm at solver.step_size %.4g ms (meets 1e-5): %.0f simulated s/s: ratio "
                   "%.2f wall (%.2f CPU) (target >= 5)\n",
                   fmu_step_needed * 1e3, SPEED_TIME / fmu_accurate.wall,
                   mj.end_to_end.wall / fmu_accurate.wall, mj.end_to_end.cpu / fmu_accurate.cpu);
    }
}

int main(int argc, char **argv) {
    if (argc != 5 + N_VR) {
        fprintf(stderr, "usage: %s LIB GUID MJCF MJCF_FRICTIONLESS", argv[0]);
        for (int i = 0; i < N_VR; i++) fprintf(stderr, " VR(%s)", VR_NAMES[i]);
        fputc('\n', stderr);
        return 2;
    }
    setvbuf(stdout, NULL, _IOLBF, 0); /* progress when piped */
    guid = argv[2];
    for (int i = 0; i < N_VR; i++) vr[i] = (fmi2ValueReference)strtoul(argv[5 + i], NULL, 10);
    load_fmu(argv[1]);
    double default_step = get_start(SOLVER_STEP);
    if (getenv("BENCH_PROFILE")) {
        /* For callgrind/perf: BENCH_PROFILE seconds (at least 1) of the fast
         * flexion at the default settings. */
        Run r = run_fmu(1e-3, fmax(1.0, atof(getenv("BENCH_PROFILE"))), 0, NULL);
        printf("profile run: %ld DoSteps, %.3f s wall\n", r.steps, r.wall);
        return 0;
    }

    printf("== C benchmark: fmi2DoStep through dlopen(%s), fast flexion, %.0f s, best of %d\n",
           argv[1], SPEED_TIME, REPEATS);
    printf("  default solver.step_size %.6g s\n", default_step);
    Run fmu_1ms = best_fmu(1e-3, SPEED_TIME, 0);
    print_fmu("communication step 1 ms:", fmu_1ms, SPEED_TIME);
    print_fmu("communication step 0.1 ms:", best_fmu(1e-4, SPEED_TIME, 0), SPEED_TIME);
    print_fmu("communication step 10 ms:", best_fmu(1e-2, SPEED_TIME, 0), SPEED_TIME);
    Run fmu_rk4_1ms = best_fmu(1e-3, SPEED_TIME, 1e-3);
    print_fmu("solver.step_size 1 ms, comm. 1 ms:", fmu_rk4_1ms, SPEED_TIME);

    long n = lround(ACCURACY_TIME / SAMPLE);
    double *run = malloc(n * sizeof *run), *ref = malloc(n * sizeof *ref);
    printf("\n== Accuracy (elbow angle every %.0f ms over the first %.0f s of the fast flexion, "
           "1 ms communication steps)\n", SAMPLE * 1e3, ACCURACY_TIME);
    static const double factors[] = {4.0, 2.0, 1.0, 0.5}; /* solver.step_size >= 1 us */
    double fmu_error = NAN, fmu_step_needed = NAN;
    for (size_t i = 0; i < sizeof factors / sizeof *factors; i++) {
        double h = default_step * factors[i];
        Run a = run_fmu(SAMPLE, ACCURACY_TIME, h, run);
        Run b = run_fmu(SAMPLE, ACCURACY_TIME, h / 100, ref);
        double e = max_difference(run, ref, n);
        if (factors[i] == 1.0) fmu_error = e;
        if (e <= TOLERANCE && isnan(fmu_step_needed)) fmu_step_needed = h;
        printf("  ActiveArm solver.step_size %-9.4g s vs %-9.4g s: max |error| %.3g rad at t = %.3f s "
               "(switch back %.3f/%.3f s)%s\n",
               h, h / 100, e, worst_time, a.switch_time, b.switch_time,
               factors[i] == 1.0 ? "  <- default" : "");
    }
    printf("  ActiveArm default settings: max error %.3g rad (target <= %.0e): %s\n", fmu_error,
           TOLERANCE, fmu_error <= TOLERANCE ? "met" : "NOT met");
    /* End to end at the accuracy target: the default if it meets it, else the
     * largest solver.step_size of the sweep that does. */
    Run fmu_accurate = fmu_1ms;
    if (fmu_error > TOLERANCE && !isnan(fmu_step_needed)) {
        fmu_accurate = best_fmu(1e-3, SPEED_TIME, fmu_step_needed);
        print_fmu("solver.step_size for 1e-5 rad:", fmu_accurate, SPEED_TIME);
        printf("  (solver.step_size %.6g s, communication step 1 ms)\n", fmu_step_needed);
    }

    pid.kp[0] = get_start(E_KP), pid.ki[0] = get_start(E_KI), pid.kd[0] = get_start(E_KD);
    pid.kp[1] = get_start(F_KP), pid.ki[1] = get_start(F_KI), pid.kd[1] = get_start(F_KD);
    pid.filter_time = get_start(FILTER_TIME);
    mjcb_control = control;
    MujocoResult friction = mujoco_section(argv[3], "same arm with joint friction (frictionloss)", run, ref, n);
    MujocoResult frictionless = mujoco_section(argv[4], "same arm without joint friction", run, ref, n);

    printf("\n== Ratios (same machine, same run; wall clock, CPU time in brackets)\n");
    print_ratios("with joint friction (the equivalent model)", friction, fmu_rk4_1ms, fmu_1ms,
                 fmu_error, fmu_accurate, fmu_step_needed);
    print_ratios("without joint friction (cheaper for MuJoCo)", frictionless, fmu_rk4_1ms, fmu_1ms,
                 fmu_error, fmu_accurate, fmu_step_needed);
    free(run);
    free(ref);
    return 0;
}
