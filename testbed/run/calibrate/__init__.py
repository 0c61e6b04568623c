"""Calibration: a unit's thresholds and what isolation needs, from fault-free flights.

calibration     the one rule (calibrate_from) and the typed Calibration
bands           per-residual band thresholds and the drift rule
sequential      the bias filter and rate-set CUSUM thresholds
extremes        thresholds for a false-alarm rate per hour (block maxima, GEV)
identification  the unit's parameters identified on fault-free flights
sensitivity     numerical fault sensitivity: first responders and their direction
"""
