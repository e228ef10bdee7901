/* A small FMI 2.0 / 3.0 co-simulation host, portable C (POSIX dlopen or Windows
 * LoadLibrary), for tests/fmu/test_platforms.py: the same source is compiled for each
 * platform the archives carry (gcc for Linux x86-64, x86_64-w64-mingw32-gcc for
 * Windows run under Wine, aarch64-linux-gnu-gcc for Linux ARM64 run under QEMU user
 * mode), loads that platform's binary and runs the default experiment:
 *
 *   fmi_host VERSION LIBRARY TOKEN RESOURCE STOP STEP VR:KIND [VR:KIND ...]
 *
 * VERSION 2 or 3; TOKEN the GUID (FMI 2) or instantiation token (FMI 3); RESOURCE the
 * fmuResourceLocation URI (FMI 2) or resource path (FMI 3); KIND r (Real / Float64),
 * i (Integer / Int32) or b (Boolean). It steps t_k = k STEP from 0 to STOP and prints
 * one CSV row per communication point (step, time, then each variable; doubles with 17
 * significant digits, so they read back bit for bit). At the middle step it saves the
 * FMU state (get, and serialize + deserialize); after the run it restores each copy,
 * repeats the second half and compares every value bit for bit with the first pass:
 * "# state get/set: N steps identical" and "# state serialized: ..." on stdout.
 * Exit status 0, or 1 for a failed call, 2 for a restored run that differs. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
static const char *load_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
static const char *load_error(void) { return dlerror(); }
#endif

typedef struct {
    unsigned vr;
    char kind;
} Var;

typedef union {
    double r;
    long long i;
} Value;

static void *lib;
static int version;
static Var *vars;
static size_t nvars;

static void *need(const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "fmi_host: %s is not exported\n", name);
        exit(1);
    }
    return f;
}

static void check(int status, const char *call) {
    if (status > 1) { /* OK 0 and Warning 1 in both versions */
        fprintf(stderr, "fmi_host: %s returned %d\n", call, status);
        exit(1);
    }
}

static void fmi2_log(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                     fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] %d %s: ", name, (int)status, category);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void fmi3_log(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    fprintf(stderr, "%d %s: %s\n", (int)status, category, message);
}

/* The instance and the version's functions behind four operations. */
static void *instance;

static void instantiate(const char *token, const char *resource, double stop) {
    if (version == 2) {
        static fmi2CallbackFunctions cb = {fmi2_log, calloc, free, NULL, NULL};
        instance = ((fmi2InstantiateTYPE *)need("fmi2Instantiate"))("host", fmi2CoSimulation, token, resource, &cb,
                                                                    fmi2False, fmi2False);
        if (!instance) check(3, "fmi2Instantiate");
        check(((fmi2SetupExperimentTYPE *)need("fmi2SetupExperiment"))(instance, fmi2False, 0.0, 0.0, fmi2True, stop),
              "fmi2SetupExperiment");
        check(((fmi2EnterInitializationModeTYPE *)need("fmi2EnterInitializationMode"))(instance),
              "fmi2EnterInitializationMode");
        check(((fmi2ExitInitializationModeTYPE *)need("fmi2ExitInitializationMode"))(instance),
              "fmi2ExitInitializationMode");
    } else {
        instance = ((fmi3InstantiateCoSimulationTYPE *)need("fmi3InstantiateCoSimulation"))(
            "host", token, resource, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, NULL, fmi3_log, NULL);
        if (!instance) check(3, "fmi3InstantiateCoSimulation");
        check(((fmi3EnterInitializationModeTYPE *)need("fmi3EnterInitializationMode"))(instance, fmi3False, 0.0, 0.0,
                                                                                      fmi3True, stop),
              "fmi3EnterInitializationMode");
        check(((fmi3ExitInitializationModeTYPE *)need("fmi3ExitInitializationMode"))(instance),
              "fmi3ExitInitializationMode");
    }
}

static void do_step(double t, double h) {
    if (version == 2) {
        check(((fmi2DoStepTYPE *)need("fmi2DoStep"))(instance, t, h, fmi2True), "fmi2DoStep");
    } else {
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        check(((fmi3DoStepTYPE *)need("fmi3DoStep"))(instance, t, h, fmi3True, &event, &terminate, &early, &last),
              "fmi3DoStep");
    }
}

static Value get(const Var *v) {
    Value x = {0};
    const fmi3ValueReference vr = v->vr;
    if (version == 2) {
        fmi2Integer n = 0;
        fmi2Boolean b = 0;
        if (v->kind == 'r') check(((fmi2GetRealTYPE *)need("fmi2GetReal"))(instance, &vr, 1, &x.r), "fmi2GetReal");
        if (v->kind == 'i') check(((fmi2GetIntegerTYPE *)need("fmi2GetInteger"))(instance, &vr, 1, &n), "fmi2GetInteger");
        if (v->kind == 'b') check(((fmi2GetBooleanTYPE *)need("fmi2GetBoolean"))(instance, &vr, 1, &b), "fmi2GetBoolean");
        if (v->kind != 'r') x.i = v->kind == 'i' ? n : b;
    } else {
        fmi3Int32 n = 0;
        fmi3Boolean b = 0;
        if (v->kind == 'r')
            check(((fmi3GetFloat64TYPE *)need("fmi3GetFloat64"))(instance, &vr, 1, &x.r, 1), "fmi3GetFloat64");
        if (v->kind == 'i') check(((fmi3GetInt32TYPE *)need("fmi3GetInt32"))(instance, &vr, 1, &n, 1), "fmi3GetInt32");
        if (v->kind == 'b')
            check(((fmi3GetBooleanTYPE *)need("fmi3GetBoolean"))(instance, &vr, 1, &b, 1), "fmi3GetBoolean");
        if (v->kind != 'r') x.i = v->kind == 'i' ? n : b;
    }
    return x;
}

/* State copies: get (how = 0) or serialize and deserialize again (how = 1). */
static void *save_state(int how) {
    void *s = NULL;
    if (version == 2) {
        check(((fmi2GetFMUstateTYPE *)need("fmi2GetFMUstate"))(instance, &s), "fmi2GetFMUstate");
    } else {
        check(((fmi3GetFMUStateTYPE *)need("fmi3GetFMUState"))(instance, &s), "fmi3GetFMUState");
    }
    if (how == 0) return s;
    size_t size = 0;
    void *copy = NULL;
    if (version == 2) {
        check(((fmi2SerializedFMUstateSizeTYPE *)need("fmi2SerializedFMUstateSize"))(instance, s, &size),
              "fmi2SerializedFMUstateSize");
        fmi2Byte *bytes = malloc(size);
        check(((fmi2SerializeFMUstateTYPE *)need("fmi2SerializeFMUstate"))(instance, s, bytes, size),
              "fmi2SerializeFMUstate");
        check(((fmi2DeSerializeFMUstateTYPE *)need("fmi2DeSerializeFMUstate"))(instance, bytes, size, &copy),
              "fmi2DeSerializeFMUstate");
        free(bytes);
        check(((fmi2FreeFMUstateTYPE *)need("fmi2FreeFMUstate"))(instance, &s), "fmi2FreeFMUstate");
    } else {
        check(((fmi3SerializedFMUStateSizeTYPE *)need("fmi3SerializedFMUStateSize"))(instance, s, &size),
              "fmi3SerializedFMUStateSize");
        fmi3Byte *bytes = malloc(size);
        check(((fmi3SerializeFMUStateTYPE *)need("fmi3SerializeFMUState"))(instance, s, bytes, size),
              "fmi3SerializeFMUState");
        check(((fmi3DeserializeFMUStateTYPE *)need("fmi3DeserializeFMUState"))(instance, bytes, size, &copy),
              "fmi3DeserializeFMUState");
        free(bytes);
        check(((fmi3FreeFMUStateTYPE *)need("fmi3FreeFMUState"))(instance, &s), "fmi3FreeFMUState");
    }
    return copy;
}

static void restore_state(void *s) {
    if (version == 2) {
        check(((fmi2SetFMUstateTYPE *)need("fmi2SetFMUstate"))(instance, s), "fmi2SetFMUstate");
        check(((fmi2FreeFMUstateTYPE *)need("fmi2FreeFMUstate"))(instance, &s), "fmi2FreeFMUstate");
    } else {
        check(((fmi3SetFMUStateTYPE *)need("fmi3SetFMUState"))(instance, s), "fmi3SetFMUState");
        check(((fmi3FreeFMUStateTYPE *)need("fmi3FreeFMUState"))(instance, &s), "fmi3FreeFMUState");
    }
}

static void finish(void) {
    if (version == 2) {
        check(((fmi2TerminateTYPE *)need("fmi2Terminate"))(instance), "fmi2Terminate");
        ((fmi2FreeInstanceTYPE *)need("fmi2FreeInstance"))(instance);
    } else {
        check(((fmi3TerminateTYPE *)need("fmi3Terminate"))(instance), "fmi3Terminate");
        ((fmi3FreeInstanceTYPE *)need("fmi3FreeInstance"))(instance);
    }
}

/* Records every variable at communication point k into row k of `rows`. */
static void record(Value *rows, long k) {
    for (size_t j = 0; j < nvars; j++) rows[k * nvars + j] = get(&vars[j]);
}

static void print_row(const Value *rows, long k, double h) {
    printf("%ld,%.17g", k, k * h);
    for (size_t j = 0; j < nvars; j++) {
        const Value *x = &rows[k * nvars + j];
        if (vars[j].kind == 'r')
            printf(",%.17g", x->r);
        else
            printf(",%lld", x->i);
    }
    putchar('\n');
}

/* Repeats steps from..n after restoring `state`; returns how many rows differ. */
static long repeat_from(void *state, const Value *rows, long from, long n, double h) {
    restore_state(state);
    Value *again = malloc((n + 1) * nvars * sizeof(Value));
    long differ = 0;
    for (long k = from; k < n; k++) {
        do_step(k * h, h);
        record(again, k + 1);
        if (memcmp(&again[(k + 1) * nvars], &rows[(k + 1) * nvars], nvars * sizeof(Value)) != 0) differ++;
    }
    free(again);
    return differ;
}

int main(int argc, char **argv) {
    if (argc < 8) {
        fprintf(stderr, "usage: fmi_host VERSION LIBRARY TOKEN RESOURCE STOP STEP VR:KIND [VR:KIND ...]\n");
        return 1;
    }
    version = atoi(argv[1]);
    lib = open_library(argv[2]);
    if (!lib) {
        fprintf(stderr, "fmi_host: cannot load %s: %s\n", argv[2], load_error());
        return 1;
    }
    double stop = atof(argv[5]), h = atof(argv[6]);
    nvars = (size_t)(argc - 7);
    vars = calloc(nvars, sizeof(Var));
    printf("step,time");
    for (size_t j = 0; j < nvars; j++) {
        if (sscanf(argv[7 + j], "%u:%c", &vars[j].vr, &vars[j].kind) != 2 || !strchr("rib", vars[j].kind)) {
            fprintf(stderr, "fmi_host: bad variable %s\n", argv[7 + j]);
            return 1;
        }
        printf(",%s", argv[7 + j]);
    }
    putchar('\n');
    long n = (long)(stop / h + 0.5), mid = n / 2;
    Value *rows = malloc((n + 1) * nvars * sizeof(Value));
    void *saved[2] = {NULL, NULL};
    instantiate(argv[3], argv[4], stop);
    record(rows, 0);
    for (long k = 0; k < n; k++) {
        if (k == mid) {
            saved[0] = save_state(0);
            saved[1] = save_state(1);
        }
        do_step(k * h, h);
        record(rows, k + 1);
    }
    for (long k = 0; k <= n; k++) print_row(rows, k, h);
    static const char *how[2] = {"get/set", "serialized"};
    int status = 0;
    for (int c = 0; c < 2; c++) {
        long differ = repeat_from(saved[c], rows, mid, n, h);
        printf("# state %s: %ld steps from step %ld, %ld differ\n", how[c], n - mid, mid, differ);
        if (differ) status = 2;
    }
    finish();
    fflush(stdout);
    return status;
}
