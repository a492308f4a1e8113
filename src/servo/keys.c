/* keys.c: the scenario keys of `hddyn servo` (docs/servo.md). Defaults are the IEEJ/NSS HDD
 * benchmark's v1 problem (Ver. 3.1, 2007) where it has a value: 7200 rpm, 220 sectors, 2x
 * multirate, 1000 revolutions, 10 ms dropped, track pitch 0.254 um. */
#include <math.h>

#include "hddyn/servo.h"
#include "hddyn/servo_pivot.h"
#include "servo_internal.h"

#define INF HUGE_VAL
#define RATE_KEY(sec) \
    {sec, "rate", HDD_KEY_ENUM, "", "off", 0, 0, 0, "off|slow|fast", NULL, \
     "off: block not used; slow: runs at Ts; fast: runs at Ts/multirate (after every slow block)", 0, 0}
#define TF_KEYS(sec)                                                                                         \
    RATE_KEY(sec),                                                                                           \
        {sec, "num", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL,                                   \
         "numerator coefficients of z^0, z^-1, ... (controller output per error unit)", 0, 0},                    \
        {sec, "den", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL,                                   \
         "denominator coefficients of z^0, z^-1, ... (den[0] != 0)", 0, 0},                                   \
        {sec, "csv", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, NULL,                                            \
         "num and den from a CSV file instead (header, then rows num_k,den_k; relative to this file)", 0, 0}
#define SS_KEYS(sec)                                                                                         \
    RATE_KEY(sec),                                                                                           \
        {sec, "A", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL, "state matrix, n x n, row by row", 0, 0}, \
        {sec, "B", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL, "input column, n values", 0, 0},          \
        {sec, "C", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL, "output row, n values", 0, 0},            \
        {sec, "D", HDD_KEY_REAL, "", "0", -INF, INF, 0, NULL, NULL, "feedthrough", 0, 0},                    \
        {sec, "csv", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, NULL,                                            \
         "A, B, C, D from a CSV file instead (header, then n rows A_i,B_i and one row C,D; relative to this file)", 0, 0}

const hdd_key_spec hdd_servo_keys[] = {
    {"servo", "rpm", HDD_KEY_REAL, "rpm", "7200", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "spindle speed", 0, 0},
    {"servo", "sectors", HDD_KEY_INT, "1", "220", 2, 1e6, 0, NULL, NULL,
     "servo sectors (PES samples) per revolution: Ts = 60 / (rpm sectors)", 0, 0},
    {"servo", "multirate", HDD_KEY_INT, "1", "2", 1, HDD_SERVO_MAX_MULTIRATE, 0, NULL, NULL,
     "m: the plant input (and the fast controller blocks) update at Ts/m", 0, 0},
    {"servo", "revolutions", HDD_KEY_INT, "1", "1000", 3, 1e6, 0, NULL, NULL, "revolutions simulated", 0, 0},
    {"servo", "skip_ms", HDD_KEY_REAL, "ms", "10", 0, INF, 0, NULL, NULL,
     "transient dropped before the budget (the benchmark: 10 ms)", 0, 0},
    {"servo", "track_pitch", HDD_KEY_REAL, "m", "0.254e-6", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "track pitch (100 kTPI: 0.254 um), for nm and % of the track pitch", 0, 0},
    {"servo", "unit", HDD_KEY_ENUM, "", "track", 0, 0, 0, "track|m", NULL,
     "unit of the plant output and of every position input (RRO, flutter, noise)", 0, 0},
    {"servo", "pes_case", HDD_KEY_INT, "1", "1", 1, 1e9, 0, NULL, NULL,
     "case (1-based, in family order) whose PES is written to pes.csv and plotted", 0, 0},
    {"servo", "nrpe_spectral_points", HDD_KEY_INT, "1", "8192", 0, 1e7, 0, NULL, NULL,
     "N: intervals of the spectral cross-check of every case's predicted NRPE (the closed loop's squared "
     "response integrated on N + 1 frequencies; at least 16; 0: skip it, keep the Lyapunov prediction)", 0, 0},
    {"plant", "kind", HDD_KEY_ENUM, "", "modal", 0, 0, 0, "modal|pivot", NULL,
     "plant kind: modal (the table below) or pivot (the arm on the pivot with clearance, [pivot])", 0, 0},
    {"plant", "freq_hz", HDD_KEY_REAL_LIST, "Hz", NULL, 0, INF, 0, NULL, NULL,
     "modal table, column 1: natural frequency of each mode (0: rigid body 1/s^2)", 0, 0},
    {"plant", "zeta", HDD_KEY_REAL_LIST, "1", NULL, 0, INF, 0, NULL, NULL, "modal table, column 2: damping ratio", 0, 0},
    {"plant", "gain", HDD_KEY_REAL_LIST, "1", NULL, -INF, INF, 0, NULL, NULL,
     "modal table, column 3: modal gain g_i with its sign", 0, 0},
    {"plant", "kp", HDD_KEY_REAL, "unit/(s^2 A)", "3.744882e9", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "input gain Kp (the benchmark: Kf/(m Tp) = 0.9512/(1e-3 x 0.254e-6) track/(s^2 A))", 0, 0},
    {"plant", "delay_s", HDD_KEY_REAL, "s", "10e-6", 0, INF, 0, NULL, NULL, "input delay Td", 0, 0},
    {"plant", "dF_pct", HDD_KEY_REAL_LIST, "%", "0", -100, INF, 0, NULL, NULL,
     "frequency perturbation rows, one value per mode per row, row after row (f = f0 (1 + dF/100))", 0, 0},
    {"plant", "dZ_pct", HDD_KEY_REAL_LIST, "%", "0", -100, INF, 0, NULL, NULL, "damping perturbation rows", 0, 0},
    {"plant", "dG_pct", HDD_KEY_REAL_LIST, "%", "0", -INF, INF, 0, NULL, NULL,
     "modal gain perturbation rows (-200 flips the sign)", 0, 0},
    {"plant", "loopgain", HDD_KEY_REAL_LIST, "1", "1", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "loop-gain perturbations (multipliers of the plant input), e.g. 1, 1.1, 0.9", 0, 0},
    RATE_KEY("pid"),
    {"pid", "kp", HDD_KEY_REAL, "A/unit", "0", -INF, INF, 0, NULL, NULL, "proportional gain", 0, 0},
    {"pid", "ki", HDD_KEY_REAL, "A/(unit s)", "0", -INF, INF, 0, NULL, NULL, "integral gain", 0, 0},
    {"pid", "kd", HDD_KEY_REAL, "A s/unit", "0", -INF, INF, 0, NULL, NULL, "derivative gain", 0, 0},
    {"pid", "fd_hz", HDD_KEY_REAL, "Hz", "5000", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "derivative filter corner (below the block's Nyquist frequency); Tustin discretisation", 0, 0},
    RATE_KEY("pd"),
    {"pd", "k1", HDD_KEY_REAL, "A/unit", "0", -INF, INF, 0, NULL, NULL, "thesis PD law: position gain K1", 0, 0},
    {"pd", "k2", HDD_KEY_REAL, "A s/unit", "0", -INF, INF, 0, NULL, NULL,
     "thesis PD law: velocity gain K2 (backward difference)", 0, 0},
    RATE_KEY("leadlag"),
    {"leadlag", "k", HDD_KEY_REAL, "A/unit", "1", -INF, INF, 0, NULL, NULL, "DC gain", 0, 0},
    {"leadlag", "fz_hz", HDD_KEY_REAL, "Hz", "500", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "zero", 0, 0},
    {"leadlag", "fp_hz", HDD_KEY_REAL, "Hz", "3000", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "pole", 0, 0},
    TF_KEYS("tf1"),
    TF_KEYS("tf2"),
    TF_KEYS("tf3"),
    TF_KEYS("tf4"),
    TF_KEYS("tf5"),
    TF_KEYS("tf6"),
    TF_KEYS("tf7"),
    TF_KEYS("tf8"),
    SS_KEYS("ss1"),
    SS_KEYS("ss2"),
    SS_KEYS("ss3"),
    SS_KEYS("ss4"),
    RATE_KEY("lowpass"),
    {"lowpass", "freq_hz", HDD_KEY_REAL, "Hz", "8000", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "corner frequency", 0, 0},
    {"lowpass", "zeta", HDD_KEY_REAL, "1", "0.7", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "damping ratio", 0, 0},
    RATE_KEY("notch"),
    {"notch", "freq_hz", HDD_KEY_REAL_LIST, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "notch frequencies (one block per value), below the block's Nyquist frequency", 0, 0},
    {"notch", "depth_db", HDD_KEY_REAL_LIST, "dB", NULL, -INF, 0, HDD_KEY_MAX_OPEN, NULL, NULL,
     "gain at each notch frequency (one value, or one per notch)", 0, 0},
    {"notch", "width", HDD_KEY_REAL_LIST, "1", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "damping ratio of each notch's poles (one value, or one per notch)", 0, 0},
    {"rro", "order", HDD_KEY_REAL_LIST, "1", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "spindle harmonics: multiples of the rotation frequency", 0, 0},
    {"rro", "amp", HDD_KEY_REAL_LIST, "unit", NULL, 0, INF, 0, NULL, NULL, "amplitude of each harmonic (0-to-peak)", 0, 0},
    {"rro", "phase_rad", HDD_KEY_REAL_LIST, "rad", NULL, -INF, INF, 0, NULL, NULL,
     "phase of each harmonic: amp sin(2 pi order f_rot t + phase)", 0, 0},
    {"rro", "sequence", HDD_KEY_REAL_LIST, "unit", NULL, -INF, INF, 0, NULL, "rro_seq",
     "per-sector RRO added every revolution (sectors values)", 0, 0},
    {"rro", "sequence_csv", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, "rro_seq",
     "the same from a CSV file (header line, then sector,value rows; relative to this file)", 0, 0},
    {"rro", "whirl_station", HDD_KEY_INT, "1", "0", 0, HDD_ROTOR_MAX_STATIONS, 0, NULL, NULL,
     "add the unbalance whirl of the thesis spindle (the spindle command's defaults, Table 4.1) at this disk station (0: off)", 0, 0},
    {"rro", "whirl_me", HDD_KEY_REAL, "kg m", "5e-7", 0, INF, 0, NULL, NULL, "unbalance m e of every disk", 0, 0},
    {"rro", "whirl_zeta", HDD_KEY_REAL, "1", "0.01", 0, 1, HDD_KEY_MAX_OPEN, NULL, NULL,
     "modal damping of the whirl modes", 0, 0},
    {"rro", "whirl_gain", HDD_KEY_REAL, "1", "1", -INF, INF, 0, NULL, NULL,
     "fraction of the station's whirl seen by the head across the track", 0, 0},
    {"force", "asd", HDD_KEY_REAL, "A/sqrt(Hz)", "0", 0, INF, 0, NULL, NULL,
     "one-sided amplitude spectral density of the white force disturbance at the plant input (sigma per Tu "
     "sample: asd / sqrt(2 Tu))", 0, 0},
    {"force", "num", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL,
     "shaping filter numerator in z^-1 at Tu (optional)", 0, 0},
    {"force", "den", HDD_KEY_REAL_LIST, "", NULL, -INF, INF, 0, NULL, NULL, "shaping filter denominator", 0, 0},
    {"force", "seed", HDD_KEY_INT, "1", "1", 0, 9e15, 0, NULL, NULL, "random seed", 0, 0},
    {"flutter", "freq_hz", HDD_KEY_REAL_LIST, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "disk flutter modes: frequencies", 0, 0},
    {"flutter", "zeta", HDD_KEY_REAL_LIST, "1", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "damping ratios", 0, 0},
    {"flutter", "asd", HDD_KEY_REAL_LIST, "unit/sqrt(Hz)", NULL, 0, INF, 0, NULL, NULL,
     "amplitude spectral density of each mode's output at its frequency", 0, 0},
    {"flutter", "seed", HDD_KEY_INT, "1", "3", 0, 9e15, 0, NULL, NULL, "random seed", 0, 0},
    {"noise", "sigma", HDD_KEY_REAL, "unit", "0", 0, INF, 0, NULL, NULL, "PES sensor noise, sigma per sample", 0, 0},
    {"noise", "seed", HDD_KEY_INT, "1", "2", 0, 9e15, 0, NULL, NULL, "random seed", 0, 0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
    {"output", "pes_csv", HDD_KEY_BOOL, "", "true", 0, 0, 0, NULL, NULL, "write pes.csv (one row per PES sample)", 0, 0},
    /* the [pivot] keys of plant.kind = pivot (servo_pivot.h) */
    HDD_SERVO_PIVOT_KEY_SPECS,
};
const size_t hdd_servo_nkeys = sizeof hdd_servo_keys / sizeof hdd_servo_keys[0];
