# Ablation: the paper's fault50 scenario with the robust MRAC off (INDI alone, v = A_m x + k_g R),
# to measure what the adaptive part adds. `rotorftc paper` flies these variants too.
base: ../paper/fault50.yaml
name: fault50_indi_only
controller:
  type: indi     # the same cascade with MRAC off
