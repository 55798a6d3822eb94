"""The piston wavemaker: wave theory, paddle signals, the linear prediction of the waves it
makes. Pure theory and signals: nothing here knows about cases (``setup.wavemaker`` turns a
case's ``[wavemaker]`` table into a signal and a prediction).

* ``theory``: dispersion, transfer functions (first order, evanescent modes, Madsen's second
  order), group speed, the JONSWAP spectrum; pure numpy.
* ``signals``: the paddle motions (segments, regular, series, spectrum), the ramp, sampling
  helpers; pure numpy and scipy.
* ``prediction``: the linear-theory elevation at any point of the flume for any signal.

The names of ``theory`` and ``signals`` are importable from here, as they were from the single
module this package replaces.
"""
from sphwave_cli.wavemaker.signals import (
    PaddleSignal,
    RegularSignal,
    SegmentsSignal,
    SeriesSignal,
    SpectrumSignal,
    max_speed,
    motion_table,
    ramp,
)
from sphwave_cli.wavemaker.theory import (
    G,
    group_speed,
    jonswap,
    piston_transfer,
    wavenumber,
)

__all__ = [
    "G",
    "wavenumber",
    "group_speed",
    "piston_transfer",
    "jonswap",
    "ramp",
    "PaddleSignal",
    "SegmentsSignal",
    "RegularSignal",
    "SeriesSignal",
    "SpectrumSignal",
    "max_speed",
    "motion_table",
]
