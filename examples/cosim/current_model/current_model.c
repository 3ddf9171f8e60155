/*
 * CurrentModel.fmu: an ocean current and a battery, an FMI 2.0 Co-Simulation FMU in
 * plain C against the official fmi2Functions.h (include/, see PROVENANCE.md).
 *
 * Current (inertial frame), at time t and for a vehicle at lateral position y:
 *   current_u(t)    = uniform_u + tide_amplitude * sin(2 pi t / tide_period)
 *   current_v(t, y) = uniform_v + (zone_y_min <= y <= zone_y_max ? zone_v : 0)
 * Battery: energy(t) = initial_energy + integral of the input power (exact for the
 * input held over each communication step, as every co-simulation master holds it),
 *   state_of_charge = 1 - energy / battery_capacity.
 *
 * Test hook: once a step would end after discard_after, a step longer than
 * discard_max_step returns fmi2Discard (the state is left at the step's start),
 * so a master's rollback can be tested deterministically.
 *
 * FMU state: get/set/serialize copy the whole instance data (one struct, no
 * pointers but the callbacks, which are kept).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define GUID "{5f1c8e2a-7b3d-4c9e-a1f0-c0ffee000013}"

enum {
    VR_CURRENT_U, VR_CURRENT_V, VR_ENERGY, VR_STATE_OF_CHARGE, /* outputs */
    VR_Y, VR_POWER,                                           /* inputs */
    VR_UNIFORM_U, VR_UNIFORM_V, VR_TIDE_AMPLITUDE, VR_TIDE_PERIOD,
    VR_ZONE_Y_MIN, VR_ZONE_Y_MAX, VR_ZONE_V,                  /* tunable parameters */
    VR_BATTERY_CAPACITY, VR_INITIAL_ENERGY, VR_DISCARD_AFTER,
    VR_DISCARD_MAX_STEP,                                      /* fixed parameters */
    N_REALS
};

/* Call states (bit mask), as in the FMI 2.0 CS state machine. */
enum {
    S_INSTANTIATED = 1, S_INIT = 2, S_STEP = 4, S_FAILED = 8, S_TERMINATED = 16
};

typedef struct {
    double r[N_REALS]; /* every variable; outputs are refreshed from the state */
    double time;
    double energy;
    int state;
} Data;

typedef struct {
    Data d;
    char name[128];
    fmi2CallbackFunctions cb;
} Instance;

static const double START[N_REALS] = {
    0, 0, 0, 1,          /* outputs (computed) */
    0, 0,                /* y, power */
    0, 0, 0, 60,         /* uniform_u, uniform_v, tide_amplitude, tide_period */
    0, 0, 0,             /* zone_y_min, zone_y_max, zone_v */
    1e5, 0, 1e300, 0     /* battery_capacity, initial_energy, discard_after, discard_max_step */
};

static void logf_(Instance *c, fmi2Status status, const char *category, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    if (!c || !c->cb.logger) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cb.logger(c->cb.componentEnvironment, c->name, status, category, "%s", buf);
}

static void refresh(Data *d)
{
    const double pi = 3.14159265358979323846;
    double y = d->r[VR_Y];
    double tide = d->r[VR_TIDE_PERIOD] > 0
        ? d->r[VR_TIDE_AMPLITUDE] * sin(2 * pi * d->time / d->r[VR_TIDE_PERIOD]) : 0;
    int in_zone = y >= d->r[VR_ZONE_Y_MIN] && y <= d->r[VR_ZONE_Y_MAX];
    d->r[VR_CURRENT_U] = d->r[VR_UNIFORM_U] + tide;
    d->r[VR_CURRENT_V] = d->r[VR_UNIFORM_V] + (in_zone ? d->r[VR_ZONE_V] : 0);
    d->r[VR_ENERGY] = d->energy;
    d->r[VR_STATE_OF_CHARGE] = 1 - d->energy / d->r[VR_BATTERY_CAPACITY];
}

static int allowed(Instance *c, int mask, const char *f)
{
    if (!c) return 0;
    if (c->d.state & mask) return 1;
    logf_(c, fmi2Error, "logStatusError", "%s: Illegal call sequence", f);
    return 0;
}

static fmi2Status bad_vr(Instance *c, const char *f, fmi2ValueReference vr)
{
    logf_(c, fmi2Error, "logStatusError", "%s: no variable with value reference %u", f, vr);
    return fmi2Error;
}

/* ---- common ---- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    (void)on; (void)n; (void)cat;
    return c ? fmi2OK : fmi2Error;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging)
{
    Instance *c;
    (void)resources; (void)visible; (void)logging;
    if (!cb || !cb->logger || !name) return NULL;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "fmi2Instantiate: %s", type != fmi2CoSimulation
                       ? "only Co-Simulation is supported" : "GUID does not match");
        return NULL;
    }
    c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->cb = *cb;
    snprintf(c->name, sizeof c->name, "%s", name);
    memcpy(c->d.r, START, sizeof START);
    c->d.state = S_INSTANTIATED;
    refresh(&c->d);
    return c;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component cc, fmi2Boolean tol_defined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop)
{
    Instance *c = cc;
    (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
    if (!allowed(c, S_INSTANTIATED, "fmi2SetupExperiment")) return fmi2Error;
    c->d.time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component cc)
{
    Instance *c = cc;
    if (!allowed(c, S_INSTANTIATED, "fmi2EnterInitializationMode")) return fmi2Error;
    c->d.state = S_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component cc)
{
    Instance *c = cc;
    if (!allowed(c, S_INIT, "fmi2ExitInitializationMode")) return fmi2Error;
    if (!(c->d.r[VR_BATTERY_CAPACITY] > 0)) {
        logf_(c, fmi2Error, "logStatusError", "battery_capacity must be > 0, not %g",
              c->d.r[VR_BATTERY_CAPACITY]);
        return fmi2Error;
    }
    c->d.energy = c->d.r[VR_INITIAL_ENERGY];
    c->d.state = S_STEP;
    refresh(&c->d);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component cc)
{
    Instance *c = cc;
    if (!allowed(c, S_STEP | S_FAILED, "fmi2Terminate")) return fmi2Error;
    c->d.state = S_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component cc)
{
    Instance *c = cc;
    if (!c) return fmi2Error;
    memset(&c->d, 0, sizeof c->d);
    memcpy(c->d.r, START, sizeof START);
    c->d.state = S_INSTANTIATED;
    refresh(&c->d);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component cc, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    Instance *c = cc;
    size_t i;
    if (!allowed(c, S_INSTANTIATED | S_INIT | S_STEP | S_FAILED | S_TERMINATED, "fmi2GetReal"))
        return fmi2Error;
    refresh(&c->d);
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return bad_vr(c, "fmi2GetReal", vr[i]);
        v[i] = c->d.r[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component cc, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    Instance *c = cc;
    size_t i;
    if (!allowed(c, S_INSTANTIATED | S_INIT | S_STEP, "fmi2SetReal")) return fmi2Error;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return bad_vr(c, "fmi2SetReal", vr[i]);
        if (vr[i] < VR_Y) {
            logf_(c, fmi2Error, "logStatusError", "fmi2SetReal: value reference %u is an output", vr[i]);
            return fmi2Error;
        }
        if (vr[i] >= VR_BATTERY_CAPACITY && c->d.state == S_STEP) {
            logf_(c, fmi2Error, "logStatusError",
                  "fmi2SetReal: value reference %u is a fixed parameter", vr[i]);
            return fmi2Error;
        }
        if (!isfinite(v[i]) && vr[i] != VR_DISCARD_AFTER) {
            logf_(c, fmi2Error, "logStatusError", "fmi2SetReal: value reference %u: %g is not finite",
                  vr[i], v[i]);
            return fmi2Error;
        }
    }
    for (i = 0; i < n; i++) c->d.r[vr[i]] = v[i];
    return fmi2OK;
}

static fmi2Status no_such_type(fmi2Component cc, const char *f, size_t n, const fmi2ValueReference vr[])
{
    Instance *c = cc;
    if (!c) return fmi2Error;
    return n == 0 ? fmi2OK : bad_vr(c, f, vr[0]);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{ (void)v; return no_such_type(c, "fmi2GetInteger", n, vr); }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{ (void)v; return no_such_type(c, "fmi2GetBoolean", n, vr); }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{ (void)v; return no_such_type(c, "fmi2GetString", n, vr); }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{ (void)v; return no_such_type(c, "fmi2SetInteger", n, vr); }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{ (void)v; return no_such_type(c, "fmi2SetBoolean", n, vr); }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{ (void)v; return no_such_type(c, "fmi2SetString", n, vr); }

/* ---- FMU state: a copy of Data ---- */

fmi2Status fmi2GetFMUstate(fmi2Component cc, fmi2FMUstate *s)
{
    Instance *c = cc;
    if (!c || !s) return fmi2Error;
    if (!*s) *s = malloc(sizeof(Data));
    if (!*s) return fmi2Error;
    memcpy(*s, &c->d, sizeof(Data));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component cc, fmi2FMUstate s)
{
    Instance *c = cc;
    if (!c || !s) return fmi2Error;
    memcpy(&c->d, s, sizeof(Data));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    if (!c || !s) return fmi2Error;
    free(*s);
    *s = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size)
{
    (void)s;
    if (!c || !size) return fmi2Error;
    *size = sizeof(Data);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component cc, fmi2FMUstate s, fmi2Byte b[], size_t size)
{
    Instance *c = cc;
    if (!c || !s || size < sizeof(Data)) return fmi2Error;
    memcpy(b, s, sizeof(Data));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component cc, const fmi2Byte b[], size_t size, fmi2FMUstate *s)
{
    Instance *c = cc;
    if (!c || !s) return fmi2Error;
    if (size != sizeof(Data)) {
        logf_(c, fmi2Error, "logStatusError", "fmi2DeSerializeFMUstate: %zu bytes, expected %zu",
              size, sizeof(Data));
        return fmi2Error;
    }
    if (!*s) *s = malloc(sizeof(Data));
    if (!*s) return fmi2Error;
    memcpy(*s, b, sizeof(Data));
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dz[], fmi2Real dv[])
{
    (void)u; (void)nu; (void)z; (void)nz; (void)dz; (void)dv;
    logf_(c, fmi2Error, "logStatusError", "fmi2GetDirectionalDerivative is not provided");
    return fmi2Error;
}

/* ---- co-simulation ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[])
{
    (void)vr; (void)n; (void)order; (void)v;
    logf_(c, fmi2Error, "logStatusError", "input derivatives are not provided");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[])
{
    (void)vr; (void)n; (void)order; (void)v;
    logf_(c, fmi2Error, "logStatusError", "output derivatives are not provided");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component cc, fmi2Real t, fmi2Real h, fmi2Boolean no_prior)
{
    Instance *c = cc;
    (void)no_prior;
    if (!allowed(c, S_STEP, "fmi2DoStep")) return fmi2Error;
    if (!(h > 0) || fabs(t - c->d.time) > 1e-9 * (1 + fabs(t))) {
        logf_(c, fmi2Error, "logStatusError",
              "fmi2DoStep: step from %.17g by %g does not continue from %.17g", t, h, c->d.time);
        return fmi2Error;
    }
    if (t + h > c->d.r[VR_DISCARD_AFTER] && h > c->d.r[VR_DISCARD_MAX_STEP]) {
        logf_(c, fmi2Discard, "logStatusDiscard",
              "fmi2DoStep: a step of %g s from t = %g is longer than discard_max_step = %g", h, t,
              c->d.r[VR_DISCARD_MAX_STEP]);
        c->d.state = S_FAILED;
        return fmi2Discard;
    }
    c->d.energy += c->d.r[VR_POWER] * h;
    c->d.time = t + h;
    refresh(&c->d);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    logf_(c, fmi2Error, "logStatusError", "fmi2CancelStep: no step is pending");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v)
{ (void)k; (void)v; return c ? fmi2Discard : fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component cc, const fmi2StatusKind k, fmi2Real *v)
{
    Instance *c = cc;
    if (!c || !v || k != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = c->d.time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v)
{ (void)k; (void)v; return c ? fmi2Discard : fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component cc, const fmi2StatusKind k, fmi2Boolean *v)
{
    Instance *c = cc;
    if (!c || !v || k != fmi2Terminated) return fmi2Discard;
    *v = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v)
{ (void)k; (void)v; return c ? fmi2Discard : fmi2Error; }

/* ---- model exchange: not provided (a Co-Simulation FMU only) ---- */

fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) { (void)c; (void)e; return fmi2Error; }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean a, fmi2Boolean *b, fmi2Boolean *d)
{ (void)c; (void)a; (void)b; (void)d; return fmi2Error; }
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { (void)c; (void)t; return fmi2Error; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n)
{ (void)c; (void)x; (void)n; return fmi2Error; }
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) { (void)c; (void)d; (void)n; return fmi2Error; }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) { (void)c; (void)e; (void)n; return fmi2Error; }
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) { (void)c; (void)x; (void)n; return fmi2Error; }
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n)
{ (void)c; (void)x; (void)n; return fmi2Error; }
