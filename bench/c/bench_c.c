/* `make bench-c`, the C side: the workloads of bench/c/workloads.txt through the installed C
 * library (linked as a C program links it: pkg-config, the shared library). Prints one line per
 * workload: KIND SPEC DIRECTION N NS_PER_POINT (the best of several runs, in CPU time). Single-threaded: run
 * with RAYON_NUM_THREADS=1 (bench_c.py does), as the Rust side. */
#include <sds.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The process's CPU time (every thread's, the pool's included): preemption on a shared machine
 * does not inflate it, as it does wall time. bench_rust.rs reads the same clock. */
static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The points of a workload, as bench_rust.rs makes them (same formulas, same doubles). */
static void points(int space, size_t n, double *a, double *b) {
    for (size_t i = 0; i < n; i++) {
        double f1 = (double)((i * 7919) % n) / (double)n, f2 = (double)((i * 104729) % n) / (double)n;
        switch (space) {
        case SDS_SPHERE: a[i] = -3.0 + 6.0 * f1, b[i] = -1.5 + 3.0 * f2; break;
        case SDS_HEMISPHERE: a[i] = -3.0 + 6.0 * f1, b[i] = 1.5 * f2; break;
        case SDS_DISC: a[i] = 0.7 * (2 * f1 - 1), b[i] = 0.7 * (2 * f2 - 1); break;
        default: a[i] = 0.99 * (2 * f1 - 1), b[i] = 0.99 * (2 * f2 - 1); break;
        }
    }
}

volatile double sink;

int main(int argc, char **argv) {
    const char *list = argc > 1 ? argv[1] : "bench/c/workloads.txt";
    double budget = argc > 2 ? atof(argv[2]) : 0.3; /* seconds per workload */
    FILE *f = fopen(list, "r");
    if (!f) {
        perror(list);
        return 2;
    }
    char line[512], kind[32], spec[256], dir[32];
    size_t n;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || sscanf(line, "%31s %255s %31s %zu", kind, spec, dir, &n) != 4) continue;
        char err[512];
        sds_mapping *m = sds_parse(spec, err, sizeof err);
        if (!m) {
            fprintf(stderr, "%s: %s\n", spec, err);
            return 2;
        }
        int fwd = !strcmp(dir, "forward");
        double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
        double *ab = malloc(2 * n * sizeof *ab), *xy = malloc(2 * n * sizeof *xy);
        float *a32 = malloc(n * sizeof *a32), *b32 = malloc(n * sizeof *b32), *x32 = malloc(n * sizeof *x32), *y32 = malloc(n * sizeof *y32);
        float *ab32 = malloc(2 * n * sizeof *ab32), *xy32 = malloc(2 * n * sizeof *xy32);
        points(fwd ? sds_domain(m) : sds_codomain(m), n, a, b);
        for (size_t i = 0; i < n; i++) {
            ab[2 * i] = a[i], ab[2 * i + 1] = b[i];
            a32[i] = (float)a[i], b32[i] = (float)b[i];
            ab32[2 * i] = a32[i], ab32[2 * i + 1] = b32[i];
        }
        int (*one)(const sds_mapping *, double, double, double *, double *) = fwd ? sds_forward : sds_inverse;
        int (*batch)(const sds_mapping *, size_t, const double *, ptrdiff_t, const double *, ptrdiff_t, double *, ptrdiff_t, double *, ptrdiff_t, unsigned) = fwd ? sds_forward_f64 : sds_inverse_f64;
        int (*batch32)(const sds_mapping *, size_t, const float *, ptrdiff_t, const float *, ptrdiff_t, float *, ptrdiff_t, float *, ptrdiff_t, unsigned) = fwd ? sds_forward_f32 : sds_inverse_f32;
        double best = INFINITY, spent = 0;
        for (int rep = 0; rep < 1000 && (rep < 5 || spent < budget); rep++) {
            double t0 = now();
            if (!strcmp(kind, "one")) {
                double s = 0, p, q;
                for (size_t i = 0; i < n; i++) {
                    one(m, a[i], b[i], &p, &q);
                    s += p + q;
                }
                sink = s;
            } else if (!strcmp(kind, "plain")) {
                batch(m, n, a, 1, b, 1, x, 1, y, 1, 0);
            } else if (!strcmp(kind, "serial")) {
                batch(m, n, a, 1, b, 1, x, 1, y, 1, SDS_SERIAL);
            } else if (!strcmp(kind, "strided")) {
                batch(m, n, ab, 2, ab + 1, 2, xy, 2, xy + 1, 2, 0);
            } else if (!strcmp(kind, "plain32")) {
                batch32(m, n, a32, 1, b32, 1, x32, 1, y32, 1, 0);
            } else if (!strcmp(kind, "strided32")) {
                batch32(m, n, ab32, 2, ab32 + 1, 2, xy32, 2, xy32 + 1, 2, 0);
            } else {
                fprintf(stderr, "unknown kind %s\n", kind);
                return 2;
            }
            double t = now() - t0;
            spent += t;
            if (t < best) best = t;
        }
        printf("%s %s %s %zu %.4f\n", kind, spec, dir, n, best * 1e9 / (double)n);
        fflush(stdout);
        free(a), free(b), free(x), free(y), free(ab), free(xy), free(a32), free(b32), free(x32), free(y32), free(ab32), free(xy32);
        sds_free(m);
    }
    fclose(f);
    return 0;
}
