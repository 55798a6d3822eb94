"""What a run's records mean: measures computed from gauges, snapshots or any arrays, each
tested on synthetic data with a known answer.

* ``flow``: dam-break error measures against Koshizuka & Oka (1996), convergence order,
  energies, wave breaking, standing-wave decay, pressure noise;
* ``waves``: wave-gauge records (zero crossings, harmonics, spectra, reflection, decay);
* ``impact``: wall-pressure impacts (Lobovsky et al. 2014: onset, rise and decay times, peaks
  of moving averages, pressure impulse).
"""
