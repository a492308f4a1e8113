/* rng.c: Philox4x32-10, the counter-based generator of Salmon, Moraes, Dror and Shaw,
 * "Parallel random numbers: as easy as 1, 2, 3" (SC'11), and the uniform / normal draws the
 * sweep builds from it. A counter-based generator has no state: the numbers for a point are
 * a pure function of (seed, counter), so they do not depend on which thread or rank draws
 * them or in what order. Checked against the Random123 known-answer vectors. */
#include <math.h>

#include "hddyn/sweep.h"

#define HDD_TWO_PI 6.283185307179586476925286766559

#define PHILOX_M0 UINT32_C(0xD2511F53)
#define PHILOX_M1 UINT32_C(0xCD9E8D57)
#define PHILOX_W0 UINT32_C(0x9E3779B9)
#define PHILOX_W1 UINT32_C(0xBB67AE85)

static void mulhilo(uint32_t a, uint32_t b, uint32_t *hi, uint32_t *lo)
{
    uint64_t p = (uint64_t)a * (uint64_t)b;
    *hi = (uint32_t)(p >> 32);
    *lo = (uint32_t)p;
}

void hdd_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4])
{
    uint32_t c0 = ctr[0], c1 = ctr[1], c2 = ctr[2], c3 = ctr[3];
    uint32_t k0 = key[0], k1 = key[1];
    for (int round = 0; round < 10; round++) {
        if (round > 0) {
            k0 += PHILOX_W0;
            k1 += PHILOX_W1;
        }
        uint32_t hi0, lo0, hi1, lo1;
        mulhilo(PHILOX_M0, c0, &hi0, &lo0);
        mulhilo(PHILOX_M1, c2, &hi1, &lo1);
        uint32_t n0 = hi1 ^ c1 ^ k0, n2 = hi0 ^ c3 ^ k1;
        c0 = n0;
        c1 = lo1;
        c2 = n2;
        c3 = lo0;
    }
    out[0] = c0;
    out[1] = c1;
    out[2] = c2;
    out[3] = c3;
}

/* 53 random bits mapped to the centre of one of 2^53 equal cells of (0, 1): never 0 or 1. */
static double to_unit(uint32_t hi, uint32_t lo)
{
    uint64_t bits = (((uint64_t)hi << 32) | lo) >> 11;
    return ((double)bits + 0.5) * 0x1p-53;
}

void hdd_sweep_uniform2(uint64_t seed, uint64_t c0, uint64_t c1, double u[2])
{
    const uint32_t key[2] = {(uint32_t)seed, (uint32_t)(seed >> 32)};
    const uint32_t ctr[4] = {(uint32_t)c0, (uint32_t)(c0 >> 32), (uint32_t)c1, (uint32_t)(c1 >> 32)};
    uint32_t out[4];
    hdd_philox4x32_10(ctr, key, out);
    u[0] = to_unit(out[0], out[1]);
    u[1] = to_unit(out[2], out[3]);
}

double hdd_sweep_normal(uint64_t seed, uint64_t c0, uint64_t c1)
{
    double u[2];
    hdd_sweep_uniform2(seed, c0, c1, u);
    return sqrt(-2.0 * log(u[0])) * cos(HDD_TWO_PI * u[1]);
}
