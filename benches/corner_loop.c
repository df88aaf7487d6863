/* Hand-written C baseline for benches/bench_contour.py: the 2-axis simple-servo (no state line) corner run
 * of the UBC master/slave controller, the same arithmetic as axislab_core::machine::simulate.
 *
 * Usage: corner_loop REF_FILE OUT_FILE REPS
 *   REF_FILE  little-endian int64 n, then n*2 float64: the slave reference positions R[k][axis] (row-major).
 *   OUT_FILE  written after timing: n*2 float64, the recorded positions of the last repetition.
 *
 * Row k (t = k*dT) measures floor(theta), forms e = R[min(k+1, n-1)] - m (the core releases the next
 * sample before it closes the loop), runs the lead-lag filter and the D/A, records the row, and (except
 * on the last row) integrates the plant over dT by Heun's rule in 3 substeps, as the core does: a step
 * whose first stage is within the current limit is the substeps composed into one affine map, one that is
 * past the limit throughout is Heun's exact answer for a constant acceleration, and one that crosses the
 * limit takes the substeps one by one (axislab_core::axis::dc_servo::Composed). Every row stores
 * time, reference, position, error, filter output, voltage and current into preallocated arrays
 * (axes interleaved, row*2 + axis, as the core does).
 *
 * Timed two ways, best of REPS each:
 *   reuse  - output arrays allocated once and reused by every repetition (the brief's baseline);
 *   alloc  - arrays malloc'ed and freed every repetition, as the core allocates its result per call.
 * Prints key=value lines.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NA 2
#define KP 33.98971469575208
#define FA 0.9014942452054795
#define FB (-0.33333333333333337)
#define KT 0.2967
#define JE 0.9636e-3
#define KA 13.6136
#define KTSA 0.047
#define KE 636.6198
#define IMAX 10.0
#define KD 0.0049
#define DAC_MAX 2048.0
#define DT 0.5e-3
#define SUBSTEPS 3

typedef struct {
    double *time, *ref, *pos, *err, *out, *volt, *cur;
} Rec;

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

static inline double icmd(double v, double omega) { return clampd((v - KTSA * omega) * KA, -IMAX, IMAX); }

/* The composed map of SUBSTEPS Heun substeps of the unsaturated plant, made as the core makes it. */
static void compose(double map[4]) {
    const double h = DT / (double)SUBSTEPS;
    const double alpha = KT * KA / JE, g = h * alpha * KTSA;
    const double sp = 1.0 - g + 0.5 * g * g, sr = h * alpha * (1.0 - 0.5 * g);
    const double sq = h * KE * (1.0 - 0.5 * g), ss = 0.5 * h * h * alpha * KE;
    double ww = 1.0, wv = 0.0, tw = 0.0, tv = 0.0;
    for (int s = 0; s < SUBSTEPS; s++) {
        double tw1 = tw + sq * ww, tv1 = tv + sq * wv + ss;
        double ww1 = sp * ww, wv1 = sp * wv + sr;
        ww = ww1, wv = wv1, tw = tw1, tv = tv1;
    }
    map[0] = ww, map[1] = wv, map[2] = tw, map[3] = tv;
}

static inline double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : (signbit(x) ? -1.0 : 1.0)); }

static void run(const double *R, int64_t n, Rec *r) {
    double omega[NA], theta[NA], cur[NA], eprev[NA], oprev[NA], map[4];
    const double h = DT / (double)SUBSTEPS;
    compose(map);
    for (int i = 0; i < NA; i++) {
        omega[i] = 0.0;
        theta[i] = R[i];
        cur[i] = 0.0;
        eprev[i] = 0.0;
        oprev[i] = 0.0;
    }
    for (int64_t k = 0; k < n; k++) {
        const int64_t idx = k + 1 < n ? k + 1 : n - 1;
        r->time[k] = (double)k * DT;
        for (int i = 0; i < NA; i++) {
            const double m = floor(theta[i]);
            const double ref = R[idx * NA + i];
            const double e = ref - m;
            const double o = KP * (e - FA * eprev[i]) - FB * oprev[i];
            eprev[i] = e;
            oprev[i] = o;
            const double v = round(clampd(o, -DAC_MAX, DAC_MAX)) * KD;
            const int64_t j = k * NA + i;
            r->ref[j] = ref;
            r->pos[j] = theta[i];
            r->err[j] = e;
            r->out[j] = o;
            r->volt[j] = v;
            r->cur[j] = cur[i];
            if (k + 1 < n) {
                double w = omega[i], th = theta[i];
                const double first = (v - KTSA * w) * KA;
                if (fabs(first) <= IMAX) {
                    omega[i] = map[0] * w + map[1] * v;
                    theta[i] = th + (map[2] * w + map[3] * v);
                } else {
                    const double accel = KT * (sgn(first) * IMAX) / JE, w_end = w + DT * accel;
                    if ((v - KTSA * w_end) * KA * sgn(first) >= IMAX) {
                        omega[i] = w_end;
                        theta[i] = th + KE * (DT * w + 0.5 * accel * DT * DT);
                    } else {
                        for (int s = 0; s < SUBSTEPS; s++) {
                            const double k1w = KT * icmd(v, w) / JE;
                            const double w2 = w + h * k1w;
                            const double k2w = KT * icmd(v, w2) / JE;
                            const double w1 = w + 0.5 * h * (k1w + k2w);
                            th = th + 0.5 * h * (KE * w + KE * w2);
                            w = w1;
                        }
                        omega[i] = w;
                        theta[i] = th;
                    }
                }
                w = omega[i];
                cur[i] = icmd(v, w);
            }
        }
    }
}

static void rec_alloc(Rec *r, int64_t n) {
    size_t rows = (size_t)n * sizeof(double), cells = rows * NA;
    r->time = malloc(rows);
    r->ref = malloc(cells);
    r->pos = malloc(cells);
    r->err = malloc(cells);
    r->out = malloc(cells);
    r->volt = malloc(cells);
    r->cur = malloc(cells);
    if (!r->time || !r->ref || !r->pos || !r->err || !r->out || !r->volt || !r->cur) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
}

static void rec_free(Rec *r) {
    free(r->time);
    free(r->ref);
    free(r->pos);
    free(r->err);
    free(r->out);
    free(r->volt);
    free(r->cur);
}

static double checksum(const Rec *r, int64_t n) {
    double s = 0.0;
    for (int64_t j = 0; j < n * NA; j++) s += r->pos[j] + r->cur[j] + r->volt[j];
    return s;
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s REF_FILE OUT_FILE REPS\n", argv[0]);
        return 2;
    }
    int reps = atoi(argv[3]);
    if (reps < 1) reps = 1;
    FILE *f = fopen(argv[1], "rb");
    int64_t n = 0;
    if (!f || fread(&n, sizeof n, 1, f) != 1 || n < 1) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    double *R = malloc((size_t)n * NA * sizeof(double));
    if (!R || fread(R, sizeof(double), (size_t)n * NA, f) != (size_t)n * NA) {
        fprintf(stderr, "short reference file\n");
        return 1;
    }
    fclose(f);

    /* Arrays reused across repetitions. */
    Rec r;
    rec_alloc(&r, n);
    double best_reuse = INFINITY, sink = 0.0;
    for (int rep = 0; rep < reps; rep++) {
        double t0 = now();
        run(R, n, &r);
        double t1 = now();
        sink += r.pos[(n - 1) * NA];
        if (t1 - t0 < best_reuse) best_reuse = t1 - t0;
    }

    /* Arrays allocated and freed on every repetition. */
    double best_alloc = INFINITY;
    for (int rep = 0; rep < reps; rep++) {
        Rec q;
        double t0 = now();
        rec_alloc(&q, n);
        run(R, n, &q);
        double t1 = now();
        sink += q.pos[(n - 1) * NA];
        rec_free(&q);
        if (t1 - t0 < best_alloc) best_alloc = t1 - t0;
    }

    printf("steps=%lld\n", (long long)n);
    printf("reps=%d\n", reps);
    printf("best_s_reuse=%.9e\n", best_reuse);
    printf("steps_per_s_reuse=%.6e\n", (double)n / best_reuse);
    printf("best_s_alloc=%.9e\n", best_alloc);
    printf("steps_per_s_alloc=%.6e\n", (double)n / best_alloc);
    printf("final_x=%.17g\n", r.pos[(n - 1) * NA + 0]);
    printf("final_y=%.17g\n", r.pos[(n - 1) * NA + 1]);
    printf("checksum=%.17g\n", checksum(&r, n));
    printf("sink=%.6g\n", sink);

    FILE *o = fopen(argv[2], "wb");
    if (!o || fwrite(r.pos, sizeof(double), (size_t)n * NA, o) != (size_t)n * NA) {
        fprintf(stderr, "cannot write %s\n", argv[2]);
        return 1;
    }
    fclose(o);
    rec_free(&r);
    free(R);
    return 0;
}
