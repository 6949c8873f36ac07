/* A trivial FMI 2.0 Co-Simulation FMU: the Python harness's own floor for
 * bench/fmpy_bench.py. It declares exactly ActiveArm's variables (the
 * benchmark copies ActiveArm's modelDescription.xml), stores whatever is set,
 * and its fmi2DoStep only copies elbow.target to elbow.angle, so fmpy does the
 * same work on it as on ActiveArm, except for the model.
 * Built by bench/fmpy_bench.py against fmpy's official FMI 2.0 headers, with
 * -DVR_TARGET=... -DVR_ANGLE=... from the model description. */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define MAX_VR 4096

typedef struct {
    fmi2Real reals[MAX_VR];
    fmi2Integer integers[MAX_VR];
    fmi2Boolean booleans[MAX_VR];
    fmi2Real time;
} Instance;

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c, (void)on, (void)n, (void)cats;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean logging) {
    (void)name, (void)guid, (void)location, (void)functions, (void)visible, (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    return calloc(1, sizeof(Instance));
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
    (void)tolerance_defined, (void)tolerance, (void)stop_defined, (void)stop;
    ((Instance *)c)->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { memset(c, 0, sizeof(Instance)); return fmi2OK; }

#define ACCESS(NAME, TYPE, FIELD, CONST, DST, SRC)                                                \
    fmi2Status NAME(fmi2Component c, const fmi2ValueReference vr[], size_t n, CONST TYPE v[]) {  \
        Instance *i = c;                                                                         \
        for (size_t k = 0; k < n; k++) {                                                         \
            if (vr[k] >= MAX_VR) return fmi2Error;                                               \
            DST = SRC;                                                                           \
        }                                                                                        \
        return fmi2OK;                                                                           \
    }
ACCESS(fmi2GetReal, fmi2Real, reals, , v[k], i->reals[vr[k]])
ACCESS(fmi2GetInteger, fmi2Integer, integers, , v[k], i->integers[vr[k]])
ACCESS(fmi2GetBoolean, fmi2Boolean, booleans, , v[k], i->booleans[vr[k]])
ACCESS(fmi2SetReal, fmi2Real, reals, const, i->reals[vr[k]], v[k])
ACCESS(fmi2SetInteger, fmi2Integer, integers, const, i->integers[vr[k]], v[k])
ACCESS(fmi2SetBoolean, fmi2Boolean, booleans, const, i->booleans[vr[k]], v[k])

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c, (void)vr, (void)n, (void)v;
    return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
    (void)c, (void)vr, (void)n, (void)v;
    return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Instance *i = c;
    (void)t, (void)no_prior;
    i->reals[VR_ANGLE] = i->reals[VR_TARGET];
    i->time += h;
    return fmi2OK;
}

/* Not provided, as in ActiveArm. */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c, (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c, (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c, (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)c, (void)s, (void)n;
    return fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)c, (void)s, (void)b, (void)n;
    return fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)c, (void)b, (void)n, (void)s;
    return fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk,
                                        const fmi2Real dk[], fmi2Real du[]) {
    (void)c, (void)u, (void)nu, (void)k, (void)nk, (void)dk, (void)du;
    return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)c, (void)vr, (void)n, (void)order, (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    (void)c, (void)vr, (void)n, (void)order, (void)v;
    return fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c, (void)s;
    *v = fmi2OK;
    return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    (void)s;
    *v = ((Instance *)c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c, (void)s, (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)c, (void)s;
    *v = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c, (void)s, (void)v;
    return fmi2Error;
}
