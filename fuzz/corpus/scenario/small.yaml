duration_s: 5
log:
  rate_hz: 0
