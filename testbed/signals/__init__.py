"""The signals layer: recorded and simulated signals, read, resampled, checked, in SI units.

Below every other layer of ``testbed`` (it imports only :mod:`fdi.errors` and
:mod:`testbed.errors`)::

    streams    Stream (a column's own samples), RawLog (a file read into streams), time columns
    readers    CSV, Parquet, PX4 ULog, the ALFA shapes (alfa), the table logs of ``testbed identify``
    resample   streams onto one grid without look-ahead: holds and gaps marked, never invented
    validity   data-validity checks of one channel: dropout, frozen, out of range, rate jump
    units      the one unit table (log units, the model's, JSBSim's imperial units)
    flight     Flight: a time base plus known signals by name, whoever produced them

A simulated flight (:mod:`testbed.truth`) and a recorded one (:mod:`testbed.replay`) reach
the FDI unit as the same :class:`~testbed.signals.flight.Flight`.
"""
