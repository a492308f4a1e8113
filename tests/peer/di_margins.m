% di_margins.m: GNU Octave's margins of sampled loops whose open loop starts as a pure double
% integrator (arg L -> -180 deg as w -> 0), the peer of hddyn's hdd_dlti_margins on them
% (tests/unit/test_dlti_octave.c, test_double_integrator_margins).
%
% Usage: octave --no-gui --norc -q tests/peer/di_margins.m OUTDIR
% Writes OUTDIR/di_margins.csv: loop,kind,freq_hz,re,im with kind
%   gm_root  every z on the unit circle (|z| - 1 < sqrt(eps), 0 < w <= pi/T) where Im L = 0,
%            from the roots of the polynomial margin.m forms (num(z) den(1/z) - num(1/z) den(z)),
%            with L there (re, im);
%   pm_root  the same for |L| = 1 (num(z) num(1/z) - den(z) den(1/z));
%   margin   the control package's margin(): re = gain margin [dB], im = phase margin [deg],
%            freq_hz = the phase-margin frequency; the gain-margin frequency in the next row
%            (kind margin_wgm, re = its frequency [Hz]).
%
% Nothing comes from hddyn: the plant is c2d(kp / s^2, T, 'zoh') of the control package, the
% controllers tf objects in z. T = 50 us (3000 rpm x 400 sectors), kp = 7 m/(N s^2), the thesis's
% PD gains K1 = 177e3 N/m, K2 = 141 N s/m:
%   1  PD (backward difference) x plant
%   2  PD x plant x z^-1 (a whole-sample input delay)
%   3  PID (Tustin, filtered derivative: kp 177e3, ki = kp 2 pi 20 Hz, kd 141, fd 5 kHz) x plant:
%      L ~ 1/s^3 at low frequency, a true phase crossover there
%   4  K1 x plant: arg L = -180 - w T / 2, below -180 deg at every frequency (no phase crossover)
pkg load control
args = argv();
outdir = args{1};
T = 50e-6; kp = 7; K1 = 177e3; K2 = 141;
z = tf('z', T);
P = c2d(tf(kp, [1 0 0]), T, 'zoh');
Cpd = tf([K1 + K2 / T, -K2 / T], [1 0], T);
ki = K1 * 2 * pi * 20; kd = K2; wd = 2 * pi * 5000;
s = tf('s');
Cpid = c2d(K1 + ki / s + kd * s / (1 + s / wd), T, 'tustin');
loops = {Cpd * P, Cpd * P / z, Cpid * P, K1 * P};
f = fopen(fullfile(outdir, 'di_margins.csv'), 'w');
fprintf(f, 'loop,kind,freq_hz,re,im\n');
for k = 1:numel(loops)
  L = minreal(loops{k}, 1e-12);
  [num, den] = tfdata(L, 'v');
  nr = fliplr(num); dr = fliplr(den);
  nl = numel(num); dl = numel(den);
  % margin.m's polynomials in z (num(1/z) z^(nl-1) is fliplr(num))
  ninv = conv(nr, [1 zeros(1, dl - 1)]); dinv = conv(dr, [1 zeros(1, nl - 1)]);
  p1 = conv(num, dinv); p2 = conv(ninv, den); n = max(numel(p1), numel(p2));
  gmp = [zeros(1, n - numel(p1)) p1] - [zeros(1, n - numel(p2)) p2];
  q1 = conv(num, ninv); q2 = conv(den, dinv); n = max(numel(q1), numel(q2));
  pmp = [zeros(1, n - numel(q1)) q1] - [zeros(1, n - numel(q2)) q2];
  kinds = {'gm_root', 'pm_root'}; polys = {gmp, pmp};
  for j = 1:2
    r = roots(polys{j});
    r = r(abs(abs(r) - 1) < sqrt(eps));
    for q = 1:numel(r)
      w = angle(r(q)) / T;
      if w <= 0, continue; end
      Lz = polyval(num, exp(1i * w * T)) / polyval(den, exp(1i * w * T));
      fprintf(f, '%d,%s,%.17g,%.17g,%.17g\n', k, kinds{j}, w / (2 * pi), real(Lz), imag(Lz));
    end
  end
  [gm, pm, wgm, wpm] = margin(L);
  fprintf(f, '%d,margin,%.17g,%.17g,%.17g\n', k, wpm / (2 * pi), 20 * log10(gm), pm);
  fprintf(f, '%d,margin_wgm,0,%.17g,0\n', k, wgm / (2 * pi));
end
fclose(f);
