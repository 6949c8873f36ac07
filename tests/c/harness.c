/* A plain C importer of ActiveArm, compiled against the official FMI 2.0
 * headers (fmpy's copy): loads the FMU's shared library with dlopen, reads
 * the GUID and value references from modelDescription.xml, and runs a
 * scenario: a step of the elbow target, FMU state get/set and
 * (de)serialization into a second instance, misuse that must give
 * fmi2Error, recovery by fmi2Reset, and clean termination.
 *
 * Usage: harness <unzipped FMU directory>; exit status 0 when every check
 * passes. Written to run under valgrind too (scripts/valgrind.sh). */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

static int failures = 0;
static int errors_logged = 0;
static int warnings_logged = 0;

#define CHECK(condition)                                                        \
    do {                                                                        \
        if (!(condition)) {                                                     \
            fprintf(stderr, "harness: check failed (line %d): %s\n", __LINE__, \
                    #condition);                                                \
            failures++;                                                         \
        }                                                                       \
    } while (0)

/* A real C-variadic logger, as every C importer has one. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[4096];
    va_list args;
    (void)env;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    if (status == fmi2Error) errors_logged++;
    if (status == fmi2Warning) warnings_logged++;
    if (getenv("HARNESS_VERBOSE"))
        fprintf(stderr, "[%s] %s (status %d): %s\n", category, instance, (int)status, text);
}

/* The FMI 2.0 functions, from the library. */
static struct {
    fmi2GetVersionTYPE *getVersion;
    fmi2GetTypesPlatformTYPE *getTypesPlatform;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInitializationMode;
    fmi2ExitInitializationModeTYPE *exitInitializationMode;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2GetRealTYPE *getReal;
    fmi2SetRealTYPE *setReal;
    fmi2GetFMUstateTYPE *getFMUstate;
    fmi2SetFMUstateTYPE *setFMUstate;
    fmi2FreeFMUstateTYPE *freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *deSerializeFMUstate;
    fmi2DoStepTYPE *doStep;
    fmi2GetRealStatusTYPE *getRealStatus;
} fmi;

static void *library;

static int load(const char *path) {
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "harness: dlopen %s: %s\n", path, dlerror());
        return 0;
    }
    /* POSIX: the object pointer from dlsym is stored into the function
     * pointer's bytes (ISO C has no conversion between the two). */
#define LOAD(field, name)                                                  \
    do {                                                                   \
        void *symbol = dlsym(library, name);                               \
        if (!symbol) {                                                     \
            fprintf(stderr, "harness: %s not exported\n", name);           \
            return 0;                                                      \
        }                                                                  \
        memcpy(&fmi.field, &symbol, sizeof symbol);                        \
    } while (0)
    LOAD(getVersion, "fmi2GetVersion");
    LOAD(getTypesPlatform, "fmi2GetTypesPlatform");
    LOAD(instantiate, "fmi2Instantiate");
    LOAD(freeInstance, "fmi2FreeInstance");
    LOAD(setupExperiment, "fmi2SetupExperiment");
    LOAD(enterInitializationMode, "fmi2EnterInitializationMode");
    LOAD(exitInitializationMode, "fmi2ExitInitializationMode");
    LOAD(terminate, "fmi2Terminate");
    LOAD(reset, "fmi2Reset");
    LOAD(getReal, "fmi2GetReal");
    LOAD(setReal, "fmi2SetReal");
    LOAD(getFMUstate, "fmi2GetFMUstate");
    LOAD(setFMUstate, "fmi2SetFMUstate");
    LOAD(freeFMUstate, "fmi2FreeFMUstate");
    LOAD(serializedFMUstateSize, "fmi2SerializedFMUstateSize");
    LOAD(serializeFMUstate, "fmi2SerializeFMUstate");
    LOAD(deSerializeFMUstate, "fmi2DeSerializeFMUstate");
    LOAD(doStep, "fmi2DoStep");
    LOAD(getRealStatus, "fmi2GetRealStatus");
#undef LOAD
    return 1;
}

/* The model description, read whole. */
static char *read_file(const char *path) {
    FILE *file = fopen(path, "rb");
    char *text;
    long size;
    if (!file) return NULL;
    fseek(file, 0, SEEK_END);
    size = ftell(file);
    fseek(file, 0, SEEK_SET);
    text = malloc((size_t)size + 1);
    if (text && fread(text, 1, (size_t)size, file) != (size_t)size) {
        free(text);
        text = NULL;
    }
    if (text) text[size] = '\0';
    fclose(file);
    return text;
}

/* The value of attribute `attribute` in the element starting at `element`. */
static int attribute(const char *element, const char *attribute, char *out, size_t n) {
    char key[64];
    const char *end = strchr(element, '>');
    const char *at;
    size_t len;
    snprintf(key, sizeof key, " %s=\"", attribute);
    at = strstr(element, key);
    if (!at || (end && at > end)) return 0;
    at += strlen(key);
    len = strcspn(at, "\"");
    if (len + 1 > n) return 0;
    memcpy(out, at, len);
    out[len] = '\0';
    return 1;
}

static fmi2ValueReference value_reference(const char *xml, const char *name) {
    char key[128], value[32];
    const char *element;
    snprintf(key, sizeof key, "<ScalarVariable name=\"%s\"", name);
    element = strstr(xml, key);
    if (!element || !attribute(element, "valueReference", value, sizeof value)) {
        fprintf(stderr, "harness: no variable %s in modelDescription.xml\n", name);
        exit(2);
    }
    return (fmi2ValueReference)strtoul(value, NULL, 10);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static fmi2Component instantiate(const char *name, const char *guid, const char *resources) {
    return fmi.instantiate(name, fmi2CoSimulation, guid, resources, &callbacks, fmi2False,
                           fmi2False);
}

static void initialize(fmi2Component c, double stop) {
    CHECK(fmi.setupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK);
    CHECK(fmi.enterInitializationMode(c) == fmi2OK);
    CHECK(fmi.exitInitializationMode(c) == fmi2OK);
}

int main(int argc, char **argv) {
    char path[4096], guid[128], resources[4200];
    char *xml;
    fmi2Component c, twin;
    fmi2ValueReference target, angle, payload, outputs[2];
    fmi2FMUstate state = NULL, copy = NULL;
    fmi2Byte *bytes;
    size_t size = 0;
    double t = 0.0, h = 1e-3, value, peak = 0.0, now = -1.0;
    double after_a[2], after_b[2];
    int k;

    if (argc != 2) {
        fprintf(stderr, "usage: %s <unzipped FMU directory>\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml || !attribute(strstr(xml, "<fmiModelDescription"), "guid", guid, sizeof guid)) {
        fprintf(stderr, "harness: cannot read the GUID from %s\n", path);
        return 2;
    }
    target = value_reference(xml, "elbow.target");
    angle = value_reference(xml, "elbow.angle");
    payload = value_reference(xml, "hand.payload_mass");
    outputs[0] = angle;
    outputs[1] = value_reference(xml, "elbow.velocity");
    free(xml);

    snprintf(path, sizeof path, "%s/binaries/linux64/ActiveArm.so", argv[1]);
    if (!load(path)) return 2;
    CHECK(strcmp(fmi.getVersion(), "2.0") == 0);
    CHECK(strcmp(fmi.getTypesPlatform(), fmi2TypesPlatform) == 0);
    snprintf(resources, sizeof resources, "file://%s/resources", argv[1]);

    /* Misuse before anything exists: nothing worse than NULL / fmi2Error. */
    CHECK(fmi.instantiate("x", fmi2CoSimulation, guid, resources, NULL, 0, 0) == NULL);
    CHECK(instantiate("x", "{not-the-guid}", resources) == NULL);
    CHECK(fmi.doStep(NULL, 0.0, h, fmi2True) == fmi2Error);
    fmi.freeInstance(NULL);

    /* The scenario: 1 kg in the hand, target 0.2 -> 1.2 rad at 0.1 s. */
    c = instantiate("harness", guid, resources);
    CHECK(c != NULL);
    if (!c) return 1;
    value = 1.0;
    CHECK(fmi.setReal(c, &payload, 1, &value) == fmi2OK);
    initialize(c, 2.0);
    for (k = 0; k < 1500; k++) {
        if (k == 100) {
            value = 1.2;
            CHECK(fmi.setReal(c, &target, 1, &value) == fmi2OK);
        }
        if (k == 800) {
            /* Keep the state at 0.8 s, for the checks below. */
            CHECK(fmi.getFMUstate(c, &state) == fmi2OK);
        }
        if (fmi.doStep(c, t, h, fmi2True) != fmi2OK) {
            CHECK(!"fmi2DoStep failed");
            break;
        }
        t = (k + 1) * h;
        CHECK(fmi.getReal(c, &angle, 1, &value) == fmi2OK);
        CHECK(isfinite(value));
        if (value > peak) peak = value;
    }
    CHECK(fmi.getReal(c, &angle, 1, &value) == fmi2OK);
    printf("harness: elbow.angle at %.3f s = %.4f rad (peak %.4f rad)\n", t, value, peak);
    CHECK(value > 0.8 && value < 1.6);

    /* Serialize the 0.8 s state, continue from it in a second instance,
     * and from the first instance's restored state: bit-for-bit equal. */
    CHECK(fmi.serializedFMUstateSize(c, state, &size) == fmi2OK);
    bytes = malloc(size);
    CHECK(bytes != NULL && fmi.serializeFMUstate(c, state, bytes, size) == fmi2OK);
    twin = instantiate("twin", guid, resources);
    CHECK(twin != NULL);
    CHECK(fmi.deSerializeFMUstate(twin, bytes, size, &copy) == fmi2OK);
    CHECK(fmi.setFMUstate(twin, copy) == fmi2OK);
    CHECK(fmi.setFMUstate(c, state) == fmi2OK);
    for (k = 0; k < 100; k++) {
        double tk = 0.8 + k * h;
        CHECK(fmi.doStep(c, tk, h, fmi2True) == fmi2OK);
        CHECK(fmi.doStep(twin, tk, h, fmi2True) == fmi2OK);
    }
    CHECK(fmi.getReal(c, outputs, 2, after_a) == fmi2OK);
    CHECK(fmi.getReal(twin, outputs, 2, after_b) == fmi2OK);
    CHECK(memcmp(after_a, after_b, sizeof after_a) == 0);

    /* Corrupt blobs are refused, the instance recovers with fmi2Reset. */
    bytes[size / 2] ^= 0x10;
    CHECK(fmi.deSerializeFMUstate(twin, bytes, size, &copy) == fmi2Error);
    CHECK(fmi.deSerializeFMUstate(twin, bytes, 3, &copy) == fmi2Error);
    CHECK(fmi.reset(twin) == fmi2OK);
    free(bytes);

    /* Misuse: NaN, an absurd target, a wrong communication point, a NULL
     * array; then fmi2Reset and a fresh run. */
    value = NAN;
    CHECK(fmi.setReal(c, &target, 1, &value) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    initialize(c, 2.0);
    value = 100.0;
    CHECK(fmi.setReal(c, &target, 1, &value) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    initialize(c, 2.0);
    value = 3.0; /* beyond the range of motion: clamped, a warning */
    CHECK(fmi.setReal(c, &target, 1, &value) == fmi2Warning);
    CHECK(fmi.doStep(c, 0.5, h, fmi2True) == fmi2Error);
    CHECK(fmi.setFMUstate(c, state) == fmi2OK);
    CHECK(fmi.getRealStatus(c, fmi2LastSuccessfulTime, &now) == fmi2OK);
    CHECK(fabs(now - 0.8) < 1e-12);
    CHECK(fmi.getReal(c, NULL, 1, &value) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    initialize(c, 2.0);
    CHECK(fmi.doStep(c, 0.0, h, fmi2True) == fmi2OK);
    CHECK(fmi.terminate(c) == fmi2OK);

    CHECK(fmi.freeFMUstate(c, &state) == fmi2OK && state == NULL);
    CHECK(fmi.freeFMUstate(twin, &copy) == fmi2OK && copy == NULL);
    fmi.freeInstance(twin);
    fmi.freeInstance(c);
    /* HARNESS_KEEP_LIBRARY: under valgrind, keep the library mapped so
     * that its one-time statics (the variable table) count as reachable,
     * not as lost when dlclose unmaps the pointers to them. */
    if (!getenv("HARNESS_KEEP_LIBRARY")) dlclose(library);

    printf("harness: %d errors and %d warnings logged by the FMU (expected), %d failed checks\n",
           errors_logged, warnings_logged, failures);
    CHECK(errors_logged >= 7 && warnings_logged >= 1);
    return failures == 0 ? 0 : 1;
}
