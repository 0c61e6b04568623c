"""Detection: residuals conditioned and tested, alarms filtered in time.

bands         tare, wrap, low-pass; per-sample bands with a persistence or CUSUM filter
compensation  the bias filter: each flight's sensor biases tracked, innovations whitened
sequential    rate-set CUSUM tests on the filter's innovations (the sequential detector)
validity      data-validity alarms of the flight's channels, scored as detections
"""
