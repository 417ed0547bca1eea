/* bench/lib/probe.c: how much faster this machine runs work on all its threads than on one,
 * at the moment it is asked — the ceiling that the 1→N column of bench/run is read against.
 *
 * The work is arithmetic only: eight independent chains of double multiply-adds per thread,
 * no memory traffic and nothing shared, split evenly between the threads, so on N free cores
 * it runs N times faster. Each pair times the work on one thread, then on all N; the JSON
 * line gives the median of the pairs' speed-ups (and their extremes). N is the number of CPUs
 * the process may run on. The N − 1 helper threads are started once and spin between pairs, as
 * a render pool's workers do, so a pair times the work and not thread start-up. A virtual
 * machine whose vCPUs share their host's cores with other guests shows it here: the speed-up
 * falls below N by as much as the host takes.
 *
 * Usage: probe [PAIRS [MILLIONS]]   (default 15 pairs of 5 million chain steps)
 * Build: cc -O2 -pthread -o probe probe.c   (bench/run builds it into bench/out/)
 */
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

static double seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* `steps` steps of eight chains that do not depend on each other (so the FP units, not one
 * chain's latency, bound the speed); the sum keeps the compiler from dropping the loop. */
static double chains(long steps) {
    double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    const double a = 0.999999, b = 1e-7;
    for (long i = 0; i < steps; i++)
        for (int c = 0; c < 8; c++) x[c] = x[c] * a + b;
    double s = 0;
    for (int c = 0; c < 8; c++) s += x[c];
    return s;
}

static atomic_long generation; /* bumped by the main thread to start a round of work */
static atomic_int done;        /* helpers that finished the current round */
static atomic_int quit;
static long share;             /* steps per thread in the current round */
static volatile double sink;

static void *helper(void *arg) {
    (void)arg;
    long seen = 0;
    for (;;) {
        long g;
        while ((g = atomic_load(&generation)) == seen && !atomic_load(&quit)) {
        }
        if (atomic_load(&quit)) return NULL;
        seen = g;
        sink = chains(share);
        atomic_fetch_add(&done, 1);
    }
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    int pairs = argc > 1 ? atoi(argv[1]) : 15;
    long steps = (argc > 2 ? atol(argv[2]) : 5) * 1000000L;
    /* The CPUs this process may run on (as shadekit's thread pool counts them). */
    cpu_set_t allowed;
    long n = sched_getaffinity(0, sizeof allowed, &allowed) == 0 ? CPU_COUNT(&allowed) : sysconf(_SC_NPROCESSORS_ONLN);
    if (pairs < 1 || pairs > 10000 || steps < 1 || n < 1 || n > 1024) {
        fprintf(stderr, "usage: probe [PAIRS (1-10000) [MILLIONS of steps (>= 1)]]\n");
        return 2;
    }
    pthread_t *threads = calloc((size_t)n, sizeof *threads);
    double *speedup = calloc((size_t)pairs, sizeof *speedup);
    if (!threads || !speedup) return 1;
    for (long t = 1; t < n; t++)
        if (pthread_create(&threads[t], NULL, helper, NULL) != 0) {
            fprintf(stderr, "probe: cannot start thread %ld\n", t);
            return 1;
        }
    sink = chains(steps / 4); /* warm up */
    for (int p = 0; p < pairs; p++) {
        double t0 = seconds();
        sink = chains(steps);
        double one = seconds() - t0;

        share = steps / n;
        atomic_store(&done, 0);
        t0 = seconds();
        atomic_fetch_add(&generation, 1);
        sink = chains(share);
        while (atomic_load(&done) < n - 1) {
        }
        double all = seconds() - t0;
        speedup[p] = one / all;
    }
    atomic_store(&quit, 1);
    for (long t = 1; t < n; t++) pthread_join(threads[t], NULL);
    qsort(speedup, (size_t)pairs, sizeof *speedup, cmp);
    double median = pairs % 2 ? speedup[pairs / 2] : (speedup[pairs / 2 - 1] + speedup[pairs / 2]) / 2;
    printf("{\"threads\": %ld, \"pairs\": %d, \"speedup\": %.4f, \"min\": %.4f, \"max\": %.4f}\n", n, pairs, median,
           speedup[0], speedup[pairs - 1]);
    return 0;
}
