/* bench/lib/probe.c: how much faster this machine runs work on all its threads than on one,
 * at the moment it is asked — the ceiling that the 1→N column of bench/run is read against.
 *
 * Two kinds of work, each split evenly between the threads:
 * - "speedup": arithmetic only, eight independent chains of double multiply-adds per thread,
 *   no memory traffic and nothing shared, so on N free cores it runs N times faster;
 * - "memory_speedup": reading an 8 MiB buffer (one load per 64-byte line, passes over it), each
 *   thread its own slice: a working set within a server's last-level cache, the same on one
 *   thread and on N, so it too runs N times faster where each core's path to that cache is its
 *   own and no one else is using it — and slower where the cache or the memory bus is shared.
 * Each pair times the work on one thread, then on all N; the JSON line gives, for each kind,
 * the median of the pairs' speed-ups (and their extremes). N is the number of CPUs the
 * process may run on. The N − 1 helper threads are started once and spin between pairs, as
 * a render pool's workers do, so a pair times the work and not thread start-up. A virtual
 * machine whose vCPUs share their host's cores with other guests shows it here: the speed-up
 * falls below N by as much as the host takes.
 *
 * Usage: probe [PAIRS [SCALE]]   (default 15 pairs of each kind; SCALE 5: 5 million chain steps
 *        and 60 passes over the buffer, about 25 ms each on one thread here)
 * Build: cc -O2 -pthread -o probe probe.c   (bench/run builds it into bench/out/)
 */
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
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
static double chains(long steps, long thread, long threads) {
    (void)thread, (void)threads;
    double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    const double a = 0.999999, b = 1e-7;
    for (long i = 0; i < steps; i++)
        for (int c = 0; c < 8; c++) x[c] = x[c] * a + b;
    double s = 0;
    for (int c = 0; c < 8; c++) s += x[c];
    return s;
}

#define BUFFER_BYTES (8L << 20)
#define LINE_WORDS 8 /* 64-byte lines of 8-byte words */
static uint64_t *buffer;

/* `passes` passes over this thread's slice of the buffer, one load per line; the pass number
 * in the sum keeps the compiler from summing the slice once. */
static double reads(long passes, long thread, long threads) {
    long lines = BUFFER_BYTES / 8 / LINE_WORDS;
    long first = lines * thread / threads, end = lines * (thread + 1) / threads;
    uint64_t s = 0;
    for (long p = 0; p < passes; p++)
        for (long i = first; i < end; i++) s += buffer[i * LINE_WORDS] ^ (uint64_t)p;
    return (double)s;
}

typedef double (*work_fn)(long units, long thread, long threads);

static atomic_long generation; /* bumped by the main thread to start a round of work */
static atomic_int done;        /* helpers that finished the current round */
static atomic_int quit;
static work_fn round_work;     /* the current round's work, */
static long round_units;       /* its size (each thread's), */
static long round_threads;     /* and how many threads share it */
static volatile double sink;

static void *helper(void *arg) {
    long thread = (long)(intptr_t)arg, seen = 0;
    for (;;) {
        long g;
        while ((g = atomic_load(&generation)) == seen && !atomic_load(&quit)) {
        }
        if (atomic_load(&quit)) return NULL;
        seen = g;
        sink = round_work(round_units, thread, round_threads);
        atomic_fetch_add(&done, 1);
    }
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

struct figure {
    double median, min, max;
};

/* The median, lowest and highest speed-up over `pairs` pairs of `fn`'s work on one thread and
 * on all `n` (`speedup`: room for `pairs`). */
static struct figure pairs_of(work_fn fn, long one_thread_units, long per_thread_units, long n, int pairs,
                              double *speedup) {
    sink = fn(one_thread_units / 4, 0, 1); /* warm up */
    for (int p = 0; p < pairs; p++) {
        double t0 = seconds();
        sink = fn(one_thread_units, 0, 1);
        double one = seconds() - t0;

        round_work = fn, round_units = per_thread_units, round_threads = n;
        atomic_store(&done, 0);
        t0 = seconds();
        atomic_fetch_add(&generation, 1);
        sink = fn(per_thread_units, 0, n);
        while (atomic_load(&done) < n - 1) {
        }
        speedup[p] = one / (seconds() - t0);
    }
    qsort(speedup, (size_t)pairs, sizeof *speedup, cmp);
    double median = pairs % 2 ? speedup[pairs / 2] : (speedup[pairs / 2 - 1] + speedup[pairs / 2]) / 2;
    return (struct figure){median, speedup[0], speedup[pairs - 1]};
}

int main(int argc, char **argv) {
    int pairs = argc > 1 ? atoi(argv[1]) : 15;
    long scale = argc > 2 ? atol(argv[2]) : 5;
    /* The CPUs this process may run on (as shadekit's thread pool counts them). */
    cpu_set_t allowed;
    long n = sched_getaffinity(0, sizeof allowed, &allowed) == 0 ? CPU_COUNT(&allowed)
                                                                  : sysconf(_SC_NPROCESSORS_ONLN);
    if (pairs < 1 || pairs > 10000 || scale < 1 || scale > 1000 || n < 1 || n > 1024) {
        fprintf(stderr, "usage: probe [PAIRS (1-10000) [SCALE (1-1000)]]\n");
        return 2;
    }
    pthread_t *pool = calloc((size_t)n, sizeof *pool);
    double *speedup = calloc((size_t)pairs, sizeof *speedup);
    buffer = malloc(BUFFER_BYTES);
    if (!pool || !speedup || !buffer) return 1;
    for (long i = 0; i < BUFFER_BYTES / 8; i++) buffer[i] = (uint64_t)i * 2654435761u;
    for (long t = 1; t < n; t++)
        if (pthread_create(&pool[t], NULL, helper, (void *)(intptr_t)t) != 0) {
            fprintf(stderr, "probe: cannot start thread %ld\n", t);
            return 1;
        }
    long steps = scale * 1000000L, passes = scale * 12;
    struct figure arithmetic = pairs_of(chains, steps, steps / n, n, pairs, speedup);
    /* Every thread makes all the passes over its slice: the same lines read as on one thread. */
    struct figure memory = pairs_of(reads, passes, passes, n, pairs, speedup);
    atomic_store(&quit, 1);
    for (long t = 1; t < n; t++) pthread_join(pool[t], NULL);
    printf("{\"threads\": %ld, \"pairs\": %d, \"speedup\": %.4f, \"speedup_min\": %.4f, \"speedup_max\": %.4f, "
           "\"memory_speedup\": %.4f, \"memory_speedup_min\": %.4f, \"memory_speedup_max\": %.4f}\n",
           n, pairs, arithmetic.median, arithmetic.min, arithmetic.max, memory.median, memory.min, memory.max);
    return 0;
}
