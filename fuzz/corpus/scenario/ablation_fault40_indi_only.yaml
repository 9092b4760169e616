# Ablation: the paper's fault40 scenario with the robust MRAC off (INDI alone, v = A_m x + k_g R),
# to measure what the adaptive part adds. `rotorftc paper` flies these variants too.
base: ../paper/fault40.yaml
name: fault40_indi_only
controller:
  type: indi     # the same cascade with MRAC off
