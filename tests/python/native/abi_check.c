/* Links against BioFish.so through the standard fmi2Functions.h: every
 * Co-Simulation function must exist with the standard's signature (each is
 * assigned to a pointer of the header's function type, which fails to compile
 * on any mismatch), and the program exercises the instance life cycle for the
 * leak check.
 *
 *   abi_check GUID RESOURCE_URI cycles N   N instantiate/free cycles
 *   abi_check GUID RESOURCE_URI run T      T seconds with FMU-state get/set/serialize;
 *                                          every serialized state is restored into a
 *                                          second instance, which must then step to
 *                                          the same outputs as the first, bit for bit
 *   abi_check GUID RESOURCE_URI run T MISSION  the same with mission_script = MISSION
 *                                          (a path in the resources), so that states
 *                                          carry and replay the pilot
 *
 * Value references come from the model description, as -DVR_DT=… -DVR_X=…
 * -DVR_WAKE=… -DVR_MISSION=… -DVR_JOINT1=… (joint_angle[1…6] are consecutive) and
 * -DVR_OUTPUTS=a,b,… (every Real output).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#include <math.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    if (status >= fmi2Error) {
        va_list args;
        va_start(args, message);
        fprintf(stderr, "[%s] %s: ", category, name);
        vfprintf(stderr, message, args);
        fputc('\n', stderr);
        va_end(args);
    }
}

/* Every function of the Co-Simulation API, checked against the header's types. */
static fmi2GetTypesPlatformTYPE *const p_types = fmi2GetTypesPlatform;
static fmi2GetVersionTYPE *const p_version = fmi2GetVersion;
static fmi2SetDebugLoggingTYPE *const p_debug = fmi2SetDebugLogging;
static fmi2InstantiateTYPE *const p_instantiate = fmi2Instantiate;
static fmi2FreeInstanceTYPE *const p_free = fmi2FreeInstance;
static fmi2SetupExperimentTYPE *const p_setup = fmi2SetupExperiment;
static fmi2EnterInitializationModeTYPE *const p_enter = fmi2EnterInitializationMode;
static fmi2ExitInitializationModeTYPE *const p_exit = fmi2ExitInitializationMode;
static fmi2TerminateTYPE *const p_terminate = fmi2Terminate;
static fmi2ResetTYPE *const p_reset = fmi2Reset;
static fmi2GetRealTYPE *const p_get_real = fmi2GetReal;
static fmi2GetIntegerTYPE *const p_get_integer = fmi2GetInteger;
static fmi2GetBooleanTYPE *const p_get_boolean = fmi2GetBoolean;
static fmi2GetStringTYPE *const p_get_string = fmi2GetString;
static fmi2SetRealTYPE *const p_set_real = fmi2SetReal;
static fmi2SetIntegerTYPE *const p_set_integer = fmi2SetInteger;
static fmi2SetBooleanTYPE *const p_set_boolean = fmi2SetBoolean;
static fmi2SetStringTYPE *const p_set_string = fmi2SetString;
static fmi2GetFMUstateTYPE *const p_get_state = fmi2GetFMUstate;
static fmi2SetFMUstateTYPE *const p_set_state = fmi2SetFMUstate;
static fmi2FreeFMUstateTYPE *const p_free_state = fmi2FreeFMUstate;
static fmi2SerializedFMUstateSizeTYPE *const p_state_size = fmi2SerializedFMUstateSize;
static fmi2SerializeFMUstateTYPE *const p_serialize = fmi2SerializeFMUstate;
static fmi2DeSerializeFMUstateTYPE *const p_deserialize = fmi2DeSerializeFMUstate;
static fmi2GetDirectionalDerivativeTYPE *const p_dir_der = fmi2GetDirectionalDerivative;
static fmi2SetRealInputDerivativesTYPE *const p_set_in_der = fmi2SetRealInputDerivatives;
static fmi2GetRealOutputDerivativesTYPE *const p_get_out_der = fmi2GetRealOutputDerivatives;
static fmi2DoStepTYPE *const p_do_step = fmi2DoStep;
static fmi2CancelStepTYPE *const p_cancel = fmi2CancelStep;
static fmi2GetStatusTYPE *const p_status = fmi2GetStatus;
static fmi2GetRealStatusTYPE *const p_real_status = fmi2GetRealStatus;
static fmi2GetIntegerStatusTYPE *const p_integer_status = fmi2GetIntegerStatus;
static fmi2GetBooleanStatusTYPE *const p_boolean_status = fmi2GetBooleanStatus;
static fmi2GetStringStatusTYPE *const p_string_status = fmi2GetStringStatus;

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

#define CHECK(call)                                                                 \
    do {                                                                            \
        fmi2Status s_ = (call);                                                     \
        if (s_ != fmi2OK) {                                                         \
            fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #call, s_); \
            return 1;                                                               \
        }                                                                           \
    } while (0)

static int cycles(const char *guid, const char *resources, long n) {
    for (long i = 0; i < n; i++) {
        fmi2Component c = p_instantiate("cycle", fmi2CoSimulation, guid, resources, &callbacks,
                                        fmi2False, fmi2False);
        if (!c) {
            fprintf(stderr, "fmi2Instantiate failed in cycle %ld\n", i);
            return 1;
        }
        if (i % 100 == 0) { /* now and then with a simulation built and stepped */
            CHECK(p_setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
            CHECK(p_enter(c));
            CHECK(p_exit(c));
            CHECK(p_do_step(c, 0.0, 0.01, fmi2True));
            CHECK(p_terminate(c));
        }
        p_free(c);
    }
    return 0;
}

static void wave(double t, double q[6]) {
    for (int i = 0; i < 6; i++) q[i] = 0.2 * sin(2.0 * 3.141592653589793 * t - 0.6 * (i + 1));
}

static const fmi2ValueReference outputs[] = {VR_OUTPUTS};
#define N_OUTPUTS (sizeof outputs / sizeof outputs[0])

/* 0 if the two instances' Real outputs agree bit for bit, else 1 (with a message). */
static int same_outputs(fmi2Component c, fmi2Component d, double t) {
    fmi2Real a[N_OUTPUTS], b[N_OUTPUTS];
    if (p_get_real(c, outputs, N_OUTPUTS, a) != fmi2OK ||
        p_get_real(d, outputs, N_OUTPUTS, b) != fmi2OK) {
        fprintf(stderr, "fmi2GetReal of the outputs failed at t = %g\n", t);
        return 1;
    }
    for (size_t i = 0; i < N_OUTPUTS; i++) {
        if (memcmp(&a[i], &b[i], sizeof a[i]) != 0) {
            fprintf(stderr, "t = %g: output vr %u differs after restoring a serialized state: %.17g vs %.17g\n",
                    t, outputs[i], a[i], b[i]);
            return 1;
        }
    }
    return 0;
}

static int run(const char *guid, const char *resources, double t_end, const char *mission) {
    fmi2Component c = p_instantiate("run", fmi2CoSimulation, guid, resources, &callbacks,
                                    fmi2False, fmi2False);
    fmi2Component d = p_instantiate("copy", fmi2CoSimulation, guid, resources, &callbacks,
                                    fmi2False, fmi2False);
    if (!c || !d) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 1;
    }
    const fmi2ValueReference joints[6] = {VR_JOINT1, VR_JOINT1 + 1, VR_JOINT1 + 2,
                                          VR_JOINT1 + 3, VR_JOINT1 + 4, VR_JOINT1 + 5};
    const fmi2ValueReference dt_ref = VR_DT, x_ref = VR_X;
    const fmi2Real dt = 0.01, h = 0.05;
    CHECK(p_debug(c, fmi2False, 0, NULL));
    CHECK(p_setup(c, fmi2False, 0.0, 0.0, fmi2True, t_end));
    CHECK(p_set_real(c, &dt_ref, 1, &dt));
    if (mission) {
        const fmi2ValueReference mission_ref = VR_MISSION;
        CHECK(p_set_string(c, &mission_ref, 1, &mission));
    }
    CHECK(p_enter(c));
    CHECK(p_exit(c));
    fmi2FMUstate state = NULL;
    int compare = 0, compared = 0;
    for (int k = 0; k * h < t_end - 1e-9; k++) {
        double t = k * h, q[6];
        wave(t, q);
        CHECK(p_set_real(c, joints, 6, q));
        CHECK(p_do_step(c, t, h, fmi2False));
        if (compare) { /* the second instance stepped from the restored copy */
            if (same_outputs(c, d, t + h)) return 1;
            compare = 0;
            compared++;
        }
        if (k % 10 == 0) { /* take a state, step, roll back, step again */
            CHECK(p_get_state(c, &state));
            CHECK(p_do_step(c, t + h, h, fmi2False));
            CHECK(p_set_state(c, state));
        }
        if (k % 25 == 0 && (k + 1) * h < t_end - 1e-9) {
            /* serialize into the second instance, step it with the input the first
             * gets next, and compare after the first's next step */
            size_t size = 0;
            fmi2FMUstate copy = NULL;
            CHECK(p_get_state(c, &state)); /* the current state, updated in place */
            CHECK(p_state_size(c, state, &size));
            fmi2Byte *bytes = malloc(size);
            CHECK(p_serialize(c, state, bytes, size));
            CHECK(p_deserialize(d, bytes, size, &copy));
            CHECK(p_set_state(d, copy));
            CHECK(p_free_state(d, &copy));
            free(bytes);
            if (same_outputs(c, d, t + h)) return 1;
            double next[6];
            wave(t + h, next);
            CHECK(p_set_real(d, joints, 6, next));
            CHECK(p_do_step(d, t + h, h, fmi2False));
            compare = 1;
        }
    }
    CHECK(p_free_state(c, &state));
    fmi2Real x = 0.0, last = 0.0;
    fmi2Integer wake = 0;
    const fmi2ValueReference wake_ref = VR_WAKE;
    CHECK(p_get_real(c, &x_ref, 1, &x));
    CHECK(p_get_integer(c, &wake_ref, 1, &wake));
    CHECK(p_real_status(c, fmi2LastSuccessfulTime, &last));
    printf("%s %s: t = %g, x = %g, wake vortices = %d, restored states compared = %d\n", p_types(),
           p_version(), last, x, wake, compared);
    CHECK(p_terminate(c));
    CHECK(p_reset(c));
    p_free(c);
    p_free(d);
    return isfinite(x) && fabs(last - t_end) < 1e-9 && compared > 0 ? 0 : 1;
}

int main(int argc, char **argv) {
    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: %s GUID RESOURCE_URI cycles N | run T [MISSION]\n", argv[0]);
        return 2;
    }
    /* Referenced so that the linker must resolve every symbol. */
    void *all[] = {(void *)p_get_boolean, (void *)p_get_string, (void *)p_set_integer,
                   (void *)p_set_boolean, (void *)p_set_string, (void *)p_dir_der,
                   (void *)p_set_in_der, (void *)p_get_out_der, (void *)p_cancel,
                   (void *)p_status, (void *)p_integer_status, (void *)p_boolean_status,
                   (void *)p_string_status};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        if (!all[i]) return 3;
    }
    if (strcmp(argv[3], "cycles") == 0) return cycles(argv[1], argv[2], atol(argv[4]));
    if (strcmp(argv[3], "run") == 0) return run(argv[1], argv[2], atof(argv[4]), argc == 6 ? argv[5] : NULL);
    return 2;
}
