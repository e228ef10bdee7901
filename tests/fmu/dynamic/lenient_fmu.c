/* A deliberately broken FMI 2.0 co-simulation FMU for tests/fmu/test_validate_dynamic.py:
 * a first-order lag y' = (u - y) / tau that keeps the FMI state machine and refuses wrong
 * types and out-of-range values, but returns fmi2OK for an unknown value reference (the
 * getters leave the value untouched, the setters ignore it): the bug the dynamic
 * validation suite must find, and that no static validator can see.
 * Value references: 0 tau (parameter, 1e-3..10 s), 1 u (input), 2 y (output). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

enum { INSTANTIATED = 1, INIT = 2, STEP = 4, TERMINATED = 8 };
typedef struct { double tau, u, y, time; int state; } Lag;

static fmi2Status allowed(fmi2Component c, int mask) { return (((Lag *)c)->state & mask) ? fmi2OK : fmi2Error; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) { return fmi2OK; }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *f, fmi2Boolean visible, fmi2Boolean log) {
    Lag *t = calloc(1, sizeof(Lag));
    t->tau = 0.1;
    t->state = INSTANTIATED;
    return t;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd, fmi2Real stop) {
    if (allowed(c, INSTANTIATED)) return fmi2Error;
    ((Lag *)c)->time = start;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    if (allowed(c, INSTANTIATED)) return fmi2Error;
    ((Lag *)c)->state = INIT;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    if (allowed(c, INIT)) return fmi2Error;
    ((Lag *)c)->state = STEP;
    return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) {
    if (allowed(c, STEP)) return fmi2Error;
    ((Lag *)c)->state = TERMINATED;
    return fmi2OK;
}
fmi2Status fmi2Reset(fmi2Component c) { memset(c, 0, sizeof(Lag)); ((Lag *)c)->tau = 0.1; ((Lag *)c)->state = INSTANTIATED; return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Lag *t = c;
    if (allowed(c, INIT | STEP | TERMINATED)) return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: v[i] = t->tau; break;
        case 1: v[i] = t->u; break;
        case 2: v[i] = t->y; break;
        default: break; /* THE BUG: an unknown value reference passes as OK */
        }
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Lag *t = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) {
            if (allowed(c, INSTANTIATED | INIT) || !(v[i] >= 1e-3 && v[i] <= 10.0)) return fmi2Error;
            t->tau = v[i];
        } else if (vr[i] == 1) {
            if (allowed(c, INSTANTIATED | INIT | STEP) || !isfinite(v[i])) return fmi2Error;
            t->u = v[i];
        } else if (vr[i] == 2) {
            return fmi2Error;
        } /* THE BUG: any other value reference is ignored */
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference k[], size_t nk,
                                        const fmi2Real dk[], fmi2Real du[]) { return fmi2Error; }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSet) {
    Lag *l = c;
    if (allowed(c, STEP) || !(h > 0)) return fmi2Error;
    l->y = l->u + (l->y - l->u) * exp(-h / l->tau);
    l->time = t + h;
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { return fmi2Error; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { return fmi2Error; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
