# fault50.yaml with GPS instead of motion capture: 10 Hz, 0.3 m horizontal / 0.5 m vertical noise,
# a velocity fix of 0.1 m/s, 100 ms late (the source's defaults, docs/sensing.md).
base: fault50.yaml
name: realistic_gps_fault50
description: "Realistic preset with GPS instead of mocap (fault50)"
sensors:
  position:
    source: gps
